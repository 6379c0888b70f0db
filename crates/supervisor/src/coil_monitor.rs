//! Coil fault detection from what the rig reports (docs/design.md §3.6, §3.9): the supervisor
//! compares the currents it commanded with the currents the rig measured
//! (`Plant::measured_currents_a`, an amplifier's current monitor, one mean per coil over each
//! frame period), declares a coil failed (open: it carries no current) or stuck (it holds a
//! current of its own), and the allocation is re-planned without it
//! ([`CoilHealth`]: the coil is masked out of the allocator, a stuck coil's field cancelled by
//! the others, [`helinav_actuation::compensate_fixed_coils`]).
//!
//! The expected mean current of each coil over a frame is the supervisor's own model of the
//! amplifier: the first-order lag (`actuation.coil_tau_ms`) with the slew limit and the current
//! clamp of docs/physics.md "Electromagnetic actuation", driven by the program it commanded,
//! sampled at 1 ms steps (the rig's rate), and carried from frame to frame. Thresholds:
//! - a frame is *off* for a coil when |measured − expected| > [`RESIDUAL_A`] (10 σ of the
//!   twin's 5 mA monitor noise, far above the model's own error);
//! - a coil is declared faulty when at least [`PERSIST_HITS`] of its last [`PERSIST_WINDOW`]
//!   frames are off (a persistence filter: one bad sample never declares a fault, and a
//!   stuck current that the command crosses now and then is still caught);
//! - the fault's kind is read from the last three measured means: all within
//!   [`OPEN_A`] of 0 → failed open; otherwise stuck at their mean.
//!
//! Detection therefore takes [`PERSIST_HITS`]–[`PERSIST_WINDOW`] frames from the first frame the
//! fault shows; a failed coil shows only while it is commanded a current.

use helinav_actuation::params::ActuationParams;
use helinav_actuation::{COIL_COUNT, CoilSystem, FieldProgram};
use std::collections::VecDeque;

/// Residual that marks a frame off, A.
pub const RESIDUAL_A: f64 = 0.05;
/// Frames looked back over.
pub const PERSIST_WINDOW: usize = 6;
/// Off frames among them that declare a fault.
pub const PERSIST_HITS: usize = 4;
/// A coil whose measured current stays within this of 0 has failed open, A.
pub const OPEN_A: f64 = 0.05;
/// Step of the amplifier model, s (the rig's physics step is at most this).
const MODEL_STEP_S: f64 = 1e-3;

/// A declared coil fault.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoilFault {
    /// The coil carries no current (open circuit).
    Open {
        /// Coil number, 1–8.
        coil: usize,
    },
    /// The coil holds a current of its own.
    Stuck {
        /// Coil number, 1–8.
        coil: usize,
        /// The current it holds, A.
        current_a: f64,
    },
}

impl CoilFault {
    /// The coil number, 1–8.
    pub fn coil(&self) -> usize {
        match *self {
            CoilFault::Open { coil } | CoilFault::Stuck { coil, .. } => coil,
        }
    }
}

impl std::fmt::Display for CoilFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CoilFault::Open { coil } => write!(f, "coil {coil} failed open"),
            CoilFault::Stuck { coil, current_a } => {
                write!(f, "coil {coil} stuck at {current_a:.3} A")
            }
        }
    }
}

/// Commanded versus measured currents, frame after frame.
#[derive(Debug, Clone)]
pub struct CoilMonitor {
    tau_s: f64,
    slew_a_per_s: f64,
    limit_a: f64,
    model_a: [f64; COIL_COUNT],
    off: [VecDeque<bool>; COIL_COUNT],
    measured: [VecDeque<f64>; COIL_COUNT],
    declared: [bool; COIL_COUNT],
}

impl CoilMonitor {
    /// A monitor of the coils of `params` (lag, slew, limit), all at rest.
    pub fn new(params: &ActuationParams) -> Self {
        CoilMonitor {
            tau_s: params.coil_tau_ms * 1e-3,
            slew_a_per_s: params.slew_a_per_ms * 1e3,
            limit_a: params.max_current_a,
            model_a: [0.0; COIL_COUNT],
            off: Default::default(),
            measured: Default::default(),
            declared: params.enabled_mask().map(|e| !e),
        }
    }

    /// The expected mean current of each coil over the frame `[t0_s, t0_s + period_s)` under
    /// `program`, advancing the model.
    pub fn expected_mean_a(
        &mut self,
        program: &FieldProgram,
        t0_s: f64,
        period_s: f64,
    ) -> [f64; COIL_COUNT] {
        let n = (period_s / MODEL_STEP_S).ceil().max(1.0) as usize;
        let h = period_s / n as f64;
        let gain = if self.tau_s > 0.0 {
            -(-h / self.tau_s).exp_m1()
        } else {
            1.0
        };
        let max_delta = self.slew_a_per_s * h;
        let mut sum = [0.0; COIL_COUNT];
        for j in 0..n {
            let sp = program.currents_at(t0_s + j as f64 * h);
            for k in 0..COIL_COUNT {
                let target = sp[k].clamp(-self.limit_a, self.limit_a);
                let d = ((target - self.model_a[k]) * gain).clamp(-max_delta, max_delta);
                self.model_a[k] += d;
                sum[k] += self.model_a[k];
            }
        }
        sum.map(|s| s / n as f64)
    }

    /// One frame: the program that was playing from `t0_s` over `period_s` (s) and the means
    /// the rig measured. Returns the faults declared this frame (each coil at most once).
    pub fn observe(
        &mut self,
        program: &FieldProgram,
        t0_s: f64,
        period_s: f64,
        measured_a: &[f64],
    ) -> Vec<CoilFault> {
        let expected = self.expected_mean_a(program, t0_s, period_s);
        let mut out = Vec::new();
        for k in 0..COIL_COUNT.min(measured_a.len()) {
            if self.declared[k] {
                continue;
            }
            let m = measured_a[k];
            let off = m.is_nan() || (m - expected[k]).abs() > RESIDUAL_A;
            push_window(&mut self.off[k], off);
            push_window(&mut self.measured[k], m);
            let hits = self.off[k].iter().filter(|&&x| x).count();
            if hits >= PERSIST_HITS && self.measured[k].len() >= 3 {
                let last: Vec<f64> = self.measured[k].iter().rev().take(3).copied().collect();
                let coil = k + 1;
                self.declared[k] = true;
                if last.iter().all(|v| v.abs() <= OPEN_A) {
                    out.push(CoilFault::Open { coil });
                } else {
                    let current_a = last.iter().sum::<f64>() / last.len() as f64;
                    out.push(CoilFault::Stuck { coil, current_a });
                }
            }
        }
        out
    }
}

fn push_window<T>(w: &mut VecDeque<T>, x: T) {
    w.push_back(x);
    while w.len() > PERSIST_WINDOW {
        w.pop_front();
    }
}

/// The coils the allocator may use and the currents of those it cannot drive.
#[derive(Debug, Clone)]
pub struct CoilHealth {
    params: ActuationParams,
    system: CoilSystem,
    fixed_a: [f64; COIL_COUNT],
    faults: Vec<CoilFault>,
}

impl CoilHealth {
    /// All coils of `system` (built from `params`) as they are.
    pub fn new(params: &ActuationParams, system: &CoilSystem) -> Self {
        CoilHealth {
            params: params.clone(),
            system: system.clone(),
            fixed_a: [0.0; COIL_COUNT],
            faults: Vec::new(),
        }
    }

    /// The coil system the allocator uses now (the faulty coils masked out).
    pub fn system(&self) -> &CoilSystem {
        &self.system
    }

    /// The currents of the stuck coils, A (0 elsewhere).
    pub fn fixed_a(&self) -> &[f64; COIL_COUNT] {
        &self.fixed_a
    }

    /// The faults declared so far.
    pub fn faults(&self) -> &[CoilFault] {
        &self.faults
    }

    /// Takes a declared fault into the allocation. Errors (the reason for a safe stop) when the
    /// remaining coils cannot make a 3-D field.
    pub fn exclude(&mut self, fault: CoilFault) -> Result<(), String> {
        let c = fault.coil();
        self.faults.push(fault);
        if let CoilFault::Stuck { current_a, .. } = fault {
            self.fixed_a[c - 1] = current_a;
        }
        if !self.params.failed_coils.contains(&c) {
            self.params.failed_coils.push(c);
        }
        let sys = CoilSystem::from_coils(*self.system.coils(), &self.params)
            .map_err(|e| format!("{fault}: the remaining coils cannot make the field ({e})"))?;
        self.system = sys;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use helinav_actuation::rotating_field_program;
    use nalgebra::Vector3;

    fn program(sys: &CoilSystem, t0: f64) -> FieldProgram {
        rotating_field_program(sys, &Vector3::zeros(), 0.3, 0.0, 10.0, 8.0, t0, 0.0, 0.01)
            .unwrap()
            .program
    }

    #[test]
    fn a_healthy_bank_is_never_declared_and_a_dead_one_is() {
        // Independent truth: an actuation bank (the twin's) played the same program.
        let p = ActuationParams::default();
        let sys = CoilSystem::new(&p).unwrap();
        let mut bank = helinav_actuation::CoilBank::new(&p).unwrap();
        let mut mon = CoilMonitor::new(&p);
        let period = 1.0 / 30.0;
        let n = 34;
        let h = period / n as f64;
        let mut declared_at = None;
        for frame in 0..120 {
            if frame == 60 {
                bank.set_failed(2, true).unwrap();
            }
            let t0 = frame as f64 * period;
            let pr = program(&sys, t0);
            let mut sum = [0.0; COIL_COUNT];
            for j in 0..n {
                bank.step(&pr.currents_at(t0 + j as f64 * h), h).unwrap();
                for (s, c) in sum.iter_mut().zip(bank.currents_a()) {
                    *s += c;
                }
            }
            let meas: Vec<f64> = sum.iter().map(|s| s / n as f64).collect();
            let got = mon.observe(&pr, t0, period, &meas);
            if frame < 60 {
                assert!(got.is_empty(), "frame {frame}: {got:?}");
            } else if !got.is_empty() {
                assert_eq!(got, vec![CoilFault::Open { coil: 2 }]);
                declared_at.get_or_insert(frame);
            }
        }
        let at = declared_at.expect("coil 2 declared");
        assert!(at < 60 + PERSIST_WINDOW + 3, "declared at frame {at}");
    }

    #[test]
    fn excluding_coils_until_the_field_is_lost() {
        let p = ActuationParams::default();
        let sys = CoilSystem::new(&p).unwrap();
        let mut h = CoilHealth::new(&p, &sys);
        h.exclude(CoilFault::Stuck {
            coil: 5,
            current_a: 0.7,
        })
        .unwrap();
        assert!(!h.system().enabled()[4]);
        assert_eq!(h.fixed_a()[4], 0.7);
        // Remove coils until rank is lost: the error is the safe-stop reason.
        let mut err = None;
        for c in [1, 2, 3, 4, 6, 7, 8] {
            if let Err(e) = h.exclude(CoilFault::Open { coil: c }) {
                err = Some(e);
                break;
            }
        }
        let e = err.expect("rank lost before all coils are gone");
        assert!(e.contains("cannot make the field"), "{e}");
    }
}
