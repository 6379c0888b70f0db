//! Classification of blobs: the robot is the blob whose area and elongation match a
//! `robot_length_um` × `robot_width_um` ellipse at the pixel size; every other blob is an
//! obstacle, described by its centre and radius and, for non-round ones, its outline (a
//! simple polygon, concave where the blob is: [`crate::outline`]).

use helinav_core::{Calibration, Shape};

use crate::blob::Blob;
use crate::outline::runs_outline;
use crate::params::VisionParams;

/// How well a blob's area and elongation match the robot's: `None` when either is outside
/// its tolerance, else max(|ln(A/A₀)| / ln(1 + tol_A), |ln(e/e₀)| / ln(1 + tol_e)) ∈ [0, 1]
/// (0 = perfect), with A₀ = π/4·L·W and e₀ = L/W in pixels.
pub fn robot_score(area_px: f64, length_px: f64, width_px: f64, p: &VisionParams) -> Option<f64> {
    if !(area_px > 0.0 && length_px > 0.0 && width_px > 0.0) {
        return None;
    }
    let a = (area_px / p.robot_area_px()).ln().abs() / (1.0 + p.robot_area_tol).ln();
    let e0 = p.robot_length_um / p.robot_width_um;
    let e = (length_px / width_px / e0).ln().abs() / (1.0 + p.robot_elongation_tol).ln();
    let s = a.max(e);
    if s <= 1.0 { Some(s) } else { None }
}

/// An obstacle seen in a frame (image frame, px; world values from the calibration).
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Centroid u, px (intensity-weighted).
    pub u: f64,
    /// Centroid v, px.
    pub v: f64,
    /// Radius of the disc of the same area, px (exact for a disc).
    pub radius_px: f64,
    /// Largest distance from the centroid to the blob's hull, px (the enclosing radius).
    pub max_radius_px: f64,
    /// Weighted area, px².
    pub area_px: f64,
    /// Convex hull of the dark pixels, px (u, v).
    pub hull_px: Vec<[f64; 2]>,
    /// Outline of the dark pixels, px (u, v), a simple polygon ([`crate::outline`]): the
    /// shape estimate of a blob that is not round. Empty for a
    /// round blob, which its equal-area disc describes ([`Obstacle::is_round`]).
    pub outline_px: Vec<[f64; 2]>,
    /// Dark pixels / hull area.
    pub solidity: f64,
    /// The blob reaches the edge of the processed region (its true extent may be larger).
    pub clipped: bool,
    /// The blob may hide the robot touching an obstacle (not convex, could not be split).
    pub ambiguous: bool,
}

/// The roundness test of [`Obstacle::is_round`] on an enclosing and an equal-area radius, px.
fn round(max_radius_px: f64, radius_px: f64) -> bool {
    max_radius_px <= 1.15 * radius_px + 0.75
}

impl Obstacle {
    /// Describes a measured blob as an obstacle.
    pub fn from_blob(b: &Blob, ambiguous: bool) -> Obstacle {
        let max_radius_px = b
            .hull_px
            .iter()
            .map(|p| ((p[0] - b.u).powi(2) + (p[1] - b.v).powi(2)).sqrt())
            .fold(0.0, f64::max);
        let radius_px = (b.area_px.max(0.0) / std::f64::consts::PI).sqrt();
        let outline_px = if round(max_radius_px, radius_px) {
            Vec::new()
        } else {
            runs_outline(&b.runs)
        };
        Obstacle {
            u: b.u,
            v: b.v,
            radius_px,
            max_radius_px,
            area_px: b.area_px,
            hull_px: b.hull_px.clone(),
            outline_px,
            solidity: b.solidity,
            clipped: b.touches_border,
            ambiguous,
        }
    }

    /// True when a disc describes it well: the enclosing radius is within 15 % (plus the
    /// half-pixel of the hull's pixel corners) of the equal-area radius.
    pub fn is_round(&self) -> bool {
        round(self.max_radius_px, self.radius_px)
    }

    /// Centre in the world frame, µm.
    pub fn center_um(&self, cal: &Calibration) -> [f64; 2] {
        cal.image_to_world(self.u, self.v)
    }

    /// The obstacle as a world shape (µm): a circle of the equal-area radius when round,
    /// else its outline as a simple polygon, concave where the blob is (at most 1.35 px beyond
    /// the dark pixels' squares and 0.6 px inside them; holes filled: [`crate::outline`]).
    pub fn to_shape(&self, cal: &Calibration) -> Shape {
        if self.is_round() || self.outline_px.len() < 3 {
            Shape::Circle {
                center: self.center_um(cal),
                radius: self.radius_px.max(0.5) * cal.pixel_um,
            }
        } else {
            Shape::Polygon {
                vertices: self
                    .outline_px
                    .iter()
                    .map(|p| cal.image_to_world(p[0], p[1]))
                    .collect(),
            }
        }
    }
}
