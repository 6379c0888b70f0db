//! The eight-coil layout of Table I (docs/physics.md, after the ETH OctoMag configuration).
//!
//! Coordinates of this crate: metres, origin at the dish centre (= the workspace centre),
//! x right, y up in the dish plane (the world axes of docs/design.md §2), z out of the dish toward
//! the upper coils (the microscope is below).
//!
//! | coil | where | azimuth | axis |
//! |---|---|---|---|
//! | 1 | in plane, +x | 0° | horizontal, toward the centre |
//! | 2 | in plane, +y | 90° | horizontal, toward the centre |
//! | 3 | in plane, −x | 180° | horizontal, toward the centre |
//! | 4 | in plane, −y | 270° | horizontal, toward the centre |
//! | 5–8 | above the dish | 45°, 135°, 225°, 315° | tilted 45° down, toward the centre |
//!
//! Pole faces of coils 1–4 at R = 73.5 mm from the centre (Table I: a = 2R = 147 mm between
//! opposite faces); faces of coils 5–8 at horizontal radius b = 52.5 mm (x = y = ±r = ±37.1 mm,
//! r = b/√2) and, their axes passing through the centre at 45°, at height b·tan 45° = 52.5 mm.
//! Table I's c = 104 mm ≈ 2R·cos 45° is the diagonal spacing implied by this layout; its
//! d = 42 mm is not needed by the dipole model (it does not fix a position of this layout).
//! Each coil is a point dipole δ = 20 mm behind its face, on its axis, so 93.5 mm (coils 1–4)
//! and 94.25 mm (coils 5–8) from the centre; its moment per ampere is calibrated so that one
//! ampere makes `mt_per_a` at the centre.

use crate::COIL_COUNT;
use crate::dipole::moment_for_on_axis_field;
use crate::error::ActuationError;
use crate::params::ActuationParams;
use nalgebra::Vector3;

/// One electromagnet modelled as a calibrated point dipole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coil {
    /// Coil number, 1–8, as in Table I.
    pub number: usize,
    /// Centre of the pole face, m.
    pub face_m: Vector3<f64>,
    /// Unit axis, pointing from the coil toward the workspace. A positive current makes a
    /// field along `axis` at the centre.
    pub axis: Vector3<f64>,
    /// Position of the equivalent point dipole, m (the face moved back δ along −`axis`).
    pub dipole_m: Vector3<f64>,
    /// Dipole moment per ampere, A·m²/A, directed along `axis`.
    pub moment_am2_per_a: f64,
}

impl Coil {
    /// A coil whose face is at `face_m` with unit `axis` toward the workspace, its dipole
    /// `setback_m` behind the face, calibrated to `mt_per_a` at `calibration_point_m`.
    ///
    /// The calibration point must lie on the coil's axis in front of the dipole (it does for
    /// the centre of the Table I layout); otherwise the on-axis formula is not exact there and
    /// an error names the key `dipole_setback_mm`.
    pub fn calibrated(
        number: usize,
        face_m: Vector3<f64>,
        axis: Vector3<f64>,
        setback_m: f64,
        mt_per_a: f64,
        calibration_point_m: Vector3<f64>,
    ) -> Result<Coil, ActuationError> {
        let axis = axis.normalize();
        let dipole_m = face_m - axis * setback_m;
        let r = calibration_point_m - dipole_m;
        let along = r.dot(&axis);
        if along.is_nan() || along <= 0.0 || (r - axis * along).norm() > 1e-9 * r.norm() {
            return Err(ActuationError::InvalidParam {
                key: "dipole_setback_mm",
                reason: format!(
                    "coil {number}: the calibration point is not on the coil's axis in front of \
                     its dipole"
                ),
            });
        }
        Ok(Coil {
            number,
            face_m,
            axis,
            dipole_m,
            moment_am2_per_a: moment_for_on_axis_field(mt_per_a, along),
        })
    }

    /// Dipole moment for a current of `current_a`, A·m².
    pub fn moment_am2(&self, current_a: f64) -> Vector3<f64> {
        self.axis * (self.moment_am2_per_a * current_a)
    }
}

/// The eight coils of Table I as docs/physics.md places them (see the module docs), from the
/// geometry keys of `params` (`in_plane_face_mm`, `tilted_face_radius_mm`, `tilt_deg`,
/// `dipole_setback_mm`) and calibrated to `params.mt_per_a` at the centre.
pub fn table_i_layout(params: &ActuationParams) -> Result<[Coil; COIL_COUNT], ActuationError> {
    params.validate()?;
    let setback = params.dipole_setback_mm * 1e-3;
    let r_in = params.in_plane_face_mm * 1e-3;
    let b = params.tilted_face_radius_mm * 1e-3;
    let tilt = params.tilt_deg.to_radians();
    let h = b * tilt.tan();
    let mut coils = Vec::with_capacity(COIL_COUNT);
    for k in 0..4 {
        let az = k as f64 * std::f64::consts::FRAC_PI_2;
        let face = Vector3::new(r_in * az.cos(), r_in * az.sin(), 0.0);
        coils.push(Coil::calibrated(
            k + 1,
            face,
            -face,
            setback,
            params.mt_per_a,
            Vector3::zeros(),
        )?);
    }
    for k in 0..4 {
        let az = std::f64::consts::FRAC_PI_4 + k as f64 * std::f64::consts::FRAC_PI_2;
        let face = Vector3::new(b * az.cos(), b * az.sin(), h);
        coils.push(Coil::calibrated(
            k + 5,
            face,
            -face,
            setback,
            params.mt_per_a,
            Vector3::zeros(),
        )?);
    }
    Ok(coils.try_into().expect("exactly eight coils"))
}

/// Maps a world point (µm, docs/design.md §2 frame) to this crate's coordinates (m, dish centre at
/// the origin), given where the dish centre lies in the world (`centre_um`, normally the
/// centre of the workspace) and the height above the dish floor `z_um`.
pub fn world_um_to_m(p_um: [f64; 2], centre_um: [f64; 2], z_um: f64) -> Vector3<f64> {
    Vector3::new(
        (p_um[0] - centre_um[0]) * 1e-6,
        (p_um[1] - centre_um[1]) * 1e-6,
        z_um * 1e-6,
    )
}
