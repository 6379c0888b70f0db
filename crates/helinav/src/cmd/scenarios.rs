//! `helinav scenarios` (docs/design.md §5): lists the shipped scenarios, one line each; with
//! `--defaults`, prints every scenario key with its default value as one TOML document (the one
//! place where all defaults are documented, generated from the code that applies them), each
//! key with a `# unit — meaning` comment from [`super::scenario_keys`].

use crate::error::CliError;
use helinav_scenario::Scenario;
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
    /// Print every scenario key with its default value, unit and meaning (a complete, commented
    /// TOML document that loads as a scenario).
    #[arg(long, conflicts_with = "show")]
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
        let text = Scenario::defaults_toml().map_err(CliError::failed)?;
        out!(
            "{}",
            super::scenario_keys::commented(&text).map_err(CliError::failed)?
        );
        return Ok(());
    }
    if let Some(name) = args.show {
        let want = name.trim_end_matches(".toml").to_string() + ".toml";
        let (_, text) = SHIPPED
            .iter()
            .find(|(f, _)| *f == want)
            .ok_or_else(|| CliError::bad(format!("no shipped scenario named `{name}`")))?;
        out!("{text}");
        return Ok(());
    }
    for (file, text) in SHIPPED {
        let sc = Scenario::parse(text, file, Path::new("scenarios")).map_err(CliError::failed)?;
        outln!(
            "{:<11} — {} [{}, {:.0} s]",
            file.trim_end_matches(".toml"),
            description(text).trim_end_matches('.'),
            format!("{:?}", sc.mode).to_lowercase(),
            sc.duration_s,
        );
    }
    Ok(())
}
