//! Per-frame time on 2048×1536 frames: full-frame `locate`, a region of interest around the
//! robot (what the tracker processes each frame), and a tracker update in ROI mode; and the
//! outline of the largest non-round obstacle a shipped case shows (the U of `u-dock`, three
//! touching 40 µm bars rendered by the twin), at full resolution and in a ×4 binned scan.
//!
//! Frames: the PNGs of `$HELINAV_BENCH_FRAMES` (written by `tools/bench_vision.sh`, which also
//! times OpenCV on the same files), else one frame rendered here.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use helinav_core::{Frame, FrameContent, ImageFrame};
use helinav_vision::outline::runs_outline;
use helinav_vision::{PixelRect, Tracker, VisionParams, detect, load_image, locate};
use rand::SeedableRng;

/// The dark pixels of the U of `u-dock`, rendered by the twin at binning `k`.
fn u_dock_runs(k: u32) -> Vec<helinav_vision::components::Run> {
    let cam = helinav_twin::CameraParams::default();
    let cal = helinav_core::Calibration::new(cam.pixel_um, cam.height_px);
    let rect = |min, max| helinav_core::Shape::Rect { min, max };
    let bars = [
        rect([900.0, 300.0], [940.0, 900.0]),
        rect([900.0, 300.0], [1300.0, 340.0]),
        rect([1260.0, 300.0], [1300.0, 900.0]),
    ];
    let scene = helinav_twin::Scene {
        robot: None,
        obstacles: &bars,
        map: None,
    };
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    let f = helinav_twin::render_binned(&cam, &cal, &scene, k, &mut rng);
    let ub = helinav_vision::binned::Unbinned::of(&f, &VisionParams::default());
    let d = detect(&ub.frame, None, None, &ub.params).unwrap();
    assert_eq!(d.blobs.len(), 1, "the U is one blob");
    d.blobs[0].runs.clone()
}

fn frames() -> Vec<ImageFrame> {
    if let Ok(dir) = std::env::var("HELINAV_BENCH_FRAMES") {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
            .expect("HELINAV_BENCH_FRAMES is a directory")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "png"))
            .collect();
        paths.sort();
        assert!(!paths.is_empty(), "no PNG in {dir}");
        return paths
            .iter()
            .map(|p| ImageFrame::full(load_image(p).expect("frame")))
            .collect();
    }
    let shapes = vec![
        common::robot(700.0, 500.0, 0.4),
        common::disc(300.0, 300.0, 60.0),
        common::disc(1500.0, 900.0, 90.0),
        common::disc(1000.0, 1200.0, 40.0),
    ];
    vec![ImageFrame::full(
        common::Scene::new(2048, 1536, shapes, 7).render(),
    )]
}

/// The tracker's ROI half-size at the defaults (robot half-length + margin + one frame's
/// gate at 30 fps), px.
fn roi_half(p: &VisionParams) -> f64 {
    0.5 * p.robot_length_px()
        + p.roi_margin_px as f64
        + (p.max_speed_um_s / 30.0 + p.gate_um) / p.pixel_um
}

fn bench(c: &mut Criterion) {
    let p = VisionParams::default();
    let frames = frames();
    let mut g = c.benchmark_group("vision");
    g.sample_size(30);
    g.measurement_time(std::time::Duration::from_secs(4));
    g.bench_function("full_frame_locate", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % frames.len();
            black_box(locate(black_box(&frames[k]), &p).unwrap())
        })
    });
    let p2 = VisionParams {
        threads: 2,
        ..p.clone()
    };
    g.bench_function("full_frame_locate_2_threads", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % frames.len();
            black_box(locate(black_box(&frames[k]), &p2).unwrap())
        })
    });
    // ROI: the region the tracker would process around each frame's robot, with the levels
    // calibrated on a full frame.
    let rois: Vec<(PixelRect, helinav_vision::Levels)> = frames
        .iter()
        .map(|f| {
            let d = detect(f, None, None, &p).unwrap();
            let r = locate(f, &p).unwrap().robot.expect("robot in bench frame");
            let h = roi_half(&p);
            let bounds = PixelRect::new(0, 0, f.width_px, f.height_px);
            (PixelRect::around(r.u, r.v, h, h, &bounds), d.levels)
        })
        .collect();
    eprintln!("ROI {}×{} px", rois[0].0.width, rois[0].0.height);
    g.bench_function("roi_detect", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % frames.len();
            black_box(detect(&frames[k], Some(rois[k].0), Some(rois[k].1), &p).unwrap())
        })
    });
    g.bench_function("tracker_roi_update", |b| {
        let mut tr = Tracker::new(VisionParams {
            full_frame_every: 0,
            ..p.clone()
        })
        .unwrap();
        let mut t = 0.0;
        let mut index = 0;
        let mut frame = |f: &ImageFrame| {
            index += 1;
            t += 1.0 / 30.0;
            Frame {
                index,
                t_s: t,
                content: FrameContent::Image(f.clone()),
            }
        };
        let f0 = frame(&frames[0]);
        assert!(tr.update(&f0).robot.is_some());
        b.iter_batched(
            || frame(&frames[0]),
            |f| {
                let r = tr.update(&f);
                assert!(!r.full_frame && r.robot.is_some());
                r
            },
            criterion::BatchSize::LargeInput,
        )
    });
    for k in [1, 4] {
        let runs = u_dock_runs(k);
        eprintln!(
            "U at ×{k}: {} runs, outline of {} vertices",
            runs.len(),
            runs_outline(&runs).len()
        );
        g.bench_function(format!("outline_u_dock_x{k}"), |b| {
            b.iter(|| black_box(runs_outline(black_box(&runs))))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
