//! Axis ticks in plain decimal notation: steps of 1, 2 or 5 × 10^k, labels without a
//! trailing ".0" ("200", "0.5", "-12.5"), never in exponent form.

/// The tick step for `[lo, hi]` with at most `max_ticks` ticks: the smallest of
/// {1, 2, 5} × 10^k that keeps the count ≤ `max_ticks` (≥ 2 ticks asked for).
pub fn tick_step(lo: f64, hi: f64, max_ticks: usize) -> f64 {
    let span = (hi - lo).abs();
    if !(span.is_finite() && span > 0.0) {
        return 1.0;
    }
    let n = max_ticks.max(2) as f64;
    let raw = span / (n - 1.0);
    let mut p = 10f64.powi(raw.log10().floor() as i32);
    loop {
        for m in [1.0, 2.0, 5.0] {
            let step = m * p;
            if count(lo.min(hi), lo.max(hi), step) <= max_ticks.max(2) {
                return step;
            }
        }
        p *= 10.0;
    }
}

fn count(lo: f64, hi: f64, step: f64) -> usize {
    let a = (lo / step - 1e-9).ceil();
    let b = (hi / step + 1e-9).floor();
    if b < a { 0 } else { (b - a) as usize + 1 }
}

/// The ticks of `[lo, hi]` at multiples of `step`, µm, s … (whatever the axis is in).
pub fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let a = (lo / step - 1e-9).ceil() as i64;
    let b = (hi / step + 1e-9).floor() as i64;
    (a..=b).map(|i| i as f64 * step).collect()
}

/// Decimals a label at `step` needs (0 for steps ≥ 1).
pub fn decimals(step: f64) -> usize {
    if !(step.is_finite() && step > 0.0) || step >= 1.0 {
        return 0;
    }
    let mut d = 0;
    let mut s = step;
    while d < 12 && (s - s.round()).abs() > 1e-9 * s.max(1e-300).max(1.0) {
        s *= 10.0;
        d += 1;
    }
    d
}

/// `v` as a tick label at `step`: plain decimal, as many decimals as the step needs, no
/// trailing zeros, no "-0".
pub fn format_tick(v: f64, step: f64) -> String {
    let d = decimals(step);
    let mut s = format!("{v:.d$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if s == "-0" {
        s = "0".to_string();
    }
    s
}

/// `v` in plain decimal with at most 6 decimals and no trailing zeros (for axes whose tick
/// positions plotters chooses).
pub fn plain(v: f64) -> String {
    format_tick(v, 1e-6)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_1_2_5_times_a_power_of_ten_on_a_table_of_ranges() {
        // (lo, hi, max ticks) → (step, labels).
        let table: &[(f64, f64, usize, f64, &[&str])] = &[
            (
                0.0,
                1000.0,
                6,
                200.0,
                &["0", "200", "400", "600", "800", "1000"],
            ),
            (0.0, 1761.0, 6, 500.0, &["0", "500", "1000", "1500"]),
            (-31.0, 12.0, 6, 10.0, &["-30", "-20", "-10", "0", "10"]),
            (0.0, 1.0, 6, 0.2, &["0", "0.2", "0.4", "0.6", "0.8", "1"]),
            (-0.05, 0.12, 5, 0.05, &["-0.05", "0", "0.05", "0.1"]),
            (90.0, 120.0, 6, 10.0, &["90", "100", "110", "120"]),
            (0.0, 3.0, 8, 0.5, &["0", "0.5", "1", "1.5", "2", "2.5", "3"]),
            (
                0.001,
                0.0042,
                5,
                0.001,
                &["0.001", "0.002", "0.003", "0.004"],
            ),
        ];
        for &(lo, hi, n, step, labels) in table {
            let s = tick_step(lo, hi, n);
            assert!((s - step).abs() < 1e-12 * step, "{lo}..{hi}: {s} vs {step}");
            let got: Vec<String> = ticks(lo, hi, s)
                .iter()
                .map(|&v| format_tick(v, s))
                .collect();
            assert_eq!(got, labels, "{lo}..{hi}");
        }
    }

    #[test]
    fn labels_never_end_in_point_zero_nor_use_exponents() {
        for k in -4..=5 {
            for m in [1.0, 2.0, 5.0] {
                let step = m * 10f64.powi(k);
                for i in -7..=7 {
                    let l = format_tick(i as f64 * step, step);
                    assert!(!l.ends_with(".0") && !l.contains('e') && l != "-0", "{l}");
                    // The label reads back as the tick value.
                    let back: f64 = l.parse().unwrap();
                    assert!(
                        (back - i as f64 * step).abs() <= 1e-9 * step.max(1.0),
                        "{l}"
                    );
                }
            }
        }
    }
}
