//! `helinav scenarios` (docs/design.md §5): lists the shipped scenarios, one line each; with
//! `--defaults`, prints every scenario key with its default value as one TOML document (the one
//! place where all defaults are documented, generated from the code that applies them).

use crate::error::CliError;
use helinav_supervisor::Scenario;
use std::path::Path;

/// The scenarios shipped in `scenarios/`, embedded in the binary: (file name, text).
pub const SHIPPED: &[(&str, &str)] = &[
    ("line.toml", include_str!("../../../../scenarios/line.toml")),
    (
        "curve.toml",
        include_str!("../../../../scenarios/curve.toml"),
    ),
    ("demo.toml", include_str!("../../../../scenarios/demo.toml")),
    (
        "static-map.toml",
        include_str!("../../../../scenarios/static-map.toml"),
    ),
    (
        "popup.toml",
        include_str!("../../../../scenarios/popup.toml"),
    ),
    (
        "moving.toml",
        include_str!("../../../../scenarios/moving.toml"),
    ),
    ("trap.toml", include_str!("../../../../scenarios/trap.toml")),
];

/// Arguments of `helinav scenarios`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print every scenario key with its default value (a complete TOML document).
    #[arg(long)]
    pub defaults: bool,
    /// Print the text of one shipped scenario (e.g. `curve` or `curve.toml`).
    #[arg(long, value_name = "NAME")]
    pub show: Option<String>,
}

/// Parses a shipped scenario (its relative paths resolve against `scenarios/`).
pub fn shipped(name: &str) -> Option<Result<Scenario, CliError>> {
    let want = if name.ends_with(".toml") {
        name.to_string()
    } else {
        format!("{name}.toml")
    };
    SHIPPED.iter().find(|(f, _)| *f == want).map(|(f, text)| {
        Scenario::parse(
            text,
            &format!("<builtin scenarios/{f}>"),
            Path::new("scenarios"),
        )
        .map_err(CliError::bad)
    })
}

/// The first comment line of a scenario file (its one-line description).
fn description(text: &str) -> String {
    let mut lines = text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .map(|l| l.trim_start_matches('#').trim());
    lines.next().unwrap_or("").to_string()
}

/// Runs `helinav scenarios`.
pub fn run(args: Args) -> Result<(), CliError> {
    if args.defaults {
        print!("{}", Scenario::defaults_toml().map_err(CliError::failed)?);
        return Ok(());
    }
    if let Some(name) = args.show {
        let want = name.trim_end_matches(".toml").to_string() + ".toml";
        let (_, text) = SHIPPED
            .iter()
            .find(|(f, _)| *f == want)
            .ok_or_else(|| CliError::bad(format!("no shipped scenario named `{name}`")))?;
        print!("{text}");
        return Ok(());
    }
    for (file, text) in SHIPPED {
        let sc = Scenario::parse(text, file, Path::new("scenarios")).map_err(CliError::failed)?;
        println!(
            "scenarios/{file:<12} {:<8} {:<6} {:>5.0} s  {}",
            format!("{:?}", sc.mode).to_lowercase(),
            sc.controller.kind.to_string(),
            sc.duration_s,
            description(text)
        );
    }
    Ok(())
}
