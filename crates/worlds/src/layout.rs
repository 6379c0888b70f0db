//! Where the static obstacles may go: the dish, the obstacles placed so far and the keep-out
//! discs (around the start, the goal, passage gaps and a dock's mouth) that nothing may enter.

use helinav_core::{Shape, Vec2};

/// The dish being filled.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Dish size `[width, height]`, µm.
    pub workspace_um: Vec2,
    /// Start, µm.
    pub start: Vec2,
    /// Goal, µm.
    pub goal: Vec2,
    /// The axis (0 = x, 1 = y) along which start and goal lie far apart.
    pub axis: usize,
    /// Static obstacles placed so far.
    pub obstacles: Vec<Shape>,
    /// Discs (centre, radius, µm) that no obstacle may enter.
    pub keep_out: Vec<(Vec2, f64)>,
}

/// Extra room kept between two single obstacles, µm.
pub const SPACING_UM: f64 = 10.0;

impl Layout {
    /// True when `shape` lies inside the dish (touching the wall is allowed), enters no
    /// keep-out disc, and keeps [`SPACING_UM`] from every obstacle placed so far (checked
    /// with its bounding circle against their exact distance).
    pub fn fits(&self, shape: &Shape) -> bool {
        let [x0, y0, x1, y1] = shape.bbox();
        let [w, h] = self.workspace_um;
        if x0 < 0.0 || y0 < 0.0 || x1 > w || y1 > h {
            return false;
        }
        if self
            .keep_out
            .iter()
            .any(|&(c, r)| shape.signed_distance(c) <= r)
        {
            return false;
        }
        let (c, radius) = shape.bounding_circle();
        self.obstacles
            .iter()
            .all(|o| o.signed_distance(c) > radius + SPACING_UM)
    }

    /// True when the rectangles of a group lie inside the dish, enter no keep-out disc and
    /// keep [`SPACING_UM`] from every obstacle placed so far (their union's bounding circle
    /// against the obstacles' exact distance).
    pub fn group_fits(&self, rects: &[Shape]) -> bool {
        let [w, h] = self.workspace_um;
        let inside = rects.iter().all(|s| {
            let [x0, y0, x1, y1] = s.bbox();
            x0 >= 0.0 && y0 >= 0.0 && x1 <= w && y1 <= h
        });
        if !inside {
            return false;
        }
        let clear_of_keep_out = rects
            .iter()
            .all(|s| self.keep_out.iter().all(|&(c, r)| s.signed_distance(c) > r));
        let clear_of_obstacles = rects.iter().all(|s| {
            let (c, radius) = s.bounding_circle();
            self.obstacles
                .iter()
                .all(|o| o.signed_distance(c) > radius + SPACING_UM)
        });
        clear_of_keep_out && clear_of_obstacles
    }
}
