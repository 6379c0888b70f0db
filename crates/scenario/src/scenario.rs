//! Scenario files (docs/design.md §4): one TOML file describes one run.
//!
//! Every table is `deny_unknown_fields`; every missing key takes its documented default (the
//! docs/physics.md defaults live in the parameter structs of the crates that own them: `[robot]` in
//! `helinav_core::robot`, `[actuation]` in `helinav_actuation`, `[disturbance]`, `[camera]` and
//! `[faults]` in `helinav_core::rig_spec`, `[controller]` in `helinav_control`, `[vision]` in
//! `helinav_vision`; the supervisor's own keys are here). [`Scenario::defaults_toml`] prints all of them as one
//! complete TOML document (`helinav scenarios --defaults`).
//!
//! Loading is three steps, each of whose errors names the file, the line and the key:
//! 1. the TOML parse and serde decoding (unknown keys, wrong types);
//! 2. a scan for NaN / infinite floats anywhere in the file;
//! 3. validation of every section (negative sizes, out-of-range values, inconsistent keys).
//!
//! Relative map paths are resolved against the scenario file's folder.

use crate::toml_lines::KeyIndex;
use helinav_actuation::ActuationError;
use helinav_actuation::params::ActuationParams;
use helinav_control::ControllerParams;
use helinav_core::Vec2;
use helinav_core::param_table::ParamSpec;
use helinav_core::params::{ParamError, check_positive, check_range};
use helinav_core::rig_spec::{CameraParams, DisturbanceParams};
use helinav_core::robot::RobotParams;
use helinav_planning::iapf::IapfError;
use helinav_vision::{VisionError, VisionParams};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A scenario error: which file, which line (when the key is written in the file), which key,
/// and what is wrong. Displays as `file:line: key: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ScenarioError {
    /// The scenario file (or `<builtin NAME>` for an embedded one).
    pub file: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// Dotted key, e.g. `robot.length_um` or `world.obstacles[1].circle.radius`.
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        write!(f, ": ")?;
        if let Some(k) = &self.key {
            write!(f, "{k}: ")?;
        }
        write!(f, "{}", self.message)
    }
}

/// Most points a reference path may have, written or sampled (a sine is sampled every ≤ 2 µm
/// of chord and ≥ 64 times per period; docs/design.md §6).
pub const MAX_REFERENCE_POINTS: usize = 1_000_000;

/// Most camera frames one run may have (`duration_s × camera.fps`): the per-frame log is kept
/// in memory (docs/design.md §6).
pub const MAX_FRAMES: usize = 1_000_000;

/// Most pixels of one camera frame (`camera.width_px × camera.height_px`), 2²⁴ = 4096 × 4096.
pub const MAX_FRAME_PX: u64 = 1 << 24;

/// Fastest field rotation a scenario may command, Hz: the twin integrates the coil currents per
/// ≤ 1 ms step with the set-point held (docs/physics.md), so a faster field would get fewer than
/// ten steps per turn. Real helical robots step out well below it (the default: 10 Hz at 10 mT).
pub const MAX_ROTATION_HZ: f64 = 100.0;

/// What a run does (docs/design.md §4 `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Track `task.reference`.
    #[default]
    Follow,
    /// Plan from `task.start` to `task.goal` and follow the plan.
    Navigate,
}

/// An optional occupancy map under the world (`world.map`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    /// `.png`, `.pgm` or `.map` file; a relative path is resolved against the scenario file.
    pub file: PathBuf,
    /// Size of one map cell or pixel, µm.
    pub cell_um: f64,
    /// Gray level below which an image pixel is an obstacle (images only; default 128).
    #[serde(default = "default_threshold")]
    pub threshold: u8,
}

fn default_threshold() -> u8 {
    128
}

/// A disc, as written in a scenario (`circle = { center, radius }`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    /// Centre, µm.
    pub center: Vec2,
    /// Radius, µm.
    pub radius: f64,
}

/// An axis-aligned rectangle (`rect = { min, max }`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RectSpec {
    /// Lower-left corner, µm.
    pub min: Vec2,
    /// Upper-right corner, µm.
    pub max: Vec2,
}

/// A polygon (`polygon = { vertices }`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolygonSpec {
    /// Vertices in order, µm.
    pub vertices: Vec<Vec2>,
}

/// An obstacle that appears during the run (`world.events`), possibly moving. Exactly one of
/// `circle`, `rect`, `polygon` is given.
///
/// Without a trigger it appears at `at_s`. With `when_robot_within_um` and/or `after_event` it
/// is *triggered*: `at_s` only arms it (with `after_event = k`, so does the appearance of
/// `world.events[k]`), and it appears at the first camera period, while armed, at which the
/// robot's true centre *comes* within `when_robot_within_um` of its edge (it was farther at the
/// previous period; the run's first period counts as coming from afar), never over the
/// robot's body. An event armed while the robot is already inside its reach waits for the
/// robot to leave and come back.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventSpec {
    /// Time of appearance (of arming, for a triggered event), s.
    pub at_s: f64,
    /// Triggered by the robot: appears once the robot's centre is this close to the obstacle's
    /// edge, µm (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub when_robot_within_um: Option<f64>,
    /// Armed only once `world.events[k]` (an earlier event) has appeared.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after_event: Option<usize>,
    /// A disc.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub circle: Option<CircleSpec>,
    /// A rectangle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rect: Option<RectSpec>,
    /// A polygon.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<PolygonSpec>,
    /// Constant velocity after appearing, µm/s (default at rest).
    #[serde(default)]
    pub velocity_um_s: Vec2,
}

/// Largest workspace side, µm (10 cm).
pub const MAX_WORKSPACE_UM: f64 = 1e5;

/// Largest size or coordinate of a scenario's shape, in workspace diagonals: a shape may lie
/// partly outside the dish, but not be absurdly large or far (a radius of 1e300 µm covers every
/// frame, so no obstacle edge is ever seen).
pub const SHAPE_EXTENT_DIAGONALS: f64 = 10.0;

/// A scenario's obstacle shape, checked beyond [`helinav_core::Shape::validate`]: a polygon
/// must enclose an area (not collinear or repeated vertices), and no size or coordinate may
/// exceed [`SHAPE_EXTENT_DIAGONALS`] workspace diagonals.
pub fn input_shape(s: &helinav_core::Shape, workspace_um: Vec2) -> Result<(), String> {
    use helinav_core::Shape;
    s.validate().map_err(|e| e.to_string())?;
    let limit = SHAPE_EXTENT_DIAGONALS * workspace_um[0].hypot(workspace_um[1]);
    let far = |p: &Vec2| p[0].abs() > limit || p[1].abs() > limit;
    let too_far = match s {
        Shape::Circle { center, radius } => far(center) || *radius > limit,
        Shape::Rect { min, max } => far(min) || far(max),
        Shape::Polygon { vertices } => vertices.iter().any(far),
    };
    if too_far {
        return Err(format!(
            "a size or coordinate beyond {limit:.0} µm ({SHAPE_EXTENT_DIAGONALS} workspace \
             diagonals): lengths are in µm"
        ));
    }
    if let Shape::Polygon { vertices } = s {
        let area = helinav_vision::hull::polygon_area(vertices);
        let [x0, y0, x1, y1] = s.bbox();
        let scale = (x1 - x0).max(y1 - y0);
        if area <= 1e-9 * scale * scale || scale <= 0.0 {
            return Err(
                "the polygon encloses no area (its vertices are collinear or repeated)".into(),
            );
        }
    }
    Ok(())
}

impl EventSpec {
    /// The obstacle's shape at its appearance.
    pub fn shape(&self) -> Option<helinav_core::Shape> {
        use helinav_core::Shape;
        match (&self.circle, &self.rect, &self.polygon) {
            (Some(c), None, None) => Some(Shape::Circle {
                center: c.center,
                radius: c.radius,
            }),
            (None, Some(r), None) => Some(Shape::Rect {
                min: r.min,
                max: r.max,
            }),
            (None, None, Some(p)) => Some(Shape::Polygon {
                vertices: p.vertices.clone(),
            }),
            _ => None,
        }
    }

    /// True when the event waits for a trigger (the robot's approach or an earlier event).
    pub fn is_triggered(&self) -> bool {
        self.when_robot_within_um.is_some() || self.after_event.is_some()
    }

    /// Moves the obstacle by `d_um`, µm.
    pub fn translate(&mut self, d_um: Vec2) {
        let add = |p: &mut Vec2| {
            p[0] += d_um[0];
            p[1] += d_um[1];
        };
        if let Some(c) = self.circle.as_mut() {
            add(&mut c.center);
        }
        if let Some(r) = self.rect.as_mut() {
            add(&mut r.min);
            add(&mut r.max);
        }
        if let Some(p) = self.polygon.as_mut() {
            p.vertices.iter_mut().for_each(add);
        }
    }
}

/// `[world]`: the workspace and what is in it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct WorldSpec {
    /// Workspace width, µm (default: the camera's field of view, `camera.width_px · pixel_um`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width_um: Option<f64>,
    /// Workspace height, µm (default: the camera's field of view).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height_um: Option<f64>,
    /// Optional occupancy map.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<MapSpec>,
    /// Static obstacles.
    pub obstacles: Vec<helinav_core::Shape>,
    /// Obstacles appearing during the run.
    pub events: Vec<EventSpec>,
}

/// A sine reference: from `from` to `to`, `periods` full periods of amplitude `amplitude_um`
/// perpendicular to the chord (positive amplitude: first lobe to the left of `from → to`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineSpec {
    /// Start of the chord, µm.
    pub from: Vec2,
    /// End of the chord, µm.
    pub to: Vec2,
    /// Amplitude, µm.
    pub amplitude_um: f64,
    /// Number of periods along the chord.
    pub periods: f64,
}

/// The path to follow (`task.reference`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum ReferenceSpec {
    /// Straight segments through the given points, µm.
    Polyline(Vec<Vec2>),
    /// A sine along a chord.
    Sine(SineSpec),
}

impl ReferenceSpec {
    /// The reference as a dense polyline, µm: a polyline as written, a sine sampled every
    /// ≤ `step_um` of chord (at least 64 points per period).
    pub fn to_polyline(&self, step_um: f64) -> Vec<Vec2> {
        match self {
            ReferenceSpec::Polyline(p) => p.clone(),
            ReferenceSpec::Sine(s) => {
                let d = [s.to[0] - s.from[0], s.to[1] - s.from[1]];
                let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
                let (ux, uy) = (d[0] / len, d[1] / len);
                let (nx, ny) = (-uy, ux);
                let n = ((len / step_um).ceil() as usize)
                    .max((64.0 * s.periods).ceil() as usize)
                    .max(2);
                (0..=n)
                    .map(|i| {
                        let tau = i as f64 / n as f64;
                        let a =
                            s.amplitude_um * (2.0 * std::f64::consts::PI * s.periods * tau).sin();
                        [
                            s.from[0] + tau * d[0] + a * nx,
                            s.from[1] + tau * d[1] + a * ny,
                        ]
                    })
                    .collect()
            }
        }
    }
}

/// `[task]`: where the robot starts and what it must do.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskSpec {
    /// Start position of the robot's centroid, µm.
    pub start: Vec2,
    /// Start heading of the body axis, rad from +x, counter-clockwise.
    pub start_heading_rad: f64,
    /// Goal (navigate mode), µm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<Vec2>,
    /// Reference path (follow mode).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceSpec>,
}

impl Default for TaskSpec {
    fn default() -> Self {
        TaskSpec {
            start: [150.0, 150.0],
            start_heading_rad: 0.0,
            goal: None,
            reference: None,
        }
    }
}

helinav_core::param_table! {
    /// `[planner]`: the supervisor's speed set-point (and, in navigate mode, the planner's).
    #[derive(Debug, Clone, PartialEq)]
    pub struct PlannerSpec in "planner" {
        /// Nominal rotation frequency. The default (docs/physics.md `planner.nominal_hz`) is
        /// 0.8·f_so, ≈ 20 µm/s. The controllers' nominal speed is F(nominal_hz) (eq. 1).
        pub nominal_hz: f64 = 8.0, "Hz", range(1e-3 <= x <= 1e3);
    }
}

helinav_core::param_table! {
    /// `[supervisor]`: the loop's own settings (safety and termination).
    #[derive(Debug, Clone, PartialEq)]
    pub struct SupervisorSpec in "supervisor" {
        /// Watchdog: the coil currents are zeroed when no valid pose has arrived for this long
        /// \[assume\]. The default is 15 frames at 30 fps.
        pub watchdog_s: f64 = 0.5, "s", range(x > 0.0);
        /// The task is done when the true robot is within this distance of the end of the
        /// reference \[assume\]. The default is a fifth of the body length.
        pub arrive_tolerance_um: f64 = 15.0, "µm", range(x > 0.0);
        /// The settling band for the settling-time metric. The default is docs/physics.md's
        /// ("Metrics use ground truth").
        pub settle_band_um: f64 = 5.0, "µm", range(x > 0.0);
    }
}

/// An actuation error as a key-naming parameter error.
fn actuation_key(e: ActuationError) -> ParamError {
    match e {
        ActuationError::InvalidParam { key, reason } => {
            ParamError::new(format!("actuation.{key}"), reason)
        }
        other => ParamError::new("actuation", other.to_string()),
    }
}

/// A vision error as a key-naming parameter error.
fn vision_key(e: VisionError) -> ParamError {
    match e {
        VisionError::InvalidParam { key, reason } => {
            ParamError::new(format!("vision.{key}"), reason)
        }
        other => ParamError::new("vision", other.to_string()),
    }
}

/// A replanner error as a key-naming parameter error.
fn replanner_key(e: IapfError) -> ParamError {
    match e {
        IapfError::Param(p) => p,
        other => ParamError::new("replanner", other.to_string()),
    }
}

fn default_name() -> String {
    "scenario".to_string()
}
fn default_seed() -> u64 {
    1
}
fn default_duration() -> f64 {
    120.0
}

/// Every section of a scenario declared with [`helinav_core::param_table!`], each with its
/// sub-tables, in file order.
pub const DECLARED_SECTIONS: &[&[ParamSpec]] = &[
    RobotParams::PARAMS,
    ActuationParams::PARAMS,
    DisturbanceParams::PARAMS,
    CameraParams::PARAMS,
    ControllerParams::PARAMS,
    VisionParams::PARAMS,
    PlannerSpec::PARAMS,
    SupervisorSpec::PARAMS,
    crate::navigation::NavigationSpec::PARAMS,
    helinav_planning::iapf::IapfParams::PARAMS,
    crate::metrics_spec::MetricsSpec::PARAMS,
    helinav_core::rig_spec::FaultSpec::PARAMS,
];

/// The keys whose value a scenario takes from another key when the file does not write them,
/// as their sections declare it (`default_from`): (key, the key it defaults to).
pub fn derived_keys() -> Vec<(&'static str, &'static str)> {
    let mut derived = Vec::new();
    for section in DECLARED_SECTIONS {
        ParamSpec::for_each_key(section, &mut |p| {
            if let Some(source) = p.default_from {
                derived.push((p.key, source));
            }
        });
    }
    derived
}

/// `text` as `# ` comment lines of at most 92 characters, broken at spaces.
fn comment_lines(text: &str) -> String {
    let mut out = String::new();
    let mut line = String::from("#");
    for word in text.split(' ') {
        if line.chars().count() + 1 + word.chars().count() > 92 {
            out.push_str(&line);
            out.push('\n');
            line = String::from("#");
        }
        line.push(' ');
        line.push_str(word);
    }
    out.push_str(&line);
    out.push('\n');
    out
}

/// One scenario file (docs/design.md §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Run name (the default output folder is `runs/NAME/`).
    #[serde(default = "default_name")]
    pub name: String,
    /// Seed of every random draw of the run.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Longest run time, s (default 120).
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// `follow` or `navigate`.
    #[serde(default)]
    pub mode: Mode,
    /// The workspace.
    #[serde(default)]
    pub world: WorldSpec,
    /// Start and task.
    #[serde(default)]
    pub task: TaskSpec,
    /// Robot model (docs/physics.md "Robot and propulsion").
    #[serde(default)]
    pub robot: RobotParams,
    /// Coils and field (docs/physics.md "Electromagnetic actuation").
    #[serde(default)]
    pub actuation: ActuationParams,
    /// Disturbances (docs/physics.md "Disturbances").
    #[serde(default)]
    pub disturbance: DisturbanceParams,
    /// Camera and sensor mode (docs/physics.md "Camera and vision").
    #[serde(default)]
    pub camera: CameraParams,
    /// Controller kind and gains (`helinav_control::ControllerParams`).
    #[serde(default)]
    pub controller: ControllerParams,
    /// Vision pipeline (`helinav_vision::VisionParams`); `pixel_um`, `origin_um`,
    /// `robot_length_um`, `robot_width_um`, `sensor_height_px` default to the camera's and the
    /// robot's values (write them to model a miscalibrated pipeline).
    #[serde(default)]
    pub vision: VisionParams,
    /// Nominal frequency.
    #[serde(default)]
    pub planner: PlannerSpec,
    /// Loop settings.
    #[serde(default)]
    pub supervisor: SupervisorSpec,
    /// Navigation settings (navigate mode).
    #[serde(default)]
    pub navigation: crate::navigation::NavigationSpec,
    /// The emergency local planner (IAPF or plain APF) and its gains (navigate mode).
    #[serde(default)]
    pub replanner: helinav_planning::iapf::IapfParams,
    /// What `helinav montecarlo` draws per seed (obstacle positions, pop-up times, velocities).
    #[serde(default)]
    pub randomize: crate::randomize::RandomizeSpec,
    /// How the metrics are measured (the course window of E_θ).
    #[serde(default)]
    pub metrics: crate::metrics_spec::MetricsSpec,
    /// Faults the rig injects (`helinav_core::rig_spec::faults`; none by default).
    #[serde(default)]
    pub faults: helinav_core::rig_spec::FaultSpec,
    /// Folder of the scenario file (for resolving relative paths); not a key.
    #[serde(skip)]
    pub base_dir: PathBuf,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            name: default_name(),
            seed: default_seed(),
            duration_s: default_duration(),
            mode: Mode::Follow,
            world: WorldSpec::default(),
            task: TaskSpec::default(),
            robot: RobotParams::default(),
            actuation: ActuationParams::default(),
            disturbance: DisturbanceParams::default(),
            camera: CameraParams::default(),
            controller: ControllerParams::default(),
            vision: VisionParams::default(),
            planner: PlannerSpec::default(),
            supervisor: SupervisorSpec::default(),
            navigation: Default::default(),
            replanner: Default::default(),
            randomize: Default::default(),
            metrics: Default::default(),
            faults: Default::default(),
            base_dir: PathBuf::from("."),
        }
    }
}

impl Scenario {
    /// Every key with its default value, as one TOML document (`helinav scenarios
    /// --defaults`). Generated from the `Default` impls that the loader applies, so it cannot
    /// drift from the code.
    pub fn defaults_toml() -> Result<String, String> {
        let body = toml::to_string_pretty(&Scenario::default()).map_err(|e| e.to_string())?;
        let derived: Vec<String> = derived_keys()
            .into_iter()
            .map(|(key, source)| format!("{key} to {source}"))
            .collect();
        Ok(format!(
            "# helinav scenario keys and their defaults (docs/physics.md reference conditions).\n\
             # Every key is optional. Not shown because they have no default: world.width_um /\n\
             # height_um (default: the camera's field of view), world.map = {{ file, cell_um,\n\
             # threshold = 128 }}, task.goal (navigate mode), task.reference (follow mode:\n\
             # {{ polyline = [[x, y], ...] }} or {{ sine = {{ from, to, amplitude_um, periods }} }}).\n\
             {}\n{body}",
            comment_lines(&format!(
                "Keys not written default to another key: {}.",
                derived.join("; ")
            ))
        ))
    }

    /// Reads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let file = path.display().to_string();
        let text = helinav_core::regular_file::read_regular_to_string(path).map_err(|e| {
            ScenarioError {
                file: file.clone(),
                line: None,
                key: None,
                message: format!("cannot read: {e}"),
            }
        })?;
        let base = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Scenario::parse(&text, &file, &base)
    }

    /// Parses and validates scenario text; `file` names it in errors, `base_dir` resolves
    /// relative paths.
    pub fn parse(text: &str, file: &str, base_dir: &Path) -> Result<Scenario, ScenarioError> {
        let idx = KeyIndex::new(text);
        let err_at = |key: Option<String>, line: Option<usize>, message: String| ScenarioError {
            file: file.to_string(),
            line,
            key,
            message,
        };
        let mut sc: Scenario = toml::from_str(text).map_err(|e| {
            let (line, key) = match e.span() {
                Some(span) => (Some(idx.line_of_offset(span.start)), idx.key_at(span.start)),
                None => (None, None),
            };
            let mut message = e.message().trim().to_string();
            if let Some(near) = crate::suggest::suggestion_for_unknown_field(&message) {
                let section = key
                    .as_deref()
                    .and_then(|k| k.rsplit_once('.').map(|(s, _)| s))
                    .map(|s| format!("{s}."))
                    .unwrap_or_default();
                message = format!("{message} (did you mean `{section}{near}`?)");
            }
            err_at(key, line, message)
        })?;
        // Arrays are decoded into fixed sizes (a point is [x, y]): an element more or fewer
        // than the key holds is refused, not dropped.
        if let Ok(decoded) = toml::Value::try_from(&sc)
            && let Some((key, off, n, k)) =
                crate::array_lengths::first_length_mismatch(text, &decoded)
        {
            return Err(err_at(
                Some(key),
                Some(idx.line_of_offset(off)),
                format!("has {n} elements, expected {k}"),
            ));
        }
        if let Some((key, line)) = KeyIndex::non_finite_floats(text).into_iter().next() {
            return Err(err_at(
                Some(key),
                Some(line),
                "must be a finite number (NaN and infinity are not allowed)".into(),
            ));
        }
        sc.base_dir = base_dir.to_path_buf();
        sc.derive_shared_keys(&idx)
            .map_err(|p| err_at(Some(p.key.clone()), idx.line_of_key(&p.key), p.message))?;
        sc.validate().map_err(|p| {
            let line = idx.line_of_key(&p.key).or_else(|| {
                // A key inside an array item, e.g. `world.obstacles[1]`: the item's own line.
                let mut k = p.key.as_str();
                while let Some(i) = k.rfind(['.', '[']) {
                    k = &k[..i];
                    if let Some(l) = idx.line_of_key(k) {
                        return Some(l);
                    }
                }
                None
            });
            let key = sc.source_key(&idx, &p.key);
            let line = idx.line_of_key(&key).or(line);
            err_at(Some(key), line, p.message)
        })?;
        Ok(sc)
    }

    /// The key an error on `key` is really about: a value derived from another section's key
    /// (`controller.latency_frames` from `camera.latency_frames`, the vision calibration from
    /// the camera's and the robot's) is reported under the key the file wrote, or that the
    /// default came from, when the derived key itself is not written.
    fn source_key(&self, idx: &KeyIndex, key: &str) -> String {
        for (derived, source) in derived_keys() {
            if key == derived && idx.line_of_key(derived).is_none() {
                return source.to_string();
            }
        }
        key.to_string()
    }

    /// Keys that two sections share take one value: `planner.nominal_hz` (docs/physics.md) is the
    /// controllers' nominal frequency (`controller.nominal_hz` is accepted as a synonym; both
    /// written with different values is an error); `controller.latency_frames` defaults to
    /// `camera.latency_frames`; the vision pipeline's calibration and robot size default to
    /// the camera's and the robot's.
    fn derive_shared_keys(&mut self, idx: &KeyIndex) -> Result<(), ParamError> {
        let written = |k: &str| idx.line_of_key(k).is_some();
        match (
            written("planner.nominal_hz"),
            written("controller.nominal_hz"),
        ) {
            (true, true) if self.planner.nominal_hz != self.controller.nominal_hz => {
                return Err(ParamError::new(
                    "controller.nominal_hz",
                    format!(
                        "conflicts with planner.nominal_hz = {} (set one of them)",
                        self.planner.nominal_hz
                    ),
                ));
            }
            (false, true) => self.planner.nominal_hz = self.controller.nominal_hz,
            _ => self.controller.nominal_hz = self.planner.nominal_hz,
        }
        if !written("controller.latency_frames") {
            self.controller.latency_frames = self.camera.latency_frames;
        }
        if !written("vision.pixel_um") {
            self.vision.pixel_um = self.camera.pixel_um;
        }
        if !written("vision.sensor_height_px") {
            self.vision.sensor_height_px = self.camera.height_px;
        }
        if !written("vision.robot_length_um") {
            self.vision.robot_length_um = self.robot.length_um;
        }
        if !written("vision.robot_width_um") {
            self.vision.robot_width_um = self.robot.width_um;
        }
        Ok(())
    }

    /// The workspace size, µm: `world.width_um`/`height_um`, else the camera's field of view.
    pub fn workspace_um(&self) -> [f64; 2] {
        let fov = self.camera_fov_um();
        [
            self.world.width_um.unwrap_or(fov[0]),
            self.world.height_um.unwrap_or(fov[1]),
        ]
    }

    /// The camera's field of view, µm.
    pub fn camera_fov_um(&self) -> [f64; 2] {
        self.camera.field_of_view_um()
    }

    /// The map file's path, resolved against the scenario file's folder.
    pub fn map_path(&self) -> Option<PathBuf> {
        self.world.map.as_ref().map(|m| {
            if m.file.is_absolute() {
                m.file.clone()
            } else {
                self.base_dir.join(&m.file)
            }
        })
    }

    /// Checks every section, naming the first bad key.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.name.trim().is_empty() {
            return Err(ParamError::new("name", "must not be empty"));
        }
        if self.name.trim() == "." || self.name.trim() == ".." || self.name.starts_with('.') {
            return Err(ParamError::new(
                "name",
                format!(
                    "`{}` is not a folder name (it names the output folder runs/NAME/; it must \
                     not start with `.`)",
                    self.name
                ),
            ));
        }
        if self
            .name
            .chars()
            .any(|c| c == '/' || c == '\\' || c.is_control())
        {
            return Err(ParamError::new(
                "name",
                "must not contain path separators or control characters (it names the output folder)",
            ));
        }
        check_positive("duration_s", self.duration_s)?;
        check_range("duration_s", self.duration_s, 0.0, 86_400.0)?;
        self.robot.validate()?;
        self.actuation.validate().map_err(actuation_key)?;
        self.disturbance.validate()?;
        self.camera.validate()?;
        // Bounded memory: the per-frame log holds one row per camera frame, and each rendered
        // frame is width × height bytes.
        let frames = self.duration_s * self.camera.fps;
        if frames > MAX_FRAMES as f64 {
            return Err(ParamError::new(
                "duration_s",
                format!(
                    "{} s at camera.fps = {} is {frames:.0} frames, more than the limit of \
                     {MAX_FRAMES} (the run keeps one log row per frame)",
                    self.duration_s, self.camera.fps
                ),
            ));
        }
        let px = self.camera.width_px as u64 * self.camera.height_px as u64;
        if px > MAX_FRAME_PX {
            return Err(ParamError::new(
                "camera.width_px",
                format!(
                    "a {} × {} px frame is {px} px, more than the limit of {MAX_FRAME_PX}",
                    self.camera.width_px, self.camera.height_px
                ),
            ));
        }
        self.controller.validate()?;
        self.validate_field_capability()?;
        self.vision.validate().map_err(vision_key)?;
        self.validate_visibility()?;
        self.planner.check_ranges()?;
        self.supervisor.check_ranges()?;
        self.navigation.validate()?;
        self.replanner.validate().map_err(replanner_key)?;
        // The world model keeps its distance field exact out to what the local planner asks.
        let reach_um = crate::navigation::world_distance_cap_um(
            self.navigation.inflation_radius_um,
            self.replanner.influence_um,
            0.5 * self.robot.length_um,
        );
        let cells = reach_um / self.navigation.map_cell_um;
        let most = helinav_planning::world_model::MAX_DISTANCE_CAP_CELLS;
        if self.mode == Mode::Navigate && (cells.is_nan() || cells > most) {
            return Err(ParamError::new(
                "replanner.influence_um",
                format!(
                    "the world model would keep distances out to {reach_um:.4e} µm \
                     (navigation.inflation_radius_um + replanner.influence_um + half the body \
                     length), {cells:.4e} cells of navigation.map_cell_um = {} µm, more than \
                     {most} cells",
                    self.navigation.map_cell_um
                ),
            ));
        }
        self.randomize.validate()?;
        self.metrics.validate()?;
        self.faults
            .validate(self.actuation.max_current_a, helinav_actuation::COIL_COUNT)?;
        self.validate_world()?;
        self.validate_task()
    }

    /// The field the controller will command can be made: its fastest rotation (the
    /// controller's frequency cap) is at most [`MAX_ROTATION_HZ`], and a field of
    /// `actuation.field_mt` rotating that fast needs no coil beyond `actuation.max_current_a`
    /// at the workspace centre ([`helinav_actuation::max_rotating_field_mt`], the coils' lag
    /// pre-compensated as the loop does). Otherwise every frame would be scaled down to the
    /// limit and the robot would step out of a field weaker than the one it is steered for.
    fn validate_field_capability(&self) -> Result<(), ParamError> {
        let field = self.actuation.field_mt;
        let map = self.controller.speed_map(&self.robot, field)?;
        let f = map.max_frequency_hz();
        let capped_by_option = self
            .controller
            .max_frequency_hz
            .is_some_and(|m| m <= f * (1.0 + 1e-12));
        let frequency_key = if capped_by_option {
            "controller.max_frequency_hz"
        } else {
            "robot.step_out_hz"
        };
        let cap_words = if capped_by_option {
            "controller.max_frequency_hz".to_string()
        } else {
            format!(
                "controller.step_out_fraction × the step-out frequency {:.4} Hz of robot.step_out_hz, \
                 step_out_field_mt, step_out_exponent at actuation.field_mt",
                map.step_out_hz()
            )
        };
        let sys = helinav_actuation::CoilSystem::new(&self.actuation).map_err(actuation_key)?;
        let tau = self.actuation.coil_tau_ms * 1e-3;
        let pitch = self.robot.pitch_rad();
        let at = |hz: f64| {
            helinav_actuation::max_rotating_field_mt(
                &sys,
                &nalgebra::Vector3::zeros(),
                pitch,
                hz,
                tau,
            )
            .map_err(actuation_key)
        };
        // A field too strong even turning slowly is the field's fault; a fast enough one is the
        // frequency's; between the two the field is too strong for that frequency.
        let b_static = at(0.0)?;
        if field <= b_static * (1.0 + 1e-9) && (f.is_nan() || f > MAX_ROTATION_HZ) {
            return Err(ParamError::new(
                frequency_key,
                format!(
                    "the controller would rotate the field at up to {f:.4e} Hz ({cap_words}), \
                     more than the limit of {MAX_ROTATION_HZ} Hz"
                ),
            ));
        }
        let b_max = at(f)?;
        if field <= b_max * (1.0 + 1e-9) {
            return Ok(());
        }
        let imax = self.actuation.max_current_a;
        Err(ParamError::new(
            "actuation.field_mt",
            format!(
                "a {field} mT field rotating at up to {f:.3} Hz ({cap_words}) needs {:.2} A in \
                 some coil at the workspace centre, more than actuation.max_current_a = {imax} A: \
                 these coils make at most {b_max:.2} mT at {f:.3} Hz and {b_static:.2} mT \
                 turning slowly (lower field_mt, or cap the rotation with \
                 controller.max_frequency_hz)",
                field / b_max * imax
            ),
        ))
    }

    /// With the vision sensor, the robot the twin renders is one the vision can find: darker
    /// than the background by `vision.min_contrast`, at least `vision.min_blob_area_px` pixels,
    /// and of the area the vision expects within `vision.robot_area_tol` (the vision's
    /// robot size and pixel size against the twin's `robot.*` and `camera.pixel_um`).
    /// Otherwise every frame would be rejected and the run would only end in a safe stop.
    fn validate_visibility(&self) -> Result<(), ParamError> {
        if self.camera.sensor != helinav_core::rig_spec::SensorKind::Vision {
            return Ok(());
        }
        let (bg, dark) = (self.camera.background_level, self.camera.robot_level);
        if bg - dark < self.vision.min_contrast {
            return Err(ParamError::new(
                "camera.robot_level",
                format!(
                    "the robot ({dark}) is not darker than the background \
                     (camera.background_level = {bg}) by vision.min_contrast = {}: the vision \
                     cannot see it",
                    self.vision.min_contrast
                ),
            ));
        }
        // The area the vision expects of the body's outline: the ellipse π/4·L·W.
        let ellipse = |l: f64, w: f64| std::f64::consts::FRAC_PI_4 * l * w;
        let px = self.camera.pixel_um;
        let rendered_px = ellipse(self.robot.length_um, self.robot.width_um) / (px * px);
        if rendered_px < self.vision.min_blob_area_px as f64 {
            return Err(ParamError::new(
                "robot.width_um",
                format!(
                    "a {} × {} µm robot covers {rendered_px:.3} px at camera.pixel_um = {px}, \
                     fewer than vision.min_blob_area_px = {}: the vision ignores it as a speck",
                    self.robot.length_um, self.robot.width_um, self.vision.min_blob_area_px
                ),
            ));
        }
        let v = &self.vision;
        let expected_px = v.robot_area_px();
        if (rendered_px / expected_px).ln().abs() > v.robot_area_tol.ln_1p() {
            let key = if v.pixel_um != px {
                "vision.pixel_um"
            } else if v.robot_length_um != self.robot.length_um {
                "vision.robot_length_um"
            } else if v.robot_width_um != self.robot.width_um {
                "vision.robot_width_um"
            } else {
                "vision.robot_area_tol"
            };
            return Err(ParamError::new(
                key,
                format!(
                    "the vision expects the robot to cover {expected_px:.4e} px \
                     (vision.robot_length_um = {}, robot_width_um = {}, pixel_um = {}) but the \
                     camera shows it over {rendered_px:.4e} px (robot.length_um = {}, \
                     width_um = {}, camera.pixel_um = {px}), outside vision.robot_area_tol = {}: \
                     every frame would be rejected",
                    v.robot_length_um,
                    v.robot_width_um,
                    v.pixel_um,
                    self.robot.length_um,
                    self.robot.width_um,
                    v.robot_area_tol
                ),
            ));
        }
        Ok(())
    }

    fn validate_world(&self) -> Result<(), ParamError> {
        // Up to 10 cm a side (a large Petri dish; the world model's grid must fit in memory).
        if let Some(w) = self.world.width_um {
            check_positive("world.width_um", w)?;
            check_range("world.width_um", w, 0.0, MAX_WORKSPACE_UM)?;
        }
        if let Some(h) = self.world.height_um {
            check_positive("world.height_um", h)?;
            check_range("world.height_um", h, 0.0, MAX_WORKSPACE_UM)?;
        }
        if let Some(m) = &self.world.map {
            let [lo, hi] = helinav_planning::grid::CELL_UM_RANGE;
            check_range("world.map.cell_um", m.cell_um, lo, hi)?;
            if m.file.as_os_str().is_empty() {
                return Err(ParamError::new("world.map.file", "must not be empty"));
            }
        }
        let [w, h] = self.workspace_um();
        for (i, s) in self.world.obstacles.iter().enumerate() {
            input_shape(s, [w, h])
                .map_err(|m| ParamError::new(format!("world.obstacles[{i}]"), m))?;
        }
        for (i, ev) in self.world.events.iter().enumerate() {
            let key = format!("world.events[{i}]");
            check_range(&format!("{key}.at_s"), ev.at_s, 0.0, f64::INFINITY)?;
            if let Some(d) = ev.when_robot_within_um {
                check_positive(&format!("{key}.when_robot_within_um"), d)?;
            }
            if let Some(k) = ev.after_event
                && k >= i
            {
                return Err(ParamError::new(
                    format!("{key}.after_event"),
                    format!(
                        "must name an earlier event (0 to {}), got {k}",
                        i as i64 - 1
                    ),
                ));
            }
            let shape = ev.shape().ok_or_else(|| {
                ParamError::new(&key, "needs exactly one of `circle`, `rect`, `polygon`")
            })?;
            input_shape(&shape, [w, h]).map_err(|m| ParamError::new(&key, m))?;
            for (j, v) in ev.velocity_um_s.iter().enumerate() {
                check_range(
                    &format!("{key}.velocity_um_s[{j}]"),
                    *v,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                )?;
            }
        }
        Ok(())
    }

    fn validate_task(&self) -> Result<(), ParamError> {
        let [w, h] = self.workspace_um();
        let inside = |key: &str, p: Vec2| -> Result<(), ParamError> {
            check_range(&format!("{key}[0]"), p[0], 0.0, w)?;
            check_range(&format!("{key}[1]"), p[1], 0.0, h)?;
            Ok(())
        };
        inside("task.start", self.task.start)?;
        check_range(
            "task.start_heading_rad",
            self.task.start_heading_rad,
            -100.0,
            100.0,
        )?;
        if let Some(g) = self.task.goal {
            inside("task.goal", g)?;
        }
        match self.mode {
            Mode::Follow => {
                let r = self.task.reference.as_ref().ok_or_else(|| {
                    ParamError::new("task.reference", "follow mode needs a reference path")
                })?;
                match r {
                    ReferenceSpec::Polyline(pts) => {
                        if pts.len() > MAX_REFERENCE_POINTS {
                            return Err(ParamError::new(
                                "task.reference.polyline",
                                format!(
                                    "has {} points, more than the limit of {MAX_REFERENCE_POINTS}",
                                    pts.len()
                                ),
                            ));
                        }
                        if pts.len() < 2 {
                            return Err(ParamError::new(
                                "task.reference.polyline",
                                format!("needs at least 2 points, got {}", pts.len()),
                            ));
                        }
                        for (i, p) in pts.iter().enumerate() {
                            inside(&format!("task.reference.polyline[{i}]"), *p)?;
                        }
                        for i in 1..pts.len() {
                            let d = (pts[i][0] - pts[i - 1][0]).hypot(pts[i][1] - pts[i - 1][1]);
                            if d <= 1e-9 {
                                return Err(ParamError::new(
                                    format!("task.reference.polyline[{i}]"),
                                    "repeats the previous point (zero-length segment)",
                                ));
                            }
                        }
                    }
                    ReferenceSpec::Sine(s) => {
                        inside("task.reference.sine.from", s.from)?;
                        inside("task.reference.sine.to", s.to)?;
                        let chord = (s.to[0] - s.from[0]).hypot(s.to[1] - s.from[1]);
                        if chord <= 1e-9 {
                            return Err(ParamError::new(
                                "task.reference.sine.to",
                                "must differ from `from`",
                            ));
                        }
                        check_range(
                            "task.reference.sine.amplitude_um",
                            s.amplitude_um,
                            f64::NEG_INFINITY,
                            f64::INFINITY,
                        )?;
                        check_positive("task.reference.sine.periods", s.periods)?;
                        // The sine is sampled every ≤ 2 µm of chord and ≥ 64 times a period:
                        // both counts are bounded before anything is allocated.
                        check_range(
                            "task.reference.sine.periods",
                            s.periods,
                            0.0,
                            MAX_REFERENCE_POINTS as f64 / 64.0,
                        )?;
                        if chord / 2.0 > MAX_REFERENCE_POINTS as f64 {
                            return Err(ParamError::new(
                                "task.reference.sine.to",
                                format!(
                                    "a chord of {chord:.0} µm needs more than \
                                     {MAX_REFERENCE_POINTS} samples"
                                ),
                            ));
                        }
                        for (i, p) in self.reference_polyline().iter().enumerate() {
                            if !(0.0..=w).contains(&p[0]) || !(0.0..=h).contains(&p[1]) {
                                return Err(ParamError::new(
                                    "task.reference.sine.amplitude_um",
                                    format!(
                                        "the sine leaves the {w:.0} × {h:.0} µm workspace \
                                         (sample {i} at [{:.1}, {:.1}])",
                                        p[0], p[1]
                                    ),
                                ));
                            }
                        }
                    }
                }
            }
            Mode::Navigate => {
                let Some(goal) = self.task.goal else {
                    return Err(ParamError::new("task.goal", "navigate mode needs a goal"));
                };
                let r = self.navigation.inflation_radius_um;
                for (key, p) in [("task.start", self.task.start), ("task.goal", goal)] {
                    for (i, s) in self.world.obstacles.iter().enumerate() {
                        let d = s.signed_distance(p);
                        if d < r {
                            return Err(ParamError::new(
                                key,
                                format!(
                                    "[{:.1}, {:.1}] lies {} world.obstacles[{i}] inflated by \
                                     navigation.inflation_radius_um = {r} µm ({d:.1} µm from it)",
                                    p[0],
                                    p[1],
                                    if d < 0.0 { "inside" } else { "within" }
                                ),
                            ));
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// The reference path as a polyline, µm (a sine sampled every ≤ 2 µm of chord).
    pub fn reference_polyline(&self) -> Vec<Vec2> {
        self.task
            .reference
            .as_ref()
            .map(|r| r.to_polyline(2.0))
            .unwrap_or_default()
    }
}
