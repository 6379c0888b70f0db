//! A driver for a real rig, as a skeleton: what helinav needs from the hardware, and how the
//! navigation supervisor is wired to it.
//!
//! helinav talks to a rig only through the `Plant` boundary (docs/design.md §1): coil currents
//! (or a field program to play) go down, timestamped camera frames come up, and the supervisor
//! asks the camera for a full frame, a binned scan or a window. A lab implements two small
//! traits for its own hardware, [`Camera`] (its camera SDK) and [`Amplifier`] (its current
//! amplifiers), and [`LabRig`] turns them into a `Plant` + `Rig` that `run_navigation` drives.
//!
//! So that this example runs anywhere, both traits are implemented here by the digital twin
//! (`SimCamera`, `SimAmplifier`, sharing one `Twin`): replace them by your SDK calls. Run with
//!
//! ```sh
//! cargo run --release -p helinav-harness --example rig_driver -- scenarios/popup.toml
//! ```

use helinav_actuation::FieldProgram;
use helinav_core::{CaptureRequest, Frame, FrameContent, ImageFrame, Plant, PlantError};
use helinav_harness::twin_rig::{TwinTruth, twin_config};
use helinav_scenario::Scenario;
use helinav_supervisor::navigate::{NavSettings, run_navigation};
use helinav_supervisor::{LoopParts, Rig, TruthProbe, TruthSample};
use helinav_twin::Twin;
use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;

/// What helinav needs from a camera: one exposure per frame period, of the part of the sensor
/// last asked for, with its capture time on the rig's clock.
pub trait Camera {
    /// Sets what the next exposures hold (full frame, binned scan or window).
    fn set_capture(&mut self, req: CaptureRequest) -> Result<(), String>;
    /// Waits for the next exposure: capture time (s) and the image (or `None` if it was lost).
    fn grab(&mut self) -> Result<(f64, Option<ImageFrame>), String>;
    /// The rig's clock now, s (the camera's timestamp counter): later than the last capture
    /// time by the camera's latency.
    fn clock_s(&self) -> f64;
}

/// What helinav needs from the coil amplifiers: currents to hold, or a rotating-field program
/// to play until the next one (the amplifier's waveform generator, or a real-time loop that
/// evaluates `FieldProgram::currents_at`).
pub trait Amplifier {
    /// Number of coils.
    fn coils(&self) -> usize;
    /// Holds these currents, A.
    fn hold(&mut self, currents_a: &[f64]) -> Result<(), String>;
    /// Plays `program` from its `t0_s` until the next call.
    fn play(&mut self, program: &FieldProgram) -> Result<(), String>;
}

/// A rig made of a camera and an amplifier: the `Plant` (and `Rig`) that helinav drives.
pub struct LabRig<C: Camera, A: Amplifier> {
    camera: C,
    amplifier: A,
    frames: u64,
}

impl<C: Camera, A: Amplifier> Plant for LabRig<C, A> {
    fn coil_count(&self) -> usize {
        self.amplifier.coils()
    }
    fn command(&mut self, currents_a: &[f64]) -> Result<(), PlantError> {
        if currents_a.len() != self.amplifier.coils() || currents_a.iter().any(|a| !a.is_finite()) {
            return Err(PlantError::BadCommand(format!("{currents_a:?}")));
        }
        self.amplifier.hold(currents_a).map_err(PlantError::Stopped)
    }
    fn next_frame(&mut self) -> Result<Frame, PlantError> {
        let (t_s, image) = self.camera.grab().map_err(PlantError::Stopped)?;
        let frame = Frame {
            index: self.frames,
            t_s,
            content: image.map_or(FrameContent::Lost, FrameContent::Image),
        };
        self.frames += 1;
        Ok(frame)
    }
    fn time_s(&self) -> f64 {
        self.camera.clock_s()
    }
    fn request_capture(&mut self, req: CaptureRequest) -> Result<(), PlantError> {
        self.camera.set_capture(req).map_err(PlantError::BadCommand)
    }
}

impl<C: Camera, A: Amplifier> Rig for LabRig<C, A> {
    fn command_program(&mut self, program: &FieldProgram) -> Result<(), PlantError> {
        self.amplifier.play(program).map_err(PlantError::Stopped)
    }
}

// ---- Stand-ins for the SDKs: the digital twin, so that the example runs. ----

/// The twin's camera.
struct SimCamera(Rc<RefCell<Twin>>);
/// The twin's coils.
struct SimAmplifier(Rc<RefCell<Twin>>);

impl Camera for SimCamera {
    fn set_capture(&mut self, req: CaptureRequest) -> Result<(), String> {
        self.0
            .borrow_mut()
            .request_capture(req)
            .map_err(|e| e.to_string())
    }
    fn grab(&mut self) -> Result<(f64, Option<ImageFrame>), String> {
        // On the twin, grabbing a frame advances the simulation by one frame period.
        let f = self
            .0
            .borrow_mut()
            .next_frame()
            .map_err(|e| e.to_string())?;
        match f.content {
            FrameContent::Image(img) => Ok((f.t_s, Some(img))),
            FrameContent::Lost => Ok((f.t_s, None)),
            FrameContent::Pose(_) => Err("the example needs camera.sensor = \"vision\"".into()),
        }
    }
    fn clock_s(&self) -> f64 {
        self.0.borrow().time_s()
    }
}

impl Amplifier for SimAmplifier {
    fn coils(&self) -> usize {
        self.0.borrow().coil_count()
    }
    fn hold(&mut self, currents_a: &[f64]) -> Result<(), String> {
        self.0
            .borrow_mut()
            .command(currents_a)
            .map_err(|e| e.to_string())
    }
    fn play(&mut self, program: &FieldProgram) -> Result<(), String> {
        Twin::command_program(&mut self.0.borrow_mut(), program).map_err(|e| e.to_string())
    }
}

/// The metrics' ground truth. A real rig has none: give `run_navigation` a probe that reads an
/// independent measurement (a second camera, say), or the tracker's estimate, and read its
/// metrics accordingly. Here it is the twin's truth.
struct SimTruth {
    twin: Rc<RefCell<Twin>>,
    inner: TwinTruth,
}

impl<C: Camera, A: Amplifier> TruthProbe<LabRig<C, A>> for SimTruth {
    fn sample(&mut self, _rig: &LabRig<C, A>) -> TruthSample {
        self.inner.sample_twin(&self.twin.borrow())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "scenarios/popup.toml".to_string());
    let sc = Scenario::load(Path::new(&path))?;
    let settings = NavSettings::from_scenario(&sc, false)?;
    let twin = Rc::new(RefCell::new(Twin::new(twin_config(&sc, sc.seed)?)?));
    let mut rig = LabRig {
        camera: SimCamera(twin.clone()),
        amplifier: SimAmplifier(twin.clone()),
        frames: 0,
    };
    let mut probe = SimTruth {
        twin,
        inner: TwinTruth::new(),
    };
    // The controller's side: the nominal coil model, the tracker, the path follower.
    let mut parts = LoopParts::from_scenario(&sc)?;
    let out = run_navigation(
        &mut rig,
        &mut probe,
        &mut parts.tracker,
        parts.controller.as_mut(),
        &parts.coils,
        &settings,
    )?;
    let m = &out.metrics;
    println!(
        "{}: reached {}, {} collisions, mean |E_d| {:.2} µm, {} emergencies, {:.1} s",
        sc.name, m.reached_goal, m.collisions, m.mean_error_um, m.emergencies, m.time_s
    );
    Ok(())
}
