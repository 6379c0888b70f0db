//! The coil system: field B(p) = M(p)·I of eight calibrated dipoles, its gradient, the force
//! on a magnetic moment.

use crate::COIL_COUNT;
use crate::allocation::{Allocation, AllocationMatrix, allocate, allocation_matrix};
use crate::dipole::{dipole_field_mt, dipole_gradient_mt_per_m};
use crate::error::ActuationError;
use crate::layout::{Coil, table_i_layout};
use crate::params::ActuationParams;
use nalgebra::{Matrix3, SMatrix, Vector3};

/// The 3 × 8 actuation matrix M(p): column k is the field (mT) that one ampere in coil k + 1
/// makes at p, so B = M(p)·I (mT/A).
pub type ActuationMatrix = SMatrix<f64, 3, COIL_COUNT>;

/// Eight coils, each a calibrated point dipole, with the current limit and the set of
/// failed coils of its parameters.
///
/// Positions are in metres, dish centre at the origin ([`crate::layout`]). The model is valid
/// outside the coils (the field of a point dipole is singular at the dipole); over the dish
/// (|p| ≲ 15 mm) it is smooth.
#[derive(Debug, Clone, PartialEq)]
pub struct CoilSystem {
    coils: [Coil; COIL_COUNT],
    enabled: [bool; COIL_COUNT],
    max_current_a: f64,
}

impl CoilSystem {
    /// The Table I system of docs/physics.md with `params`' geometry, calibration, current limit
    /// and failed coils. Fails on invalid parameters, or when the coils left after removing
    /// `failed_coils` cannot make an arbitrary 3-D field at the centre (key `failed_coils`).
    pub fn new(params: &ActuationParams) -> Result<CoilSystem, ActuationError> {
        let coils = table_i_layout(params)?;
        Self::from_coils(coils, params)
    }

    /// A system from any eight coils (e.g. a lab's own measured layout), with the current
    /// limit and failed coils of `params` (its geometry keys are ignored).
    pub fn from_coils(
        coils: [Coil; COIL_COUNT],
        params: &ActuationParams,
    ) -> Result<CoilSystem, ActuationError> {
        params.validate()?;
        for c in &coils {
            let ok = c
                .face_m
                .iter()
                .chain(c.dipole_m.iter())
                .all(|v| v.is_finite())
                && c.moment_am2_per_a.is_finite()
                && (c.axis.norm() - 1.0).abs() < 1e-9;
            if !ok {
                return Err(ActuationError::NonFinite {
                    what: "coil geometry (position, unit axis or moment)",
                });
            }
        }
        let sys = CoilSystem {
            coils,
            enabled: params.enabled_mask(),
            max_current_a: params.max_current_a,
        };
        // Reject a failed set that leaves no 3-D control at the centre.
        match allocate(
            &sys,
            &Vector3::zeros(),
            &Vector3::new(0.0, 0.0, 0.0),
            &sys.enabled,
        ) {
            Err(ActuationError::RankDeficient { enabled, ratio, .. }) => {
                Err(ActuationError::InvalidParam {
                    key: "failed_coils",
                    reason: format!(
                        "the remaining coils {enabled:?} cannot make a 3-D field at the centre \
                         (eigenvalue ratio {ratio:.2e})"
                    ),
                })
            }
            Err(e) => Err(e),
            Ok(_) => Ok(sys),
        }
    }

    /// The coils, index k = coil k + 1.
    pub fn coils(&self) -> &[Coil; COIL_COUNT] {
        &self.coils
    }

    /// Which coils are in order (index k = coil k + 1), from `failed_coils`.
    pub fn enabled(&self) -> [bool; COIL_COUNT] {
        self.enabled
    }

    /// Current limit of every coil, A.
    pub fn max_current_a(&self) -> f64 {
        self.max_current_a
    }

    /// M(p), mT/A, at `p_m` (m). Every column is the physics of its coil, failed or not.
    pub fn actuation_matrix(&self, p_m: &Vector3<f64>) -> ActuationMatrix {
        let mut m = ActuationMatrix::zeros();
        for (k, c) in self.coils.iter().enumerate() {
            let b = dipole_field_mt(&c.moment_am2(1.0), &(p_m - c.dipole_m));
            m.set_column(k, &b);
        }
        m
    }

    /// Per-coil field gradients at `p_m`: entry k is ∂B_i/∂x_j for one ampere in coil k + 1,
    /// mT/(m·A).
    pub fn gradient_matrices(&self, p_m: &Vector3<f64>) -> [Matrix3<f64>; COIL_COUNT] {
        std::array::from_fn(|k| {
            let c = &self.coils[k];
            dipole_gradient_mt_per_m(&c.moment_am2(1.0), &(p_m - c.dipole_m))
        })
    }

    /// Field at `p_m` (m) for the coil currents `currents_a` (A), mT: B = M(p)·I.
    pub fn field(&self, p_m: &Vector3<f64>, currents_a: &[f64; COIL_COUNT]) -> Vector3<f64> {
        let mut b = Vector3::zeros();
        for (c, &i) in self.coils.iter().zip(currents_a) {
            if i != 0.0 {
                b += dipole_field_mt(&c.moment_am2(i), &(p_m - c.dipole_m));
            }
        }
        b
    }

    /// Field gradient at `p_m` for `currents_a`: entry (i, j) is ∂B_i/∂x_j, mT/m.
    pub fn field_gradient(
        &self,
        p_m: &Vector3<f64>,
        currents_a: &[f64; COIL_COUNT],
    ) -> Matrix3<f64> {
        let mut g = Matrix3::zeros();
        for (c, &i) in self.coils.iter().zip(currents_a) {
            if i != 0.0 {
                g += dipole_gradient_mt_per_m(&c.moment_am2(i), &(p_m - c.dipole_m));
            }
        }
        g
    }

    /// Force on a point moment `moment_am2` (A·m²) at `p_m`, N: F = ∇(m·B) = Gᵀ·m (with G in
    /// T/m; G is symmetric in free space). This is the gradient pull behind the twin's
    /// field-gradient drift.
    pub fn force_n(
        &self,
        p_m: &Vector3<f64>,
        currents_a: &[f64; COIL_COUNT],
        moment_am2: &Vector3<f64>,
    ) -> Vector3<f64> {
        self.field_gradient(p_m, currents_a).transpose() * moment_am2 * 1e-3
    }

    /// Minimum-norm currents for `desired_b_mt` at `p_m` with this system's enabled coils
    /// (see [`crate::allocation::allocate`]).
    pub fn allocate(
        &self,
        p_m: &Vector3<f64>,
        desired_b_mt: &Vector3<f64>,
    ) -> Result<Allocation, ActuationError> {
        allocate(self, p_m, desired_b_mt, &self.enabled)
    }

    /// The allocation matrix P(p) (8 × 3, A/mT) with this system's enabled coils (see
    /// [`crate::allocation::allocation_matrix`]).
    pub fn allocation_matrix(
        &self,
        p_m: &Vector3<f64>,
    ) -> Result<AllocationMatrix, ActuationError> {
        allocation_matrix(self, p_m, &self.enabled)
    }
}
