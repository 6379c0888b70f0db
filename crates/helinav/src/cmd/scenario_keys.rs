//! The unit and meaning of every scenario key, and the commented defaults that
//! `helinav scenarios --defaults` prints from them: each `key = value` line of
//! [`helinav_scenario::Scenario::defaults_toml`] gets a `# unit — meaning` comment.
//!
//! The sections declared with [`helinav_core::param_table!`] ([`DECLARED`]) carry their keys'
//! units and meanings themselves; [`OTHER_KEYS`] lists the keys of the other sections.

use helinav_actuation::ActuationParams;
use helinav_control::ControllerParams;
use helinav_core::param_table::ParamSpec;
use helinav_core::robot::RobotParams;
use helinav_vision::VisionParams;
use std::borrow::Cow;

/// The sections declared with [`helinav_core::param_table!`], each with its sub-tables.
pub const DECLARED: &[&[ParamSpec]] = &[
    RobotParams::PARAMS,
    ActuationParams::PARAMS,
    ControllerParams::PARAMS,
    VisionParams::PARAMS,
];

/// The keys of the sections not declared with [`helinav_core::param_table!`]:
/// (dotted key, unit (empty: none), meaning).
pub const OTHER_KEYS: &[(&str, &str, &str)] = &[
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

/// Longest meaning printed, characters (a longer one is cut at a word, with ` …`).
const MAX_MEANING: usize = 90;

/// The meaning of a declared key as one comment: the first sentence of its doc comment
/// without rustdoc markup and `[assume]` marks, cut to [`MAX_MEANING`], then the names it
/// accepts and the key it defaults to.
fn meaning_of(spec: &ParamSpec) -> String {
    let doc = spec
        .meaning()
        .replace(" \\[assume\\]", "")
        .replace("[`", "")
        .replace("`]", "")
        .replace('`', "");
    // A sentence ends at a full stop before a capital (not in "eq. 17" or "i.e. full").
    let end = doc
        .match_indices(". ")
        .find(|(i, _)| doc[i + 2..].starts_with(char::is_uppercase))
        .map_or(doc.len(), |(i, _)| i);
    let first = doc[..end].strip_suffix('.').unwrap_or(&doc[..end]);
    let mut m = if first.chars().count() <= MAX_MEANING {
        first.to_string()
    } else {
        let cut: String = first.chars().take(MAX_MEANING).collect();
        let cut = cut.rsplit_once(' ').map_or(cut.as_str(), |(head, _)| head);
        format!("{} …", cut.trim_end_matches([',', ';', ':']))
    };
    if !spec.choices.is_empty() {
        m.push_str(&format!(": {}", spec.choices.join(", ")));
    }
    if let Some(from) = spec.default_from {
        m.push_str(&format!(" ({from} when absent)"));
    }
    m
}

/// Every key of the declared sections (sub-tables expanded).
pub fn declared_keys() -> Vec<&'static ParamSpec> {
    let mut keys = Vec::new();
    for section in DECLARED {
        ParamSpec::for_each_key(section, &mut |p| keys.push(p));
    }
    keys
}

/// The unit and meaning of `key`.
pub fn describe(key: &str) -> Option<(&'static str, Cow<'static, str>)> {
    if let Some(spec) = declared_keys().into_iter().find(|p| p.key == key) {
        return Some((spec.unit, Cow::Owned(meaning_of(spec))));
    }
    OTHER_KEYS
        .iter()
        .find(|(k, _, _)| *k == key)
        .map(|(_, u, m)| (*u, Cow::Borrowed(*m)))
}

/// The reference path the printed defaults carry as an example (it has no default), µm.
pub const EXAMPLE_REFERENCE: &str = "reference = { polyline = [[150.0, 150.0], [1500.0, 150.0]] }";

/// Column the comments start at.
const COMMENT_COLUMN: usize = 34;

/// `text` (a TOML document as `toml` pretty-prints it) with every multi-line array joined onto
/// one line and a `# unit — meaning` comment after every `key = value`. Errors list the keys
/// that have no description ([`describe`]).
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
                let (unit, meaning) =
                    describe("task.reference").unwrap_or(("µm", Cow::Borrowed("the path")));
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
    use helinav_core::param_table::{ParamSection, Range};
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
        // Every key described is printed (none stale), each once: the declared keys that
        // have a default and every other entry.
        let declared = declared_keys();
        let with_default = declared.iter().filter(|p| p.default != "None").count();
        assert_eq!(n, with_default + OTHER_KEYS.len());
        let mut keys: Vec<&str> = declared.iter().map(|p| p.key).collect();
        keys.extend(OTHER_KEYS.iter().map(|k| k.0));
        let all = keys.len();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), all);
    }

    /// The table at the dotted `path` of `doc`.
    fn table_at<'a>(doc: &'a toml::Table, path: &str) -> &'a toml::Table {
        path.split('.').fold(doc, |t, k| {
            t.get(k)
                .and_then(toml::Value::as_table)
                .unwrap_or_else(|| panic!("no table {path}"))
        })
    }

    /// The printed defaults of section `T` are `T::default()`, key for key, and they are
    /// exactly the keys `T` declares (those with a default value; sub-tables recursively).
    fn printed_section_is_declared<T: ParamSection + serde::Serialize>(doc: &toml::Table) {
        let printed = table_at(doc, T::SECTION);
        let expected = toml::Table::try_from(T::default()).unwrap();
        assert_eq!(printed, &expected, "[{}]", T::SECTION);
        fn keys(specs: &[ParamSpec], t: &toml::Table) {
            let declared: Vec<&str> = specs
                .iter()
                .filter(|p| p.default != "None")
                .map(ParamSpec::name)
                .collect();
            let printed: Vec<&str> = t.keys().map(String::as_str).collect();
            let mut d = declared.clone();
            d.sort();
            let mut p = printed.clone();
            p.sort();
            assert_eq!(d, p, "{declared:?}");
            for s in specs {
                if let Some(sub) = s.table {
                    keys(sub, t[s.name()].as_table().unwrap());
                }
            }
        }
        keys(T::PARAMS, printed);
    }

    #[test]
    fn each_declared_section_prints_its_declared_defaults() {
        let doc: toml::Table = printed().parse().unwrap();
        printed_section_is_declared::<RobotParams>(&doc);
        printed_section_is_declared::<ActuationParams>(&doc);
        printed_section_is_declared::<ControllerParams>(&doc);
        printed_section_is_declared::<VisionParams>(&doc);
    }

    /// Values just inside and just outside `range` for a key whose default is `default`
    /// (integer keys step by 1, float keys by one ulp; floats also try NaN and ±∞).
    fn probes(
        range: &Range,
        default: Option<&toml::Value>,
    ) -> (Vec<toml::Value>, Vec<toml::Value>) {
        use toml::Value::{Float, Integer};
        let (mut inside, mut outside) = (Vec::new(), Vec::new());
        let integer = matches!(default, Some(Integer(_)));
        let lo = range.lo > f64::NEG_INFINITY;
        let hi = range.hi < f64::INFINITY;
        if integer {
            let step = |b: f64, open: bool, up: bool| {
                let b = b as i64;
                let d = if up { 1 } else { -1 };
                if open { (b + d, b) } else { (b, b - d) }
            };
            if lo {
                let (i, o) = step(range.lo, range.lo_open, true);
                inside.push(Integer(i));
                outside.push(Integer(o));
            }
            if hi {
                let (i, o) = step(range.hi, range.hi_open, false);
                inside.push(Integer(i));
                outside.push(Integer(o));
            }
        } else {
            if lo {
                let b = range.lo;
                let (i, o) = if range.lo_open {
                    (b.next_up(), b)
                } else {
                    (b, b.next_down())
                };
                inside.push(Float(i));
                outside.push(Float(o));
            }
            if hi {
                let b = range.hi;
                let (i, o) = if range.hi_open {
                    (b.next_down(), b)
                } else {
                    (b, b.next_up())
                };
                inside.push(Float(i));
                outside.push(Float(o));
            }
            if !lo && !hi {
                inside.push(Float(-1e300));
                inside.push(Float(1e300));
            }
            outside.extend([
                Float(f64::NAN),
                Float(f64::INFINITY),
                Float(f64::NEG_INFINITY),
            ]);
        }
        (inside, outside)
    }

    /// `doc` with the dotted `key` set to `v` (every element of an array key).
    fn with_value(doc: &toml::Table, key: &str, v: &toml::Value) -> toml::Table {
        let mut doc = doc.clone();
        let (path, name) = key.rsplit_once('.').unwrap();
        let mut t = &mut doc;
        for k in path.split('.') {
            t = t.get_mut(k).and_then(toml::Value::as_table_mut).unwrap();
        }
        let value = match t.get(name) {
            Some(toml::Value::Array(a)) => toml::Value::Array(vec![v.clone(); a.len()]),
            _ => v.clone(),
        };
        t.insert(name.to_string(), value);
        doc
    }

    /// Every declared range of section `T` accepts the values just inside it (`T`'s range
    /// check, the rest at the defaults) and the scenario loader rejects the values just
    /// outside it, naming the key.
    fn ranges_hold<T: ParamSection + serde::Serialize + serde::de::DeserializeOwned>(
        doc: &toml::Table,
    ) {
        let mut n = 0;
        let mut specs = Vec::new();
        ParamSpec::for_each_key(T::PARAMS, &mut |p| specs.push(p));
        for spec in specs {
            let Some(range) = spec.range else { continue };
            let section = T::SECTION;
            let path = &spec.key[section.len() + 1..];
            let defaults = toml::Table::try_from(T::default()).unwrap();
            let (_, name) = spec.key.rsplit_once('.').unwrap();
            let parent = path
                .rsplit_once('.')
                .map_or(&defaults, |(p, _)| table_at(&defaults, p));
            let default = match parent.get(name) {
                Some(toml::Value::Array(a)) => a.first(),
                other => other,
            };
            let (inside, outside) = probes(&range, default);
            for v in inside {
                let sub = table_at(&with_value(doc, spec.key, &v), section).clone();
                let p: T = toml::Value::Table(sub)
                    .try_into()
                    .unwrap_or_else(|e| panic!("{} = {v}: {e}", spec.key));
                assert_eq!(
                    p.check_ranges(),
                    Ok(()),
                    "{} = {v} is inside {range}",
                    spec.key
                );
                n += 1;
            }
            for v in outside {
                let text = toml::to_string(&with_value(doc, spec.key, &v)).unwrap();
                let e = Scenario::parse(&text, "<probe>", Path::new("."))
                    .err()
                    .unwrap_or_else(|| panic!("{} = {v} is outside {range}", spec.key));
                // The key itself, or one element of an array key.
                let named = e.key.as_deref().unwrap_or_default();
                let element = named.strip_prefix(spec.key).unwrap_or("-");
                assert!(
                    element.is_empty() || element.starts_with('['),
                    "{} = {v}: {e}",
                    spec.key
                );
                n += 1;
            }
        }
        assert!(n > 0, "[{}] declares no range", T::SECTION);
    }

    #[test]
    fn each_declared_range_accepts_just_inside_and_rejects_just_outside() {
        let doc: toml::Table = printed().parse().unwrap();
        ranges_hold::<RobotParams>(&doc);
        ranges_hold::<ActuationParams>(&doc);
        ranges_hold::<ControllerParams>(&doc);
        ranges_hold::<VisionParams>(&doc);
    }

    /// The value at the dotted `key` of `doc`.
    fn value_at<'a>(doc: &'a toml::Table, key: &str) -> &'a toml::Value {
        let (path, name) = key.rsplit_once('.').unwrap();
        &table_at(doc, path)[name]
    }

    #[test]
    fn each_declared_default_from_is_what_the_scenario_derives() {
        let doc: toml::Table = printed().parse().unwrap();
        let derived: Vec<_> = declared_keys()
            .into_iter()
            .filter_map(|p| p.default_from.map(|from| (p.key, from)))
            .collect();
        assert_eq!(derived.len(), 6, "{derived:?}");
        for (key, from) in derived {
            // The file writes `from` (changed from its default) and not `key`.
            let changed = match value_at(&doc, from) {
                toml::Value::Float(v) => toml::Value::Float(v * 1.0625),
                toml::Value::Integer(v) => toml::Value::Integer(v + 1),
                other => panic!("{from} = {other}"),
            };
            let mut file = with_value(&doc, from, &changed);
            let (path, name) = key.rsplit_once('.').unwrap();
            let mut t = &mut file;
            for k in path.split('.') {
                t = t.get_mut(k).and_then(toml::Value::as_table_mut).unwrap();
            }
            t.remove(name);
            let text = toml::to_string(&file).unwrap();
            let sc = Scenario::parse(&text, "<derived>", Path::new("."))
                .unwrap_or_else(|e| panic!("{from} = {changed}: {e}"));
            let loaded = toml::Table::try_from(&sc).unwrap();
            assert_eq!(value_at(&loaded, key), &changed, "{key} from {from}");
        }
    }

    #[test]
    fn a_key_without_a_description_is_reported() {
        let err = commented("[robot]\nno_such_key = 1\n").unwrap_err();
        assert!(err.contains("robot.no_such_key"), "{err}");
    }
}
