//! The twin's world: the workspace rectangle (its edges are walls), static obstacle shapes, an
//! optional occupancy map of blocked squares, and events (obstacles that appear at a time and
//! may move at a constant velocity). Collision and clearance of the robot's true footprint
//! against the true geometry (docs/design.md §3.8).
//!
//! Obstacles do not push the robot: overlap is detected and reported (the metrics count the
//! frames with overlap), the robot is not stopped. The workspace edges are hard walls: the
//! robot's footprint is kept inside.

use crate::footprint::Footprint;
use helinav_core::params::{ParamError, check_positive};
use helinav_core::{Shape, Vec2};
use helinav_planning::OccupancyGrid;

/// The twin's occupancy map: planning's [`OccupancyGrid`] itself (docs/design.md §2 map
/// convention: row 0 is the top row, cell (c, r) covers x ∈ [c·s, (c+1)·s],
/// y ∈ [(H−1−r)·s, (H−r)·s], the grid's lower-left corner at the world origin), with the
/// nearest-blocked-cell index the contact test needs.
///
/// Why the twin holds planning's grid rather than a grid of its own (or a trait in
/// helinav-core over two grids): the map the planner reads and the map the twin collides with
/// are the same data in the same frame, so one type with one set of cell ↔ world functions
/// ([`OccupancyGrid::cell_of_world`], [`OccupancyGrid::cell_bounds_world`]) removes both the
/// copy and the chance of two frame conventions. The dependency twin → planning adds no
/// cycle: planning depends on helinav-core only.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldMap {
    grid: OccupancyGrid,
    /// For each cell (row-major from the top row), the index `r·W + c` of the nearest blocked
    /// cell (by centre distance), or `usize::MAX` when no cell is blocked.
    nearest: Vec<usize>,
}

impl From<OccupancyGrid> for WorldMap {
    fn from(grid: OccupancyGrid) -> Self {
        WorldMap::new(grid)
    }
}

impl WorldMap {
    /// The map of `grid` (its cells are µm squares of `grid.cell_um`, its lower-left corner at
    /// the world origin). The grid checked its own size and cell size.
    pub fn new(grid: OccupancyGrid) -> WorldMap {
        let (cols, rows) = (grid.width as usize, grid.height as usize);
        let nearest = nearest_blocked(cols, rows, |c, r| grid.is_blocked(c as u32, r as u32));
        WorldMap { grid, nearest }
    }

    /// The occupancy grid.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// True when any cell is blocked.
    pub fn any_blocked(&self) -> bool {
        self.nearest.first().is_some_and(|&n| n != usize::MAX)
    }

    /// The square of cell (c, r) as a rectangle, µm.
    fn cell_square(&self, c: usize, r: usize) -> Shape {
        let [x0, y0, x1, y1] = self.grid.cell_bounds_world(c as u32, r as u32);
        Shape::Rect {
            min: [x0, y0],
            max: [x1, y1],
        }
    }

    /// The cell (column, row) containing world point `p`, µm, the point first clamped onto the
    /// grid's rectangle (a point that is not finite gives cell (0, 0)).
    fn cell_clamped(&self, p: Vec2) -> (usize, usize) {
        let g = &self.grid;
        let q = [
            p[0].clamp(0.0, g.width_um()),
            p[1].clamp(0.0, g.height_um()),
        ];
        let (c, r) = g.cell_of_world(q).unwrap_or((0, 0));
        (c as usize, r as usize)
    }

    /// Exact collision and clearance of `fp` against the blocked cells. The overlap test is
    /// exact; the clearance is the exact footprint–square distance over candidate cells (the
    /// nearest blocked cells of the cells under 48 boundary samples and their 3 × 3
    /// neighbourhoods): exact except, rarely, an over-estimate below one cell diagonal.
    pub fn contact(&self, fp: &Footprint) -> Contact {
        if !self.any_blocked() {
            return Contact::clear();
        }
        let g = &self.grid;
        let (cols, rows) = (g.width as usize, g.height as usize);
        // Overlap: every blocked cell under the footprint's bounding box.
        let bb = fp.bbox();
        let (c0, r1) = self.cell_clamped([bb[0], bb[1]]);
        let (c1, r0) = self.cell_clamped([bb[2], bb[3]]);
        let inside_map =
            bb[2] >= 0.0 && bb[3] >= 0.0 && bb[0] <= g.width_um() && bb[1] <= g.height_um();
        let mut depth: f64 = 0.0;
        let mut hit = false;
        if inside_map {
            for r in r0..=r1 {
                for c in c0..=c1 {
                    if g.is_blocked(c as u32, r as u32) {
                        let (h, cl) = fp.contact(&self.cell_square(c, r));
                        if h {
                            hit = true;
                            depth = depth.min(cl);
                        }
                    }
                }
            }
        }
        if hit {
            return Contact {
                collision: true,
                clearance_um: depth.min(0.0),
            };
        }
        let mut cand: Vec<usize> = Vec::with_capacity(64);
        const N: usize = 48;
        for i in 0..N {
            let t = std::f64::consts::TAU * i as f64 / N as f64;
            let (c, r) = self.cell_clamped(fp.boundary_point(t));
            for dr in -1i64..=1 {
                for dc in -1i64..=1 {
                    let (cc, rr) = (c as i64 + dc, r as i64 + dr);
                    if cc >= 0 && rr >= 0 && (cc as usize) < cols && (rr as usize) < rows {
                        let n = self.nearest[rr as usize * cols + cc as usize];
                        if n != usize::MAX && !cand.contains(&n) {
                            cand.push(n);
                        }
                    }
                }
            }
        }
        let mut d = f64::INFINITY;
        for n in cand {
            d = d.min(fp.contact(&self.cell_square(n % cols, n / cols)).1);
        }
        Contact {
            collision: false,
            clearance_um: d,
        }
    }
}

/// Exact Euclidean nearest-blocked-cell transform (cell centres), Felzenszwalb & Huttenlocher's
/// separable lower-envelope algorithm with arg-min tracking.
fn nearest_blocked(cols: usize, rows: usize, blocked: impl Fn(usize, usize) -> bool) -> Vec<usize> {
    const NONE: usize = usize::MAX;
    // Pass 1, along each column: nearest blocked row in the same column.
    let mut col_near = vec![NONE; cols * rows];
    for c in 0..cols {
        let mut last = NONE;
        for r in 0..rows {
            if blocked(c, r) {
                last = r;
            }
            col_near[r * cols + c] = last;
        }
        let mut next = NONE;
        for r in (0..rows).rev() {
            if blocked(c, r) {
                next = r;
            }
            let cur = col_near[r * cols + c];
            let pick = match (cur, next) {
                (NONE, n) => n,
                (p, NONE) => p,
                (p, n) => {
                    if r - p <= n - r {
                        p
                    } else {
                        n
                    }
                }
            };
            col_near[r * cols + c] = pick;
        }
    }
    // Pass 2, along each row: lower envelope of parabolas f(c') + (c − c')².
    let mut out = vec![NONE; cols * rows];
    let mut v = vec![0usize; cols];
    let mut z = vec![0f64; cols + 1];
    let mut f = vec![0f64; cols];
    for r in 0..rows {
        let mut any = false;
        for c in 0..cols {
            let n = col_near[r * cols + c];
            f[c] = if n == NONE {
                f64::INFINITY
            } else {
                any = true;
                let d = n as f64 - r as f64;
                d * d
            };
        }
        if !any {
            continue;
        }
        let mut k = 0usize;
        let mut started = false;
        for q in 0..cols {
            if !f[q].is_finite() {
                continue;
            }
            if !started {
                v[0] = q;
                z[0] = f64::NEG_INFINITY;
                z[1] = f64::INFINITY;
                started = true;
                continue;
            }
            let mut sq;
            loop {
                let p = v[k];
                sq = ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64))
                    / (2.0 * (q as f64 - p as f64));
                // z[0] = −∞, so this stops at k = 0 at the latest.
                if sq <= z[k] && k > 0 {
                    k -= 1;
                } else {
                    break;
                }
            }
            k += 1;
            v[k] = q;
            z[k] = sq;
            z[k + 1] = f64::INFINITY;
        }
        let mut k = 0usize;
        for c in 0..cols {
            while z[k + 1] < c as f64 {
                k += 1;
            }
            let cc = v[k];
            out[r * cols + c] = col_near[r * cols + cc] * cols + cc;
        }
    }
    out
}

/// Collision state of the footprint against some geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// True when the footprint overlaps the geometry.
    pub collision: bool,
    /// Gap to the nearest geometry, µm (∞ when there is none); ≤ 0 when overlapping.
    pub clearance_um: f64,
}

impl Contact {
    /// No geometry at all.
    pub fn clear() -> Contact {
        Contact {
            collision: false,
            clearance_um: f64::INFINITY,
        }
    }

    /// The worse of two contacts.
    pub fn merge(self, other: Contact) -> Contact {
        Contact {
            collision: self.collision || other.collision,
            clearance_um: self.clearance_um.min(other.clearance_um),
        }
    }
}

/// An obstacle that appears at `at_s` and then moves at `velocity_um_s` (docs/design.md §4 `events`).
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Time of appearance, s (`f64::INFINITY` while a triggered event waits for its trigger).
    pub at_s: f64,
    /// The obstacle's shape at `at_s`, µm.
    pub shape: Shape,
    /// Constant velocity after appearing, µm/s (zero: it stays put).
    pub velocity_um_s: Vec2,
    /// What makes it appear, when not a time (`None`: it appears at `at_s`).
    pub trigger: Option<Trigger>,
}

/// The condition a triggered [`Event`] waits for; the twin checks it at the start of every
/// camera period and, when it holds, sets the event's `at_s` to that time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trigger {
    /// Not before this time, s.
    pub armed_s: f64,
    /// Once the robot's true centre is within this distance of the obstacle's edge, µm.
    pub robot_within_um: Option<f64>,
    /// Once `events[k]` (an earlier event) has appeared.
    pub after_event: Option<usize>,
}

impl Trigger {
    /// A triggered event appears only where its edge keeps this much more than the robot's
    /// half length from the robot's centre, µm (never over the body).
    pub const BODY_MARGIN_UM: f64 = 5.0;
}

impl Event {
    /// An event that appears at `at_s` (no trigger).
    pub fn timed(at_s: f64, shape: Shape, velocity_um_s: Vec2) -> Event {
        Event {
            at_s,
            shape,
            velocity_um_s,
            trigger: None,
        }
    }

    /// True while a triggered event waits for its trigger.
    pub fn is_pending(&self) -> bool {
        self.trigger.is_some() && !self.at_s.is_finite()
    }

    /// True when the obstacle moves.
    pub fn is_moving(&self) -> bool {
        self.velocity_um_s != [0.0, 0.0]
    }

    /// The shape at time `t_s` (None before it appears).
    pub fn shape_at(&self, t_s: f64) -> Option<Shape> {
        if t_s < self.at_s {
            return None;
        }
        let dt = t_s - self.at_s;
        Some(
            self.shape
                .translated([self.velocity_um_s[0] * dt, self.velocity_um_s[1] * dt]),
        )
    }
}

/// The world of the twin. Lengths µm, world frame (docs/design.md §2).
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    /// Workspace width, µm (the walls are x = 0 and x = width).
    pub width_um: f64,
    /// Workspace height, µm (the walls are y = 0 and y = height).
    pub height_um: f64,
    /// Static obstacles.
    pub obstacles: Vec<Shape>,
    /// Optional occupancy map of blocked squares.
    pub map: Option<WorldMap>,
    /// Obstacles appearing during the run.
    pub events: Vec<Event>,
}

impl Default for World {
    /// The default workspace (the default camera's field of view, 1761.28 × 1320.96 µm),
    /// empty.
    fn default() -> Self {
        let fov = helinav_core::rig_spec::CameraParams::default().field_of_view_um();
        World::empty(fov[0], fov[1])
    }
}

impl World {
    /// An empty workspace of `width_um` × `height_um`.
    pub fn empty(width_um: f64, height_um: f64) -> World {
        World {
            width_um,
            height_um,
            obstacles: Vec::new(),
            map: None,
            events: Vec::new(),
        }
    }

    /// Checks sizes, shapes and events, naming the bad key (`world.KEY`).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("world.width_um", self.width_um)?;
        check_positive("world.height_um", self.height_um)?;
        for (i, s) in self.obstacles.iter().enumerate() {
            s.validate()
                .map_err(|e| ParamError::new(format!("world.obstacles[{i}]"), e.to_string()))?;
        }
        for (i, e) in self.events.iter().enumerate() {
            e.shape
                .validate()
                .map_err(|er| ParamError::new(format!("world.events[{i}]"), er.to_string()))?;
            if let Some(tr) = &e.trigger {
                if !tr.armed_s.is_finite() || tr.armed_s < 0.0 {
                    return Err(ParamError::new(
                        format!("world.events[{i}].at_s"),
                        format!("must be a finite time ≥ 0, got {}", tr.armed_s),
                    ));
                }
                if let Some(d) = tr.robot_within_um
                    && !(d.is_finite() && d > 0.0)
                {
                    return Err(ParamError::new(
                        format!("world.events[{i}].when_robot_within_um"),
                        format!("must be a finite distance > 0, got {d}"),
                    ));
                }
                if tr.after_event.is_some_and(|k| k >= i) {
                    return Err(ParamError::new(
                        format!("world.events[{i}].after_event"),
                        "must name an earlier event",
                    ));
                }
            } else if !e.at_s.is_finite() || e.at_s < 0.0 {
                return Err(ParamError::new(
                    format!("world.events[{i}].at_s"),
                    format!("must be a finite time ≥ 0, got {}", e.at_s),
                ));
            }
            if !(e.velocity_um_s[0].is_finite() && e.velocity_um_s[1].is_finite()) {
                return Err(ParamError::new(
                    format!("world.events[{i}].velocity_um_s"),
                    "must be finite",
                ));
            }
        }
        Ok(())
    }

    /// Workspace centre, µm (the dish centre of the actuation frame).
    pub fn center_um(&self) -> Vec2 {
        [0.5 * self.width_um, 0.5 * self.height_um]
    }

    /// All obstacle shapes present at `t_s`: the static ones, then the events that have
    /// appeared, moved to where they are at `t_s`. (The map's cells are separate.)
    pub fn obstacles_at(&self, t_s: f64) -> Vec<Shape> {
        let mut v = self.obstacles.clone();
        v.extend(self.events.iter().filter_map(|e| e.shape_at(t_s)));
        v
    }

    /// Number of events that have appeared by `t_s` (changes when the obstacle set changes).
    pub fn events_appeared(&self, t_s: f64) -> usize {
        self.events.iter().filter(|e| t_s >= e.at_s).count()
    }

    /// The moving obstacles present at `t_s`.
    pub fn moving_at(&self, t_s: f64) -> Vec<Shape> {
        self.events
            .iter()
            .filter(|e| e.is_moving())
            .filter_map(|e| e.shape_at(t_s))
            .collect()
    }

    /// Collision and clearance of `fp` against every obstacle present at `t_s` and the map.
    /// The workspace edges are walls, not obstacles: see [`World::wall_clearance_um`].
    pub fn contact(&self, fp: &Footprint, t_s: f64) -> Contact {
        let mut c = Contact::clear();
        let bb = fp.bbox();
        // Nearest bounding boxes first; a shape whose box is farther than the best clearance
        // so far cannot improve it (the box gap is a lower bound of the true gap).
        let moved: Vec<Shape> = self.events.iter().filter_map(|e| e.shape_at(t_s)).collect();
        let mut shapes: Vec<(f64, &Shape)> = self
            .obstacles
            .iter()
            .chain(moved.iter())
            .map(|s| {
                let sb = s.bbox();
                let gap_x = (sb[0] - bb[2]).max(bb[0] - sb[2]).max(0.0);
                let gap_y = (sb[1] - bb[3]).max(bb[1] - sb[3]).max(0.0);
                (gap_x.hypot(gap_y), s)
            })
            .collect();
        shapes.sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(gap, s) in &shapes {
            if gap > c.clearance_um && gap > 0.0 {
                break;
            }
            let (hit, cl) = fp.contact(s);
            c = c.merge(Contact {
                collision: hit,
                clearance_um: cl,
            });
        }
        if let Some(m) = &self.map {
            c = c.merge(m.contact(fp));
        }
        c
    }

    /// Smallest distance from the footprint's bounding box to a workspace edge, µm.
    pub fn wall_clearance_um(&self, fp: &Footprint) -> f64 {
        let b = fp.bbox();
        b[0].min(b[1])
            .min(self.width_um - b[2])
            .min(self.height_um - b[3])
    }

    /// Moves `center` the least needed so that a footprint with half-extents `half` lies
    /// inside the workspace (the walls). Returns the clamped centre.
    pub fn keep_inside(&self, center: Vec2, half: Vec2) -> Vec2 {
        let clamp = |v: f64, h: f64, w: f64| {
            if 2.0 * h >= w {
                0.5 * w
            } else {
                v.clamp(h, w - h)
            }
        };
        [
            clamp(center[0], half[0], self.width_um),
            clamp(center[1], half[1], self.height_um),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_nearest(cols: usize, rows: usize, blocked: &[bool], i: usize) -> f64 {
        let (c, r) = ((i % cols) as f64, (i / cols) as f64);
        (0..cols * rows)
            .filter(|&k| blocked[k])
            .map(|k| ((k % cols) as f64 - c).hypot((k / cols) as f64 - r))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn nearest_transform_is_exact() {
        let (cols, rows) = (23, 17);
        let mut s: u64 = 12345;
        let blocked: Vec<bool> = (0..cols * rows)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 33).is_multiple_of(13)
            })
            .collect();
        let near = nearest_blocked(cols, rows, |c, r| blocked[r * cols + c]);
        for (i, &n) in near.iter().enumerate() {
            let d = ((n % cols) as f64 - (i % cols) as f64)
                .hypot((n / cols) as f64 - (i / cols) as f64);
            assert!(blocked[n]);
            assert!(
                (d - brute_nearest(cols, rows, &blocked, i)).abs() < 1e-12,
                "{i}"
            );
        }
    }

    #[test]
    fn map_contact_matches_the_equivalent_rects() {
        // A 10-µm map with a 3 × 2 block of cells; compare with the block as one rectangle.
        let mut grid = OccupancyGrid::new(30, 20, 10.0).unwrap();
        for r in 5..7 {
            for c in 12..15 {
                grid.set_blocked(c, r, true);
            }
        }
        let map = WorldMap::new(grid);
        // Rows 5–6 from the top of 20 → y ∈ [130, 150]; columns 12–14 → x ∈ [120, 150].
        let rect = Shape::Rect {
            min: [120.0, 130.0],
            max: [150.0, 150.0],
        };
        for (x, y, h) in [
            (70.0, 140.0, 0.0),
            (135.0, 100.0, 0.3),
            (100.0, 170.0, -0.8),
            (135.0, 120.0, 0.0),
            (140.0, 140.0, 1.0),
        ] {
            let fp = Footprint::new([x, y], h, 75.0, 31.0);
            let a = map.contact(&fp);
            assert_eq!(a.collision, fp.overlaps(&rect), "{x} {y}");
            if !a.collision {
                assert!(
                    (a.clearance_um - fp.clearance(&rect)).abs() < 1e-9,
                    "{x} {y}"
                );
            }
        }
    }

    #[test]
    fn events_appear_and_move() {
        let mut w = World::empty(1000.0, 1000.0);
        w.events.push(Event {
            at_s: 2.0,
            shape: Shape::Circle {
                center: [500.0, 500.0],
                radius: 20.0,
            },
            velocity_um_s: [-3.0, 0.0],
            trigger: None,
        });
        w.validate().unwrap();
        assert!(w.obstacles_at(1.9).is_empty());
        assert_eq!(w.events_appeared(2.0), 1);
        match &w.obstacles_at(4.0)[0] {
            Shape::Circle { center, .. } => assert!((center[0] - 494.0).abs() < 1e-12),
            _ => unreachable!(),
        }
        // A robot at (400, 500) pointing along x: tip at 437.5; the disc's left edge is at
        // 480 − 3·(t − 2) → gap 42.5 − 3·(t − 2), touching at t ≈ 16.17 s.
        let fp = Footprint::new([400.0, 500.0], 0.0, 75.0, 31.0);
        assert!(!w.contact(&fp, 15.5).collision);
        assert!((w.contact(&fp, 15.5).clearance_um - 2.0).abs() < 1e-9);
        assert!(w.contact(&fp, 17.0).collision);
        let mut bad = w.clone();
        bad.events[0].at_s = f64::NAN;
        assert_eq!(bad.validate().unwrap_err().key, "world.events[0].at_s");
    }

    #[test]
    fn walls_keep_the_footprint_inside() {
        let w = World::empty(100.0, 50.0);
        let fp = Footprint::new([0.0, 0.0], 0.0, 75.0, 31.0);
        let c = w.keep_inside([-5.0, 60.0], fp.half_extents());
        assert!((c[0] - 37.5).abs() < 1e-12 && (c[1] - 34.5).abs() < 1e-12);
        let fp2 = Footprint::new(c, 0.0, 75.0, 31.0);
        assert!(w.wall_clearance_um(&fp2).abs() < 1e-12);
    }

    #[test]
    fn text_row_zero_is_the_top_edge_of_the_world() {
        // The first text row (as in a Moving AI file) is the top of the world: a footprint
        // near y = height touches its cell, the same footprint mirrored to y ≈ 0 does not.
        let grid =
            OccupancyGrid::from_rows(&["#.........", "..........", ".........."], 20.0).unwrap();
        // Cell (0, 0) covers x ∈ [0, 20], y ∈ [40, 60].
        assert_eq!(grid.cell_bounds_world(0, 0), [0.0, 40.0, 20.0, 60.0]);
        let map = WorldMap::new(grid);
        let square = Shape::Rect {
            min: [0.0, 40.0],
            max: [20.0, 60.0],
        };
        let top = Footprint::new([40.0, 50.0], 0.0, 30.0, 10.0);
        let bottom = Footprint::new([40.0, 10.0], 0.0, 30.0, 10.0);
        // Tip at x = 25: 5 µm from the square's right edge.
        assert!(!map.contact(&top).collision);
        assert!((map.contact(&top).clearance_um - 5.0).abs() < 1e-9);
        assert!((map.contact(&top).clearance_um - top.clearance(&square)).abs() < 1e-12);
        let over = Footprint::new([30.0, 50.0], 0.0, 30.0, 10.0);
        assert!(map.contact(&over).collision);
        // Bottom: the square is 25 µm above the footprint's top (y ≤ 15); with the rows
        // flipped the cell would lie under it.
        let b = map.contact(&bottom);
        assert!(!b.collision && b.clearance_um >= 25.0 - 1e-9, "{b:?}");
        assert!((b.clearance_um - bottom.clearance(&square)).abs() < 1e-12);
    }

    #[test]
    fn map_contact_agrees_with_brute_force_over_all_blocked_cells() {
        // Seeded random maps and footprints: the collision flag is exact; the clearance is
        // never below the true one and over-estimates by less than one cell diagonal.
        let mut s: u64 = 777;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let (cols, rows, cell) = (24u32, 18u32, 10.0);
        let (mut exact, mut total) = (0, 0);
        for _ in 0..6 {
            let mut grid = OccupancyGrid::new(cols, rows, cell).unwrap();
            for r in 0..rows {
                for c in 0..cols {
                    if next() < 0.06 {
                        grid.set_blocked(c, r, true);
                    }
                }
            }
            let squares: Vec<Shape> = grid
                .blocked_cells()
                .map(|(c, r)| {
                    let [x0, y0, x1, y1] = grid.cell_bounds_world(c, r);
                    Shape::Rect {
                        min: [x0, y0],
                        max: [x1, y1],
                    }
                })
                .collect();
            let map = WorldMap::new(grid);
            for _ in 0..60 {
                let p = [next() * 260.0 - 10.0, next() * 200.0 - 10.0];
                let fp = Footprint::new(p, next() * 6.3, 40.0, 14.0);
                let got = map.contact(&fp);
                let hit = squares.iter().any(|q| fp.overlaps(q));
                assert_eq!(got.collision, hit, "{p:?}");
                if !hit {
                    let want = squares
                        .iter()
                        .map(|q| fp.clearance(q))
                        .fold(f64::INFINITY, f64::min);
                    assert!(got.clearance_um >= want - 1e-9, "{p:?}");
                    assert!(got.clearance_um - want < cell * std::f64::consts::SQRT_2);
                    exact += ((got.clearance_um - want).abs() < 1e-9) as usize;
                    total += 1;
                }
            }
        }
        // Over-estimates are rare.
        assert!(
            total > 100 && exact * 20 >= total * 19,
            "{exact} of {total}"
        );
    }
}
