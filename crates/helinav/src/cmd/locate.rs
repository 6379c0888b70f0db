//! `helinav locate FRAME.png [--pixel-um P] [--json]` (docs/design.md §5): the robot's pose and the
//! obstacles in one camera image (PNG or PGM), without history.

use std::path::PathBuf;

use helinav_core::ImageFrame;
use helinav_vision::{ThresholdMode, VisionError, VisionParams, load_image, locate};
use serde_json::json;

use crate::error::CliError;

/// Arguments of `helinav locate`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// The camera frame: a PNG (any bit depth; colour is converted to gray) or PGM image.
    pub frame: PathBuf,
    /// Pixel size in the dish plane, µm/px.
    #[arg(long, default_value_t = 0.86, allow_hyphen_values = true)]
    pub pixel_um: f64,
    /// Threshold: `background` (calibrated from the histogram), `otsu`, or a gray level 0–255.
    #[arg(long, default_value = "background")]
    pub threshold: String,
    /// Print one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
}

fn threshold_mode(s: &str) -> Result<ThresholdMode, CliError> {
    match s {
        "background" => Ok(ThresholdMode::Background),
        "otsu" => Ok(ThresholdMode::Otsu),
        _ => s.parse::<u8>().map(ThresholdMode::Fixed).map_err(|_| {
            CliError::bad(format!(
                "--threshold: expected `background`, `otsu` or a gray level 0–255, got `{s}`"
            ))
        }),
    }
}

/// Runs `helinav locate`.
pub fn run(args: Args) -> Result<(), CliError> {
    let params = VisionParams {
        pixel_um: args.pixel_um,
        threshold: threshold_mode(&args.threshold)?,
        ..VisionParams::default()
    };
    params.validate().map_err(|e| match e {
        VisionError::InvalidParam {
            key: "pixel_um",
            reason,
        } => CliError::bad(format!("--pixel-um: {reason}")),
        other => CliError::bad(other),
    })?;
    let img = load_image(&args.frame).map_err(CliError::bad)?;
    let frame = ImageFrame::full(img);
    let found = locate(&frame, &params).map_err(|e| match e {
        VisionError::Corrupt(reason) => CliError::bad(format!(
            "{}: unusable frame: {reason}",
            args.frame.display()
        )),
        other => CliError::bad(format!("{}: {other}", args.frame.display())),
    })?;
    if args.json {
        let robot = found.robot.map(|r| {
            json!({
                "u": r.u,
                "v": r.v,
                "x_um": r.x_um,
                "y_um": r.y_um,
                "heading_rad": r.axis_rad,
                "length_px": r.length_px,
                "width_px": r.width_px,
            })
        });
        let obstacles: Vec<_> = found
            .obstacles
            .iter()
            .map(|o| json!({ "u": o.u, "v": o.v, "radius_px": o.radius_px }))
            .collect();
        let doc = json!({ "robot": robot, "obstacles": obstacles });
        outln!("{doc}");
    } else {
        outln!(
            "{}: {}×{} px at {} µm/px (background {:.1}, dark {:.1}, threshold {})",
            args.frame.display(),
            frame.width_px,
            frame.height_px,
            params.pixel_um,
            found.levels.background,
            found.levels.foreground,
            found
                .levels
                .threshold
                .map_or("none".to_string(), |t| t.to_string())
        );
        match &found.robot {
            Some(r) => outln!(
                "robot: (u, v) = ({:.3}, {:.3}) px, (x, y) = ({:.2}, {:.2}) µm, axis {:.4} rad, \
                 {:.1} × {:.1} px{}",
                r.u,
                r.v,
                r.x_um,
                r.y_um,
                r.axis_rad,
                r.length_px,
                r.width_px,
                if r.separated {
                    " (separated from a touching blob)"
                } else {
                    ""
                }
            ),
            None => outln!("robot: not found"),
        }
        if found.robot_candidates > 1 {
            outln!(
                "note: {} blobs match the robot's size; the best match is reported",
                found.robot_candidates
            );
        }
        outln!("obstacles: {}", found.obstacles.len());
        for o in &found.obstacles {
            outln!(
                "  (u, v) = ({:.2}, {:.2}) px, radius {:.2} px{}{}",
                o.u,
                o.v,
                o.radius_px,
                if o.clipped {
                    ", clipped by the frame edge"
                } else {
                    ""
                },
                if o.ambiguous {
                    ", ambiguous (may hide the robot touching it)"
                } else {
                    ""
                }
            );
        }
    }
    Ok(())
}
