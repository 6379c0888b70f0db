//! The unit and meaning of every scenario key, in one table, and the commented defaults that
//! `helinav scenarios --defaults` prints from it: each `key = value` line of
//! [`helinav_scenario::Scenario::defaults_toml`] gets a `# unit — meaning` comment.

/// Every key of the defaults: (dotted key, unit (empty: none), meaning).
pub const KEYS: &[(&str, &str, &str)] = &[
    (
        "name",
        "",
        "Run name (the default output folder is runs/NAME/)",
    ),
    ("seed", "", "Seed of every random draw of the run"),
    ("duration_s", "s", "Longest run time"),
    ("mode", "", "follow or navigate"),
    (
        "world.obstacles",
        "µm",
        "Static obstacles: { circle = { center, radius } }, { rect = { min, max } }, { polygon = … }",
    ),
    (
        "world.events",
        "µm, s",
        "Obstacles appearing during the run: { at_s, circle|rect|polygon, velocity_um_s }",
    ),
    (
        "task.reference",
        "µm",
        "Follow mode: the path, { polyline = [[x, y], …] } or { sine = { from, to, amplitude_um, periods } }",
    ),
    ("task.start", "µm", "Start position of the robot's centroid"),
    (
        "task.start_heading_rad",
        "rad",
        "Start heading of the body axis, rad from +x, counter-clockwise",
    ),
    ("robot.length_um", "µm", "Body length"),
    ("robot.width_um", "µm", "Body width"),
    (
        "robot.advance_per_rev_um",
        "µm",
        "Advance per body revolution κ",
    ),
    (
        "robot.step_out_hz",
        "Hz",
        "Step-out frequency f_so_ref at the reference field step_out_field_mt",
    ),
    (
        "robot.step_out_field_mt",
        "mT",
        "Reference field B_ref for step_out_hz",
    ),
    ("robot.step_out_exponent", "", "Exponent n of f_so ∝ |B|^n"),
    ("robot.wobble_deg_at_2hz", "deg", "Wobble angle ψ_2 at 2 Hz"),
    (
        "robot.wobble_max_deg",
        "deg",
        "Cap on the wobble angle ψ_max",
    ),
    (
        "robot.pitch_deg",
        "deg",
        "Pitch angle α of the propulsion axis out of the dish plane",
    ),
    (
        "robot.heading_tau_s",
        "s",
        "Time constant of the body axis turning toward the field's rotation axis",
    ),
    (
        "robot.max_yaw_rate_rad_s",
        "rad/s",
        "Maximum yaw rate of the body axis ω_max; sets R_min (eq. 17)",
    ),
    (
        "actuation.field_mt",
        "mT",
        "Amplitude of the rotating field (eq. 23)",
    ),
    (
        "actuation.mt_per_a",
        "mT/A",
        "Field per ampere of each coil at the workspace centre",
    ),
    (
        "actuation.max_current_a",
        "A",
        "Current limit of every coil's supply, A (set-points are clipped to ±this)",
    ),
    (
        "actuation.coil_tau_ms",
        "ms",
        "Time constant τ = L/R of each coil's first-order current lag",
    ),
    (
        "actuation.slew_a_per_ms",
        "A/ms",
        "Maximum rate of change of a coil current",
    ),
    (
        "actuation.saturation",
        "",
        "Core saturation on (the erf form I_eff = a·erf(b·I), a = 2·I_max, a·b = √π/2, as in ETH's …",
    ),
    (
        "actuation.hysteresis_frac",
        "fraction",
        "Width of the play-operator hysteresis on each coil's effective current, as a fraction of …",
    ),
    (
        "actuation.failed_coils",
        "",
        "Coils that are out of order, numbered 1–8 as in Table I (see crate::layout)",
    ),
    (
        "actuation.true_gain_error",
        "",
        "The twin's true coils: 1σ of each coil's seeded gain error (0.03 = 3 %); the controller keeps the nominal model",
    ),
    (
        "actuation.true_position_error_mm",
        "mm",
        "The twin's true coils: 1σ of each coil's seeded position error",
    ),
    (
        "metrics.course_rotations",
        "",
        "E_θ window: whole field rotations of the course (8 = 1 s at 8 Hz)",
    ),
    (
        "faults.drop_rate",
        "",
        "Fault: each frame is lost with this probability (≤ 0.3)",
    ),
    (
        "faults.corrupt_rate",
        "",
        "Fault: each frame's image gets pixel noise and white stripes with this probability",
    ),
    (
        "faults.outlier_rate",
        "",
        "Fault: each frame shows the robot displaced by faults.outlier_jump_um with this probability",
    ),
    (
        "faults.outlier_jump_um",
        "µm",
        "Fault: the outliers' displacement",
    ),
    (
        "faults.latency_spike_rate",
        "",
        "Fault: each frame a latency spike begins with this probability",
    ),
    (
        "faults.latency_spike_frames",
        "frames",
        "Fault: the extra delay during a latency spike",
    ),
    (
        "faults.latency_spike_length",
        "frames",
        "Fault: how long a latency spike lasts",
    ),
    (
        "actuation.in_plane_face_mm",
        "mm",
        "Distance from the workspace centre to the pole faces of the in-plane coils 1–4",
    ),
    (
        "actuation.tilted_face_radius_mm",
        "mm",
        "Horizontal distance from the workspace centre to the pole faces of the tilted coils 5–8",
    ),
    (
        "actuation.tilt_deg",
        "deg",
        "Downward tilt of the axes of coils 5–8",
    ),
    (
        "actuation.dipole_setback_mm",
        "mm",
        "Distance δ from a pole face back to the coil's equivalent point dipole",
    ),
    (
        "disturbance.scale",
        "×",
        "Overall scale multiplying every magnitude below (0 = no disturbance)",
    ),
    ("disturbance.brownian", "", "Brownian motion on/off"),
    (
        "disturbance.brownian_d_um2_s",
        "µm²/s",
        "Free translational diffusivity D_t from Stokes–Einstein",
    ),
    (
        "disturbance.near_wall_factor",
        "×",
        "Near-wall reduction of the diffusivity (and, by the Einstein relation, of the drag …",
    ),
    (
        "disturbance.drift_sigma_um_s",
        "µm/s",
        "Stationary standard deviation σ of the Ornstein–Uhlenbeck drift flow, per axis",
    ),
    (
        "disturbance.drift_tau_s",
        "s",
        "Correlation time τ of the drift flow",
    ),
    (
        "disturbance.wall_drift_ratio",
        "fraction of speed",
        "Wall-induced lateral drift as a fraction of the forward speed, perpendicular to the body …",
    ),
    (
        "disturbance.wobble_um",
        "µm",
        "Amplitude of the centroid wobble at the body's rotation phase, µm, lateral to the body axis …",
    ),
    (
        "disturbance.gradient_drift",
        "",
        "Field-gradient drift F = ∇(m·B) from the coil model on/off",
    ),
    (
        "disturbance.moment_a_m2",
        "A·m²",
        "Magnetic moment |m| of the robot for the gradient force",
    ),
    (
        "disturbance.white_noise_um_s",
        "µm/s",
        "Gaussian white velocity noise (docs/design.md §3.8) on top of the Brownian motion: the …",
    ),
    (
        "camera.sensor",
        "",
        "\"vision\" (rendered frames, default) or \"ideal\" (true pose + noise)",
    ),
    ("camera.fps", "Hz", "Frame rate"),
    ("camera.pixel_um", "µm/px", "Pixel size in the object plane"),
    ("camera.width_px", "px", "Frame width"),
    ("camera.height_px", "px", "Frame height"),
    (
        "camera.centroid_noise_px",
        "px",
        "Ideal sensor: standard deviation of the centroid noise, per axis",
    ),
    (
        "camera.heading_noise_rad",
        "rad",
        "Ideal sensor: standard deviation of the body-axis heading noise",
    ),
    (
        "camera.latency_frames",
        "frames",
        "Latency: the frame delivered now shows the state this many frames ago",
    ),
    (
        "camera.pixel_noise",
        "fraction",
        "Rendered frames: standard deviation of the Gaussian pixel noise, fraction of full scale",
    ),
    (
        "camera.blur_sigma_px",
        "px",
        "Rendered frames: Gaussian optical blur σ",
    ),
    (
        "camera.background_level",
        "fraction",
        "Rendered frames: background (bright-field) level, fraction of full scale",
    ),
    (
        "camera.robot_level",
        "fraction",
        "Rendered frames: level inside the robot, fraction of full scale",
    ),
    (
        "camera.obstacle_level",
        "fraction",
        "Rendered frames: level inside an obstacle, fraction of full scale",
    ),
    (
        "camera.supersample",
        "sub-rows/px",
        "Rendered frames: sub-scanlines per pixel row for anti-aliasing (coverage is exact along each …",
    ),
    (
        "camera.frame_drop_prob",
        "probability",
        "Probability that a frame is lost (delivered as FrameContent::Lost)",
    ),
    (
        "controller.kind",
        "",
        "Which controller: plos, pid, plos-pid, plos-pid-eso (the paper's), ilos",
    ),
    (
        "controller.nominal_hz",
        "Hz",
        "Nominal rotation frequency; the nominal speed is F at this frequency (eq. 1)",
    ),
    (
        "controller.lookahead_factor",
        "× R_min",
        "Look-ahead factor: L = factor·R_min with R_min = v/ω_max (eq. 17: factor 2)",
    ),
    ("controller.k_los_per_um", "rad/µm", "K_LOS of eq. 18"),
    (
        "controller.plos_pursuit",
        "",
        "PLOS aims from the robot at the look-ahead point instead of using −atan2(d, b)",
    ),
    ("controller.kp_rad_per_um", "rad/µm", "K_p of eq. 19"),
    ("controller.ki_rad_per_um_s", "rad/(µm·s)", "K_i of eq. 19"),
    ("controller.kd_rad_s_per_um", "rad·s/µm", "K_d of eq. 19"),
    (
        "controller.integral_limit_rad",
        "rad",
        "Anti-windup: bound on |K_i ∫e_la|",
    ),
    (
        "controller.integral_band_um",
        "µm",
        "Integral separation: the PID integrates only while |e_la| ≤ this",
    ),
    (
        "controller.derivative_tau_s",
        "s",
        "Time constant of the PID's derivative filter",
    ),
    (
        "controller.max_deviation_rad",
        "rad",
        "Bound on every law's deviation |ψ − γ| from the path direction",
    ),
    (
        "controller.mu",
        "ratio",
        "μ of eq. 20: weight ratio of PLOS to PID",
    ),
    (
        "controller.lowpass_tau_s",
        "s",
        "Time constant of the low-pass LP(·) of eq. 20, s (0 = none)",
    ),
    (
        "controller.eso_bandwidth_rad_s",
        "rad/s",
        "ESO bandwidth ω_o (both observer poles at −ω_o)",
    ),
    (
        "controller.eso_discretisation",
        "",
        "ESO discretisation: exact (pole-matched) or euler",
    ),
    (
        "controller.eso_input",
        "",
        "Heading used for the ESO's expected velocity g: command or body",
    ),
    (
        "controller.eso_predict_position",
        "",
        "Steer from the ESO's latency-compensated position estimate instead of the measurement",
    ),
    (
        "controller.latency_frames",
        "frames",
        "Measurement latency the controller assumes (camera.latency_frames when absent)",
    ),
    (
        "controller.heading_source",
        "",
        "Source of E_θ: auto, positions, body, estimate",
    ),
    (
        "controller.course_window_frames",
        "frames",
        "Window of the position-based course (eq. 3 over several frames)",
    ),
    (
        "controller.ilos_sigma",
        "",
        "ILOS integral weight σ (dimensionless)",
    ),
    (
        "controller.ilos_integral_limit_um",
        "µm",
        "ILOS anti-windup: bound on |σ·y_int|",
    ),
    (
        "controller.step_out_fraction",
        "fraction",
        "Step-out margin: the commanded frequency never exceeds this fraction of the step-out …",
    ),
    (
        "controller.stop_at_end",
        "",
        "Stop the robot (f = 0) once it has passed the end of the path",
    ),
    (
        "controller.turn_rate_factor",
        "× ω_max",
        "Slew limit of the commanded heading as a multiple of the robot's yaw-rate bound ω_max …",
    ),
    (
        "vision.pixel_um",
        "µm/px",
        "Size of one (square) pixel in the dish plane",
    ),
    (
        "vision.origin_um",
        "µm",
        "World position of the image's lower-left corner, µm (see Calibration)",
    ),
    ("vision.robot_length_um", "µm", "Robot body length"),
    ("vision.robot_width_um", "µm", "Robot body width"),
    (
        "vision.robot_area_tol",
        "fraction",
        "Relative tolerance on the robot's blob area: accepted when |ln(area / expected)| ≤ ln(1 + tol)",
    ),
    (
        "vision.robot_elongation_tol",
        "fraction",
        "Relative tolerance on the robot's elongation (length / width), same form",
    ),
    (
        "vision.threshold",
        "",
        "Threshold: \"background\", \"otsu\" or { fixed = 0–255 }",
    ),
    (
        "vision.min_contrast",
        "fraction",
        "Minimal background − dark contrast, as a fraction of full scale (0–1)",
    ),
    (
        "vision.noise_sigmas",
        "σ",
        "The threshold stays at least this many noise σ below the background level",
    ),
    (
        "vision.min_blob_area_px",
        "px",
        "Blobs with fewer dark pixels than this are ignored (specks)",
    ),
    (
        "vision.ring_px",
        "px",
        "Width of the ring of sub-threshold pixels around a blob that still counts in the …",
    ),
    (
        "vision.blur_sigma_px",
        "px",
        "Gaussian blur σ of the optics; subtracted (as a variance) from the second moments when …",
    ),
    (
        "vision.split_neck_frac",
        "fraction",
        "Blobs are split at narrow necks (watershed on the distance transform) when the neck is …",
    ),
    (
        "vision.ambiguous_solidity",
        "fraction",
        "A blob that cannot be split but whose solidity (area / convex-hull area) is below this is …",
    ),
    (
        "vision.max_dark_fraction",
        "fraction",
        "Frames more than this fraction dark are corrupt (0–1)",
    ),
    (
        "vision.max_noise",
        "fraction",
        "Frames whose background noise σ exceeds this fraction of full scale are corrupt",
    ),
    (
        "vision.roi_margin_px",
        "px",
        "Margin around the predicted robot footprint for region-of-interest processing",
    ),
    (
        "vision.full_frame_every",
        "frames",
        "Process the full frame every this many frames even while tracking (refreshes the obstacles …",
    ),
    (
        "vision.max_speed_um_s",
        "µm/s",
        "Largest speed the robot can reach: a measurement further from the prediction than …",
    ),
    (
        "vision.gate_um",
        "µm",
        "Constant part of the outlier gate (centroid noise, wobble)",
    ),
    (
        "vision.max_missed",
        "frames",
        "After this many consecutive rejected or missing measurements the track is dropped and the …",
    ),
    (
        "vision.velocity_window",
        "positions",
        "Number of recent accepted positions used for the velocity estimate (least squares)",
    ),
    (
        "vision.min_resolve_speed_um_s",
        "µm/s",
        "Below this speed the motion does not resolve the 180° heading ambiguity",
    ),
    (
        "vision.sensor_height_px",
        "px",
        "Sensor height: places pose-only measurements (the twin's ideal sensor) in the image",
    ),
    (
        "vision.threads",
        "count",
        "Threads for a large region (≥ 2¹⁸ px, i.e. full frames): the row scan and the blob …",
    ),
    (
        "vision.capture.scan_every_frames",
        "frames",
        "Every this many requests one is a binned full-frame scan (1 = always scan; 0 = never …",
    ),
    (
        "vision.capture.scan_binning",
        "px/px",
        "Binning factor of the scans, 1–16 (1 = full resolution scans)",
    ),
    (
        "vision.capture.roi_margin_um",
        "µm",
        "Margin of the robot's window beyond its half-length and the outlier gate: it covers the …",
    ),
    (
        "vision.capture.moving_reach_um",
        "µm",
        "Confirmed moving obstacles whose predicted box comes within this distance of the robot's …",
    ),
    (
        "vision.obstacle_tracks.confirm_detections",
        "detections",
        "A track is confirmed after this many associated detections (M)",
    ),
    (
        "vision.obstacle_tracks.gate_um",
        "µm",
        "Constant part of the association gate (centroid noise, binning)",
    ),
    (
        "vision.obstacle_tracks.max_speed_um_s",
        "µm/s",
        "Largest obstacle speed: the gate grows by this × the time since last seen",
    ),
    (
        "vision.obstacle_tracks.size_tol",
        "fraction",
        "Relative tolerance on the enclosing radius for an association",
    ),
    (
        "vision.obstacle_tracks.drop_after_s",
        "s",
        "A confirmed track is dropped when a processed region covered it and it has not been seen for …",
    ),
    (
        "vision.obstacle_tracks.velocity_window",
        "centres",
        "Number of recent centres in the velocity fit (≥ 2)",
    ),
    (
        "vision.obstacle_tracks.position_sigma_um",
        "µm",
        "Floor of the per-detection centroid noise in the velocity's uncertainty",
    ),
    (
        "vision.obstacle_tracks.moving_speed_um_s",
        "µm/s",
        "A track is moving when its speed exceeds both this and 3 × its velocity σ",
    ),
    ("planner.nominal_hz", "Hz", "Nominal rotation frequency"),
    (
        "supervisor.watchdog_s",
        "s",
        "Watchdog: the coil currents are zeroed when no valid pose has arrived for this long",
    ),
    (
        "supervisor.arrive_tolerance_um",
        "µm",
        "The task is done when the true robot is within this distance of the end of the reference",
    ),
    (
        "supervisor.settle_band_um",
        "µm",
        "The settling band for the settling-time metric",
    ),
    (
        "navigation.map_cell_um",
        "µm",
        "Cell size of the world model's occupancy grid",
    ),
    (
        "navigation.inflation_radius_um",
        "µm",
        "Inflation radius: the clearance every planned point keeps from the obstacles",
    ),
    (
        "navigation.survey_scans",
        "scans",
        "Full-view scans the survey waits for before the first plan",
    ),
    (
        "navigation.emergency_horizon_s",
        "s",
        "A blockage reached within this time on the plan switches to the emergency (IAPF); further …",
    ),
    (
        "navigation.prediction_horizon_s",
        "s",
        "Moving obstacles are predicted at constant velocity over this horizon",
    ),
    (
        "navigation.replan_latency_frames",
        "frames",
        "A global replan, started at frame k, is adopted at frame k + this (it runs beside the loop …",
    ),
    (
        "navigation.local_target_beyond_um",
        "µm",
        "The local target is the first free point of the global path at least this far beyond the …",
    ),
    (
        "navigation.local_target_blocked_s",
        "s",
        "A local target that stays blocked this long triggers a global replan",
    ),
    (
        "navigation.local_end_tolerance_um",
        "µm",
        "The local path ends (past the obstacle) when the robot is this close to its end",
    ),
    (
        "navigation.rejoin_band_um",
        "µm",
        "Back on the global path when |E_d| (estimated) stays below this for 10 frames",
    ),
    (
        "navigation.moving_margin_um",
        "µm",
        "The moving-obstacle part of the blockage check keeps this extra clearance",
    ),
    (
        "replanner.kind",
        "",
        "Emergency local planner: \"iapf\" (the paper's) or \"apf\" (plain)",
    ),
    (
        "replanner.speed_um_s",
        "µm/s",
        "Cruise speed v_max: the local path's speed bound",
    ),
    ("replanner.k_att", "1/s²", "Attraction gain k_a of eq. 10"),
    (
        "replanner.attract_saturation_um",
        "µm",
        "Distance beyond which the attraction's magnitude stops growing: |F_a| ≤ k_att · …",
    ),
    ("replanner.k_rep", "µm⁴/s²", "Repulsion gain k_r of eq. 11"),
    (
        "replanner.influence_um",
        "µm",
        "Influence range λ_o of eq. 11, µm beyond the (inflated) obstacle surface",
    ),
    (
        "replanner.k_rot",
        "µm/s²",
        "Rotating-force gain k_s of eq. 13",
    ),
    (
        "replanner.rotation_deg",
        "deg",
        "Rotation angle of T_R in eq. 13, in (0, 90]",
    ),
    ("replanner.damping", "1/s", "Damping gain k of eq. 14"),
    ("replanner.step_s", "s", "Integration step dt"),
    (
        "replanner.horizon_s",
        "s",
        "Look-ahead of crate::iapf::LocalPlanner::plan",
    ),
    (
        "replanner.target_tolerance_um",
        "µm",
        "The target counts as reached within this distance",
    ),
    (
        "replanner.stuck_window_s",
        "s",
        "Window of the no-progress and oscillation tests",
    ),
    (
        "replanner.stuck_progress_fraction",
        "fraction",
        "Stuck when the progress toward the target over the window is below this fraction of v_max × …",
    ),
    (
        "replanner.balance_fraction",
        "fraction",
        "Eq. 12's condition: stuck when |F_a + ΣF_r| < this fraction of |F_a| while ΣF_r ≠ 0 and the …",
    ),
    (
        "replanner.oscillation_reversals",
        "count",
        "Oscillating when the path reverses direction (consecutive steps at > 90°) this many times …",
    ),
    (
        "replanner.max_attempts",
        "count",
        "Rotating-force attempts without progress before giving up as Stuck",
    ),
    (
        "replanner.attempt_timeout_s",
        "s",
        "One attempt fails when it has not escaped after this long",
    ),
    (
        "replanner.escape_margin_um",
        "µm",
        "Escaped once the distance to the target is this much below its value when stuck was detected",
    ),
    (
        "replanner.probe_range_um",
        "µm",
        "How far the freer-side probes look",
    ),
    (
        "replanner.clearance_offset_um",
        "µm",
        "Subtracted from the static query's distance to get the clearance ρ",
    ),
    (
        "replanner.moving_inflation_um",
        "µm",
        "Added to each moving obstacle's radius (the robot's own extent)",
    ),
];

/// The unit and meaning of `key`.
pub fn describe(key: &str) -> Option<(&'static str, &'static str)> {
    KEYS.iter()
        .find(|(k, _, _)| *k == key)
        .map(|(_, u, m)| (*u, *m))
}

/// The reference path the printed defaults carry as an example (it has no default), µm.
pub const EXAMPLE_REFERENCE: &str = "reference = { polyline = [[150.0, 150.0], [1500.0, 150.0]] }";

/// Column the comments start at.
const COMMENT_COLUMN: usize = 34;

/// `text` (a TOML document as `toml` pretty-prints it) with every multi-line array joined onto
/// one line and a `# unit — meaning` comment after every `key = value`. Errors list the keys
/// that have no entry in [`KEYS`].
pub fn commented(text: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut section = String::new();
    let mut missing = Vec::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        let t = line.trim();
        if t.starts_with('[') && t.ends_with(']') && !t.contains('=') {
            section = t.trim_matches(|c| c == '[' || c == ']').to_string();
            out.push_str(line);
            out.push('\n');
            if section == "task" && !text.contains("\nreference = ") {
                // No default: an example, so that the document runs as it is.
                let (unit, meaning) = describe("task.reference").unwrap_or(("µm", "the path"));
                out.push_str(&format!(
                    "{EXAMPLE_REFERENCE}  # {unit} — {meaning} (no default; an example)\n"
                ));
            }
            continue;
        }
        let Some((k, v)) = line.split_once(" = ").filter(|_| !t.starts_with('#')) else {
            out.push_str(line);
            out.push('\n');
            continue;
        };
        let mut value = v.trim().to_string();
        if value.starts_with('[') && !value.ends_with(']') {
            // A pretty-printed array: gather its items onto one line.
            let mut items = Vec::new();
            let rest = value.trim_start_matches('[').trim();
            if !rest.is_empty() {
                items.push(rest.trim_end_matches(',').to_string());
            }
            for l in lines.by_ref() {
                let l = l.trim();
                if l == "]" {
                    break;
                }
                items.push(l.trim_end_matches(',').to_string());
            }
            value = format!("[{}]", items.join(", "));
        }
        let key = k.trim();
        let dotted = if section.is_empty() {
            key.to_string()
        } else {
            format!("{section}.{key}")
        };
        let assignment = format!("{key} = {value}");
        match describe(&dotted) {
            Some((unit, meaning)) => {
                let unit = if unit.is_empty() { "no unit" } else { unit };
                let pad = COMMENT_COLUMN
                    .saturating_sub(assignment.chars().count())
                    .max(1);
                out.push_str(&format!("{assignment}{:pad$}# {unit} — {meaning}\n", ""));
            }
            None => missing.push(dotted),
        }
    }
    if missing.is_empty() {
        Ok(out)
    } else {
        Err(format!(
            "scenario keys without a description: {}",
            missing.join(", ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use helinav_scenario::Scenario;
    use std::path::Path;

    fn printed() -> String {
        commented(&Scenario::defaults_toml().unwrap()).unwrap()
    }

    #[test]
    fn the_commented_defaults_parse_back_to_the_defaults() {
        let text = printed();
        let sc = Scenario::parse(&text, "<defaults>", Path::new(".")).expect("parses");
        let d = Scenario::default();
        // Every section as the loader applied it (the base folder aside).
        let strip = |s: &Scenario| {
            let mut s = s.clone();
            s.base_dir = Default::default();
            s.task.reference = None;
            format!("{s:?}")
        };
        assert_eq!(strip(&sc), strip(&d));
    }

    #[test]
    fn every_key_line_has_a_unit_and_meaning_comment() {
        let text = printed();
        let mut n = 0;
        for line in text
            .lines()
            .filter(|l| !l.starts_with('#') && l.contains(" = "))
        {
            let (_, comment) = line.split_once("# ").unwrap_or_else(|| panic!("{line}"));
            let (unit, meaning) = comment
                .split_once(" — ")
                .unwrap_or_else(|| panic!("{line}"));
            assert!(!unit.is_empty() && meaning.len() > 3, "{line}");
            n += 1;
        }
        // Every entry of the table is printed (none stale), each once.
        assert_eq!(n, KEYS.len());
        let mut keys: Vec<&str> = KEYS.iter().map(|k| k.0).collect();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), KEYS.len());
    }

    #[test]
    fn a_key_without_a_description_is_reported() {
        let err = commented("[robot]\nno_such_key = 1\n").unwrap_err();
        assert!(err.contains("robot.no_such_key"), "{err}");
    }
}
