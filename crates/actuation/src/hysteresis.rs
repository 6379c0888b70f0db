//! Play-operator (backlash) hysteresis: the output follows the input only once the input
//! has moved more than half the width away from it.
//!
//! y_k = clamp(y_{k−1}, x_k − w/2, x_k + w/2). On a slow up-and-down sweep the ascending
//! branch is y = x − w/2 and the descending one y = x + w/2: at any output level the two
//! branches are `w` apart along the input axis (the loop's width), and the remanence at
//! x = 0 after a large excursion is ±w/2. It is rate-independent, as core hysteresis is at
//! these frequencies (to first order).

/// A play operator of full width `width`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlayOperator {
    half_width: f64,
    output: f64,
}

impl PlayOperator {
    /// A play operator of full width `width` (≥ 0, same unit as its input) with output 0.
    pub fn new(width: f64) -> Self {
        PlayOperator {
            half_width: 0.5 * width.max(0.0),
            output: 0.0,
        }
    }

    /// Feeds the input `x` and returns the new output.
    pub fn update(&mut self, x: f64) -> f64 {
        self.output = self.output.clamp(x - self.half_width, x + self.half_width);
        self.output
    }

    /// The current output.
    pub fn output(&self) -> f64 {
        self.output
    }

    /// The full width of the loop.
    pub fn width(&self) -> f64 {
        2.0 * self.half_width
    }

    /// Sets the output to 0 (a demagnetised core).
    pub fn reset(&mut self) {
        self.output = 0.0;
    }
}
