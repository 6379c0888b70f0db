//! The flags the scenario subcommands share, each defined once and flattened into their
//! `Args`: `--controller`, `--seed`, `--sensor` / `--disturbance-scale`, `--out` / `--json`.

use crate::error::CliError;
use helinav_control::ControllerKind;
use helinav_harness::RunOptions;
use helinav_twin::SensorKind;
use std::path::{Path, PathBuf};

/// `--controller KIND`.
#[derive(clap::Args, Debug, Clone)]
pub struct ControllerFlag {
    /// Controller instead of the scenario's `controller.kind` (one of
    /// [`ControllerKind::NAMES`]).
    #[arg(long, help = controller_help())]
    pub controller: Option<String>,
}

/// The help of `--controller`: the controllers by name.
fn controller_help() -> String {
    format!(
        "Controller instead of the scenario's `controller.kind` ({})",
        ControllerKind::NAMES.join(", ")
    )
}

impl ControllerFlag {
    /// The controller asked for (None: the scenario's); exit 2 on an unknown kind.
    pub fn kind(&self) -> Result<Option<ControllerKind>, CliError> {
        self.controller.as_deref().map(parse_controller).transpose()
    }
}

/// `--seed N`.
#[derive(clap::Args, Debug, Clone)]
pub struct SeedFlag {
    /// Seed instead of the scenario's.
    #[arg(long)]
    pub seed: Option<u64>,
}

/// `--out DIR` and `--json`.
#[derive(clap::Args, Debug, Clone)]
pub struct OutputFlags {
    /// Output folder (default `runs/NAME/`; `runs/NAME-compare/` for compare).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the result as one JSON document on stdout (nothing else there).
    #[arg(long)]
    pub json: bool,
}

impl OutputFlags {
    /// The output folder: `--out`, else `runs/<default_name>`.
    pub fn dir_or(&self, default_name: &str) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| Path::new("runs").join(default_name))
    }
}

/// Parses `--controller`.
pub fn parse_controller(s: &str) -> Result<ControllerKind, CliError> {
    s.parse::<ControllerKind>()
        .map_err(|e| CliError::bad(format!("--controller: {}", e.message)))
}

/// Parses `--sensor`.
pub fn parse_sensor(s: &str) -> Result<SensorKind, CliError> {
    s.parse::<SensorKind>()
        .map_err(|e| CliError::bad(format!("--sensor: {}", e.message)))
}

/// The overrides `simulate`, `compare` and `montecarlo` share.
#[derive(clap::Args, Debug, Clone)]
pub struct RunFlags {
    /// Sensor instead of the scenario's `camera.sensor` (vision | ideal).
    #[arg(long)]
    pub sensor: Option<String>,
    /// Disturbance scale instead of the scenario's `disturbance.scale`.
    #[arg(long)]
    pub disturbance_scale: Option<f64>,
    /// Emergency local planner instead of the scenario's `replanner.kind` (iapf | apf).
    #[arg(long)]
    pub local_planner: Option<String>,
    /// Apply the scenario's `[randomize]` draws for the seed (`montecarlo` always does:
    /// `simulate --randomize --seed N` reruns its run N).
    #[arg(long)]
    pub randomize: bool,
    /// `random`: replace the scenario's `[faults]` by random faults drawn for the seed
    /// (`montecarlo --faults random`; `simulate --faults random --seed N` reruns its run N);
    /// `scenario` (default): the scenario's own.
    #[arg(long, value_name = "random|scenario")]
    pub faults: Option<String>,
}

impl RunFlags {
    /// The run options these flags ask for, with `controller` and `seed`; exit 2 on a bad flag.
    pub fn options(
        &self,
        controller: Option<ControllerKind>,
        seed: Option<u64>,
        keep_log: bool,
    ) -> Result<RunOptions, CliError> {
        if let Some(x) = self.disturbance_scale
            && !(x.is_finite() && x >= 0.0)
        {
            return Err(CliError::bad(format!(
                "--disturbance-scale: must be a finite number ≥ 0, got {x}"
            )));
        }
        Ok(RunOptions {
            controller,
            seed,
            sensor: self.sensor.as_deref().map(parse_sensor).transpose()?,
            disturbance_scale: self.disturbance_scale,
            duration_s: None,
            local_planner: self
                .local_planner
                .as_deref()
                .map(|k| {
                    k.parse::<helinav_planning::iapf::LocalPlannerKind>()
                        .map_err(|e| CliError::bad(format!("--local-planner: {e}")))
                })
                .transpose()?,
            randomize: self.randomize,
            random_faults: match self.faults.as_deref() {
                None | Some("scenario") => false,
                Some("random") => true,
                Some(other) => {
                    return Err(CliError::bad(format!(
                        "--faults: unknown value `{other}`; expected random or scenario"
                    )));
                }
            },
            keep_log,
        })
    }
}
