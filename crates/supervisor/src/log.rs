//! The per-frame run log (`log.csv`, docs/design.md §5): time, true and estimated pose, reference
//! point, E_d, E_θ, mode, command, currents.

use helinav_core::Vec2;
use std::io::Write;

/// The supervisor's mode in a frame: the navigation state machine's modes (follow mode uses
/// track, coast, watchdog and arrived).
pub use crate::navigate::mode::NavMode as LoopMode;

/// One control frame of the log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRow {
    /// Frame time, s.
    pub t_s: f64,
    /// True centroid, µm (ground truth; metrics only).
    pub true_um: Vec2,
    /// True body heading, rad.
    pub true_heading_rad: f64,
    /// True course angle (velocity over one field period), rad; NaN when not moving.
    pub true_course_rad: f64,
    /// Estimated centroid, µm (`None`: no valid pose this frame).
    pub est_um: Option<Vec2>,
    /// Estimated body heading, rad.
    pub est_heading_rad: Option<f64>,
    /// Reference point (true centroid's projection on the path), µm.
    pub ref_um: Vec2,
    /// True signed cross-track error E_d, µm.
    pub e_d_um: f64,
    /// True course error E_θ, rad (NaN when not moving).
    pub e_theta_rad: f64,
    /// The supervisor's mode.
    pub mode: LoopMode,
    /// Commanded heading θ_C, rad.
    pub cmd_heading_rad: f64,
    /// Commanded speed, µm/s.
    pub cmd_speed_um_s: f64,
    /// Commanded rotation frequency, Hz.
    pub cmd_frequency_hz: f64,
    /// Allocation scale (1 = unsaturated).
    pub field_scale: f64,
    /// Commanded coil currents at the frame's command instant, A.
    pub currents_a: Vec<f64>,
    /// Frame compute time, ms.
    pub compute_ms: f64,
    /// The full-frame pixels the frame's image covered: (column, row, width, height), px
    /// (`None`: a pose-sensor or lost frame). Not in the CSV.
    pub capture_px: Option<[u32; 4]>,
    /// The robot's true footprint overlapped an obstacle at the frame (twin truth). Not in
    /// the CSV.
    pub collision: bool,
}

fn f(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.6}")
    } else {
        String::new()
    }
}

/// Writes the log as CSV (empty cells for undefined values).
pub fn write_csv<W: Write>(rows: &[LogRow], out: W) -> std::io::Result<()> {
    let coils = rows.first().map(|r| r.currents_a.len()).unwrap_or(8);
    let mut w = std::io::BufWriter::new(out);
    let mut header = vec![
        "t_s",
        "true_x_um",
        "true_y_um",
        "true_heading_rad",
        "true_course_rad",
        "est_x_um",
        "est_y_um",
        "est_heading_rad",
        "ref_x_um",
        "ref_y_um",
        "e_d_um",
        "e_theta_rad",
        "mode",
        "cmd_heading_rad",
        "cmd_speed_um_s",
        "cmd_frequency_hz",
        "field_scale",
    ]
    .into_iter()
    .map(String::from)
    .collect::<Vec<_>>();
    header.extend((1..=coils).map(|i| format!("i{i}_a")));
    header.push("compute_ms".into());
    writeln!(w, "{}", header.join(","))?;
    for r in rows {
        let mut cells = vec![
            f(r.t_s),
            f(r.true_um[0]),
            f(r.true_um[1]),
            f(r.true_heading_rad),
            f(r.true_course_rad),
            r.est_um.map(|p| f(p[0])).unwrap_or_default(),
            r.est_um.map(|p| f(p[1])).unwrap_or_default(),
            r.est_heading_rad.map(f).unwrap_or_default(),
            f(r.ref_um[0]),
            f(r.ref_um[1]),
            f(r.e_d_um),
            f(r.e_theta_rad),
            r.mode.as_str().to_string(),
            f(r.cmd_heading_rad),
            f(r.cmd_speed_um_s),
            f(r.cmd_frequency_hz),
            f(r.field_scale),
        ];
        cells.extend(r.currents_a.iter().map(|&i| f(i)));
        cells.push(f(r.compute_ms));
        writeln!(w, "{}", cells.join(","))?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_header_and_blanks() {
        let row = LogRow {
            t_s: 0.5,
            true_um: [1.0, 2.0],
            true_heading_rad: 0.1,
            true_course_rad: f64::NAN,
            est_um: None,
            est_heading_rad: None,
            ref_um: [1.0, 0.0],
            e_d_um: 2.0,
            e_theta_rad: f64::NAN,
            mode: LoopMode::Coast,
            cmd_heading_rad: 0.0,
            cmd_speed_um_s: 20.0,
            cmd_frequency_hz: 8.0,
            field_scale: 1.0,
            currents_a: vec![0.5; 8],
            compute_ms: 0.1,
            capture_px: None,
            collision: false,
        };
        let mut buf = Vec::new();
        write_csv(&[row], &mut buf).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 2);
        let h: Vec<&str> = lines[0].split(',').collect();
        let v: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(h.len(), v.len());
        assert_eq!(h.len(), 17 + 8 + 1);
        assert_eq!(v[5], "");
        assert_eq!(v[12], "coast");
        assert_eq!(v[10], "2.000000");
    }
}
