//! The rig protocol's messages (docs/ros.md, "The rig protocol"): the vector layouts of its
//! `std_msgs/Float64MultiArray` messages, which carry f64 values exactly so a lockstep run
//! over ROS sees the same numbers as in process, and a camera frame back from its
//! `sensor_msgs/Image` and `sensor_msgs/CameraInfo` (the other direction is
//! [`helinav_rosmsg::convert::camera_msgs`]).

use helinav_actuation::{COIL_COUNT, FieldProgram};
use helinav_core::{CaptureRequest, Frame, FrameContent, ImageFrame};
use helinav_rosmsg::{CameraInfo, Float64MultiArray, Image};
use helinav_supervisor::TruthSample;
use image::GrayImage;

/// Layout of `/helinav/rig/coil_program`: `[seq, t0_s, phase0_rad, frequency_hz, cos_a ×8,
/// sin_a ×8, offset_a ×8]` (eq. 23's program plus the constant currents that cancel a stuck
/// coil's field, docs/ros.md).
pub const PROGRAM_LAYOUT: &str = "seq,t0_s,phase0_rad,frequency_hz,cos_a[8],sin_a[8],offset_a[8]";

/// A field program as the rig protocol's message, step `seq`.
pub fn program_msg(seq: u64, p: &FieldProgram) -> Float64MultiArray {
    let mut d = vec![seq as f64, p.t0_s, p.phase0_rad, p.frequency_hz];
    d.extend_from_slice(&p.cos_a);
    d.extend_from_slice(&p.sin_a);
    d.extend_from_slice(&p.offset_a);
    Float64MultiArray::vector(PROGRAM_LAYOUT, d)
}

/// The step and the program of a `/helinav/rig/coil_program` message; errors name the field.
pub fn program_of(m: &Float64MultiArray) -> Result<(u64, FieldProgram), String> {
    let d = &m.data;
    if d.len() != 4 + 3 * COIL_COUNT {
        return Err(format!(
            "coil_program: {} values, expected {} ({PROGRAM_LAYOUT})",
            d.len(),
            4 + 3 * COIL_COUNT
        ));
    }
    let p = FieldProgram {
        t0_s: d[1],
        phase0_rad: d[2],
        frequency_hz: d[3],
        cos_a: std::array::from_fn(|k| d[4 + k]),
        sin_a: std::array::from_fn(|k| d[4 + COIL_COUNT + k]),
        offset_a: std::array::from_fn(|k| d[4 + 2 * COIL_COUNT + k]),
    };
    if !p.is_finite() {
        return Err("coil_program: a non-finite value".into());
    }
    Ok((seq_of(d[0])?, p))
}

fn seq_of(v: f64) -> Result<u64, String> {
    if v.is_finite() && v >= 0.0 && v.fract() == 0.0 {
        Ok(v as u64)
    } else {
        Err(format!("seq: {v} is not a step number"))
    }
}

/// Layout of `/helinav/rig/capture_request`: `[seq, kind, a, b, c, d]`, kind 0 full frame,
/// 1 binned (a = factor), 2 window (a, b = origin column, row; c, d = width, height; px).
pub const CAPTURE_LAYOUT: &str = "seq,kind(0 full|1 binned|2 window),a,b,c,d";

/// A capture request as the rig protocol's message, step `seq`.
pub fn capture_msg(seq: u64, r: &CaptureRequest) -> Float64MultiArray {
    let v = match *r {
        CaptureRequest::Full => [0.0, 0.0, 0.0, 0.0, 0.0],
        CaptureRequest::Binned { factor } => [1.0, factor as f64, 0.0, 0.0, 0.0],
        CaptureRequest::Window { origin_px, size_px } => [
            2.0,
            origin_px.0 as f64,
            origin_px.1 as f64,
            size_px.0 as f64,
            size_px.1 as f64,
        ],
    };
    let mut d = vec![seq as f64];
    d.extend_from_slice(&v);
    Float64MultiArray::vector(CAPTURE_LAYOUT, d)
}

/// The step and the request of a `/helinav/rig/capture_request` message.
pub fn capture_of(m: &Float64MultiArray) -> Result<(u64, CaptureRequest), String> {
    let d = &m.data;
    if d.len() != 6 {
        return Err(format!(
            "capture_request: {} values, expected 6 ({CAPTURE_LAYOUT})",
            d.len()
        ));
    }
    let u = |v: f64| -> Result<u32, String> {
        if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= u32::MAX as f64 {
            Ok(v as u32)
        } else {
            Err(format!("capture_request: {v} is not a pixel count"))
        }
    };
    let r = match d[1] as i64 {
        0 => CaptureRequest::Full,
        1 => CaptureRequest::Binned { factor: u(d[2])? },
        2 => CaptureRequest::Window {
            origin_px: (u(d[2])?, u(d[3])?),
            size_px: (u(d[4])?, u(d[5])?),
        },
        k => return Err(format!("capture_request: kind {k} (0, 1 or 2)")),
    };
    Ok((seq_of(d[0])?, r))
}

/// Layout of `/helinav/rig/state`: `[seq, plant_time_s, frame_index, frame_t_s, fill, lost]`
/// (exact f64 clock values; `frame_index` −1 and `lost` 1 for the sync reply).
pub const STATE_LAYOUT: &str = "seq,plant_time_s,frame_index,frame_t_s,fill,lost";

/// The rig's state after step `seq`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigState {
    /// Step.
    pub seq: u64,
    /// The plant clock, s.
    pub plant_time_s: f64,
    /// The frame's counter (−1: no frame, the sync reply).
    pub frame_index: i64,
    /// The frame's capture time, s.
    pub frame_t_s: f64,
    /// The value of pixels outside the window.
    pub fill: u8,
    /// No image with this step (a lost frame or the sync reply).
    pub lost: bool,
}

/// The rig state message.
pub fn state_msg(s: &RigState) -> Float64MultiArray {
    Float64MultiArray::vector(
        STATE_LAYOUT,
        vec![
            s.seq as f64,
            s.plant_time_s,
            s.frame_index as f64,
            s.frame_t_s,
            s.fill as f64,
            if s.lost { 1.0 } else { 0.0 },
        ],
    )
}

/// The rig state of a `/helinav/rig/state` message.
pub fn state_of(m: &Float64MultiArray) -> Result<RigState, String> {
    let d = &m.data;
    if d.len() != 6 || d.iter().any(|v| !v.is_finite()) {
        return Err(format!("state: expected 6 finite values ({STATE_LAYOUT})"));
    }
    Ok(RigState {
        seq: seq_of(d[0])?,
        plant_time_s: d[1],
        frame_index: d[2] as i64,
        frame_t_s: d[3],
        fill: d[4].clamp(0.0, 255.0) as u8,
        lost: d[5] != 0.0,
    })
}

/// Layout of `/helinav/rig/measured_currents`: `[seq, I_1 … I_n]`, A.
pub const CURRENTS_LAYOUT: &str = "seq,current_a[n]";

/// Layout of `/helinav/coil_currents` (commanded): `[I_1 … I_8]` at the program's start, A.
pub const COMMANDED_LAYOUT: &str = "current_a[8] at t0";

/// Layout of `/helinav/rig/truth`: `[seq, t_s, x_um, y_um, heading_rad, course_x_um_s,
/// course_y_um_s, has_window, w0_x_um, w0_y_um, w1_x_um, w1_y_um, collision, clearance_um,
/// course1_x_um_s, course1_y_um_s, has_window1, v0_x_um, v0_y_um, v1_x_um, v1_y_um]` (the
/// course over the metrics' N rotations, then over one rotation).
pub const TRUTH_LAYOUT: &str = "seq,t_s,x_um,y_um,heading_rad,course_x_um_s,course_y_um_s,\
has_window,w0_x_um,w0_y_um,w1_x_um,w1_y_um,collision,clearance_um,course1_x_um_s,\
course1_y_um_s,has_window1,v0_x_um,v0_y_um,v1_x_um,v1_y_um,wall_contact";

/// Number of values of a `/helinav/rig/truth` message.
const TRUTH_LEN: usize = 22;

/// A truth sample (for the metrics only) as a message, step `seq`. An infinite clearance is
/// sent as −1 (CDR carries it, but a negative number is clearer to a reader).
pub fn truth_msg(seq: u64, t: &TruthSample) -> Float64MultiArray {
    let w = t.course_window_um;
    let (w0, w1) = w.map_or(([0.0; 2], [0.0; 2]), |w| (w[0], w[1]));
    let v = t.course_1rot_window_um;
    let (v0, v1) = v.map_or(([0.0; 2], [0.0; 2]), |w| (w[0], w[1]));
    Float64MultiArray::vector(
        TRUTH_LAYOUT,
        vec![
            seq as f64,
            t.t_s,
            t.position_um[0],
            t.position_um[1],
            t.heading_rad,
            t.course_um_s[0],
            t.course_um_s[1],
            if w.is_some() { 1.0 } else { 0.0 },
            w0[0],
            w0[1],
            w1[0],
            w1[1],
            if t.collision { 1.0 } else { 0.0 },
            if t.clearance_um.is_finite() {
                t.clearance_um
            } else {
                -1.0
            },
            t.course_1rot_um_s[0],
            t.course_1rot_um_s[1],
            if v.is_some() { 1.0 } else { 0.0 },
            v0[0],
            v0[1],
            v1[0],
            v1[1],
            if t.wall_contact { 1.0 } else { 0.0 },
        ],
    )
}

/// The step and the truth sample of a `/helinav/rig/truth` message.
pub fn truth_of(m: &Float64MultiArray) -> Result<(u64, TruthSample), String> {
    let d = &m.data;
    if d.len() != TRUTH_LEN {
        return Err(format!("truth: {} values, expected {TRUTH_LEN}", d.len()));
    }
    let clearance = if d[13] == -1.0 { f64::INFINITY } else { d[13] };
    Ok((
        seq_of(d[0])?,
        TruthSample {
            t_s: d[1],
            position_um: [d[2], d[3]],
            heading_rad: d[4],
            course_um_s: [d[5], d[6]],
            course_window_um: (d[7] != 0.0).then_some([[d[8], d[9]], [d[10], d[11]]]),
            collision: d[12] != 0.0,
            wall_contact: d[21] != 0.0,
            clearance_um: clearance,
            course_1rot_um_s: [d[14], d[15]],
            course_1rot_window_um: (d[16] != 0.0).then_some([[d[17], d[18]], [d[19], d[20]]]),
        },
    ))
}

/// The frame of an image, its camera info and the rig state (index, exact capture time, fill).
/// Errors name the inconsistent field.
pub fn frame_of(image: &Image, info: &CameraInfo, st: &RigState) -> Result<Frame, String> {
    if image.encoding != "mono8" {
        return Err(format!(
            "image.encoding: {:?}, expected mono8",
            image.encoding
        ));
    }
    let (w, h) = (image.width, image.height);
    if image.step != w || image.data.len() != w as usize * h as usize {
        return Err(format!(
            "image: step {} and {} bytes do not fit {w}×{h} mono8",
            image.step,
            image.data.len()
        ));
    }
    let window = GrayImage::from_raw(w, h, image.data.clone())
        .ok_or_else(|| "image: data does not fit width × height".to_string())?;
    if info.binning_x != info.binning_y {
        return Err(format!(
            "camera_info.binning: {}×{} (helinav bins square blocks)",
            info.binning_x, info.binning_y
        ));
    }
    Ok(Frame {
        index: st.frame_index.max(0) as u64,
        t_s: st.frame_t_s,
        content: FrameContent::Image(ImageFrame {
            width_px: info.width,
            height_px: info.height,
            origin_px: (info.roi.x_offset, info.roi.y_offset),
            window,
            fill: st.fill,
            binning: info.binning_x.max(1),
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use helinav_rosmsg::convert::camera_msgs;

    #[test]
    fn rig_protocol_vectors_carry_f64_exactly() {
        let p = FieldProgram {
            t0_s: 1.0 / 3.0,
            phase0_rad: -2.5e-7,
            frequency_hz: 8.000000000000002,
            cos_a: std::array::from_fn(|k| (k as f64 + 0.1).sqrt()),
            sin_a: std::array::from_fn(|k| -(k as f64).exp()),
            offset_a: std::array::from_fn(|k| if k == 3 { 1.25 } else { 1e-9 * k as f64 }),
        };
        assert_eq!(program_of(&program_msg(42, &p)).unwrap(), (42, p));
        for r in [
            CaptureRequest::Full,
            CaptureRequest::Binned { factor: 4 },
            CaptureRequest::Window {
                origin_px: (17, 300),
                size_px: (64, 48),
            },
        ] {
            assert_eq!(capture_of(&capture_msg(7, &r)).unwrap(), (7, r));
        }
        let t = TruthSample {
            t_s: 0.1,
            position_um: [1.0 / 7.0, 2.0],
            heading_rad: 3.0,
            course_um_s: [4.0, -5.0],
            course_window_um: Some([[6.0, 7.0], [8.0, 9.0]]),
            course_1rot_um_s: [-0.5, 1.0 / 3.0],
            course_1rot_window_um: Some([[10.0, 11.0], [12.0, 13.5]]),
            collision: true,
            wall_contact: true,
            clearance_um: f64::INFINITY,
        };
        assert_eq!(truth_of(&truth_msg(3, &t)).unwrap(), (3, t));
        let bad = Float64MultiArray::vector("x", vec![1.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(capture_of(&bad).unwrap_err().contains("seq"));
    }

    #[test]
    fn a_binned_window_survives_image_and_camera_info() {
        let win = GrayImage::from_fn(5, 3, |i, j| image::Luma([(i * 10 + j) as u8]));
        let f = Frame {
            index: 9,
            t_s: 0.3,
            content: FrameContent::Image(ImageFrame {
                width_px: 640,
                height_px: 480,
                origin_px: (8, 12),
                window: win.clone(),
                fill: 201,
                binning: 2,
            }),
        };
        let FrameContent::Image(im) = &f.content else {
            unreachable!("an image frame");
        };
        let (img, info) = camera_msgs(f.t_s, im);
        assert_eq!((info.roi.width, info.roi.height), (10, 6));
        let st = RigState {
            seq: 1,
            plant_time_s: 0.3,
            frame_index: 9,
            frame_t_s: 0.3,
            fill: 201,
            lost: false,
        };
        let g = frame_of(&img, &info, &st).unwrap();
        let (FrameContent::Image(a), FrameContent::Image(b)) = (&f.content, &g.content) else {
            panic!("image frames");
        };
        assert_eq!(a.window, b.window);
        assert_eq!(
            (a.origin_px, a.binning, a.fill, a.width_px, a.height_px),
            (b.origin_px, b.binning, b.fill, b.width_px, b.height_px)
        );
        assert_eq!((g.index, g.t_s), (9, 0.3));
    }
}
