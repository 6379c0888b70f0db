//! `helinav figures [--out DIR] [--runs N] [--sweep-seeds K]`: the paper's figure set from the
//! twin, each as PNG, SVG and PDF (docs/commands.md):
//!
//! - `curve-trajectory`, `curve-errors`: every controller on the built-in curve (Figs. 3, 9,
//!   11), the paper's controller on top; `line-errors`: the line with the paper's controller
//!   (Fig. 8);
//! - `static-map`, `popup`: the navigation maps (Figs. 12, 13);
//! - `controllers`: E_d over time and the mean |E_d| per controller on the curve;
//! - `montecarlo`: the distribution of the mean |E_d| over the pop-up scenario with seeds 1..N
//!   (randomized), histogram and box plot;
//! - `disturbance-sweep`: mean |E_d| per controller on the curve at disturbance scales 0, 0.5,
//!   1, 2, 4 (seeds 1..K), set on the parsed scenario;
//! - `speed-frequency`: the open-loop twin's speed against the field frequency beside the
//!   docs/physics.md step-out law, the step-out region shaded.
//!
//! The runs go through rayon.

use super::common::run_err;
use super::scenarios::shipped;
use crate::error::CliError;
use crate::report::nav::plot_map;
use crate::report::outputs::create_dir;
use crate::report::plots::{plot_errors, plot_trajectory};
use crate::report::summary::{
    SpeedFrequency, SweepLine, plot_comparison, plot_distribution, plot_speed_frequency, plot_sweep,
};
use helinav_control::ControllerKind;
use helinav_harness::{RunOptions, RunResult, run_scenario};
use helinav_scenario::Scenario;
use rayon::prelude::*;
use std::path::PathBuf;

/// The disturbance scales of the sweep.
pub const SWEEP_SCALES: [f64; 5] = [0.0, 0.5, 1.0, 2.0, 4.0];

/// Arguments of `helinav figures`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder (e.g. `docs/img`).
    #[arg(long, default_value = "runs/figures")]
    pub out: PathBuf,
    /// Monte Carlo runs of the pop-up scenario (seeds 1..N).
    #[arg(long, default_value_t = 50)]
    pub runs: u64,
    /// Seeds per point of the disturbance sweep (1..K).
    #[arg(long, default_value_t = 3)]
    pub sweep_seeds: u64,
    /// Only these figures (comma-separated stems, e.g. `speed-frequency,montecarlo`).
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
}

fn builtin(name: &str) -> Result<Scenario, CliError> {
    shipped(name).ok_or_else(|| CliError::failed(format!("no built-in scenario `{name}`")))?
}

fn opts(controller: Option<ControllerKind>, seed: Option<u64>, keep_log: bool) -> RunOptions {
    RunOptions {
        controller,
        seed,
        keep_log,
        ..RunOptions::default()
    }
}

/// Every controller on `sc`, in parallel, in [`ControllerKind::ALL`] order.
fn all_controllers(sc: &Scenario) -> Result<Vec<RunResult>, CliError> {
    ControllerKind::ALL
        .par_iter()
        .map(|&k| run_scenario(sc, &opts(Some(k), None, true)).map_err(run_err))
        .collect()
}

/// The open-loop twin at `field_mt`: mean speed along +x over `secs` at each frequency, after
/// a 0.5-s settle, the field program re-commanded every camera frame (no disturbance).
pub fn measure_speed_frequency(
    freqs: &[f64],
    field_mt: f64,
    secs: f64,
) -> Result<Vec<(f64, f64)>, CliError> {
    use helinav_actuation::{rotating_field_program, world_um_to_m};
    use helinav_core::Plant;
    use helinav_twin::{CameraParams, DisturbanceParams, SensorKind, Twin, TwinConfig, World};
    freqs
        .par_iter()
        .map(|&f| {
            let cfg = TwinConfig {
                disturbance: DisturbanceParams::none(),
                camera: CameraParams {
                    sensor: SensorKind::Ideal,
                    ..CameraParams::default()
                },
                world: World::default(),
                start: [300.0, 660.0],
                ..TwinConfig::default()
            };
            let mut twin = Twin::new(cfg).map_err(|e| CliError::failed(e.to_string()))?;
            let tau = twin.config().actuation.coil_tau_ms * 1e-3;
            let drive = |twin: &mut Twin| -> Result<(), CliError> {
                let c = twin.config().world.center_um();
                let p = world_um_to_m(twin.truth().body_center_um, c, 0.0);
                let t0 = twin.time_s();
                let phase = (std::f64::consts::TAU * f * t0).rem_euclid(std::f64::consts::TAU);
                let cmd = rotating_field_program(
                    twin.coil_system(),
                    &p,
                    0.0,
                    0.0,
                    field_mt,
                    f,
                    t0,
                    phase,
                    tau,
                )
                .map_err(|e| CliError::failed(e.to_string()))?;
                twin.command_program(&cmd.program)
                    .map_err(|e| CliError::failed(e.to_string()))?;
                twin.advance_period();
                Ok(())
            };
            for _ in 0..15 {
                drive(&mut twin)?;
            }
            let (x0, t0) = (twin.truth().position_um[0], twin.time_s());
            for _ in 0..(secs * 30.0) as usize {
                drive(&mut twin)?;
            }
            Ok((f, (twin.truth().position_um[0] - x0) / (twin.time_s() - t0)))
        })
        .collect()
}

/// Runs `helinav figures`.
pub fn run(args: Args) -> Result<(), CliError> {
    if args.runs == 0 || args.runs > super::montecarlo::MAX_RUNS {
        return Err(CliError::bad(format!(
            "--runs: must be in 1..={}, got {}",
            super::montecarlo::MAX_RUNS,
            args.runs
        )));
    }
    if args.sweep_seeds > super::montecarlo::MAX_RUNS {
        return Err(CliError::bad(format!(
            "--sweep-seeds: at most {}, got {}",
            super::montecarlo::MAX_RUNS,
            args.sweep_seeds
        )));
    }
    if args.sweep_seeds == 0 {
        return Err(CliError::bad("--sweep-seeds: must be ≥ 1"));
    }
    let out = &args.out;
    create_dir(out)?;
    let want = |stem: &str| args.only.is_empty() || args.only.iter().any(|s| s == stem);
    let mut written: Vec<&str> = Vec::new();
    if want("curve-trajectory") || want("curve-errors") || want("controllers") {
        eprintln!("helinav figures: every controller on the curve …");
        let curve = builtin("curve")?;
        let runs = all_controllers(&curve)?;
        let refs: Vec<&RunResult> = runs.iter().collect();
        if want("curve-trajectory") {
            plot_trajectory(out, "curve-trajectory", &refs)?;
            written.push("curve-trajectory");
        }
        if want("curve-errors") {
            plot_errors(out, "curve-errors", &refs)?;
            written.push("curve-errors");
        }
        if want("controllers") {
            plot_comparison(out, &refs)?;
            written.push("controllers");
        }
    }
    if want("line-errors") {
        eprintln!("helinav figures: the line …");
        let r = run_scenario(&builtin("line")?, &opts(None, None, true)).map_err(run_err)?;
        plot_errors(out, "line-errors", &[&r])?;
        written.push("line-errors");
    }
    for name in ["static-map", "popup"] {
        if want(name) {
            eprintln!("helinav figures: {name} …");
            let r = run_scenario(&builtin(name)?, &opts(None, None, true)).map_err(run_err)?;
            plot_map(out, name, &r)?;
            written.push(name);
        }
    }
    if want("montecarlo") {
        eprintln!("helinav figures: {} Monte Carlo runs of popup …", args.runs);
        let sc = builtin("popup")?;
        let errs: Vec<f64> = (1..=args.runs)
            .into_par_iter()
            .map(|seed| {
                let o = RunOptions {
                    randomize: true,
                    ..opts(None, Some(seed), false)
                };
                run_scenario(&sc, &o)
                    .map(|r| r.outcome.metrics.mean_error_um)
                    .map_err(run_err)
            })
            .collect::<Result<_, _>>()?;
        plot_distribution(out, "montecarlo", &errs, "mean |E_d| (µm)")?;
        written.push("montecarlo");
    }
    if want("disturbance-sweep") {
        eprintln!(
            "helinav figures: disturbance sweep ({} scales × {} controllers × {} seeds) …",
            SWEEP_SCALES.len(),
            ControllerKind::ALL.len(),
            args.sweep_seeds
        );
        let base = builtin("curve")?;
        let jobs: Vec<(usize, usize, u64)> = (0..ControllerKind::ALL.len())
            .flat_map(|c| {
                (0..SWEEP_SCALES.len())
                    .flat_map(move |s| (1..=args.sweep_seeds).map(move |seed| (c, s, seed)))
            })
            .collect();
        let res: Vec<(usize, usize, f64)> = jobs
            .par_iter()
            .map(|&(c, s, seed)| {
                let mut sc = base.clone();
                sc.disturbance.scale = SWEEP_SCALES[s];
                let o = opts(Some(ControllerKind::ALL[c]), Some(seed), false);
                run_scenario(&sc, &o)
                    .map(|r| (c, s, r.outcome.metrics.mean_error_um))
                    .map_err(run_err)
            })
            .collect::<Result<_, _>>()?;
        let lines: Vec<SweepLine> = ControllerKind::ALL
            .iter()
            .enumerate()
            .map(|(c, k)| SweepLine {
                controller: k.as_str().to_string(),
                points: SWEEP_SCALES
                    .iter()
                    .enumerate()
                    .map(|(s, &x)| {
                        let v: Vec<f64> = res
                            .iter()
                            .filter(|r| r.0 == c && r.1 == s)
                            .map(|r| r.2)
                            .collect();
                        (x, v.iter().sum::<f64>() / v.len().max(1) as f64)
                    })
                    .collect(),
            })
            .collect();
        plot_sweep(out, &lines)?;
        written.push("disturbance-sweep");
    }
    if want("speed-frequency") {
        eprintln!("helinav figures: speed–frequency of the open-loop twin …");
        let robot = helinav_core::robot::RobotParams::default();
        let field = helinav_actuation::params::ActuationParams::default().field_mt;
        let freqs: Vec<f64> = (1..=40).map(|i| i as f64 * 0.5).collect();
        let measured = measure_speed_frequency(&freqs, field, 4.0)?;
        let closed_form = (0..=400)
            .map(|i| {
                let f = i as f64 * 0.05;
                (f, helinav_core::robot::forward_speed_um_s(&robot, f, field))
            })
            .collect();
        let d = SpeedFrequency {
            measured,
            closed_form,
            step_out_hz: helinav_core::robot::step_out_hz(&robot, field),
            field_mt: field,
        };
        plot_speed_frequency(out, &d)?;
        written.push("speed-frequency");
    }
    if written.is_empty() {
        return Err(CliError::bad(format!(
            "--only: no figure named {}",
            args.only.join(", ")
        )));
    }
    for w in &written {
        outln!("{}/{w}.png (.svg, .pdf)", out.display());
    }
    Ok(())
}
