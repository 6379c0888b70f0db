//! Our image steps against the `imageproc` crate, in the same run, on one rendered 2048 × 1536
//! frame: connected components of the dark pixels (ours on runs, imageproc on a label image
//! of the thresholded frame, thresholding included) and Otsu's level
//! (ours on the histogram the tracker samples, every 4th row and column; imageproc on the
//! whole frame). `tests/against_imageproc.rs` checks that both give the same answers.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use helinav_core::ImageFrame;
use helinav_vision::View;
use helinav_vision::components::label;
use helinav_vision::threshold::{histogram, otsu};
use image::{GrayImage, Luma};
use imageproc::region_labelling::{Connectivity, connected_components};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let shapes = vec![
        common::robot(700.0, 500.0, 0.4),
        common::disc(300.0, 300.0, 60.0),
        common::disc(1500.0, 900.0, 90.0),
        common::disc(1000.0, 1200.0, 40.0),
    ];
    let img = common::Scene::new(2048, 1536, shapes, 7).render();
    let frame = ImageFrame::full(img.clone());
    let view = View::window(&frame);
    let mut g = c.benchmark_group("against_imageproc");
    g.sample_size(20);
    g.measurement_time(std::time::Duration::from_secs(3));

    g.bench_function("components/ours", |b| {
        b.iter(|| black_box(label(black_box(&view), 128, 1)))
    });
    g.bench_function("components/imageproc", |b| {
        b.iter(|| {
            let binary = GrayImage::from_fn(img.width(), img.height(), |x, y| {
                Luma([u8::from(img.get_pixel(x, y).0[0] <= 128) * 255])
            });
            black_box(connected_components(
                &binary,
                Connectivity::Eight,
                Luma([0u8]),
            ))
        })
    });

    g.bench_function("otsu/ours_sampled", |b| {
        b.iter(|| black_box(otsu(&histogram(black_box(&view), 4, 4))))
    });
    g.bench_function("otsu/imageproc", |b| {
        b.iter(|| black_box(imageproc::contrast::otsu_level(black_box(&img))))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
