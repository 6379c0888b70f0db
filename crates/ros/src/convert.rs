//! helinav's data ↔ ROS messages (docs/ros.md, "Conventions"): world frame `world` (x right,
//! y up in the dish plane, z out of it: docs/design.md §2), metres in ROS messages (µm × 10⁻⁶),
//! headings as a yaw quaternion about z, sim time in header stamps. The rig protocol's vector
//! messages (`std_msgs/Float64MultiArray`) carry f64 values exactly, so a lockstep run over
//! ROS sees the same numbers as in process.

use crate::msg::{
    CameraInfo, Float64MultiArray, Header, Image, MapMetaData, OccupancyGrid, Path, Point, Pose,
    PoseStamped, Quaternion, RegionOfInterest, Time,
};
use helinav_actuation::{COIL_COUNT, FieldProgram};
use helinav_core::{CaptureRequest, Frame, FrameContent, ImageFrame, Vec2};
use helinav_supervisor::TruthSample;
use image::GrayImage;

/// The world frame's `frame_id`.
pub const WORLD_FRAME: &str = "world";
/// The camera's `frame_id`.
pub const CAMERA_FRAME: &str = "camera";

/// µm → m.
pub fn um_to_m(um: f64) -> f64 {
    um * 1e-6
}

/// m → µm.
pub fn m_to_um(m: f64) -> f64 {
    m * 1e6
}

/// A header in the world frame at sim time `t_s` (s).
pub fn world_header(t_s: f64) -> Header {
    Header {
        stamp: Time::from_secs(t_s),
        frame_id: WORLD_FRAME.into(),
    }
}

/// The pose at `p_um` (µm) with heading `heading_rad` (rad, from +x towards +y): metres and
/// the yaw quaternion (0, 0, sin(ψ/2), cos(ψ/2)).
pub fn pose(p_um: Vec2, heading_rad: f64) -> Pose {
    let (s, c) = (0.5 * heading_rad).sin_cos();
    Pose {
        position: Point {
            x: um_to_m(p_um[0]),
            y: um_to_m(p_um[1]),
            z: 0.0,
        },
        orientation: Quaternion {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        },
    }
}

/// A stamped pose in the world frame at sim time `t_s` (s).
pub fn pose_stamped(t_s: f64, p_um: Vec2, heading_rad: f64) -> PoseStamped {
    PoseStamped {
        header: world_header(t_s),
        pose: pose(p_um, heading_rad),
    }
}

/// The position (µm) and yaw (rad, (−π, π]) of a pose: the inverse of [`pose`] for a rotation
/// about z (any other rotation is projected onto its yaw).
pub fn pose_um(p: &Pose) -> (Vec2, f64) {
    let q = &p.orientation;
    let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    ([m_to_um(p.position.x), m_to_um(p.position.y)], yaw)
}

/// A path through `points_um` (µm) at sim time `t_s` (s): each pose's heading is the
/// direction to the next point (the last repeats its predecessor's).
pub fn path(t_s: f64, points_um: &[Vec2]) -> Path {
    let n = points_um.len();
    let poses = (0..n)
        .map(|i| {
            let (a, b) = if i + 1 < n {
                (points_um[i], points_um[i + 1])
            } else if n >= 2 {
                (points_um[n - 2], points_um[n - 1])
            } else {
                (points_um[i], points_um[i])
            };
            let h = (b[1] - a[1]).atan2(b[0] - a[0]);
            pose_stamped(t_s, points_um[i], h)
        })
        .collect();
    Path {
        header: world_header(t_s),
        poses,
    }
}

/// The map as a ROS occupancy grid at sim time `t_s` (s): ROS row 0 is the bottom row (at the
/// origin, y = 0), helinav's row 0 the top one (docs/design.md §2), so ROS row j is helinav row
/// H − 1 − j; 100 = blocked, 0 = free; resolution in m/cell.
pub fn occupancy_grid(t_s: f64, g: &helinav_planning::OccupancyGrid) -> OccupancyGrid {
    let (w, h) = (g.width, g.height);
    let mut data = Vec::with_capacity(w as usize * h as usize);
    for j in 0..h {
        let r = h - 1 - j;
        for c in 0..w {
            data.push(if g.is_blocked(c, r) { 100 } else { 0 });
        }
    }
    OccupancyGrid {
        header: world_header(t_s),
        info: MapMetaData {
            map_load_time: Time::from_secs(t_s),
            resolution: um_to_m(g.cell_um) as f32,
            width: w,
            height: h,
            origin: pose([0.0, 0.0], 0.0),
        },
        data,
    }
}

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
course1_y_um_s,has_window1,v0_x_um,v0_y_um,v1_x_um,v1_y_um";

/// Number of values of a `/helinav/rig/truth` message.
const TRUTH_LEN: usize = 21;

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
            clearance_um: clearance,
            course_1rot_um_s: [d[14], d[15]],
            course_1rot_window_um: (d[16] != 0.0).then_some([[d[17], d[18]], [d[19], d[20]]]),
        },
    ))
}

/// A camera frame as `sensor_msgs/Image` (mono8, the captured window) and
/// `sensor_msgs/CameraInfo` (full sensor size, binning, the window as `roi` in full-sensor
/// pixels); both stamped with the capture time. `None` for a frame without an image.
pub fn frame_msgs(f: &Frame) -> Option<(Image, CameraInfo)> {
    let FrameContent::Image(im) = &f.content else {
        return None;
    };
    let header = Header {
        stamp: Time::from_secs(f.t_s),
        frame_id: CAMERA_FRAME.into(),
    };
    let (w, h) = (im.window.width(), im.window.height());
    let (cx, cy, cw, ch) = im.covered_px();
    let image = Image {
        header: header.clone(),
        height: h,
        width: w,
        encoding: "mono8".into(),
        is_bigendian: 0,
        step: w,
        data: im.window.as_raw().clone(),
    };
    let info = CameraInfo {
        header,
        height: im.height_px,
        width: im.width_px,
        distortion_model: String::new(),
        d: Vec::new(),
        k: [0.0; 9],
        r: [0.0; 9],
        p: [0.0; 12],
        binning_x: im.bin(),
        binning_y: im.bin(),
        roi: RegionOfInterest {
            x_offset: cx,
            y_offset: cy,
            height: ch,
            width: cw,
            do_rectify: false,
        },
    };
    Some((image, info))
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

    #[test]
    fn poses_round_trip_through_metres_and_the_yaw_quaternion() {
        for k in -7..=8 {
            let h = k as f64 * std::f64::consts::PI / 8.0;
            let p = pose([1234.5, -67.25], h);
            assert!((p.position.x - 1.2345e-3).abs() < 1e-18);
            let q = p.orientation;
            assert!((q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0).abs() < 1e-15);
            let (xy, yaw) = pose_um(&p);
            assert!((xy[0] - 1234.5).abs() < 1e-9 && (xy[1] + 67.25).abs() < 1e-9);
            // (−π, π]: −π comes back as π.
            let want = if k == -8 { std::f64::consts::PI } else { h };
            assert!((yaw - want).abs() < 1e-12, "{h} → {yaw}");
        }
    }

    #[test]
    fn occupancy_rows_are_flipped_to_ros_bottom_first_order() {
        // helinav row 0 is the top: "#.." blocks the top-left cell, x ∈ [0, 10], y ∈ [10, 20].
        let g = helinav_planning::OccupancyGrid::from_rows(&["#..", "..#"], 10.0).unwrap();
        let m = occupancy_grid(1.5, &g);
        assert_eq!((m.info.width, m.info.height), (3, 2));
        // ROS row 0 (y ∈ [0, 10]) is helinav's bottom row "..#".
        assert_eq!(m.data, vec![0, 0, 100, 100, 0, 0]);
        assert!((m.info.resolution - 1e-5).abs() < 1e-12);
        assert_eq!(
            m.header.stamp,
            Time {
                sec: 1,
                nanosec: 500_000_000
            }
        );
    }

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
        let (img, info) = frame_msgs(&f).unwrap();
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
