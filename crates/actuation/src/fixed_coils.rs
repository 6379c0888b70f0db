//! Allocation around coils the allocator cannot drive (docs/design.md §3.6): a coil that has
//! failed open carries 0 A, a coil whose amplifier is stuck carries a fixed current. Both are
//! removed from the allocation (the system's mask, `failed_coils`); a stuck coil's field
//! B_fix = Σ_k I_fix,k·M_k(p) is then cancelled by the remaining coils with the constant
//! currents I_0 = P_e(p)·(−B_fix) (the same minimum-norm allocator over the enabled coils,
//! [`crate::allocation::allocate`]), and the rotating part of the program is scaled so that
//! every coil's peak |I_0,k| + sqrt(I_c,k² + I_s,k²) stays within the limit.

use crate::COIL_COUNT;
use crate::error::ActuationError;
use crate::field_program::FieldCommand;
use crate::system::CoilSystem;
use nalgebra::Vector3;

/// `cmd` (allocated on `sys`, whose mask excludes the fixed coils) with the constant currents
/// that cancel the field of the coils held at `fixed_a` (A, index k = coil k + 1; 0 for a coil
/// that is not fixed) at `p_m` (m), and the rotating part scaled to the limit. When the
/// cancelling currents alone would exceed the limit they are scaled to it (the field is not
/// fully cancelled) and the rotating field drops to 0; the result is then `saturated` with
/// `scale` 0.
///
/// Errors: a non-finite position; [`ActuationError::RankDeficient`] when the enabled coils
/// cannot make a 3-D field at `p_m`.
pub fn compensate_fixed_coils(
    sys: &CoilSystem,
    p_m: &Vector3<f64>,
    fixed_a: &[f64; COIL_COUNT],
    cmd: FieldCommand,
) -> Result<FieldCommand, ActuationError> {
    if fixed_a.iter().all(|&i| i == 0.0) {
        return Ok(cmd);
    }
    let b_fix = sys.field(p_m, fixed_a);
    let cancel = sys.allocate(p_m, &(-b_fix))?;
    let limit = sys.max_current_a();
    let mut out = cmd;
    out.program.offset_a = cancel.currents_a;
    let mut s: f64 = if cancel.saturated { 0.0 } else { 1.0 };
    for k in 0..COIL_COUNT {
        let peak = cmd.program.cos_a[k].hypot(cmd.program.sin_a[k]);
        if peak > 0.0 {
            let room = (limit - cancel.currents_a[k].abs()).max(0.0);
            s = s.min(room / peak);
        }
    }
    let s = s.clamp(0.0, 1.0);
    out.program.cos_a = cmd.program.cos_a.map(|i| i * s);
    out.program.sin_a = cmd.program.sin_a.map(|i| i * s);
    out.scale = cmd.scale * s;
    out.saturated = cmd.saturated || s < 1.0;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::ActuationParams;
    use crate::rotating_field_program;

    #[test]
    fn the_stuck_coils_field_is_cancelled_and_the_rotation_kept() {
        // Coil 3 stuck at 1.2 A; the others allocate a 10 mT, 8 Hz field at (2, −1, 0) mm.
        let p = ActuationParams {
            failed_coils: vec![3],
            ..ActuationParams::default()
        };
        let sys = CoilSystem::new(&p).unwrap();
        let pos = Vector3::new(2e-3, -1e-3, 0.0);
        let cmd = rotating_field_program(&sys, &pos, 0.4, 0.0, 10.0, 8.0, 0.0, 0.0, 0.0).unwrap();
        let mut fixed = [0.0; COIL_COUNT];
        fixed[2] = 1.2;
        let out = compensate_fixed_coils(&sys, &pos, &fixed, cmd).unwrap();
        assert_eq!(out.program.offset_a[2], 0.0, "the stuck coil is not driven");
        assert_eq!(out.program.cos_a[2], 0.0);
        // Independent check: the total field (programmed coils + the stuck coil) equals the
        // uncompensated rotating field of the healthy allocation, times the scale, at any phase.
        for j in 0..16 {
            let t = j as f64 / 128.0;
            let mut i = out.program.currents_at(t);
            i[2] = 1.2;
            let b = sys.field(&pos, &i);
            let want = sys.field(&pos, &cmd.program.currents_at(t)) * (out.scale / cmd.scale);
            assert!((b - want).norm() < 1e-9 * 10.0, "t {t}: {b} vs {want}");
        }
        assert!(
            out.program
                .peak_a()
                .iter()
                .all(|&a| a <= sys.max_current_a() + 1e-12)
        );
        assert!(out.scale > 0.0);
    }

    #[test]
    fn nothing_fixed_leaves_the_command_alone() {
        let sys = CoilSystem::new(&ActuationParams::default()).unwrap();
        let pos = Vector3::zeros();
        let cmd = rotating_field_program(&sys, &pos, 0.0, 0.0, 10.0, 8.0, 0.0, 0.0, 0.01).unwrap();
        let out = compensate_fixed_coils(&sys, &pos, &[0.0; COIL_COUNT], cmd).unwrap();
        assert_eq!(out, cmd);
    }
}
