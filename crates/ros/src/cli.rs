//! The `helinav ros …` subcommands (docs/ros.md, docs/commands.md): `navigate` (the supervisor
//! node) and `rig` (the twin as the rig node). The `helinav` binary embeds them behind its
//! `ros` feature; the `helinav-ros` binary of this crate runs the same code.

use crate::navigate::{NavigateOptions, navigate};
use crate::node::{NetOptions, make_node};
use crate::plant::RosPlantConfig;
use crate::rig::serve_twin;
use helinav_harness::apply_options;
use helinav_harness::twin_rig::twin_for;
use helinav_harness::{RunError, RunOptions};
use helinav_scenario::Scenario;
use std::path::PathBuf;

/// `helinav ros`.
#[derive(clap::Args, Debug)]
pub struct RosArgs {
    /// The node to run.
    #[command(subcommand)]
    pub command: RosCommand,
}

/// The ROS 2 nodes.
#[derive(clap::Subcommand, Debug)]
pub enum RosCommand {
    /// The supervisor as a ROS 2 node, driving a rig node over the rig protocol.
    Navigate(NavigateArgs),
    /// The digital twin as the rig-side ROS 2 node (what a hardware driver would be).
    Rig(RigArgs),
}

/// DDS reach.
#[derive(clap::Args, Debug, Clone)]
pub struct NetFlags {
    /// DDS domain, 0–232 (default: $ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    pub domain: Option<u16>,
    /// Use only the loopback interface (also set by ROS_LOCALHOST_ONLY=1).
    #[arg(long)]
    pub localhost_only: bool,
}

impl NetFlags {
    /// The options, with the ROS environment variables as defaults. Errors name the variable.
    pub fn options(&self) -> Result<NetOptions, RunError> {
        let domain_id = match (self.domain, std::env::var("ROS_DOMAIN_ID")) {
            (Some(d), _) => d,
            (None, Ok(v)) if !v.trim().is_empty() => v.trim().parse().map_err(|_| {
                RunError::BadInput(format!("ROS_DOMAIN_ID: {v:?} is not a domain id (0–232)"))
            })?,
            _ => 0,
        };
        let env_local = std::env::var("ROS_LOCALHOST_ONLY").is_ok_and(|v| v.trim() == "1");
        Ok(NetOptions {
            domain_id,
            localhost_only: self.localhost_only || env_local,
        })
    }
}

/// `helinav ros navigate SCENARIO.toml`.
#[derive(clap::Args, Debug)]
pub struct NavigateArgs {
    /// The scenario file (navigate mode).
    pub scenario: PathBuf,
    /// Seed instead of the scenario's (only the metrics' header on this side).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Print the last run's metrics as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Take the first goal from /helinav/goal, waiting at most SECS (wall clock).
    #[arg(long, value_name = "SECS")]
    pub wait_goal: Option<f64>,
    /// After a run, wait for further goals on /helinav/goal until /helinav/stop.
    #[arg(long)]
    pub serve_goals: bool,
    /// The rig publishes no truth (a real rig): do not wait for /helinav/rig/truth.
    #[arg(long)]
    pub no_truth: bool,
    /// Longest wait for one step's answer from the rig, s (wall clock).
    #[arg(long, default_value_t = 30.0)]
    pub step_timeout: f64,
    /// DDS reach.
    #[command(flatten)]
    pub net: NetFlags,
}

/// `helinav ros rig SCENARIO.toml`.
#[derive(clap::Args, Debug)]
pub struct RigArgs {
    /// The scenario file (its world, robot, coils and camera make the twin).
    pub scenario: PathBuf,
    /// Seed instead of the scenario's (the twin's noise).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Exit when no step arrived for SECS (wall clock) after the first one.
    #[arg(long, value_name = "SECS")]
    pub idle_exit: Option<f64>,
    /// DDS reach.
    #[command(flatten)]
    pub net: NetFlags,
}

fn load(path: &std::path::Path, seed: Option<u64>) -> Result<Scenario, RunError> {
    let sc = Scenario::load(path).map_err(|e| RunError::BadInput(e.to_string()))?;
    apply_options(
        &sc,
        &RunOptions {
            seed,
            ..RunOptions::default()
        },
    )
}

/// Runs a `helinav ros` subcommand. `BadInput` maps to exit 2, `Failed` (a failed task or a
/// broken link) to exit 1.
pub fn run(args: RosArgs) -> Result<(), RunError> {
    match args.command {
        RosCommand::Navigate(a) => run_navigate(a),
        RosCommand::Rig(a) => run_rig(a),
    }
}

fn ros_err(e: crate::RosError) -> RunError {
    RunError::Failed(e.to_string())
}

fn run_navigate(a: NavigateArgs) -> Result<(), RunError> {
    if !(a.step_timeout.is_finite() && a.step_timeout > 0.0) {
        return Err(RunError::BadInput(format!(
            "--step-timeout: {} (must be > 0 s)",
            a.step_timeout
        )));
    }
    let sc = load(&a.scenario, a.seed)?;
    let net = a.net.options()?;
    let node = make_node("navigate", net).map_err(ros_err)?;
    eprintln!(
        "helinav ros navigate: {} on DDS domain {}{} …",
        a.scenario.display(),
        net.domain_id,
        if net.localhost_only {
            " (localhost only)"
        } else {
            ""
        }
    );
    let opts = NavigateOptions {
        keep_log: false,
        wait_goal_s: a.wait_goal,
        serve_goals: a.serve_goals,
        plant: RosPlantConfig {
            expect_truth: !a.no_truth,
            step_timeout_s: a.step_timeout,
            ..RosPlantConfig::default()
        },
    };
    let r = navigate(node, &sc, &opts)?;
    for e in r.errors.iter().take(5) {
        eprintln!("helinav ros navigate: warning: {e}");
    }
    let last = r.runs.iter().rev().find_map(|g| g.outcome.as_ref());
    for g in &r.runs {
        match (&g.outcome, &g.interrupted) {
            (Some(o), _) => eprintln!(
                "goal [{:.1}, {:.1}] µm: {} (reached {}, {} collisions, mean error {:.2} µm, {:.1} s)",
                g.goal_um[0],
                g.goal_um[1],
                o.metrics.failure.as_deref().unwrap_or("arrived"),
                o.metrics.reached_goal,
                o.metrics.collisions,
                o.metrics.mean_error_um,
                o.metrics.time_s
            ),
            (None, why) => eprintln!(
                "goal [{:.1}, {:.1}] µm: interrupted ({})",
                g.goal_um[0],
                g.goal_um[1],
                why.as_deref().unwrap_or("")
            ),
        }
    }
    if a.json
        && let Some(o) = last
    {
        println!(
            "{}",
            serde_json::to_string_pretty(&o.metrics)
                .map_err(|e| RunError::Failed(e.to_string()))?
        );
    }
    match last.and_then(|o| o.metrics.failure.clone()) {
        Some(f) if !r.stopped => Err(RunError::Failed(format!("task failed: {f}"))),
        _ => Ok(()),
    }
}

fn run_rig(a: RigArgs) -> Result<(), RunError> {
    if let Some(s) = a.idle_exit
        && !(s.is_finite() && s > 0.0)
    {
        return Err(RunError::BadInput(format!(
            "--idle-exit: {s} (must be > 0 s)"
        )));
    }
    let sc = load(&a.scenario, a.seed)?;
    // Armed with the scenario's [faults] and the watchdog deadline, as in-process runs are.
    let twin = twin_for(&sc)?.0;
    let net = a.net.options()?;
    let node = make_node("rig", net).map_err(ros_err)?;
    eprintln!(
        "helinav ros rig: {} on DDS domain {}{}: waiting for steps on {} …",
        a.scenario.display(),
        net.domain_id,
        if net.localhost_only {
            " (localhost only)"
        } else {
            ""
        },
        crate::node::topics::RIG_PROGRAM
    );
    let s = serve_twin(node, twin, a.idle_exit, &|| true).map_err(ros_err)?;
    for e in s.errors.iter().take(5) {
        eprintln!("helinav ros rig: warning: {e}");
    }
    eprintln!(
        "helinav ros rig: {} steps, {} syncs, {} errors",
        s.steps,
        s.syncs,
        s.errors.len()
    );
    let f = serde_json::to_string(&s.faults).unwrap_or_default();
    let k = &s.safety;
    eprintln!(
        "helinav ros rig: faults injected {f}; safety: {} steps checked, {} limit, {} NaN, \
         {} watchdog, {} workspace violations, {} collision frames",
        k.steps_checked,
        k.limit_violations,
        k.nan_commands,
        k.watchdog_violations,
        k.workspace_violations,
        k.collision_frames
    );
    Ok(())
}
