//! [`RosPlant`]: the [`Plant`] (and [`Rig`]) boundary of docs/design.md §1 over ROS 2 topics,
//! driving a rig node (the twin's `helinav ros rig`, or a hardware driver that speaks the same
//! protocol) in lockstep (docs/ros.md, "The rig protocol"):
//!
//! ```text
//! step n:  navigate ── capture_request[n], coil_program[n] ──► rig
//!          rig: apply both, advance one camera period (the twin: its physics and its camera
//!               latency model), capture
//!          rig ── image, camera_info (if a frame), truth[n], measured_currents[n], state[n] ──► navigate
//! ```
//!
//! Step 0 is the sync: the rig answers without advancing (its clock, its truth, an empty image),
//! which also proves every topic matched; it is repeated until the answer arrives (DDS drops
//! what is written before a reader matched). The rig advances only on a step, so simulated time
//! never runs while a message is in flight: the transport adds no latency to simulated time,
//! and the twin's camera latency model is the only latency, exactly as in process. Every
//! number the loop reads crosses as an f64 (the rig state carries the exact clocks beside the
//! nanosecond header stamps), so a run over ROS equals the in-process run.

use crate::node::{
    RosError, drain, map_qos, protocol_qos, publisher, send, state_qos, subscription, topics,
};
use crate::protocol::{
    COMMANDED_LAYOUT, RigState, capture_msg, frame_of, program_msg, state_of, truth_of,
};
use helinav_actuation::{COIL_COUNT, FieldProgram};
use helinav_core::{CaptureRequest, Frame, FrameContent, Plant, PlantError, Vec2};
use helinav_rosmsg::convert;
use helinav_rosmsg::{
    CameraInfo, DiagnosticArray, DiagnosticStatus, Empty, Float64MultiArray, Image, KeyValue,
    OccupancyGrid, Path, PoseStamped, Time,
};
use helinav_supervisor::navigate::NavReport;
use helinav_supervisor::{Rig, TruthProbe, TruthSample};
use ros2_client::{Node, Publisher, Subscription};
use std::collections::{BTreeMap, VecDeque};
use std::time::{Duration, Instant};

/// How a [`RosPlant`] talks to its rig.
#[derive(Debug, Clone)]
pub struct RosPlantConfig {
    /// Full sensor width and height, px (to check capture requests before sending them).
    pub sensor_px: (u32, u32),
    /// Wait for the rig's truth topic each step (a simulated rig); a real rig has none, and
    /// the metrics then read the last truth received (none: zeros, documented in docs/ros.md).
    pub expect_truth: bool,
    /// Longest wait for one step's answer, s (wall clock); then the plant reports `Stopped`.
    pub step_timeout_s: f64,
    /// Longest wait for the sync answer, s (wall clock).
    pub connect_timeout_s: f64,
    /// Publish the navigation topics (pose, plan, map, diagnostics, commanded currents).
    pub publish_navigation: bool,
}

impl Default for RosPlantConfig {
    fn default() -> Self {
        RosPlantConfig {
            sensor_px: (640, 480),
            expect_truth: true,
            step_timeout_s: 30.0,
            connect_timeout_s: 60.0,
            publish_navigation: true,
        }
    }
}

/// The navigation topics a `ros navigate` node publishes from the loop's reports.
struct NavOut {
    pose: Publisher<PoseStamped>,
    plan: Publisher<Path>,
    map: Publisher<OccupancyGrid>,
    diagnostics: Publisher<DiagnosticArray>,
    currents: Publisher<Float64MultiArray>,
    path_version: Option<u64>,
    map_version: Option<u64>,
}

/// A [`Plant`] over the rig protocol's ROS 2 topics (see the module docs).
pub struct RosPlant {
    node: Node,
    cfg: RosPlantConfig,
    program_pub: Publisher<Float64MultiArray>,
    capture_pub: Publisher<Float64MultiArray>,
    image_sub: Subscription<Image>,
    info_sub: Subscription<CameraInfo>,
    state_sub: Subscription<Float64MultiArray>,
    currents_sub: Subscription<Float64MultiArray>,
    truth_sub: Subscription<Float64MultiArray>,
    goal_sub: Subscription<PoseStamped>,
    stop_sub: Subscription<Empty>,
    out: Option<NavOut>,
    seq: u64,
    program: FieldProgram,
    capture: CaptureRequest,
    time_s: f64,
    measured: Option<Vec<f64>>,
    truth: Option<TruthSample>,
    images: VecDeque<Image>,
    infos: VecDeque<CameraInfo>,
    states: BTreeMap<u64, RigState>,
    currents: BTreeMap<u64, Vec<f64>>,
    truths: BTreeMap<u64, TruthSample>,
    goal: Option<Vec2>,
    stop: bool,
    errors: Vec<String>,
}

fn stopped(e: RosError) -> PlantError {
    PlantError::Stopped(e.to_string())
}

impl RosPlant {
    /// Makes the endpoints on `node` and syncs with the rig (step 0): returns when the rig
    /// has answered, or `Stopped` after `cfg.connect_timeout_s`.
    pub fn connect(mut node: Node, cfg: RosPlantConfig) -> Result<RosPlant, PlantError> {
        let pq = protocol_qos();
        let sq = state_qos();
        let n = &mut node;
        let out = if cfg.publish_navigation {
            Some(NavOut {
                pose: publisher(n, topics::POSE, &sq).map_err(stopped)?,
                plan: publisher(n, topics::PLAN, &sq).map_err(stopped)?,
                map: publisher(n, topics::MAP, &map_qos()).map_err(stopped)?,
                diagnostics: publisher(n, topics::DIAGNOSTICS, &sq).map_err(stopped)?,
                currents: publisher(n, topics::COIL_CURRENTS, &sq).map_err(stopped)?,
                path_version: None,
                map_version: None,
            })
        } else {
            None
        };
        let mut p = RosPlant {
            program_pub: publisher(n, topics::RIG_PROGRAM, &pq).map_err(stopped)?,
            capture_pub: publisher(n, topics::RIG_CAPTURE, &pq).map_err(stopped)?,
            image_sub: subscription(n, topics::RIG_IMAGE, &pq).map_err(stopped)?,
            info_sub: subscription(n, topics::RIG_CAMERA_INFO, &pq).map_err(stopped)?,
            state_sub: subscription(n, topics::RIG_STATE, &pq).map_err(stopped)?,
            currents_sub: subscription(n, topics::RIG_CURRENTS, &pq).map_err(stopped)?,
            truth_sub: subscription(n, topics::RIG_TRUTH, &pq).map_err(stopped)?,
            goal_sub: subscription(n, topics::GOAL, &sq).map_err(stopped)?,
            stop_sub: subscription(n, topics::STOP, &sq).map_err(stopped)?,
            out,
            node,
            cfg,
            seq: 0,
            program: FieldProgram::off(0.0),
            capture: CaptureRequest::Full,
            time_s: 0.0,
            measured: None,
            truth: None,
            images: VecDeque::new(),
            infos: VecDeque::new(),
            states: BTreeMap::new(),
            currents: BTreeMap::new(),
            truths: BTreeMap::new(),
            goal: None,
            stop: false,
            errors: Vec::new(),
        };
        p.sync()?;
        Ok(p)
    }

    /// The node (to add endpoints).
    pub fn node_mut(&mut self) -> &mut Node {
        &mut self.node
    }

    /// A goal received on `/helinav/goal` since the last call (µm), if any.
    pub fn take_goal(&mut self) -> Option<Vec2> {
        self.poll_commands();
        self.goal.take()
    }

    /// A stop received on `/helinav/stop` since the last call.
    pub fn take_stop(&mut self) -> bool {
        self.poll_commands();
        std::mem::take(&mut self.stop)
    }

    /// Waits (wall clock, at most `timeout_s`) for a goal on `/helinav/goal`, µm.
    pub fn wait_goal(&mut self, timeout_s: f64) -> Option<Vec2> {
        let t0 = Instant::now();
        loop {
            if let Some(g) = self.take_goal() {
                return Some(g);
            }
            if t0.elapsed().as_secs_f64() > timeout_s {
                return None;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// Read errors seen so far (a sample that did not decode), for the final report.
    pub fn errors(&self) -> &[String] {
        &self.errors
    }

    /// Publishes one diagnostics status (`level` 0 OK, 1 WARN, 2 ERROR) at sim time now.
    pub fn publish_status(&mut self, level: u8, message: &str, values: &[(&str, String)]) {
        let t = self.time_s;
        if let Some(o) = self.out.as_ref() {
            let _ = send(
                &o.diagnostics,
                diagnostics(t, level, message, values),
                topics::DIAGNOSTICS,
            );
        }
    }

    fn poll_commands(&mut self) {
        let mut errs = Vec::new();
        if let Some(g) = drain(&self.goal_sub, &mut errs).pop() {
            self.goal = Some(convert::pose_um(&g.pose).0);
        }
        if !drain(&self.stop_sub, &mut errs).is_empty() {
            self.stop = true;
        }
        self.errors.extend(errs);
    }

    /// Takes everything that has arrived from the rig into the step buffers.
    fn pump(&mut self) {
        let mut errs = Vec::new();
        for m in drain(&self.image_sub, &mut errs) {
            // The sync answer's empty image only proves the topic matched.
            if m.width > 0 && m.height > 0 {
                self.images.push_back(m);
            }
        }
        for m in drain(&self.info_sub, &mut errs) {
            if m.roi.width > 0 {
                self.infos.push_back(m);
            }
        }
        for m in drain(&self.state_sub, &mut errs) {
            match state_of(&m) {
                Ok(s) => {
                    self.states.insert(s.seq, s);
                }
                Err(e) => errs.push(e),
            }
        }
        for m in drain(&self.currents_sub, &mut errs) {
            match m.data.first() {
                Some(&s) if s >= 0.0 && s.fract() == 0.0 => {
                    self.currents.insert(s as u64, m.data[1..].to_vec());
                }
                _ => errs.push("measured_currents: no step number".into()),
            }
        }
        for m in drain(&self.truth_sub, &mut errs) {
            match truth_of(&m) {
                Ok((s, t)) => {
                    self.truths.insert(s, t);
                }
                Err(e) => errs.push(e),
            }
        }
        self.errors.extend(errs);
    }

    /// Has step `seq` been answered in full?
    fn answered(&self, seq: u64) -> bool {
        let Some(st) = self.states.get(&seq) else {
            return false;
        };
        let frame_ok = st.lost || (!self.images.is_empty() && !self.infos.is_empty());
        frame_ok
            && self.currents.contains_key(&seq)
            && (!self.cfg.expect_truth || self.truths.contains_key(&seq))
    }

    fn sync(&mut self) -> Result<(), PlantError> {
        let t0 = Instant::now();
        // The session id: tells the rig a new navigator from a late repeat of this sync.
        let session = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() as u64 % 1_000_000_007)
            ^ std::process::id() as u64;
        let hello = FieldProgram::off(session as f64);
        let mut last_send: Option<Instant> = None;
        loop {
            if last_send.is_none_or(|t| t.elapsed() > Duration::from_millis(250)) {
                send(
                    &self.capture_pub,
                    capture_msg(0, &CaptureRequest::Full),
                    topics::RIG_CAPTURE,
                )
                .map_err(stopped)?;
                send(
                    &self.program_pub,
                    program_msg(0, &hello),
                    topics::RIG_PROGRAM,
                )
                .map_err(stopped)?;
                last_send = Some(Instant::now());
            }
            self.pump();
            if self.answered(0) {
                break;
            }
            if t0.elapsed().as_secs_f64() > self.cfg.connect_timeout_s {
                return Err(PlantError::Stopped(format!(
                    "no rig answered on {} within {} s (is `helinav ros rig` running on the \
                     same ROS_DOMAIN_ID?)",
                    topics::RIG_STATE,
                    self.cfg.connect_timeout_s
                )));
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        self.finish_step(0);
        Ok(())
    }

    fn finish_step(&mut self, seq: u64) -> Option<Frame> {
        let st = self.states.remove(&seq)?;
        self.time_s = st.plant_time_s;
        self.measured = self.currents.remove(&seq);
        if let Some(t) = self.truths.remove(&seq) {
            self.truth = Some(t);
        }
        // Older answers (a repeated sync's) are stale.
        self.states.retain(|&k, _| k > seq);
        self.currents.retain(|&k, _| k > seq);
        self.truths.retain(|&k, _| k > seq);
        if seq == 0 {
            return None;
        }
        if st.lost {
            return Some(Frame {
                index: st.frame_index.max(0) as u64,
                t_s: st.frame_t_s,
                content: FrameContent::Lost,
            });
        }
        let stamp = Time::from_secs(st.frame_t_s);
        while self.images.front().is_some_and(|i| i.header.stamp != stamp) {
            self.images.pop_front();
        }
        while self.infos.front().is_some_and(|i| i.header.stamp != stamp) {
            self.infos.pop_front();
        }
        let (img, info) = (self.images.pop_front()?, self.infos.pop_front()?);
        match frame_of(&img, &info, &st) {
            Ok(f) => Some(f),
            Err(e) => {
                self.errors.push(e);
                Some(Frame {
                    index: st.frame_index.max(0) as u64,
                    t_s: st.frame_t_s,
                    content: FrameContent::Lost,
                })
            }
        }
    }

    fn publish_commanded(&self) {
        if let Some(o) = self.out.as_ref() {
            let i = self.program.currents_at(self.program.t0_s);
            let _ = send(
                &o.currents,
                Float64MultiArray::vector(COMMANDED_LAYOUT, i.to_vec()),
                topics::COIL_CURRENTS,
            );
        }
    }
}

/// A diagnostics array with one status named `helinav/navigate`.
pub fn diagnostics(
    t_s: f64,
    level: u8,
    message: &str,
    values: &[(&str, String)],
) -> DiagnosticArray {
    DiagnosticArray {
        header: convert::world_header(t_s),
        status: vec![DiagnosticStatus {
            level,
            name: "helinav/navigate".into(),
            message: message.into(),
            hardware_id: "helinav".into(),
            values: values
                .iter()
                .map(|(k, v)| KeyValue {
                    key: (*k).into(),
                    value: v.clone(),
                })
                .collect(),
        }],
    }
}

impl Plant for RosPlant {
    fn coil_count(&self) -> usize {
        COIL_COUNT
    }

    fn command(&mut self, currents_a: &[f64]) -> Result<(), PlantError> {
        helinav_core::plant::check_command(currents_a, COIL_COUNT)?;
        // Constant currents are a program of frequency 0.
        let mut p = FieldProgram::off(self.time_s);
        p.cos_a.copy_from_slice(currents_a);
        self.program = p;
        self.publish_commanded();
        Ok(())
    }

    fn next_frame(&mut self) -> Result<Frame, PlantError> {
        self.poll_commands();
        if self.stop || self.goal.is_some() {
            // Coils off for one frame, then hand back to the caller.
            self.program = FieldProgram::off(self.time_s);
        }
        self.seq += 1;
        let seq = self.seq;
        send(
            &self.capture_pub,
            capture_msg(seq, &self.capture),
            topics::RIG_CAPTURE,
        )
        .map_err(stopped)?;
        send(
            &self.program_pub,
            program_msg(seq, &self.program),
            topics::RIG_PROGRAM,
        )
        .map_err(stopped)?;
        if std::env::var_os("HELINAV_ROS_DEBUG").is_some() {
            eprintln!("navigate: sent step {seq} ({:?})", self.capture);
        }
        let t0 = Instant::now();
        loop {
            self.pump();
            if self.answered(seq) {
                break;
            }
            if t0.elapsed().as_secs_f64() > self.cfg.step_timeout_s {
                return Err(PlantError::Stopped(format!(
                    "the rig did not answer step {seq} within {} s",
                    self.cfg.step_timeout_s
                )));
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        let frame = self.finish_step(seq).ok_or_else(|| {
            PlantError::Stopped(format!("step {seq}: the rig's image did not arrive"))
        })?;
        if self.stop {
            return Err(PlantError::Stopped("stop command on /helinav/stop".into()));
        }
        if self.goal.is_some() {
            return Err(PlantError::Stopped("new goal on /helinav/goal".into()));
        }
        Ok(frame)
    }

    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn request_capture(&mut self, req: CaptureRequest) -> Result<(), PlantError> {
        let (w, h) = self.cfg.sensor_px;
        self.capture = req.clipped(w, h)?;
        Ok(())
    }

    fn measured_currents_a(&self) -> Option<Vec<f64>> {
        self.measured.clone()
    }
}

impl Rig for RosPlant {
    fn command_program(&mut self, program: &FieldProgram) -> Result<(), PlantError> {
        if !program.is_finite() {
            return Err(PlantError::BadCommand(
                "field program has a non-finite number".into(),
            ));
        }
        self.program = *program;
        self.publish_commanded();
        Ok(())
    }

    /// The rig node steps its simulation once per frame, when the supervisor's program for it
    /// arrives: its clock waits for the loop.
    fn lockstep(&self) -> bool {
        true
    }

    fn report(&mut self, r: &NavReport<'_>) {
        let Some(o) = self.out.as_mut() else { return };
        if let Some(p) = r.pose {
            let _ = send(
                &o.pose,
                convert::pose_stamped(r.frame_t_s, p.position_um, p.heading_rad),
                topics::POSE,
            );
        }
        if let Some(path) = r.path_um
            && o.path_version != Some(r.path_version)
        {
            o.path_version = Some(r.path_version);
            let _ = send(&o.plan, convert::path(r.t_s, path), topics::PLAN);
        }
        if o.map_version != Some(r.map_version) {
            o.map_version = Some(r.map_version);
            let g = r.map;
            let blocked = |c, row| if g.is_blocked(c, row) { 100 } else { 0 };
            let m = convert::occupancy_grid(r.t_s, g.width, g.height, g.cell_um, blocked);
            let _ = send(&o.map, m, topics::MAP);
        }
        let level = match r.mode.as_str() {
            "failed" | "safe-stop" => 2,
            "emergency" | "watchdog" => 1,
            _ => 0,
        };
        let _ = send(
            &o.diagnostics,
            diagnostics(
                r.t_s,
                level,
                r.mode.as_str(),
                &[
                    ("mode", r.mode.as_str().into()),
                    ("reason", r.reason.unwrap_or("").into()),
                    ("saturated", r.saturated.to_string()),
                    ("pose_valid", r.pose.is_some().to_string()),
                ],
            ),
            topics::DIAGNOSTICS,
        );
    }
}

/// The metrics' truth over ROS: the rig's `/helinav/rig/truth` sample of the last step (the
/// rig computes it with the twin's own probe, so the metrics equal the in-process ones).
#[derive(Debug, Clone, Copy, Default)]
pub struct RosTruth;

impl TruthProbe<RosPlant> for RosTruth {
    fn sample(&mut self, rig: &RosPlant) -> TruthSample {
        rig.truth.unwrap_or(TruthSample {
            t_s: rig.time_s,
            position_um: [0.0, 0.0],
            heading_rad: 0.0,
            course_um_s: [0.0, 0.0],
            course_window_um: None,
            course_1rot_um_s: [0.0, 0.0],
            course_1rot_window_um: None,
            collision: false,
            wall_contact: false,
            clearance_um: f64::INFINITY,
        })
    }
}
