//! Reference oracles: the obstacle queries, the box growth and the verification pass as first
//! written (line by line, side by side, sample by sample). The fast versions in the crate must
//! return exactly what these return (the tests compare them bit for bit).

use helinav_trajectory::obstacles::{ObstacleIndex, Side};
use helinav_trajectory::verify::{BETWEEN_SAMPLES_UM, BOX_TOL_UM, LIMIT_REL_TOL};
use helinav_trajectory::{
    Limits, OccupancyGrid, SafeBox, SegmentEval, Trajectory, VerifyReport, Violation, ViolationKind,
};

/// The grid's nearest blocked cell along every row and column, found by scanning the cells
/// (rows counted from the bottom, `j = H − 1 − r`): what the line-by-line oracles look up.
pub struct Lines {
    /// Columns.
    pub w: usize,
    /// Rows.
    pub h: usize,
    /// Cell size, µm.
    pub s: f64,
    /// Whether any cell is blocked.
    pub any_blocked: bool,
    blocked: Vec<bool>,
}

impl Lines {
    /// Reads the cells of `g`.
    pub fn new(g: &OccupancyGrid) -> Self {
        let (w, h) = (g.width as usize, g.height as usize);
        let mut blocked = vec![false; w * h];
        for j in 0..h {
            for c in 0..w {
                blocked[j * w + c] = g.is_blocked(c as u32, (h - 1 - j) as u32);
            }
        }
        Lines {
            w,
            h,
            s: g.cell_um,
            any_blocked: blocked.iter().any(|&b| b),
            blocked,
        }
    }
    fn at(&self, c: usize, j: usize) -> bool {
        self.blocked[j * self.w + c]
    }
    /// Smallest blocked column ≥ c in bottom-row j, or `w`.
    pub fn next_right(&self, j: usize, c: usize) -> usize {
        (c..self.w).find(|&x| self.at(x, j)).unwrap_or(self.w)
    }
    /// Largest blocked column ≤ min(c, w − 1) in bottom-row j.
    pub fn prev_left(&self, j: usize, c: i64) -> Option<usize> {
        if c < 0 {
            return None;
        }
        (0..=(c as usize).min(self.w - 1))
            .rev()
            .find(|&x| self.at(x, j))
    }
    /// Smallest blocked bottom-row ≥ j in column c, or `h`.
    pub fn next_up(&self, c: usize, j: usize) -> usize {
        (j..self.h).find(|&y| self.at(c, y)).unwrap_or(self.h)
    }
    /// Largest blocked bottom-row ≤ min(j, h − 1) in column c.
    pub fn prev_down(&self, c: usize, j: i64) -> Option<usize> {
        if j < 0 {
            return None;
        }
        (0..=(j as usize).min(self.h - 1))
            .rev()
            .find(|&y| self.at(c, y))
    }
}

/// The growth as first written: every limit from a fresh [`ObstacleIndex::side_limit`]
/// (cached only per unchanged perpendicular extent, without shapes), every side's limit
/// queried every round. [`grow_box`] must return exactly the same boxes.
pub fn grow_box_reference(
    idx: &ObstacleIndex,
    init: SafeBox,
    c: f64,
    step: f64,
    cap: &SafeBox,
) -> Option<SafeBox> {
    let map = idx.bounds();
    let inside =
        map.contains([init.x_min, init.y_min], 0.0) && map.contains([init.x_max, init.y_max], 0.0);
    if !inside || !idx.box_is_clear(&init, c) {
        return None;
    }
    let mut b = init;
    let sides = [Side::Right, Side::Top, Side::Left, Side::Bottom];
    let mut st = step;
    let eps = (step / 16.0).max(1e-3);
    let cacheable = idx.shapes().is_empty();
    let mut cache: [Option<(f64, f64, f64)>; 4] = [None; 4];
    let mut limit = |b: &SafeBox, si: usize, side: Side| -> f64 {
        let perp = match side {
            Side::Right | Side::Left => (b.y_min, b.y_max),
            Side::Top | Side::Bottom => (b.x_min, b.x_max),
        };
        if cacheable
            && let Some((lo, hi, lim)) = cache[si]
            && lo == perp.0
            && hi == perp.1
        {
            return lim;
        }
        let lim = idx.side_limit(b, side, c);
        cache[si] = Some((perp.0, perp.1, lim));
        lim
    };
    let mut halving = false;
    let mut blocked = [false; 4];
    loop {
        let mut moved = false;
        let mut all_moved = true;
        for (si, &side) in sides.iter().enumerate() {
            let lim = limit(&b, si, side);
            let (cur, bound, up) = match side {
                Side::Right => (&mut b.x_max, cap.x_max, true),
                Side::Top => (&mut b.y_max, cap.y_max, true),
                Side::Left => (&mut b.x_min, cap.x_min, false),
                Side::Bottom => (&mut b.y_min, cap.y_min, false),
            };
            let mut this = false;
            if up {
                let target = (*cur + st).min(bound.max(*cur));
                if target > *cur && lim >= target {
                    *cur = target;
                    this = true;
                }
            } else {
                let target = (*cur - st).max(bound.min(*cur));
                if target < *cur && lim <= target {
                    *cur = target;
                    this = true;
                }
            }
            moved |= this;
            if !this {
                blocked[si] = true;
            }
            all_moved &= this || blocked[si];
        }
        if !moved {
            if st <= eps {
                break;
            }
            st *= 0.5;
            halving = true;
        } else if !halving && all_moved {
            st = (st * 2.0).min(16.0 * step);
        }
    }
    for (si, &side) in sides.iter().enumerate() {
        let lim = limit(&b, si, side);
        match side {
            Side::Right => b.x_max = lim.min(cap.x_max.max(b.x_max)),
            Side::Top => b.y_max = lim.min(cap.y_max.max(b.y_max)),
            Side::Left => b.x_min = lim.max(cap.x_min.min(b.x_min)),
            Side::Bottom => b.y_min = lim.max(cap.y_min.min(b.y_min)),
        }
    }
    Some(b)
}

/// The line-by-line side limit on the grid (every spanned line scanned, one square root
/// each): the reference the summed-area-table version must equal bit for bit.
pub fn side_limit_by_lines(idx: &Lines, b: &SafeBox, side: Side, c_um: f64) -> f64 {
    const EPS: f64 = 1e-9;
    let s = idx.s;
    let cu = c_um / s;
    let (u0, u1, w0, w1) = (b.x_min / s, b.x_max / s, b.y_min / s, b.y_max / s);
    let (across, along, n, forward, rows) = match side {
        Side::Right => ([w0, w1], [u0, u1], [idx.h, idx.w], true, true),
        Side::Left => ([w0, w1], [u0, u1], [idx.h, idx.w], false, true),
        Side::Top => ([u0, u1], [w0, w1], [idx.w, idx.h], true, false),
        Side::Bottom => ([u0, u1], [w0, w1], [idx.w, idx.h], false, false),
    };
    let [a0, a1] = across;
    let [l0, l1] = along;
    let mut lim = if forward { n[1] as f64 } else { 0.0 };
    if idx.any_blocked {
        let lo = (a0 - cu).floor().max(0.0) as i64;
        let hi = ((a1 + cu).floor() as i64).min(n[0] as i64 - 1);
        for line in lo..=hi {
            let lf = line as f64;
            let gap = (lf - a1).max(a0 - (lf + 1.0)).max(0.0);
            if gap >= cu {
                continue;
            }
            let need = (cu * cu - gap * gap).sqrt();
            let l = line as usize;
            if forward {
                let from = l1.floor().max(0.0) as usize;
                let i1 = if rows {
                    idx.next_right(l, from)
                } else {
                    idx.next_up(l, from)
                };
                if i1 < n[1] {
                    lim = lim.min(i1 as f64 - need - EPS);
                }
            } else {
                let from = l0.ceil() as i64 - 1;
                let i0 = if rows {
                    idx.prev_left(l, from)
                } else {
                    idx.prev_down(l, from)
                };
                if let Some(i0) = i0 {
                    lim = lim.max(i0 as f64 + 1.0 + need + EPS);
                }
            }
        }
    }
    (if forward { lim.max(l1) } else { lim.min(l0) }) * s
}

/// The row-by-row box test on the grid: the reference for [`ObstacleIndex::box_is_clear`].
pub fn box_is_clear_by_lines(idx: &Lines, b: &SafeBox, c_um: f64) -> bool {
    let s = idx.s;
    let cu = c_um / s;
    let (u0, u1, w0, w1) = (b.x_min / s, b.x_max / s, b.y_min / s, b.y_max / s);
    if idx.any_blocked {
        let jlo = (w0 - cu).floor().max(0.0) as i64;
        let jhi = ((w1 + cu).floor() as i64).min(idx.h as i64 - 1);
        for j in jlo..=jhi {
            let jf = j as f64;
            let gy = (jf - w1).max(w0 - (jf + 1.0)).max(0.0);
            if gy >= cu {
                continue;
            }
            let need = (cu * cu - gy * gy).sqrt();
            let from = (u0 - need).floor().max(0.0) as usize;
            let c1 = idx.next_right(j as usize, from);
            if c1 < idx.w {
                let cf = c1 as f64;
                let gx = (cf - u1).max(u0 - (cf + 1.0)).max(0.0);
                if gx < need {
                    return false;
                }
            }
        }
    }
    true
}

/// The row-by-row box clearance: the reference for [`ObstacleIndex::box_clearance_um`].
pub fn box_clearance_by_lines(idx: &Lines, b: &SafeBox, cap_um: f64) -> f64 {
    let s = idx.s;
    let (u0, u1, w0, w1) = (b.x_min / s, b.x_max / s, b.y_min / s, b.y_max / s);
    let mut best = cap_um / s;
    if idx.any_blocked {
        let jlo = (w0 - best).floor().max(0.0) as i64;
        let jhi = ((w1 + best).floor() as i64).min(idx.h as i64 - 1);
        let cl = u0.floor();
        for j in jlo..=jhi {
            let jf = j as f64;
            let gy = (jf - w1).max(w0 - (jf + 1.0)).max(0.0);
            if gy >= best {
                continue;
            }
            let j = j as usize;
            if cl < idx.w as f64 {
                let c1 = idx.next_right(j, cl.max(0.0) as usize);
                if c1 < idx.w {
                    let gx = (c1 as f64 - u1).max(0.0);
                    best = best.min(gx.hypot(gy));
                }
            }
            if let Some(c0) = idx.prev_left(j, cl as i64 - 1) {
                let gx = (u0 - (c0 as f64 + 1.0)).max(0.0);
                best = best.min(gx.hypot(gy));
            }
        }
    }
    best * s
}

/// The sample-by-sample pass as first written (one `eval` per sample, no batches); it also
/// returns every accepted sample. [`verify`] must give the same report bit for bit.
#[allow(clippy::too_many_arguments)]
pub fn verify_reference(
    samples_out: &mut Vec<(usize, [f64; 2])>,
    traj: &Trajectory,
    boxes: &[SafeBox],
    idx: &ObstacleIndex,
    limits: &Limits,
    required_clearance_um: f64,
    step_um: f64,
) -> VerifyReport {
    let step = step_um.clamp(1e-3, 1.0);
    let cap = required_clearance_um + idx.cell_um();
    let mut rep = VerifyReport {
        min_clearance_um: cap,
        ..Default::default()
    };
    let vlim = limits.speed_um_s * (1.0 + LIMIT_REL_TOL);
    let alim = limits.accel_um_s2 * (1.0 + LIMIT_REL_TOL);
    let (vlim2, alim2) = (vlim * vlim, alim * alim);
    let dt_max = (8.0 * BETWEEN_SAMPLES_UM / limits.accel_um_s2).sqrt();
    let mut prev_p: Option<[f64; 2]> = None;
    let mut runs: Vec<Violation> = Vec::new();
    for (k, seg) in traj.segments.iter().enumerate() {
        let t_len = seg.duration();
        let ev = SegmentEval::new(seg);
        // Coarse speed estimate → sample count; doubled until the travel gap holds.
        let mut vmax2: f64 = 0.0;
        for i in 0..=64 {
            let (_, v, _) = ev.eval(t_len * i as f64 / 64.0);
            vmax2 = vmax2.max(v[0] * v[0] + v[1] * v[1]);
        }
        let mut n = ((t_len * vmax2.sqrt() * 1.25 / step).ceil() as usize)
            .max((t_len / dt_max).ceil() as usize)
            .max(8);
        let bx = boxes[k];
        // Certify the box once: its exact clearance to the true geometry.
        let box_cl = idx.box_clearance_um(&bx, cap);
        let certified = box_cl >= required_clearance_um;
        for _attempt in 0..6 {
            runs.clear();
            let mut local_gap2: f64 = 0.0;
            let mut pts = Vec::new();
            let mut open: [Option<Violation>; 4] = [None; 4];
            let mut last = ev.eval(0.0).0;
            let mut seg_rep = (cap, 0.0f64, 0.0f64, 0.0f64);
            let inv_n = 1.0 / n as f64;
            for i in 0..=n {
                let tau = i as f64 * inv_n;
                let (p, v, a) = ev.eval(tau * t_len);
                pts.push((k, p));
                let (gx, gy) = (p[0] - last[0], p[1] - last[1]);
                local_gap2 = local_gap2.max(gx * gx + gy * gy);
                last = p;
                let out = bx.outside_by(p);
                let sp2 = v[0] * v[0] + v[1] * v[1];
                let ac2 = a[0] * a[0] + a[1] * a[1];
                seg_rep.1 = seg_rep.1.max(sp2);
                seg_rep.2 = seg_rep.2.max(ac2);
                seg_rep.3 = seg_rep.3.max(out);
                let cl = if certified && out == 0.0 {
                    // The shortest way from p to an obstacle leaves the box through a point of
                    // it, itself ≥ box_cl from every obstacle: clearance ≥ box_cl + inset.
                    let inset = (p[0] - bx.x_min)
                        .min(bx.x_max - p[0])
                        .min(p[1] - bx.y_min)
                        .min(bx.y_max - p[1]);
                    let bound = (box_cl + inset).min(cap);
                    if bound >= rep.min_clearance_um.min(seg_rep.0) {
                        // Cannot lower the minimum so far: no query needed.
                        bound
                    } else {
                        idx.clearance_um(p, cap)
                    }
                } else {
                    idx.clearance_um(p, cap)
                };
                seg_rep.0 = seg_rep.0.min(cl);
                let bad_box = out > BOX_TOL_UM;
                let bad_v = sp2 > vlim2;
                let bad_a = ac2 > alim2;
                let bad_c = cl < required_clearance_um;
                if !(bad_box || bad_v || bad_a || bad_c || open.iter().any(Option::is_some)) {
                    continue;
                }
                let checks = [
                    (ViolationKind::OutsideBox, bad_box, out),
                    (ViolationKind::Speed, bad_v, sp2.sqrt() - limits.speed_um_s),
                    (ViolationKind::Accel, bad_a, ac2.sqrt() - limits.accel_um_s2),
                    (ViolationKind::Clearance, bad_c, required_clearance_um - cl),
                ];
                for (ci, &(kind, bad, amount)) in checks.iter().enumerate() {
                    if bad {
                        let v = Violation {
                            segment: k,
                            tau,
                            kind,
                            amount,
                            inside_box: out <= BOX_TOL_UM,
                        };
                        match &mut open[ci] {
                            Some(o) if o.amount >= amount => {}
                            slot => *slot = Some(v),
                        }
                    } else if let Some(v) = open[ci].take() {
                        runs.push(v);
                    }
                }
            }
            runs.extend(open.iter().flatten().copied());
            let local_gap = local_gap2.sqrt();
            if local_gap <= 1.0 || n > 50_000_000 {
                rep.samples += n + 1;
                samples_out.extend(pts.iter().copied());
                rep.max_gap_um = rep.max_gap_um.max(local_gap);
                rep.min_clearance_um = rep.min_clearance_um.min(seg_rep.0);
                rep.max_speed_um_s = rep.max_speed_um_s.max(seg_rep.1.sqrt());
                rep.max_accel_um_s2 = rep.max_accel_um_s2.max(seg_rep.2.sqrt());
                rep.max_box_excess_um = rep.max_box_excess_um.max(seg_rep.3);
                break;
            }
            n *= 2;
        }
        if let Some(pp) = prev_p {
            let p0 = seg.eval(seg.t0).p;
            rep.max_gap_um = rep.max_gap_um.max((p0[0] - pp[0]).hypot(p0[1] - pp[1]));
        }
        prev_p = Some(seg.eval(seg.t1).p);
        // Keep the four worst runs per kind.
        for kind in [
            ViolationKind::OutsideBox,
            ViolationKind::Speed,
            ViolationKind::Accel,
            ViolationKind::Clearance,
        ] {
            let mut of: Vec<Violation> = runs.iter().copied().filter(|v| v.kind == kind).collect();
            of.sort_by(|a, b| b.amount.partial_cmp(&a.amount).unwrap());
            rep.violations.extend(of.into_iter().take(4));
        }
    }
    rep
}
