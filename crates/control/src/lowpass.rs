//! The first-order low-pass filter LP(·) of eq. 20.

/// A first-order low-pass y' = (x − y)/τ, discretised exactly for a piecewise-constant input:
/// y_k+1 = y_k + (1 − e^(−dt/τ))·(x − y_k). τ = 0 passes the input through. The first sample
/// initialises the output to the input (no start-up transient).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPass {
    tau_s: f64,
    y: Option<f64>,
}

impl LowPass {
    /// A filter with time constant `tau_s` (s, ≥ 0).
    pub fn new(tau_s: f64) -> Self {
        LowPass {
            tau_s: tau_s.max(0.0),
            y: None,
        }
    }

    /// The time constant, s.
    pub fn tau_s(&self) -> f64 {
        self.tau_s
    }

    /// Forgets the output.
    pub fn reset(&mut self) {
        self.y = None;
    }

    /// The current output, if any sample has been filtered.
    pub fn output(&self) -> Option<f64> {
        self.y
    }

    /// Filters `x` over a step of `dt_s` seconds and returns the new output.
    pub fn filter(&mut self, x: f64, dt_s: f64) -> f64 {
        let y = match self.y {
            None => x,
            Some(_) if self.tau_s <= 0.0 => x,
            Some(y) => {
                let a = -(-dt_s.max(0.0) / self.tau_s).exp_m1();
                y + a * (x - y)
            }
        };
        self.y = Some(y);
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_response_is_exponential() {
        let mut lp = LowPass::new(0.5);
        lp.filter(0.0, 0.1);
        let dt = 0.01;
        let mut y = 0.0;
        for _ in 0..100 {
            y = lp.filter(1.0, dt);
        }
        // After 1 s = 2τ: 1 − e^−2.
        assert!((y - (1.0 - (-2.0f64).exp())).abs() < 1e-12, "{y}");
        let mut pass = LowPass::new(0.0);
        pass.filter(3.0, 0.1);
        assert_eq!(pass.filter(-2.0, 0.1), -2.0);
    }
}
