//! The camera renderer: a bright-field microscope image of the robot and the obstacles
//! (docs/design.md §3.8; docs/physics.md "Camera and vision"). Usable on its own, e.g. by the vision
//! crate's tests, with any calibration.
//!
//! # Image model
//! - Background at `background_level`; the robot a dark ellipse (`robot_level`) of its length
//!   × width along its heading; obstacles (discs, rectangles, polygons, blocked map cells)
//!   dark at `obstacle_level`. Levels are fractions of full scale (255).
//! - Anti-aliasing by coverage: each pixel row is cut into `supersample` sub-scanlines; along
//!   each, the shape's exact chord [u_l, u_r] is intersected with every pixel's span, so the
//!   coverage is exact horizontally and a midpoint rule over `supersample` strata vertically.
//!   Intensity = background − Σ (background − level)·coverage (clamped).
//! - Optical blur: a separable Gaussian of σ = `blur_sigma_px` on the darkness
//!   (background − intensity), truncated at 4σ and renormalised; coverage is computed on the
//!   window padded by the kernel radius, so the window's pixels are exactly what a full-frame
//!   render would give there.
//! - Pixel noise: i.i.d. Gaussian of σ = `pixel_noise`·255 on every window pixel, then
//!   rounding to u8 with clamping to [0, 255].
//!
//! Pixel (i, j) spans u ∈ [i − ½, i + ½], v ∈ [j − ½, j + ½] (its centre is (i, j), docs/design.md §2);
//! world ↔ image through [`helinav_core::Calibration`].

use crate::disturbance::normal;
use crate::world::WorldMap;
use helinav_core::rig_spec::CameraParams;
use helinav_core::{Calibration, ImageFrame, Shape, Vec2};
use image::GrayImage;
use rand::Rng;

/// Where the robot is, for drawing: centre, heading of the body axis, size (µm, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotPose {
    /// Centroid, µm.
    pub center_um: Vec2,
    /// Heading of the body axis, rad.
    pub heading_rad: f64,
    /// Body length, µm.
    pub length_um: f64,
    /// Body width, µm.
    pub width_um: f64,
}

/// What is in front of the camera.
#[derive(Debug, Clone, Copy)]
pub struct Scene<'a> {
    /// The robot, if in view.
    pub robot: Option<RobotPose>,
    /// Obstacle shapes, world µm.
    pub obstacles: &'a [Shape],
    /// Blocked map cells, drawn as obstacles.
    pub map: Option<&'a WorldMap>,
}

/// Which part of the sensor to render.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Region {
    /// The whole frame.
    Full,
    /// A window: top-left pixel (column `u0`, row `v0`) and size, px (clamped to the sensor).
    Window {
        /// Left column.
        u0: u32,
        /// Top row.
        v0: u32,
        /// Width, px.
        width: u32,
        /// Height, px.
        height: u32,
    },
}

impl Region {
    /// The window of pixels covering the world box `[x_min, y_min, x_max, y_max]` (µm),
    /// clamped to the sensor (at least one pixel).
    pub fn around_world_box(cam: &CameraParams, calib: &Calibration, b: [f64; 4]) -> Region {
        let (ua, va) = calib.world_to_image([b[0], b[3]]);
        let (ub, vb) = calib.world_to_image([b[2], b[1]]);
        let clamp_i = |x: f64, n: u32| -> u32 { x.clamp(0.0, (n - 1) as f64) as u32 };
        let u0 = clamp_i(ua.min(ub).floor(), cam.width_px);
        let u1 = clamp_i(ua.max(ub).ceil(), cam.width_px);
        let v0 = clamp_i(va.min(vb).floor(), cam.height_px);
        let v1 = clamp_i(va.max(vb).ceil(), cam.height_px);
        Region::Window {
            u0,
            v0,
            width: u1 - u0 + 1,
            height: v1 - v0 + 1,
        }
    }

    fn bounds(&self, cam: &CameraParams) -> (u32, u32, u32, u32) {
        match *self {
            Region::Full => (0, 0, cam.width_px, cam.height_px),
            Region::Window {
                u0,
                v0,
                width,
                height,
            } => {
                let u0 = u0.min(cam.width_px - 1);
                let v0 = v0.min(cam.height_px - 1);
                let w = width.clamp(1, cam.width_px - u0);
                let h = height.clamp(1, cam.height_px - v0);
                (u0, v0, w, h)
            }
        }
    }
}

/// A shape in image coordinates (px), ready for scanline coverage.
enum PxShape {
    Ellipse {
        c: [f64; 2],
        // Quadratic coefficients of the chord: α t² + 2β t + γ ≤ 0, with β = β1·dv and
        // γ = γ2·dv² − 1, t = u − c_u, dv = v − c_v.
        alpha: f64,
        beta1: f64,
        gamma2: f64,
        bbox: [f64; 4],
    },
    Circle {
        c: [f64; 2],
        r: f64,
    },
    Polygon {
        v: Vec<[f64; 2]>,
        bbox: [f64; 4],
    },
}

impl PxShape {
    fn bbox(&self) -> [f64; 4] {
        match self {
            PxShape::Ellipse { bbox, .. } | PxShape::Polygon { bbox, .. } => *bbox,
            PxShape::Circle { c, r } => [c[0] - r, c[1] - r, c[0] + r, c[1] + r],
        }
    }

    /// Covered u-intervals on the scanline at `v`, appended to `out`.
    fn chords(&self, v: f64, out: &mut Vec<(f64, f64)>, xs: &mut Vec<f64>) {
        match self {
            PxShape::Ellipse {
                c,
                alpha,
                beta1,
                gamma2,
                ..
            } => {
                let dv = v - c[1];
                let beta = beta1 * dv;
                let gamma = gamma2 * dv * dv - 1.0;
                let disc = beta * beta - alpha * gamma;
                if disc > 0.0 {
                    let s = disc.sqrt();
                    out.push((c[0] + (-beta - s) / alpha, c[0] + (-beta + s) / alpha));
                }
            }
            PxShape::Circle { c, r } => {
                let dv = v - c[1];
                let q = r * r - dv * dv;
                if q > 0.0 {
                    let s = q.sqrt();
                    out.push((c[0] - s, c[0] + s));
                }
            }
            PxShape::Polygon { v: vs, .. } => {
                xs.clear();
                let n = vs.len();
                for i in 0..n {
                    let a = vs[i];
                    let b = vs[(i + 1) % n];
                    if (a[1] > v) != (b[1] > v) {
                        xs.push(a[0] + (v - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
                    }
                }
                xs.sort_by(|p, q| p.total_cmp(q));
                for pair in xs.chunks_exact(2) {
                    out.push((pair[0], pair[1]));
                }
            }
        }
    }
}

fn ellipse_px(calib: &Calibration, pose: &RobotPose) -> PxShape {
    let (uc, vc) = calib.world_to_image(pose.center_um);
    let a = 0.5 * pose.length_um / calib.pixel_um;
    let b = 0.5 * pose.width_um / calib.pixel_um;
    let (s, c) = pose.heading_rad.sin_cos();
    // Image axes: the body axis is (cos θ, −sin θ), its normal (sin θ, cos θ).
    let (dx, dy) = (c, -s);
    let (nx, ny) = (s, c);
    let (ia, ib) = (1.0 / (a * a), 1.0 / (b * b));
    let alpha = dx * dx * ia + nx * nx * ib;
    let beta1 = dx * dy * ia + nx * ny * ib;
    let gamma2 = dy * dy * ia + ny * ny * ib;
    let hu = (a * a * dx * dx + b * b * nx * nx).sqrt();
    let hv = (a * a * dy * dy + b * b * ny * ny).sqrt();
    PxShape::Ellipse {
        c: [uc, vc],
        alpha,
        beta1,
        gamma2,
        bbox: [uc - hu, vc - hv, uc + hu, vc + hv],
    }
}

fn shape_px(calib: &Calibration, s: &Shape) -> PxShape {
    let poly = |vs: Vec<[f64; 2]>| {
        let mut bb = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for p in &vs {
            bb = [
                bb[0].min(p[0]),
                bb[1].min(p[1]),
                bb[2].max(p[0]),
                bb[3].max(p[1]),
            ];
        }
        PxShape::Polygon { v: vs, bbox: bb }
    };
    let to_px = |p: &Vec2| {
        let (u, v) = calib.world_to_image(*p);
        [u, v]
    };
    match s {
        Shape::Circle { center, radius } => PxShape::Circle {
            c: to_px(center),
            r: radius / calib.pixel_um,
        },
        Shape::Rect { min, max } => poly(
            crate::footprint::rect_vertices(min, max)
                .iter()
                .map(to_px)
                .collect(),
        ),
        Shape::Polygon { vertices } => poly(vertices.iter().map(to_px).collect()),
    }
}

/// Coverage accumulator over a rectangle of pixels [u0, u0+w) × [v0, v0+h) (may extend
/// beyond the sensor: the padded window).
struct Coverage {
    u0: i64,
    v0: i64,
    w: usize,
    h: usize,
    cov: Vec<f32>,
    diff: Vec<f32>,
}

impl Coverage {
    fn new(u0: i64, v0: i64, w: usize, h: usize) -> Self {
        Coverage {
            u0,
            v0,
            w,
            h,
            cov: vec![0.0; w * h],
            diff: vec![0.0; w + 1],
        }
    }

    /// Adds weight × the length of [ul, ur] ∩ each pixel's span to row `row` (local index),
    /// full pixels through the difference array `diff` (flushed by `flush_row`).
    fn add_interval(&mut self, row: usize, ul: f64, ur: f64, weight: f32) {
        let lo = self.u0 as f64 - 0.5;
        let hi = (self.u0 + self.w as i64) as f64 - 0.5;
        let ul = ul.max(lo);
        let ur = ur.min(hi);
        if ur <= ul {
            return;
        }
        // Pixel containing a coordinate u: floor(u + 0.5), local index minus u0.
        let il = (((ul + 0.5).floor() as i64) - self.u0).clamp(0, self.w as i64 - 1) as usize;
        let ir = (((ur + 0.5).floor() as i64) - self.u0).clamp(0, self.w as i64 - 1) as usize;
        let base = row * self.w;
        if il == ir {
            self.cov[base + il] += weight * (ur - ul) as f32;
            return;
        }
        let left_edge = (il as i64 + self.u0) as f64 + 0.5;
        let right_edge = (ir as i64 + self.u0) as f64 - 0.5;
        self.cov[base + il] += weight * (left_edge - ul) as f32;
        self.cov[base + ir] += weight * (ur - right_edge) as f32;
        if ir > il + 1 {
            self.diff[il + 1] += weight;
            self.diff[ir] -= weight;
        }
    }

    fn flush_row(&mut self, row: usize) {
        let base = row * self.w;
        let mut acc = 0.0f32;
        for i in 0..self.w {
            acc += self.diff[i];
            self.diff[i] = 0.0;
            if acc != 0.0 {
                self.cov[base + i] += acc;
            }
        }
        self.diff[self.w] = 0.0;
    }
}

/// Rasterises `shapes` (and the map) into `cov` with `ss` sub-scanlines per row.
fn rasterize(
    cov: &mut Coverage,
    shapes: &[PxShape],
    map: Option<(&WorldMap, &Calibration)>,
    ss: u32,
) {
    let weight = 1.0 / ss as f32;
    let mut chords = Vec::new();
    let mut xs = Vec::new();
    let (wu0, wu1) = (cov.u0 as f64 - 0.5, (cov.u0 + cov.w as i64) as f64 - 0.5);
    let active: Vec<&PxShape> = shapes
        .iter()
        .filter(|s| {
            let b = s.bbox();
            b[2] >= wu0 && b[0] <= wu1
        })
        .collect();
    // Rows that any shape (or the map) can touch.
    let (mut r0, mut r1) = (0usize, cov.h);
    if map.is_none() {
        let (mut vlo, mut vhi) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &active {
            let b = s.bbox();
            vlo = vlo.min(b[1]);
            vhi = vhi.max(b[3]);
        }
        if vlo > vhi {
            return;
        }
        let lo = ((vlo + 0.5).floor() as i64 - cov.v0).clamp(0, cov.h as i64) as usize;
        let hi = ((vhi + 0.5).floor() as i64 + 1 - cov.v0).clamp(0, cov.h as i64) as usize;
        (r0, r1) = (lo, hi);
    }
    for row in r0..r1 {
        let j = cov.v0 + row as i64;
        let mut any = false;
        for k in 0..ss {
            let v = j as f64 - 0.5 + (k as f64 + 0.5) / ss as f64;
            chords.clear();
            for s in &active {
                let b = s.bbox();
                if v >= b[1] && v <= b[3] {
                    s.chords(v, &mut chords, &mut xs);
                }
            }
            if let Some((m, calib)) = map {
                map_chords(m, calib, v, wu0, wu1, &mut chords);
            }
            for &(a, b) in &chords {
                cov.add_interval(row, a, b, weight);
                any = true;
            }
        }
        if any {
            cov.flush_row(row);
        }
    }
}

/// Blocked runs of the map row under image row coordinate `v`, as u-intervals.
fn map_chords(
    m: &WorldMap,
    calib: &Calibration,
    v: f64,
    wu0: f64,
    wu1: f64,
    out: &mut Vec<(f64, f64)>,
) {
    let g = m.grid();
    let y = calib.image_to_world(0.0, v)[1];
    let Some((_, r)) = g.cell_of_world([0.0, y]) else {
        return;
    };
    let s = g.cell_um;
    let cols = g.width as usize;
    // Column range under the window.
    let x0 = calib.image_to_world(wu0, v)[0];
    let x1 = calib.image_to_world(wu1, v)[0];
    let c0 = ((x0 / s).floor().max(0.0) as usize).min(cols);
    let c1 = (((x1 / s).ceil()).max(0.0) as usize).min(cols);
    let mut c = c0;
    while c < c1 {
        if g.is_blocked(c as u32, r) {
            let start = c;
            while c < c1 && g.is_blocked(c as u32, r) {
                c += 1;
            }
            let xa = g.cell_bounds_world(start as u32, r)[0];
            let xb = g.cell_bounds_world(c as u32 - 1, r)[2];
            let (ua, _) = calib.world_to_image([xa, y]);
            let (ub, _) = calib.world_to_image([xb, y]);
            out.push((ua, ub));
        } else {
            c += 1;
        }
    }
}

/// Normalised Gaussian kernel of σ `sigma` px, radius ceil(4σ).
fn gaussian_kernel(sigma: f64) -> Vec<f32> {
    if sigma <= 0.0 {
        return vec![1.0];
    }
    let r = (4.0 * sigma).ceil() as i64;
    let k: Vec<f64> = (-r..=r)
        .map(|i| (-(i * i) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let sum: f64 = k.iter().sum();
    k.iter().map(|v| (v / sum) as f32).collect()
}

/// Renders `scene` as the camera `cam` would see it through `calib`, over `region`, with pixel
/// noise drawn from `rng` (σ = `cam.pixel_noise`; set it to 0 for a noise-free image).
/// Pixels outside the window read `fill` = the background level.
pub fn render<R: Rng + ?Sized>(
    cam: &CameraParams,
    calib: &Calibration,
    scene: &Scene<'_>,
    region: Region,
    rng: &mut R,
) -> ImageFrame {
    let (u0, v0, w, h) = region.bounds(cam);
    let kernel = gaussian_kernel(cam.blur_sigma_px);
    let pad = (kernel.len() / 2) as i64;
    let (pu0, pv0) = (u0 as i64 - pad, v0 as i64 - pad);
    let (pw, ph) = (w as usize + 2 * pad as usize, h as usize + 2 * pad as usize);
    let ss = cam.supersample.max(1);
    let bg = cam.background_level as f32;

    // Robot coverage and obstacle coverage, separately (different levels).
    let mut dark = vec![0f32; pw * ph];
    let mut dirty = [i64::MAX, i64::MAX, i64::MIN, i64::MIN]; // local col/row bbox
    let mut mark = |bb: [f64; 4]| {
        let c0 = ((bb[0] + 0.5).floor() as i64 - pu0).max(0);
        let r0 = ((bb[1] + 0.5).floor() as i64 - pv0).max(0);
        let c1 = ((bb[2] + 0.5).floor() as i64 - pu0).min(pw as i64 - 1);
        let r1 = ((bb[3] + 0.5).floor() as i64 - pv0).min(ph as i64 - 1);
        if c0 > c1 || r0 > r1 {
            return;
        }
        dirty = [
            dirty[0].min(c0),
            dirty[1].min(r0),
            dirty[2].max(c1),
            dirty[3].max(r1),
        ];
    };
    if let Some(pose) = &scene.robot {
        let e = ellipse_px(calib, pose);
        mark(e.bbox());
        let mut cov = Coverage::new(pu0, pv0, pw, ph);
        rasterize(&mut cov, std::slice::from_ref(&e), None, ss);
        let contrast = bg - cam.robot_level as f32;
        for (d, c) in dark.iter_mut().zip(&cov.cov) {
            *d += contrast * c.clamp(0.0, 1.0);
        }
    }
    // Only the obstacles that reach the padded window.
    let (wu0, wv0) = (pu0 as f64 - 0.5, pv0 as f64 - 0.5);
    let (wu1, wv1) = (wu0 + pw as f64, wv0 + ph as f64);
    let obs: Vec<PxShape> = scene
        .obstacles
        .iter()
        .map(|s| shape_px(calib, s))
        .filter(|s| {
            let b = s.bbox();
            b[2] >= wu0 && b[0] <= wu1 && b[3] >= wv0 && b[1] <= wv1
        })
        .collect();
    let map_in_view = scene.map.filter(|m| m.any_blocked());
    if !obs.is_empty() || map_in_view.is_some() {
        for o in &obs {
            mark(o.bbox());
        }
        if let Some(m) = map_in_view {
            let g = m.grid();
            let (ua, va) = calib.world_to_image([0.0, g.height_um()]);
            let (ub, vb) = calib.world_to_image([g.width_um(), 0.0]);
            mark([ua, va, ub, vb]);
        }
        let mut cov = Coverage::new(pu0, pv0, pw, ph);
        rasterize(&mut cov, &obs, map_in_view.map(|m| (m, calib)), ss);
        let contrast = bg - cam.obstacle_level as f32;
        let floor = bg - (cam.robot_level.min(cam.obstacle_level) as f32);
        for (d, c) in dark.iter_mut().zip(&cov.cov) {
            *d = (*d + contrast * c.clamp(0.0, 1.0)).min(floor.max(0.0));
        }
    }

    // Blur the darkness inside the dirty rectangle (padded by the kernel radius), as row-wise
    // AXPYs (vectorisable, no bounds checks in the inner loops). Outputs are needed on the
    // window only: rows/cols [pad, p − pad) of the padded buffer, whose taps are in bounds.
    let p = pad as usize;
    let lo_c = ((dirty[0] - pad).max(p as i64)) as usize;
    let hi_c = ((dirty[2] + pad + 1).min((pw - p) as i64)).max(lo_c as i64) as usize;
    let lo_r = ((dirty[1] - pad).max(p as i64)) as usize;
    let hi_r = ((dirty[3] + pad + 1).min((ph - p) as i64)).max(lo_r as i64) as usize;
    if kernel.len() > 1 && lo_c < hi_c && lo_r < hi_r {
        let n = hi_c - lo_c;
        // Horizontal pass on the rows the vertical pass reads.
        let (tr0, tr1) = (lo_r - p, hi_r + p);
        let mut tmp = vec![0f32; (tr1 - tr0) * n];
        for r in tr0..tr1 {
            let out = &mut tmp[(r - tr0) * n..(r - tr0 + 1) * n];
            let row = &dark[r * pw..(r + 1) * pw];
            for (t, &k) in kernel.iter().enumerate() {
                let src = &row[lo_c + t - p..lo_c + t - p + n];
                for (o, &v) in out.iter_mut().zip(src) {
                    *o += k * v;
                }
            }
        }
        // Vertical pass, written back into `dark`.
        let mut acc = vec![0f32; n];
        for r in lo_r..hi_r {
            acc.iter_mut().for_each(|a| *a = 0.0);
            for (t, &k) in kernel.iter().enumerate() {
                let rr = r + t - p - tr0;
                let src = &tmp[rr * n..(rr + 1) * n];
                for (a, &v) in acc.iter_mut().zip(src) {
                    *a += k * v;
                }
            }
            dark[r * pw + lo_c..r * pw + hi_c].copy_from_slice(&acc);
        }
    }

    // Crop, add noise, quantise.
    let sigma = (cam.pixel_noise * 255.0) as f32;
    let mut raw = Vec::with_capacity(w as usize * h as usize);
    for y in 0..h as usize {
        let row = &dark[(y + p) * pw + p..(y + p) * pw + p + w as usize];
        if sigma > 0.0 {
            for &d in row {
                let val = (bg - d) * 255.0 + sigma * normal(rng) as f32;
                // Round half up; the cast truncates the non-negative clamped value.
                raw.push((val + 0.5).clamp(0.0, 255.0) as u8);
            }
        } else {
            for &d in row {
                let val = (bg - d) * 255.0;
                raw.push((val + 0.5).clamp(0.0, 255.0) as u8);
            }
        }
    }
    let img = GrayImage::from_raw(w, h, raw).expect("buffer has w·h pixels");
    ImageFrame {
        width_px: cam.width_px,
        height_px: cam.height_px,
        origin_px: (u0, v0),
        window: img,
        fill: (bg * 255.0).round().clamp(0.0, 255.0) as u8,
        binning: 1,
    }
}

/// Renders a full frame binned `factor` × `factor` (`docs/design.md` §3.8): ⌊W/k⌋ × ⌊H/k⌋
/// pixels, each the average of the k × k sensor pixels it covers (a last partial block of
/// columns or rows is not read out). It is rendered directly at the binned resolution, not
/// rendered in full and averaged: the pixel is k·`pixel_um` wide, its coverage is exact as in
/// [`render`] (so it equals the mean coverage of its k × k sensor pixels), the optical blur is
/// the same σ in µm (σ/k binned pixels) and the pixel noise is that of a mean of k² i.i.d.
/// pixels (σ/k), quantised once. It agrees with the k × k average of a full render up to the
/// blur's discretisation on the coarser grid (≤ 12 % of the contrast on edge pixels, < 0.05
/// gray levels on average, see the tests), and costs about 1/k² of a full render (k = 4:
/// ≈ 2 ms for 512 × 384). `factor` ≤ 1 renders the full frame.
pub fn render_binned<R: Rng + ?Sized>(
    cam: &CameraParams,
    calib: &Calibration,
    scene: &Scene<'_>,
    factor: u32,
    rng: &mut R,
) -> ImageFrame {
    let k = factor.clamp(1, cam.width_px.min(cam.height_px).max(1));
    if k == 1 {
        return render(cam, calib, scene, Region::Full, rng);
    }
    let (wb, hb) = (cam.width_px / k, cam.height_px / k);
    let kf = k as f64;
    let coarse = CameraParams {
        pixel_um: calib.pixel_um * kf,
        width_px: wb,
        height_px: hb,
        blur_sigma_px: cam.blur_sigma_px / kf,
        pixel_noise: cam.pixel_noise / kf,
        ..*cam
    };
    // The binned grid's lower-left corner: the sensor rows below the last whole block are not
    // read out.
    let cal = Calibration {
        pixel_um: calib.pixel_um * kf,
        height_px: hb,
        origin_um: [
            calib.origin_um[0],
            calib.origin_um[1] + (calib.height_px - hb * k) as f64 * calib.pixel_um,
        ],
    };
    let mut f = render(&coarse, &cal, scene, Region::Full, rng);
    f.width_px = cam.width_px;
    f.height_px = cam.height_px;
    f.origin_px = (0, 0);
    f.binning = k;
    f
}
