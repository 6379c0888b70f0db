//! The PID law of eq. 19 with integral anti-windup and a filtered derivative.
//!
//! u = K_p e + K_i ∫e dt + K_d ė_f, where ė_f is the derivative of e passed through a
//! first-order low-pass of time constant τ_d (the "filtered derivative"; no derivative kick on
//! the first sample). Anti-windup: the integral contribution K_i ∫e is clamped to
//! ±`integral_limit`, and the integrator does not integrate while the output is saturated at
//! ±`output_limit` in the direction the error would push it further (conditional integration),
//! nor while |e| exceeds `integral_band` (integral separation: a large transient error, such as
//! the initial offset, is left to the proportional action instead of winding up the integral).

use crate::lowpass::LowPass;

/// PID gains and limits. Units depend on the use: for eq. 19, e in µm and u in rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional gain K_p (u per unit e).
    pub kp: f64,
    /// Integral gain K_i (u per unit e·s).
    pub ki: f64,
    /// Derivative gain K_d (u per unit e/s).
    pub kd: f64,
    /// Time constant τ_d of the derivative filter, s (0: raw difference quotient).
    pub derivative_tau_s: f64,
    /// Bound on |K_i ∫e|, in units of u.
    pub integral_limit: f64,
    /// Bound on |u|, in units of u.
    pub output_limit: f64,
    /// The integrator runs only while |e| ≤ this, in units of e (∞: always).
    pub integral_band: f64,
}

/// A PID controller (eq. 19).
#[derive(Debug, Clone)]
pub struct Pid {
    g: PidGains,
    integral: f64,
    prev_e: Option<f64>,
    deriv: LowPass,
    last_output: f64,
}

impl Pid {
    /// A controller with gains `g`, at rest.
    pub fn new(g: PidGains) -> Self {
        Pid {
            g,
            integral: 0.0,
            prev_e: None,
            deriv: LowPass::new(g.derivative_tau_s),
            last_output: 0.0,
        }
    }

    /// The gains.
    pub fn gains(&self) -> &PidGains {
        &self.g
    }

    /// Back to rest: integral, derivative filter and previous error cleared.
    pub fn reset(&mut self) {
        self.integral = 0.0;
        self.prev_e = None;
        self.deriv.reset();
        self.last_output = 0.0;
    }

    /// The integral contribution K_i ∫e dt (after anti-windup), in units of u.
    pub fn integral_term(&self) -> f64 {
        self.g.ki * self.integral
    }

    /// The last output u.
    pub fn output(&self) -> f64 {
        self.last_output
    }

    /// One sample: error `e` after `dt_s` seconds; returns u, clamped to ±output_limit.
    /// A non-finite error or dt leaves the state unchanged and returns the previous output.
    pub fn step(&mut self, e: f64, dt_s: f64) -> f64 {
        if !(e.is_finite() && dt_s.is_finite() && dt_s >= 0.0) {
            return self.last_output;
        }
        let g = self.g;
        let d = match self.prev_e {
            Some(pe) if dt_s > 0.0 => self.deriv.filter((e - pe) / dt_s, dt_s),
            _ => self.deriv.output().unwrap_or(0.0),
        };
        self.prev_e = Some(e);
        let p_d = g.kp * e + g.kd * d;
        // Conditional integration: integrate unless the unclamped output is already beyond the
        // limit in the direction this error drives it.
        let trial = p_d + g.ki * (self.integral + e * dt_s);
        let pushing_out = trial.abs() > g.output_limit && trial.signum() == (g.ki * e).signum();
        if !pushing_out && e.abs() <= g.integral_band {
            self.integral += e * dt_s;
        }
        if g.ki != 0.0 {
            let max_i = g.integral_limit / g.ki.abs();
            self.integral = self.integral.clamp(-max_i, max_i);
        }
        let u = (p_d + g.ki * self.integral).clamp(-g.output_limit, g.output_limit);
        self.last_output = u;
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gains() -> PidGains {
        PidGains {
            kp: 2.0,
            ki: 0.5,
            kd: 0.0,
            derivative_tau_s: 0.0,
            integral_limit: 0.3,
            output_limit: 1.0,
            integral_band: f64::INFINITY,
        }
    }

    #[test]
    fn proportional_and_integral_by_hand() {
        let mut pid = Pid::new(gains());
        // u = 2·0.1 + 0.5·(0.1·0.2) = 0.21
        assert!((pid.step(0.1, 0.2) - 0.21).abs() < 1e-15);
        assert!((pid.step(0.1, 0.2) - 0.22).abs() < 1e-15);
    }

    #[test]
    fn integral_is_clamped_and_recovers_at_once() {
        let mut pid = Pid::new(PidGains {
            kp: 0.0,
            output_limit: 10.0,
            ..gains()
        });
        // A long constant error: without anti-windup K_i∫e would reach 0.5·100 = 50.
        for _ in 0..1000 {
            pid.step(1.0, 0.1);
        }
        assert!((pid.integral_term() - 0.3).abs() < 1e-12);
        // When the error reverses, the output leaves the limit after one step of the new sign
        // (no unwinding of a huge integral).
        let u = pid.step(-1.0, 0.1);
        assert!((u - (0.3 - 0.05)).abs() < 1e-12, "{u}");
    }

    #[test]
    fn no_integration_while_saturated() {
        let mut pid = Pid::new(PidGains {
            kp: 5.0,
            integral_limit: 100.0,
            ..gains()
        });
        // kp·e = 5 > output limit 1: saturated, the integrator stays at 0.
        for _ in 0..50 {
            assert_eq!(pid.step(1.0, 0.1), 1.0);
        }
        assert_eq!(pid.integral_term(), 0.0);
        // Inside the limit it integrates again.
        pid.step(0.1, 0.1);
        assert!(pid.integral_term() > 0.0);
    }

    #[test]
    fn integral_separation() {
        let mut pid = Pid::new(PidGains {
            integral_band: 0.5,
            ..gains()
        });
        pid.step(2.0, 0.1);
        assert_eq!(pid.integral_term(), 0.0);
        pid.step(0.4, 0.1);
        assert!((pid.integral_term() - 0.5 * 0.04).abs() < 1e-15);
    }

    #[test]
    fn filtered_derivative_of_a_ramp() {
        // e = t: derivative 1; the filtered derivative approaches 1 as 1 − e^(−t/τ).
        let mut pid = Pid::new(PidGains {
            kp: 0.0,
            ki: 0.0,
            kd: 1.0,
            derivative_tau_s: 0.2,
            integral_limit: 1.0,
            output_limit: 10.0,
            integral_band: f64::INFINITY,
        });
        let dt = 0.01;
        assert_eq!(pid.step(0.0, dt), 0.0); // no kick on the first sample
        let mut u = 0.0;
        for k in 1..=100 {
            u = pid.step(k as f64 * dt, dt);
        }
        // The filter's first sample initialises it to 1 (the first difference quotient).
        assert!((u - 1.0).abs() < 1e-12, "{u}");
        // A step in e gives a decaying derivative, not an impulse of 1/dt.
        let mut pid = Pid::new(PidGains {
            kp: 0.0,
            ki: 0.0,
            kd: 1.0,
            derivative_tau_s: 0.2,
            integral_limit: 1.0,
            output_limit: 1e9,
            integral_band: f64::INFINITY,
        });
        pid.step(0.0, dt);
        pid.step(0.0, dt);
        let kick = pid.step(1.0, dt);
        let a = 1.0 - (-dt / 0.2f64).exp();
        assert!((kick - a * 100.0).abs() < 1e-9, "{kick}");
    }
}
