//! An axis-aligned corridor box in world µm (one per trajectory segment).

use helinav_core::Vec2;

/// An axis-aligned box `[x_min, x_max] × [y_min, y_max]`, world µm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafeBox {
    /// Left edge, µm.
    pub x_min: f64,
    /// Bottom edge, µm.
    pub y_min: f64,
    /// Right edge, µm.
    pub x_max: f64,
    /// Top edge, µm.
    pub y_max: f64,
}

impl SafeBox {
    /// The degenerate box holding one point.
    pub fn point(p: Vec2) -> Self {
        SafeBox {
            x_min: p[0],
            y_min: p[1],
            x_max: p[0],
            y_max: p[1],
        }
    }

    /// `[x_min, y_min, x_max, y_max]` (the order of docs/design.md §5's `boxes`).
    pub fn to_array(&self) -> [f64; 4] {
        [self.x_min, self.y_min, self.x_max, self.y_max]
    }

    /// True when `p` lies in the closed box enlarged by `tol` µm on every side.
    pub fn contains(&self, p: Vec2, tol: f64) -> bool {
        p[0] >= self.x_min - tol
            && p[0] <= self.x_max + tol
            && p[1] >= self.y_min - tol
            && p[1] <= self.y_max + tol
    }

    /// How far `p` lies outside the box, µm (0 inside).
    pub fn outside_by(&self, p: Vec2) -> f64 {
        let dx = (self.x_min - p[0]).max(p[0] - self.x_max).max(0.0);
        let dy = (self.y_min - p[1]).max(p[1] - self.y_max).max(0.0);
        dx.max(dy)
    }

    /// The intersection with `other`, or `None` when they do not meet.
    pub fn intersection(&self, other: &SafeBox) -> Option<SafeBox> {
        let b = SafeBox {
            x_min: self.x_min.max(other.x_min),
            y_min: self.y_min.max(other.y_min),
            x_max: self.x_max.min(other.x_max),
            y_max: self.y_max.min(other.y_max),
        };
        (b.x_min <= b.x_max && b.y_min <= b.y_max).then_some(b)
    }

    /// Width, µm.
    pub fn width(&self) -> f64 {
        self.x_max - self.x_min
    }

    /// Height, µm.
    pub fn height(&self) -> f64 {
        self.y_max - self.y_min
    }

    /// Centre, µm.
    pub fn center(&self) -> Vec2 {
        [
            0.5 * (self.x_min + self.x_max),
            0.5 * (self.y_min + self.y_max),
        ]
    }
}
