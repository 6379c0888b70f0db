//! helinav-worlds: the navigation benchmark's worlds (docs/design.md §3.11,
//! docs/navigation.md "Benchmark"), in the manner of BARN and Arena-Rosnav.
//!
//! - [`generate`]: a seeded generator of graded worlds. Each is a valid navigate-mode
//!   [`helinav_scenario::Scenario`] (vision sensor, docs/physics.md defaults otherwise) in the
//!   shipped scenarios' dish (the camera's field of view, 1761 × 1321 µm): start and goal far
//!   apart, static clutter (circles, rectangles, star-shaped polygons), concave groups of
//!   touching rectangles (U and L; a U may be a dock with the goal inside), walls across the
//!   dish with one narrow gap, pop-ups on the oracle's path ahead of the robot at graded lead
//!   times, second pop-ups while the robot avoids a first one, and movers crossing or
//!   approaching the path at graded speeds.
//! - [`oracle`]: plans each world on its true geometry (every pop-up in place, movers left out,
//!   the dish wall an obstacle, the scenario's inflation radius plus one 5 µm map cell) and says
//!   whether it is feasible, and its optimal length and time. The generator keeps only feasible draws and
//!   records the ones it rejected.
//! - [`world_file`]: a world as a scenario file that `helinav simulate` re-runs.
//!
//! # Grades
//!
//! | grade | single obstacles (size µm) | concave groups (dock chance) | passages (gap − 2·inflation, µm) | pop-ups (lead s) | second pop-ups (lead s) | movers (µm/s) |
//! |---|---|---|---|---|---|---|
//! | 0 | 3–5 (30–70) | 0 | 0 | 1 (6–10) | 0 | 0 |
//! | 1 | 5–8 (30–80) | 1 (25 %) | 0 | 1 (4–7) | 0 | 1 (4–8) |
//! | 2 | 7–10 (30–90) | 1 (35 %) | 1 (20–35) | 2 (3–5) | 1 (2–4) | 1 (6–10) |
//! | 3 | 8–12 (30–90) | 2 (50 %) | 1 (14–25) | 2 (2–4) | 1 (1.5–3) | 2 (8–12) |
//! | 4 | 10–14 (30–90) | 2 (50 %) | 2 (10–18) | 2 (1.5–3) | 2 (1.5–3) | 2 (10–16) |
//!
//! Pop-up sizes are 30–45 µm at grade 0, 30–50 µm at grades 1–2 and 30–55 µm at grades 3–4
//! (a circle's radius or 0.9 of it as half a square's side). Lead times are nominal: on the
//! [`schedule::Schedule`] (departure [`schedule::START_DELAY_S`] after the start, then the
//! oracle path at cruise speed), the time the robot's nose needs to reach the pop-up's edge.
//!
//! # Example
//!
//! ```
//! let w = helinav_worlds::generate(0, 7)?;
//! assert!(w.oracle.feasible);
//! assert_eq!(w.scenario.mode, helinav_scenario::scenario::Mode::Navigate);
//! let text = helinav_worlds::world_file::world_toml(&w, &w.scenario)?;
//! assert!(text.contains("[task]"));
//! # Ok::<(), helinav_worlds::WorldError>(())
//! ```
#![warn(missing_docs)]

pub mod clutter;
pub mod concave;
pub mod cruise;
pub mod draw;
pub mod endpoints;
pub mod error;
pub mod generate;
pub mod grade;
pub mod layout;
pub mod mover;
pub mod oracle;
pub mod passage;
pub mod polyline;
pub mod popup;
pub mod schedule;
pub mod world;
pub mod world_file;

pub use error::WorldError;
pub use generate::generate;
pub use grade::{GradeParams, MAX_GRADE, grade_params};
pub use oracle::{OracleResult, oracle_for};
pub use world::GeneratedWorld;
