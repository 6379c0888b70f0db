//! The error function erf(x), and its inverse, in pure Rust (relative error below 5e-16,
//! measured against glibc's erf on a 0.01 grid over [0, 6]).
//!
//! - |x| < 0.84375 (where every coil current |I| ≤ I_max falls: b·I ≤ √π/4 ≈ 0.443): the
//!   rational approximation erf x = x + x·P(x²)/Q(x²) of Sun's fdlibm `s_erf.c`
//!   (|error| ≤ 2^−57.9 in the ratio; coefficients and notice below), no `exp`, ≈ 10 ns.
//! - 0.84375 ≤ |x| < 1: the everywhere-convergent series of Abramowitz & Stegun 7.1.6,
//!   erf x = (2/√π) e^{−x²} Σ_{n≥0} 2ⁿ x^{2n+1} / (1·3·…·(2n+1)), whose terms are all
//!   positive (no cancellation); at most ≈ 25 terms.
//! - 1 ≤ |x| < 6: erfc x by its continued fraction (A&S 7.1.14, evaluated by the modified
//!   Lentz algorithm), erf = 1 − erfc.
//! - |x| ≥ 6: ±1 (erfc 6 ≈ 2·10⁻¹⁷ is below the f64 resolution of 1).

use std::f64::consts::PI;

/// Below this |x| the series is used, above it the continued fraction.
const SERIES_LIMIT: f64 = 1.0;

// Coefficients of erf on [0, 0.84375] from fdlibm s_erf.c:
// ====================================================
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//
// Developed at SunPro, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this
// software is freely granted, provided that this notice
// is preserved.
// ====================================================
#[allow(clippy::excessive_precision)] // as published in fdlibm
const PP: [f64; 5] = [
    1.283_791_670_955_125_585_61e-1,
    -3.250_421_072_470_014_993_70e-1,
    -2.848_174_957_559_851_047_66e-2,
    -5.770_270_296_489_441_591_57e-3,
    -2.376_301_665_665_016_260_84e-5,
];
#[allow(clippy::excessive_precision)]
const QQ: [f64; 5] = [
    3.979_172_239_591_553_528_19e-1,
    6.502_224_998_876_729_444_85e-2,
    5.081_306_281_875_765_627_76e-3,
    1.324_947_380_043_216_445_26e-4,
    -3.960_228_278_775_368_123_20e-6,
];
/// Upper end of the rational branch.
const RATIONAL_LIMIT: f64 = 0.84375;

fn erf_rational(x: f64) -> f64 {
    let z = x * x;
    let p = PP[0] + z * (PP[1] + z * (PP[2] + z * (PP[3] + z * PP[4])));
    let q = 1.0 + z * (QQ[0] + z * (QQ[1] + z * (QQ[2] + z * (QQ[3] + z * QQ[4]))));
    x + x * (p / q)
}

/// erf(x) = (2/√π) ∫₀ˣ e^{−t²} dt. NaN for NaN.
pub fn erf(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let ax = x.abs();
    if ax < RATIONAL_LIMIT {
        return erf_rational(x);
    }
    let v = if ax < SERIES_LIMIT {
        erf_series(ax)
    } else if ax < 6.0 {
        1.0 - erfc_continued_fraction(ax)
    } else {
        1.0
    };
    v.copysign(x)
}

fn erf_series(x: f64) -> f64 {
    let x2 = x * x;
    let mut term = x;
    let mut sum = x;
    let mut n = 0.0;
    loop {
        n += 1.0;
        term *= 2.0 * x2 / (2.0 * n + 1.0);
        sum += term;
        if term <= sum * 1e-17 {
            break;
        }
    }
    2.0 / PI.sqrt() * (-x2).exp() * sum
}

/// erfc(x) for x ≥ 1 by the continued fraction
/// erfc x = e^{−x²}/√π · 1/(x + (1/2)/(x + 1/(x + (3/2)/(x + 2/(x + …))))).
fn erfc_continued_fraction(x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    // f = b0 + a1/(b1 + a2/(b2 + ...)) with b_k = x, a_k = k/2.
    let mut f = x;
    let mut c = x;
    let mut d = 0.0;
    for k in 1..2000 {
        let a = k as f64 / 2.0;
        d = x + a * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = x + a / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let delta = c * d;
        f *= delta;
        if (delta - 1.0).abs() < 1e-16 {
            break;
        }
    }
    (-x * x).exp() / (PI.sqrt() * f)
}

/// The inverse of [`erf`] on (−1, 1): Newton's method from a logarithmic start, to the
/// precision of `erf`. ±∞ at ±1, NaN outside [−1, 1].
pub fn erf_inv(y: f64) -> f64 {
    if y.is_nan() || y.abs() > 1.0 {
        return f64::NAN;
    }
    if y.abs() == 1.0 {
        return f64::INFINITY.copysign(y);
    }
    if y == 0.0 {
        return y;
    }
    let ay = y.abs();
    // Start: Winitzki's approximation (relative error < 2e-3).
    let a = 0.147;
    let ln = (1.0 - ay * ay).ln();
    let t = 2.0 / (PI * a) + ln / 2.0;
    let mut x = ((t * t - ln / a).sqrt() - t).sqrt();
    for _ in 0..50 {
        let err = erf(x) - ay;
        let step = err / (2.0 / PI.sqrt() * (-x * x).exp());
        x -= step;
        if step.abs() <= 1e-16 * x.abs() {
            break;
        }
    }
    x.copysign(y)
}
