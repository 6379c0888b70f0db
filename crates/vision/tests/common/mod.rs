//! A reference renderer for tests and benchmarks: exact-coverage shapes (16×16 supersampling
//! per pixel), optional Gaussian blur and Gaussian pixel noise from a seeded generator.
//! Pixel (i, j) covers [i − ½, i + ½] × [j − ½, j + ½] (docs/design.md §2).
#![allow(dead_code)]

use image::GrayImage;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use rand_pcg::Pcg64;

/// A shape drawn dark on the background.
#[derive(Debug, Clone, Copy)]
pub enum Shape {
    /// Ellipse: centre (u, v), heading (rad, from +u toward −v), full length and width (px).
    Ellipse {
        cu: f64,
        cv: f64,
        heading: f64,
        length: f64,
        width: f64,
        level: f64,
    },
    /// Disc: centre, radius (px).
    Disc {
        cu: f64,
        cv: f64,
        r: f64,
        level: f64,
    },
}

impl Shape {
    fn inside(&self, x: f64, y: f64) -> bool {
        match *self {
            Shape::Ellipse {
                cu,
                cv,
                heading,
                length,
                width,
                ..
            } => {
                let (dx, dy) = (x - cu, y - cv);
                let (c, s) = (heading.cos(), heading.sin());
                // Axis unit vector in image coordinates: (cos h, −sin h).
                let along = dx * c - dy * s;
                let across = dx * s + dy * c;
                let (a, b) = (0.5 * length, 0.5 * width);
                (along / a).powi(2) + (across / b).powi(2) <= 1.0
            }
            Shape::Disc { cu, cv, r, .. } => (x - cu).powi(2) + (y - cv).powi(2) <= r * r,
        }
    }

    fn bbox(&self) -> (f64, f64, f64, f64) {
        match *self {
            Shape::Ellipse { cu, cv, length, .. } => {
                (cu - length, cv - length, cu + length, cv + length)
            }
            Shape::Disc { cu, cv, r, .. } => {
                (cu - r - 1.0, cv - r - 1.0, cu + r + 1.0, cv + r + 1.0)
            }
        }
    }

    fn level(&self) -> f64 {
        match *self {
            Shape::Ellipse { level, .. } | Shape::Disc { level, .. } => level,
        }
    }
}

/// A scene to render.
#[derive(Debug, Clone)]
pub struct Scene {
    pub width: u32,
    pub height: u32,
    pub background: f64,
    pub shapes: Vec<Shape>,
    pub blur_sigma: f64,
    pub noise_sigma: f64,
    pub seed: u64,
}

/// Default test levels: background 220, robot 40, obstacles 70 (of 255); noise 0.02 of
/// full scale (docs/physics.md camera.pixel_noise), blur σ 1 px.
pub const BG: f64 = 220.0;
pub const ROBOT_LEVEL: f64 = 40.0;
pub const OBSTACLE_LEVEL: f64 = 70.0;
pub const NOISE: f64 = 0.02 * 255.0;
pub const BLUR: f64 = 1.0;
/// Robot size at 0.86 µm/px.
pub const ROBOT_L: f64 = 75.0 / 0.86;
pub const ROBOT_W: f64 = 31.0 / 0.86;

pub fn robot(cu: f64, cv: f64, heading: f64) -> Shape {
    Shape::Ellipse {
        cu,
        cv,
        heading,
        length: ROBOT_L,
        width: ROBOT_W,
        level: ROBOT_LEVEL,
    }
}

pub fn disc(cu: f64, cv: f64, r: f64) -> Shape {
    Shape::Disc {
        cu,
        cv,
        r,
        level: OBSTACLE_LEVEL,
    }
}

impl Scene {
    pub fn new(width: u32, height: u32, shapes: Vec<Shape>, seed: u64) -> Scene {
        Scene {
            width,
            height,
            background: BG,
            shapes,
            blur_sigma: BLUR,
            noise_sigma: NOISE,
            seed,
        }
    }

    pub fn clean(mut self) -> Scene {
        self.blur_sigma = 0.0;
        self.noise_sigma = 0.0;
        self
    }

    /// Floating-point intensities before quantisation.
    pub fn render_f64(&self) -> Vec<f64> {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut img = vec![self.background; w * h];
        const S: usize = 16;
        for sh in &self.shapes {
            let (x0, y0, x1, y1) = sh.bbox();
            let xa = x0.floor().max(0.0) as usize;
            let ya = y0.floor().max(0.0) as usize;
            let xb = (x1.ceil() as i64).clamp(0, w as i64 - 1) as usize;
            let yb = (y1.ceil() as i64).clamp(0, h as i64 - 1) as usize;
            for j in ya..=yb {
                for i in xa..=xb {
                    let mut n = 0;
                    for sy in 0..S {
                        let y = j as f64 - 0.5 + (sy as f64 + 0.5) / S as f64;
                        for sx in 0..S {
                            let x = i as f64 - 0.5 + (sx as f64 + 0.5) / S as f64;
                            n += sh.inside(x, y) as usize;
                        }
                    }
                    if n > 0 {
                        let cov = n as f64 / (S * S) as f64;
                        let val = self.background - cov * (self.background - sh.level());
                        let p = &mut img[j * w + i];
                        *p = p.min(val);
                    }
                }
            }
        }
        if self.blur_sigma > 0.0 {
            img = blur(&img, w, h, self.blur_sigma);
        }
        if self.noise_sigma > 0.0 {
            let mut rng = Pcg64::seed_from_u64(self.seed);
            let n = Normal::new(0.0, self.noise_sigma).unwrap();
            for p in &mut img {
                *p += n.sample(&mut rng);
            }
        }
        img
    }

    pub fn render(&self) -> GrayImage {
        let f = self.render_f64();
        GrayImage::from_raw(
            self.width,
            self.height,
            f.iter()
                .map(|&x| x.round().clamp(0.0, 255.0) as u8)
                .collect(),
        )
        .unwrap()
    }
}

/// Separable Gaussian blur, edges clamped.
pub fn blur(img: &[f64], w: usize, h: usize, sigma: f64) -> Vec<f64> {
    let r = (3.0 * sigma).ceil() as i64;
    let k: Vec<f64> = (-r..=r)
        .map(|d| (-(d * d) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let ks: f64 = k.iter().sum();
    let k: Vec<f64> = k.iter().map(|x| x / ks).collect();
    let mut tmp = vec![0.0; w * h];
    for y in 0..h {
        for x in 0..w {
            let mut s = 0.0;
            for (t, kv) in k.iter().enumerate() {
                let xx = (x as i64 + t as i64 - r).clamp(0, w as i64 - 1) as usize;
                s += kv * img[y * w + xx];
            }
            tmp[y * w + x] = s;
        }
    }
    let mut out = vec![0.0; w * h];
    for y in 0..h {
        for x in 0..w {
            let mut s = 0.0;
            for (t, kv) in k.iter().enumerate() {
                let yy = (y as i64 + t as i64 - r).clamp(0, h as i64 - 1) as usize;
                s += kv * tmp[yy * w + x];
            }
            out[y * w + x] = s;
        }
    }
    out
}

/// Smallest angle between two axes (mod π), rad.
pub fn axis_error(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::PI);
    d.min(std::f64::consts::PI - d)
}

/// Smallest angle between two headings (mod 2π), rad.
pub fn heading_error(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * std::f64::consts::PI);
    d.min(2.0 * std::f64::consts::PI - d)
}
