//! Fuzz targets for every reader (docs/reliability.md "Bad input and fuzzing"): scenario TOML,
//! Moving AI `.map` and `.map.scen`, PNG/PGM maps, and `locate` on arbitrary bytes and on
//! arbitrary images. Each must return `Ok` or an error, never panic or abort.
//!
//! Under plain `cargo test` each target replays its committed corpus
//! (`tests/__fuzz__/TARGET/corpus`, and any `crashes` kept there) and nothing else: no unseeded random inputs (the
//! iteration count is 0 unless `BOLERO_RANDOM_ITERATIONS` asks for more).
//! `scripts/fuzz.sh TARGET SECONDS` runs one coverage-guided (`cargo bolero test`).

use helinav_core::ImageFrame;
use helinav_planning::{decode_image_map, parse_movingai_map, parse_movingai_scen};
use helinav_scenario::Scenario;
use helinav_vision::{VisionParams, decode_image, locate};
use std::path::Path;

/// Inputs longer than this are cut (the readers' own limits are what is under test, not the
/// fuzzer's memory).
const MAX_LEN: usize = 64 * 1024;

#[test]
fn scenario_toml() {
    bolero::check!()
        .with_iterations(0)
        .with_max_len(MAX_LEN)
        .for_each(|bytes: &[u8]| {
            if let Ok(text) = std::str::from_utf8(bytes) {
                // A map named by the input is resolved against a folder that does not exist.
                let _ = Scenario::parse(text, "fuzz.toml", Path::new("/nonexistent-fuzz-dir"));
            }
        });
}

#[test]
fn movingai_map() {
    bolero::check!()
        .with_iterations(0)
        .with_max_len(MAX_LEN)
        .for_each(|bytes: &[u8]| {
            if let Ok(text) = std::str::from_utf8(bytes)
                && let Ok(g) = parse_movingai_map(text, 1.0)
            {
                assert!(g.width >= 1 && g.height >= 1);
            }
        });
}

#[test]
fn movingai_scen() {
    bolero::check!()
        .with_iterations(0)
        .with_max_len(MAX_LEN)
        .for_each(|bytes: &[u8]| {
            if let Ok(text) = std::str::from_utf8(bytes)
                && let Ok(list) = parse_movingai_scen(text)
            {
                for s in list {
                    assert!(s.start.0 < s.width && s.goal.1 < s.height);
                }
            }
        });
}

#[test]
fn image_map() {
    bolero::check!()
        .with_iterations(0)
        .with_max_len(MAX_LEN)
        .for_each(|bytes: &[u8]| {
            if let Ok(g) = decode_image_map(bytes, 128, 1.0, "fuzz") {
                assert!(g.width as u64 * g.height as u64 <= helinav_planning::MAX_MAP_CELLS);
            }
        });
}

#[test]
fn locate_bytes() {
    bolero::check!()
        .with_iterations(0)
        .with_max_len(MAX_LEN)
        .for_each(|bytes: &[u8]| {
            if let Ok(img) = decode_image(bytes)
                && img.width() as u64 * img.height() as u64 <= 1 << 20
            {
                let _ = locate(&ImageFrame::full(img), &VisionParams::default());
            }
        });
}

#[test]
fn locate_image() {
    bolero::check!()
        .with_iterations(0)
        .with_max_len(MAX_LEN)
        .for_each(|bytes: &[u8]| {
            // Two bytes of size (1..=256 × 1..=256 px), then the pixels (repeated to fill).
            if bytes.len() < 3 {
                return;
            }
            let (w, h) = (bytes[0] as u32 + 1, bytes[1] as u32 + 1);
            let px = &bytes[2..];
            let img = image::GrayImage::from_fn(w, h, |x, y| {
                image::Luma([px[((y * w + x) as usize) % px.len()]])
            });
            let params = VisionParams {
                pixel_um: 0.86,
                ..VisionParams::default()
            };
            if let Ok(found) = locate(&ImageFrame::full(img), &params)
                && let Some(r) = found.robot
            {
                assert!(r.u.is_finite() && r.v.is_finite() && r.axis_rad.is_finite());
            }
        });
}

/// The replay really reads the committed folders: the `replay_canary` corpus holds one input
/// that this target rejects, so if bolero looked elsewhere (the folder is named after the test's
/// path) the test would pass silently and fail here.
#[test]
// bolero reports a failing input as "test failed" (the assertion below is printed with it).
#[should_panic(expected = "test failed")]
fn replay_canary() {
    bolero::check!()
        .with_iterations(0)
        .for_each(|bytes: &[u8]| {
            assert!(bytes != b"helinav replay canary\n", "canary input replayed");
        });
}

/// The replay is not empty: every target has a committed corpus.
#[test]
fn every_target_has_a_committed_corpus() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/__fuzz__");
    for t in TARGETS {
        let dir = root.join(format!("{t}/corpus"));
        let n = std::fs::read_dir(&dir)
            .map(|d| d.filter_map(Result::ok).count())
            .unwrap_or(0);
        assert!(n >= 1, "{}: no corpus files", dir.display());
    }
}

/// The targets, as scripts/fuzz.sh names them.
const TARGETS: [&str; 6] = [
    "scenario_toml",
    "movingai_map",
    "movingai_scen",
    "image_map",
    "locate_bytes",
    "locate_image",
];

/// scripts/fuzz.sh knows every target, and no other.
#[test]
fn the_fuzz_script_lists_every_target() {
    let script = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/fuzz.sh"),
    )
    .unwrap();
    let line = script
        .lines()
        .find_map(|l| l.strip_prefix("TARGETS=\""))
        .expect("TARGETS= line in scripts/fuzz.sh")
        .trim_end_matches('"');
    let mut listed: Vec<&str> = line.split_whitespace().collect();
    let mut ours = TARGETS.to_vec();
    listed.sort_unstable();
    ours.sort_unstable();
    assert_eq!(listed, ours);
}
