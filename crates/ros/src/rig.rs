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
use helinav_actuation::FieldProgram;
use helinav_core::{CaptureRequest, FrameContent, Plant};
use helinav_harness::twin_rig::TwinTruth;
use helinav_rosmsg::convert::{CAMERA_FRAME, camera_msgs};
use helinav_rosmsg::{CameraInfo, Clock, Float64MultiArray, Header, Image, Time};
use helinav_twin::Twin;
use ros2_client::{Node, Publisher, Subscription};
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
    twin: Twin,
    idle_exit_s: Option<f64>,
    keep_going: &dyn Fn() -> bool,
) -> Result<RigSummary, RosError> {
    let mut rig = RigServer {
        ports: RigPorts::open(&mut node)?,
        twin,
        probe: TwinTruth::new(),
        programs: BTreeMap::new(),
        captures: BTreeMap::new(),
        next: 1,
        sum: RigSummary::default(),
        last_session: None,
        debug: std::env::var_os("HELINAV_ROS_DEBUG").is_some(),
    };
    let mut last_step: Option<Instant> = None;
    while keep_going() {
        rig.receive();
        let mut progressed = false;
        if rig.sync_requested() {
            rig.answer_sync()?;
            progressed = true;
        }
        while let Some((seq, p, r)) = rig.take_step() {
            if !rig.play_step(seq, &p, r)? {
                break;
            }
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
    rig.sum.faults = rig.twin.fault_counts();
    rig.sum.safety = rig.twin.safety_counts();
    Ok(rig.sum)
}

/// The rig protocol's topics as the rig node uses them: the navigator's requests in, the
/// frame, truth, currents, state and `/clock` out.
struct RigPorts {
    program_sub: Subscription<Float64MultiArray>,
    capture_sub: Subscription<Float64MultiArray>,
    image_pub: Publisher<Image>,
    info_pub: Publisher<CameraInfo>,
    state_pub: Publisher<Float64MultiArray>,
    currents_pub: Publisher<Float64MultiArray>,
    truth_pub: Publisher<Float64MultiArray>,
    clock_pub: Publisher<Clock>,
}

impl RigPorts {
    /// Subscribes and advertises on `n` (protocol QoS; `/clock` with the state QoS).
    fn open(n: &mut Node) -> Result<Self, RosError> {
        let pq = protocol_qos();
        Ok(RigPorts {
            program_sub: subscription(n, topics::RIG_PROGRAM, &pq)?,
            capture_sub: subscription(n, topics::RIG_CAPTURE, &pq)?,
            image_pub: publisher(n, topics::RIG_IMAGE, &pq)?,
            info_pub: publisher(n, topics::RIG_CAMERA_INFO, &pq)?,
            state_pub: publisher(n, topics::RIG_STATE, &pq)?,
            currents_pub: publisher(n, topics::RIG_CURRENTS, &pq)?,
            truth_pub: publisher(n, topics::RIG_TRUTH, &pq)?,
            clock_pub: publisher(n, topics::CLOCK, &state_qos())?,
        })
    }
}

/// The rig node between messages: the twin, the requests received per step and not yet
/// played, the next step to play and what it has done so far.
struct RigServer {
    ports: RigPorts,
    twin: Twin,
    probe: TwinTruth,
    programs: BTreeMap<u64, FieldProgram>,
    captures: BTreeMap<u64, CaptureRequest>,
    /// The next step to play (1 after a sync).
    next: u64,
    sum: RigSummary,
    /// The session of the last sync (its program's `t0_s`).
    last_session: Option<f64>,
    /// `HELINAV_ROS_DEBUG` is set: log syncs and steps to stderr.
    debug: bool,
}

impl RigServer {
    /// Takes the field programs and capture requests that arrived, by step; the messages that
    /// cannot be decoded go to the summary's errors.
    fn receive(&mut self) {
        let mut errs = Vec::new();
        for m in drain(&self.ports.program_sub, &mut errs) {
            match program_of(&m) {
                Ok((s, p)) => {
                    self.programs.insert(s, p);
                }
                Err(e) => errs.push(e),
            }
        }
        for m in drain(&self.ports.capture_sub, &mut errs) {
            match capture_of(&m) {
                Ok((s, r)) => {
                    self.captures.insert(s, r);
                }
                Err(e) => errs.push(e),
            }
        }
        self.sum.errors.extend(errs);
    }

    /// Both halves of a sync (step 0) have arrived.
    fn sync_requested(&self) -> bool {
        self.programs.contains_key(&0) && self.captures.contains_key(&0)
    }

    /// Sync: answer without advancing. A new session (a new navigator: the program's t0_s
    /// carries its id) drops what an earlier one left pending and counts from step 1 again; a
    /// repeated sync of the same session (DDS may deliver the retries late) is answered again
    /// and changes nothing.
    fn answer_sync(&mut self) -> Result<(), RosError> {
        let session = self.programs.remove(&0).map(|p| p.t0_s);
        self.captures.remove(&0);
        if session != self.last_session {
            self.last_session = session;
            self.programs.clear();
            self.captures.clear();
            self.next = 1;
        }
        if self.debug {
            eprintln!("rig: sync (session {session:?}), next step {}", self.next);
        }
        let ports = &self.ports;
        let t = self.twin.time_s();
        let truth = self.probe.sample_twin(&self.twin);
        let header = Header::new(t, CAMERA_FRAME);
        send(
            &ports.image_pub,
            Image {
                header: header.clone(),
                encoding: "mono8".into(),
                ..Image::default()
            },
            topics::RIG_IMAGE,
        )?;
        send(
            &ports.info_pub,
            CameraInfo {
                header,
                ..CameraInfo::default()
            },
            topics::RIG_CAMERA_INFO,
        )?;
        send(&ports.truth_pub, truth_msg(0, &truth), topics::RIG_TRUTH)?;
        send(
            &ports.currents_pub,
            currents_msg(0, &self.twin),
            topics::RIG_CURRENTS,
        )?;
        let st = RigState {
            seq: 0,
            plant_time_s: t,
            frame_index: -1,
            frame_t_s: t,
            fill: 255,
            lost: true,
        };
        send(&ports.state_pub, state_msg(&st), topics::RIG_STATE)?;
        self.sum.syncs += 1;
        Ok(())
    }

    /// The next step's number, program and capture request, once both have arrived (taken
    /// out, and the next step counted on).
    fn take_step(&mut self) -> Option<(u64, FieldProgram, CaptureRequest)> {
        if !(self.programs.contains_key(&self.next) && self.captures.contains_key(&self.next)) {
            return None;
        }
        let (Some(p), Some(r)) = (
            self.programs.remove(&self.next),
            self.captures.remove(&self.next),
        ) else {
            return None;
        };
        let seq = self.next;
        self.next += 1;
        Some((seq, p, r))
    }

    /// Plays step `seq`: the capture request `r` and program `p` for one camera period, then
    /// publishes its frame, truth, currents, state and `/clock`. `Ok(false)` when the twin gave
    /// no frame (the error goes to the summary): the steps stop for this round.
    fn play_step(
        &mut self,
        seq: u64,
        p: &FieldProgram,
        r: CaptureRequest,
    ) -> Result<bool, RosError> {
        if self.debug {
            eprintln!("rig: step {seq} {r:?}");
        }
        let twin = &mut self.twin;
        let errors = &mut self.sum.errors;
        if let Err(e) = twin.request_capture(r) {
            errors.push(format!("step {seq}: capture_request: {e}"));
            let _ = twin.request_capture(CaptureRequest::Full);
        }
        if let Err(e) = twin.command_program(p) {
            errors.push(format!("step {seq}: coil_program: {e}"));
        }
        let frame = match twin.next_frame() {
            Ok(f) => f,
            Err(e) => {
                errors.push(format!("step {seq}: {e}"));
                return Ok(false);
            }
        };
        let truth = self.probe.sample_twin(twin);
        let ports = &self.ports;
        let (fill, lost) = match &frame.content {
            FrameContent::Image(im) => {
                let (img, info) = camera_msgs(frame.t_s, im);
                send(&ports.image_pub, img, topics::RIG_IMAGE)?;
                send(&ports.info_pub, info, topics::RIG_CAMERA_INFO)?;
                (im.fill, false)
            }
            _ => (255, true),
        };
        send(&ports.truth_pub, truth_msg(seq, &truth), topics::RIG_TRUTH)?;
        send(
            &ports.currents_pub,
            currents_msg(seq, twin),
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
        send(&ports.state_pub, state_msg(&st), topics::RIG_STATE)?;
        let _ = send(
            &ports.clock_pub,
            Clock {
                clock: Time::from_secs(twin.time_s()),
            },
            topics::CLOCK,
        );
        self.sum.steps += 1;
        Ok(true)
    }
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
