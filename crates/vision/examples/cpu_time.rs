//! CPU time per frame (this thread's own time from /proc/thread-self/schedstat, Linux), for
//! comparisons on a shared machine where wall-clock times mostly measure the other processes.
//!
//! `cargo run --release -p helinav-vision --example cpu_time -- FRAME_DIR` (the frames of
//! `gen_frames bench`): prints JSON with full-frame `locate` and ROI `detect` CPU ms/frame.

use std::hint::black_box;
use std::path::PathBuf;

use helinav_core::ImageFrame;
use helinav_vision::{PixelRect, VisionParams, detect, load_image, locate};

fn cpu_ns() -> u64 {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").expect("Linux schedstat");
    s.split_whitespace().next().unwrap().parse().unwrap()
}

fn per_call_ms(reps: u32, mut f: impl FnMut()) -> f64 {
    f();
    let t0 = cpu_ns();
    for _ in 0..reps {
        f();
    }
    (cpu_ns() - t0) as f64 / reps as f64 / 1e6
}

fn main() {
    let dir = std::env::args().nth(1).expect("usage: cpu_time FRAME_DIR");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("frame dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    paths.sort();
    let frames: Vec<ImageFrame> = paths
        .iter()
        .map(|p| ImageFrame::full(load_image(p).expect("frame")))
        .collect();
    let p = VisionParams::default();
    let half = 0.5 * p.robot_length_px()
        + p.roi_margin_px as f64
        + (p.max_speed_um_s / 30.0 + p.gate_um) / p.pixel_um;
    let mut full = Vec::new();
    let mut roi = Vec::new();
    for f in &frames {
        let l = locate(f, &p).unwrap();
        let r = l.robot.expect("robot");
        let rect = PixelRect::around(
            r.u,
            r.v,
            half,
            half,
            &PixelRect::new(0, 0, f.width_px, f.height_px),
        );
        full.push(per_call_ms(100, || {
            black_box(locate(black_box(f), &p).unwrap());
        }));
        roi.push(per_call_ms(3000, || {
            black_box(detect(black_box(f), Some(rect), Some(l.levels), &p).unwrap());
        }));
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    println!(
        "{{\"full_frame_cpu_ms\": {:.4}, \"roi_cpu_ms\": {:.4}}}",
        mean(&full),
        mean(&roi)
    );
}
