//! helinav-actuation: the eight-coil electromagnetic actuation system of the paper's
//! Section IV — dipole field model, rotating field (eq. 23), current allocation and coil
//! dynamics. It is the part of helinav a lab reuses on real hardware; the digital twin
//! (`helinav-twin`) builds its coils on it.
//!
//! # Units and frames
//! - Positions in **metres**, origin at the dish centre (= the workspace centre), x right,
//!   y up in the dish plane (docs/design.md §2 world axes), z out of the dish toward the upper coils.
//!   [`layout::world_um_to_m`] maps a world point in µm onto this frame.
//! - Field in mT, field gradient in mT/m, current in A, force in N, moment in A·m², time in s
//!   (parameters named `_ms` in ms), angles in rad (parameters named `_deg` in degrees).
//! - Coils are numbered 1–8 as in Table I; arrays of per-coil values are indexed 0–7.
//!
//! # What is where
//! - [`params::ActuationParams`]: the `[actuation]` keys and the docs/physics.md defaults.
//! - [`dipole`]: the point-dipole field and gradient (free functions).
//! - [`layout`]: the Table I layout; [`system::CoilSystem`]: B(p) = M(p)·I, ∇B, force.
//! - [`rotating`]: eq. 23, B = R(A, φ)·B_ini.
//! - [`allocation::allocate`]: minimum-norm currents, uniform scaling to the limit, failed
//!   coils dropped.
//! - [`field_program::rotating_field_program`]: the rotating field of eq. 23 as a
//!   [`field_program::FieldProgram`] (a sinusoid per coil over one frame, coil lag
//!   pre-compensated, scaled once to the limit): what the loop commands and the twin plays.
//! - [`field_force::allocate_field_and_force`]: field and gradient force at once (e.g. a
//!   rotating field with zero gradient pull).
//! - [`capability::max_rotating_field_mt`]: the largest rotating field the coils make within
//!   the current limit at a given frequency (what a scenario's `field_mt` is checked against).
//! - [`calibration`]: the true coils of a rig (seeded gain and position error) beside the
//!   nominal model the controller keeps.
//! - [`bank::CoilBank`]: lag, slew, saturation ([`saturation`], erf from `libm`) and hysteresis
//!   ([`hysteresis`]).
//!
//! # Modelling assumptions (all of them)
//! 1. **Layout** \[assume, after ETH's OctoMag; Table I fits it: a = 2R, c ≈ 2R·cos 45°,
//!    r = b/√2\]: coils 1–4 in the dish plane at azimuths 0°, 90°, 180°, 270° (+x, +y, −x, −y),
//!    axes horizontal through the centre, pole faces at R = 73.5 mm; coils 5–8 above the dish
//!    at azimuths 45°, 135°, 225°, 315°, axes through the centre tilted 45° down, pole faces at
//!    horizontal radius b = 52.5 mm and height 52.5 mm. Table I's d = 42 mm is not used.
//!    The dish floor is the plane z = 0 through the centre.
//! 2. **Field model**: each coil is a point dipole on its axis, δ = 20 mm behind its pole face,
//!    in free space (no iron between coils, no mutual coupling of cores, no eddy currents):
//!    fields superpose linearly in the effective currents, B(p) = M(p)·I_eff. A real soft-iron
//!    core shapes the near field; 74–94 mm away over a 15 mm dish, the dipole term dominates
//!    and the model is accurate to a few per cent, which calibration absorbs at the centre.
//! 3. **Calibration**: every coil's moment is set so that 1 A gives `mt_per_a` = 1.5 mT at the
//!    centre \[assume; a published 8-coil system gives 2.07 mT/A at 65 mm\]. 10 mT in plane then
//!    needs ≈ 2.2 A per coil.
//! 4. **Gradient and force**: the dipole gradient G = ∂B_i/∂x_j is exact for the model;
//!    the force on a moment m is F = ∇(m·B) = Gᵀm (m treated as fixed — a hard or saturated
//!    magnet — so no induced-moment term).
//! 5. **Rotating field** (eq. 23): A = [cos θ cos α, sin θ cos α, sin α],
//!    B_ini = ∂A/∂α (the upward normal of A in its vertical plane, +z for α = 0), R(A, φ) the
//!    right-handed rotation by φ = 2πf·t about A: the field's angular velocity is +2πf·A, and a
//!    right-handed helix then advances along +A.
//! 6. **Allocation**: the minimum-norm (Moore–Penrose) solution of M(p)·I = B over the enabled
//!    coils, scaled uniformly when any |I_k| would exceed `max_current_a`, which keeps the
//!    field's direction and reduces its magnitude (reported). It inverts the linear model: it
//!    does not compensate lag, saturation or hysteresis (a controller may pre-compensate
//!    saturation with [`saturation::Saturation::precompensate`]). It is rank-checked: when the
//!    enabled coils' M·Mᵀ has eigenvalue ratio < 1e-10 it errors instead of returning huge
//!    currents.
//! 7. **Coil dynamics** (twin): per coil, a supply clipping set-points to ±I_max; a first-order
//!    lag τ = L/R = 10 ms \[assume\] (at 10 Hz: amplitude 0.85, phase lag 32°); a slew limit of
//!    0.5 A/ms \[assume: 10 V of headroom on L = 20 mH\]; core saturation I_s = a·erf(b·I),
//!    a = 2·I_max, a·b = √π/2 (gain 1 at 0, I_s(I_max) ≈ 0.938·I_max); play-operator
//!    hysteresis of full width 0.03·I_max on the saturated current \[assume\], rate-independent.
//!    Coils are independent (no mutual inductance). Integrated exactly per ≤ 1 ms sub-step with
//!    the set-point held (zero-order hold).
//! 8. **Failed coils**: an open circuit — zero current, no field — known to the allocator,
//!    which re-allocates over the other coils.
//! 9. **Field + force allocation** (beyond the paper): the robot's moment is supplied by the
//!    caller (docs/physics.md: m ≈ 1.3·10⁻¹² A·m², aligned with the field); the 6 × 8 system is
//!    solved for the minimum-norm currents, and needs at least six working coils in general
//!    position.
//!
//! # Example
//!
//! Currents for a 10 mT field along +x at the workspace centre, and the field they make:
//!
//! ```
//! use helinav_actuation::{ActuationParams, CoilSystem};
//! use nalgebra::Vector3;
//!
//! let coils = CoilSystem::new(&ActuationParams::default())?; // Table I, 1.5 mT/A, 5 A
//! let centre = Vector3::zeros(); // m, the dish centre
//! let want = Vector3::new(10.0, 0.0, 0.0); // mT
//! let a = coils.allocate(&centre, &want)?;
//! assert!(!a.saturated && a.scale == 1.0);
//! assert!(a.currents_a.iter().all(|i| i.abs() <= 5.0));
//! // The model field of those currents is the request (minimum-norm exact solution).
//! assert!((coils.field(&centre, &a.currents_a) - want).norm() < 1e-9);
//! // Coils 1 and 3 (on ±x) carry currents of the same size, ≈ 2.22 A.
//! assert!((a.currents_a[0].abs() - a.currents_a[2].abs()).abs() < 1e-9);
//! assert!((a.currents_a[0].abs() - 2.222).abs() < 0.01);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod allocation;
pub mod bank;
pub mod calibration;
pub mod capability;
pub mod dipole;
pub mod error;
pub mod field_force;
pub mod field_program;
pub mod fixed_coils;
pub mod hysteresis;
pub mod layout;
pub mod params;
pub mod rotating;
pub mod saturation;
pub mod system;

/// Number of coils of the Table I system.
pub const COIL_COUNT: usize = 8;

pub use allocation::{Allocation, AllocationMatrix, allocate, allocation_matrix};
pub use bank::CoilBank;
pub use calibration::{CalibrationError, perturbed_coils, true_coil_system};
pub use capability::max_rotating_field_mt;
pub use error::ActuationError;
pub use field_force::{FieldForceAllocation, allocate_field_and_force};
pub use field_program::{FieldCommand, FieldProgram, rotating_field_program};
pub use fixed_coils::compensate_fixed_coils;
pub use layout::{Coil, world_um_to_m};
pub use params::ActuationParams;
pub use rotating::{
    PhaseAccumulator, field_angular_velocity, initial_field_direction, propulsion_axis,
    rotating_field, rotating_field_rate, rotation_matrix,
};
pub use saturation::{Saturation, erf_inv};
pub use system::{ActuationMatrix, CoilSystem};
