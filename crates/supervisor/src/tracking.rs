//! `tracking_error_um` (docs/design.md §5): mean |E_d| from the first settle to the end of the
//! run, the disturbance rejection apart from the approach to the path.

use crate::metrics::FrameSample;

/// Mean |E_d| (µm) over the samples from the settling time on: the first sample after which
/// |E_d| stays below `band_um` to the end (the `settling_time_s` of the metrics). `None`
/// when the run never settles (or has no samples).
pub fn tracking_error_um(samples: &[FrameSample], band_um: f64) -> Option<f64> {
    let from = match samples.iter().rposition(|x| x.e_d_um.abs() >= band_um) {
        None => 0,
        Some(i) => i + 1,
    };
    let tail = &samples[from.min(samples.len())..];
    if tail.is_empty() {
        return None;
    }
    Some(tail.iter().map(|x| x.e_d_um.abs()).sum::<f64>() / tail.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(e: f64) -> FrameSample {
        FrameSample {
            t_s: 0.0,
            e_d_um: e,
            e_theta_rad: None,
            e_theta_1rot_rad: None,
            tracking: true,
            collision: false,
            wall_contact: false,
            clearance_um: f64::INFINITY,
            saturated: false,
            course_speed_um_s: 0.0,
            compute_ms: 0.0,
            cpu_ms: None,
            position_um: [0.0, 0.0],
            heading_rad: 0.0,
        }
    }

    #[test]
    fn from_the_first_settle_by_hand() {
        // Settles after the −6 (the 4.9 before it does not count: |E_d| leaves the band later).
        let v: Vec<FrameSample> = [30.0, 4.9, -6.0, 2.0, -1.0, 3.0].map(s).to_vec();
        assert_eq!(tracking_error_um(&v, 5.0), Some(2.0));
        // Never settles: the last sample is outside the band.
        let v: Vec<FrameSample> = [1.0, 2.0, 7.0].map(s).to_vec();
        assert_eq!(tracking_error_um(&v, 5.0), None);
        // Inside the band from the start: the whole run.
        let v: Vec<FrameSample> = [1.0, -3.0].map(s).to_vec();
        assert_eq!(tracking_error_um(&v, 5.0), Some(2.0));
        assert_eq!(tracking_error_um(&[], 5.0), None);
    }
}
