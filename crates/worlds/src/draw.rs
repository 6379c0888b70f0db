//! Seeded draws: one PCG-64 stream per (seed, grade, draw number), so that a world depends on
//! nothing but its seed and grade, and the k-th retry of a seed is the same whatever ran before.

use rand::RngExt;
use rand_pcg::Pcg64;

/// Stream id of the world generator (distinct from the twin's and `[randomize]`'s streams).
const STREAM: u128 = 0x776f_726c_6473; // "worlds"

/// A seeded source of uniform draws.
#[derive(Debug, Clone)]
pub struct Draws {
    rng: Pcg64,
}

impl Draws {
    /// The stream of draw number `attempt` of `seed` at `grade`.
    pub fn new(seed: u64, grade: u8, attempt: u32) -> Self {
        let state = (seed as u128) | ((attempt as u128) << 64) | ((grade as u128) << 96);
        Draws {
            rng: Pcg64::new(state ^ (STREAM << 80), STREAM | 1),
        }
    }

    /// A uniform draw from `[r[0], r[1]]` (`r[0]` when the range is empty).
    pub fn uniform(&mut self, r: [f64; 2]) -> f64 {
        if r[1] > r[0] {
            r[0] + (r[1] - r[0]) * self.rng.random::<f64>()
        } else {
            r[0]
        }
    }

    /// A uniform whole number from `[r[0], r[1]]` inclusive.
    pub fn count(&mut self, r: [u32; 2]) -> u32 {
        if r[1] > r[0] {
            self.rng.random_range(r[0]..=r[1])
        } else {
            r[0]
        }
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.rng.random::<f64>() < p
    }

    /// A uniform index into `0..n` (`n` > 0).
    pub fn index(&mut self, n: usize) -> usize {
        self.rng.random_range(0..n)
    }
}
