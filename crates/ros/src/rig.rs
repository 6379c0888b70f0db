//! The rig-side node: the digital twin behind the rig protocol (what a hardware driver would
//! be; docs/ros.md "The rig protocol", "A real rig"). Each step n it takes the capture
//! request and the field program for n, plays the program for one camera period (the twin's
//! physics and camera latency model), and publishes the frame (`sensor_msgs/Image` +
//! `sensor_msgs/CameraInfo`), the truth (for the metrics only), the measured coil currents,
//! the state (exact clocks) and `/clock`. Step 0 (sync) is answered without advancing.

use crate::node::{
    RosError, drain, protocol_qos, publisher, send, state_qos, subscription, topics,
};
use crate::protocol::{CURRENTS_LAYOUT, RigState, capture_of, program_of, state_msg, truth_msg};
use helinav_core::{CaptureRequest, FrameContent, Plant};
use helinav_harness::twin_rig::TwinTruth;
use helinav_rosmsg::convert::{CAMERA_FRAME, camera_msgs};
use helinav_rosmsg::{CameraInfo, Clock, Float64MultiArray, Header, Image, Time};
use helinav_supervisor::TruthProbe;
use helinav_twin::Twin;
use ros2_client::Node;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// What a rig node did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RigSummary {
    /// Steps advanced (camera periods).
    pub steps: u64,
    /// Sync requests answered.
    pub syncs: u64,
    /// Messages that could not be decoded or applied (each names its topic).
    pub errors: Vec<String>,
    /// The faults the twin injected (the scenario's `[faults]`).
    pub faults: helinav_core::rig_spec::FaultCounts,
    /// The twin's safety monitor: limit, NaN, watchdog and workspace checks of every step.
    pub safety: helinav_core::rig_spec::SafetyCounts,
}

/// Serves the rig protocol with `twin` on `node` until `keep_going` returns false (checked
/// between messages) or, with `idle_exit_s`, until no step arrived for that long after the
/// first step (wall clock).
pub fn serve_twin(
    mut node: Node,
    mut twin: Twin,
    idle_exit_s: Option<f64>,
    keep_going: &dyn Fn() -> bool,
) -> Result<RigSummary, RosError> {
    let pq = protocol_qos();
    let n = &mut node;
    let program_sub = subscription::<Float64MultiArray>(n, topics::RIG_PROGRAM, &pq)?;
    let capture_sub = subscription::<Float64MultiArray>(n, topics::RIG_CAPTURE, &pq)?;
    let image_pub = publisher::<Image>(n, topics::RIG_IMAGE, &pq)?;
    let info_pub = publisher::<CameraInfo>(n, topics::RIG_CAMERA_INFO, &pq)?;
    let state_pub = publisher::<Float64MultiArray>(n, topics::RIG_STATE, &pq)?;
    let currents_pub = publisher::<Float64MultiArray>(n, topics::RIG_CURRENTS, &pq)?;
    let truth_pub = publisher::<Float64MultiArray>(n, topics::RIG_TRUTH, &pq)?;
    let clock_pub = publisher::<Clock>(n, topics::CLOCK, &state_qos())?;
    let mut probe = TwinTruth::new();
    let mut programs = BTreeMap::new();
    let mut captures = BTreeMap::new();
    let mut next = 1u64;
    let mut sum = RigSummary::default();
    let mut last_step: Option<Instant> = None;
    let mut last_session: Option<f64> = None;
    let debug = std::env::var_os("HELINAV_ROS_DEBUG").is_some();
    while keep_going() {
        let mut errs = Vec::new();
        for m in drain(&program_sub, &mut errs) {
            match program_of(&m) {
                Ok((s, p)) => {
                    programs.insert(s, p);
                }
                Err(e) => errs.push(e),
            }
        }
        for m in drain(&capture_sub, &mut errs) {
            match capture_of(&m) {
                Ok((s, r)) => {
                    captures.insert(s, r);
                }
                Err(e) => errs.push(e),
            }
        }
        sum.errors.extend(errs);
        let mut progressed = false;
        if programs.contains_key(&0) && captures.contains_key(&0) {
            // Sync: answer without advancing. A new session (a new navigator: the program's
            // t0_s carries its id) drops what an earlier one left pending and counts from
            // step 1 again; a repeated sync of the same session (DDS may deliver the retries
            // late) is answered again and changes nothing.
            let session = programs.remove(&0).map(|p| p.t0_s);
            captures.remove(&0);
            if session != last_session {
                last_session = session;
                programs.clear();
                captures.clear();
                next = 1;
            }
            if debug {
                eprintln!("rig: sync (session {session:?}), next step {next}");
            }
            let t = twin.time_s();
            let truth = probe.sample(&twin);
            let header = Header::new(t, CAMERA_FRAME);
            send(
                &image_pub,
                Image {
                    header: header.clone(),
                    encoding: "mono8".into(),
                    ..Image::default()
                },
                topics::RIG_IMAGE,
            )?;
            send(
                &info_pub,
                CameraInfo {
                    header,
                    ..CameraInfo::default()
                },
                topics::RIG_CAMERA_INFO,
            )?;
            send(&truth_pub, truth_msg(0, &truth), topics::RIG_TRUTH)?;
            send(&currents_pub, currents_msg(0, &twin), topics::RIG_CURRENTS)?;
            let st = RigState {
                seq: 0,
                plant_time_s: t,
                frame_index: -1,
                frame_t_s: t,
                fill: 255,
                lost: true,
            };
            send(&state_pub, state_msg(&st), topics::RIG_STATE)?;
            sum.syncs += 1;
            progressed = true;
        }
        while programs.contains_key(&next) && captures.contains_key(&next) {
            let (Some(p), Some(r)) = (programs.remove(&next), captures.remove(&next)) else {
                break;
            };
            let seq = next;
            next += 1;
            if debug {
                eprintln!("rig: step {seq} {r:?}");
            }
            if let Err(e) = twin.request_capture(r) {
                sum.errors.push(format!("step {seq}: capture_request: {e}"));
                let _ = twin.request_capture(CaptureRequest::Full);
            }
            if let Err(e) = twin.command_program(&p) {
                sum.errors.push(format!("step {seq}: coil_program: {e}"));
            }
            let frame = match twin.next_frame() {
                Ok(f) => f,
                Err(e) => {
                    sum.errors.push(format!("step {seq}: {e}"));
                    break;
                }
            };
            let truth = probe.sample(&twin);
            let (fill, lost) = match &frame.content {
                FrameContent::Image(im) => {
                    let (img, info) = camera_msgs(frame.t_s, im);
                    send(&image_pub, img, topics::RIG_IMAGE)?;
                    send(&info_pub, info, topics::RIG_CAMERA_INFO)?;
                    (im.fill, false)
                }
                _ => (255, true),
            };
            send(&truth_pub, truth_msg(seq, &truth), topics::RIG_TRUTH)?;
            send(
                &currents_pub,
                currents_msg(seq, &twin),
                topics::RIG_CURRENTS,
            )?;
            let st = RigState {
                seq,
                plant_time_s: twin.time_s(),
                frame_index: frame.index as i64,
                frame_t_s: frame.t_s,
                fill,
                lost,
            };
            send(&state_pub, state_msg(&st), topics::RIG_STATE)?;
            let _ = send(
                &clock_pub,
                Clock {
                    clock: Time::from_secs(twin.time_s()),
                },
                topics::CLOCK,
            );
            sum.steps += 1;
            last_step = Some(Instant::now());
            progressed = true;
        }
        if let (Some(limit), Some(t)) = (idle_exit_s, last_step)
            && t.elapsed().as_secs_f64() > limit
        {
            break;
        }
        if !progressed {
            std::thread::sleep(Duration::from_micros(200));
        }
    }
    sum.faults = twin.fault_counts();
    sum.safety = twin.safety_counts();
    Ok(sum)
}

/// `/helinav/rig/measured_currents` for step `seq`: what the twin's current monitor reported
/// for the step's period (`Plant::measured_currents_a`: each coil's mean current over the
/// frame period, with the monitor's noise), A; before the first period, the coils' currents.
fn currents_msg(seq: u64, twin: &Twin) -> Float64MultiArray {
    let mut d = vec![seq as f64];
    match twin.measured_currents_a() {
        Some(m) => d.extend_from_slice(&m),
        None => d.extend_from_slice(&twin.truth().currents_a),
    }
    Float64MultiArray::vector(CURRENTS_LAYOUT, d)
}
