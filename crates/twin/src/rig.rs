//! The twin as a rig: the finger's commands drive the MuJoCo actuators, poses come at the camera's
//! frame rate (from frames rendered off-screen through the same ArUco tracker as the webcam's, or
//! MuJoCo's ground truth), and the clock is simulated time.

use vfm_core::{
    CameraShot, Clock, Finger, FingerTelemetry, FrameMarkers, FrameSchedule, NotTracked,
    PlanarPose, PoseReading, PoseSource, Rig, RigError, SceneGeometry, Spin, WorldView,
};
use vfm_vision::tracker::Observation;
use vfm_vision::Degradation;

use crate::camera::TwinTracking;
use crate::Twin;

/// How the twin's pose source sees the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PoseMode {
    /// The overhead camera rendered at 30 Hz, through the ArUco tracker (as on the real rig).
    Camera,
    /// MuJoCo's ground truth, sampled at the camera's frame times (separates control from vision
    /// error).
    Truth,
}

/// The twin behind the rig traits.
pub struct TwinRig {
    twin: Twin,
    mode: PoseMode,
    frame_hz: f64,
    /// Frames by step index from the rig's start, so each is taken at its control tick.
    schedule: FrameSchedule,
    latest: PoseReading,
    /// Readings captured but not yet delivered: a camera's latency in whole frames (a USB webcam
    /// delivers each frame at least a frame late: exposure, transfer, tracking).
    in_flight: std::collections::VecDeque<(PoseReading, FrameMarkers)>,
    /// The markers of the frame `latest` came from.
    latest_markers: Option<FrameMarkers>,
    latency_frames: usize,
    /// The camera on its own thread (with a delay of a frame or more): a frame is rendered and
    /// tracked while the physics steps to the tick it is delivered at.
    camera_thread: Option<crate::camera::CameraThread>,
    /// The last frame the camera thread delivered, for viewers.
    thread_shot: Option<crate::camera::CapturedFrame>,
    /// Controlled point on the object, in the object's frame (m): what the pose readings report.
    point_local_m: [f64; 2],
    tracking: Option<TwinTracking>,
    /// The model's geometry, derived once (viewers ask for it at every run's start).
    scene: std::sync::OnceLock<SceneGeometry>,
    /// Ball, pad and sleeve forces summed over the samples since the last frame, and their count.
    force_sums: [f64; 3],
    force_samples: u32,
    /// Their means over the last frame interval (N).
    frame_forces: Option<[f64; 3]>,
    /// MuJoCo's viewer watching the run (`--view`).
    view: Option<crate::view::LiveView>,
    /// Gaussian noise on ground-truth poses (`PoseMode::Truth`), per frame: σ per axis (m), σ of
    /// the yaw (rad), and its generator.
    truth_noise: Option<TruthNoise>,
}

/// A tracker's error as noise on ground-truth poses (a camera as noisy as the thesis' ArUco,
/// ~1.5 mm and 1°, without rendering).
struct TruthNoise {
    sigma_m: f64,
    sigma_yaw_rad: f64,
    rng: rand::rngs::StdRng,
}

/// Forces are sampled every this many physics steps (50 kHz / 8: 31 samples per 200 Hz period).
const FORCE_SAMPLE_EVERY_STEPS: u64 = 8;

impl TwinRig {
    /// A rig whose poses are MuJoCo's ground truth (`PoseMode::Truth`) or the camera's with the
    /// given realism (`PoseMode::Camera`, at the camera's 30 Hz whatever `frame_hz` says).
    pub fn new(twin: Twin, mode: PoseMode, frame_hz: f64, point_local_m: [f64; 2]) -> Self {
        Self::with_camera(twin, mode, frame_hz, point_local_m, Degradation::WEBCAM, 1)
            .expect("the twin's camera builds")
    }

    pub fn with_camera(
        twin: Twin,
        mode: PoseMode,
        frame_hz: f64,
        point_local_m: [f64; 2],
        degradation: Degradation,
        seed: u64,
    ) -> Result<Self, RigError> {
        let now = twin.sim_time_s();
        let tracking = match mode {
            PoseMode::Camera => {
                Some(TwinTracking::new(&twin, degradation, seed).map_err(RigError::backend)?)
            }
            PoseMode::Truth => None,
        };
        let frame_hz = if mode == PoseMode::Camera {
            crate::camera::CAMERA_RATE_HZ
        } else {
            frame_hz
        };
        let mut rig = Self {
            schedule: FrameSchedule::new(now, twin.timestep_s(), 1.0 / frame_hz),
            twin,
            mode,
            frame_hz,
            latest: PoseReading::NotTracked {
                stamp_s: now,
                reason: NotTracked::NoFrame,
            },
            in_flight: std::collections::VecDeque::new(),
            latest_markers: None,
            latency_frames: 0,
            camera_thread: None,
            thread_shot: None,
            point_local_m,
            tracking,
            scene: std::sync::OnceLock::new(),
            force_sums: [0.0; 3],
            force_samples: 0,
            frame_forces: None,
            view: None,
            truth_noise: None,
        };
        rig.capture_frame()?;
        Ok(rig)
    }

    /// Opens MuJoCo's viewer on the run: the scene is shown as it steps, paced to real time, and
    /// closing the window stops the run.
    pub fn attach_view(&mut self) -> Result<(), RigError> {
        self.view = Some(crate::view::LiveView::open(&self.twin, None)?);
        Ok(())
    }

    /// Delivers each camera frame `frames` frame periods after it was captured (its time stamp
    /// stays the capture's, so the record's `pose_latency_ms` shows it); 0, the default, delivers
    /// it at its own tick. Ground-truth poses (`PoseMode::Truth`) have none.
    pub fn with_camera_latency_frames(mut self, frames: usize) -> Self {
        if self.mode == PoseMode::Camera {
            self.latency_frames = frames;
        }
        self
    }

    /// Ground-truth poses with Gaussian noise of `sigma_mm` per axis and `sigma_deg` on the yaw,
    /// drawn anew each frame from `seed`: a tracker's error without its frames (the thesis' ArUco
    /// was ~1.5 mm and 1°). Camera poses keep their own error: this is refused there.
    pub fn with_truth_noise(
        mut self,
        sigma_mm: f64,
        sigma_deg: f64,
        seed: u64,
    ) -> Result<Self, RigError> {
        use rand::SeedableRng;
        if self.mode != PoseMode::Truth {
            return Err(RigError::Setup(
                "pose noise is for ground-truth poses: camera poses carry their tracker's own error".into(),
            ));
        }
        if !(sigma_mm.is_finite() && sigma_mm >= 0.0 && sigma_deg.is_finite() && sigma_deg >= 0.0) {
            return Err(RigError::Setup(format!(
                "pose noise must be finite and >= 0 (got {sigma_mm} mm, {sigma_deg} deg)"
            )));
        }
        self.truth_noise = Some(TruthNoise {
            sigma_m: sigma_mm * 1e-3,
            sigma_yaw_rad: sigma_deg.to_radians(),
            rng: rand::rngs::StdRng::seed_from_u64(seed),
        });
        Ok(self)
    }

    /// With a delay of a frame or more, renders and tracks each frame on a second thread while the
    /// physics steps on (the same frames, seeds and tracker: the same records, sooner).
    pub fn with_camera_thread(mut self) -> Result<Self, RigError> {
        if self.mode == PoseMode::Camera && self.latency_frames >= 1 {
            let tracking = self.tracking.as_ref().expect("camera mode has a tracker");
            self.camera_thread = Some(
                crate::camera::CameraThread::spawn(&self.twin, tracking)
                    .map_err(RigError::backend)?,
            );
        }
        Ok(self)
    }

    pub fn twin(&self) -> &Twin {
        &self.twin
    }

    pub fn twin_mut(&mut self) -> &mut Twin {
        &mut self.twin
    }

    /// Delivers the frames in flight, oldest first, until `kept` are left: the newest delivered is
    /// the latest reading.
    fn deliver_keeping(&mut self, kept: usize) {
        while self.in_flight.len() > kept {
            let (reading, markers) = self.in_flight.pop_front().expect("a frame in flight");
            self.latest = reading;
            self.latest_markers = Some(markers);
        }
    }

    fn capture_frame(&mut self) -> Result<(), RigError> {
        if self.force_samples > 0 {
            let n = f64::from(self.force_samples);
            self.frame_forces = Some(self.force_sums.map(|f| f / n));
            (self.force_sums, self.force_samples) = ([0.0; 3], 0);
        }
        let stamp_s = self.twin.sim_time_s();
        match self.mode {
            PoseMode::Truth => {
                let mut pose = self.twin.object_point_o(self.point_local_m);
                if let Some(noise) = self.truth_noise.as_mut() {
                    use rand_distr::{Distribution, StandardNormal};
                    let mut draw = || -> f64 { StandardNormal.sample(&mut noise.rng) };
                    pose.x_m += draw() * noise.sigma_m;
                    pose.y_m += draw() * noise.sigma_m;
                    pose.yaw_rad = vfm_core::wrap_pi(pose.yaw_rad + draw() * noise.sigma_yaw_rad);
                }
                self.latest = PoseReading::Tracked { pose, stamp_s };
            }
            PoseMode::Camera => {
                if let Some(thread) = self.camera_thread.as_mut() {
                    // this frame goes to the thread; the one before it comes back, a frame late
                    thread.submit(&self.twin).map_err(RigError::backend)?;
                    let previous = thread.collect_all_but_newest().map_err(RigError::backend)?;
                    for captured in previous {
                        let reading = reading_of(&captured.observation, self.point_local_m);
                        self.in_flight
                            .push_back((reading, captured.markers.clone()));
                        self.thread_shot = Some(captured);
                    }
                    // one frame is always in the thread: the delay's first frame
                    self.deliver_keeping(self.latency_frames - 1);
                    self.schedule.taken(stamp_s);
                    return Ok(());
                }
                let tracking = self.tracking.as_mut().expect("camera mode has a tracker");
                // The rig keeps the schedule: the camera renders when asked.
                let observed = tracking
                    .capture(&mut self.twin)
                    .map_err(RigError::backend)?;
                let captured = reading_of(&observed, self.point_local_m);
                self.in_flight
                    .push_back((captured, tracking.last_markers().clone()));
                self.deliver_keeping(self.latency_frames);
            }
        }
        self.schedule.taken(stamp_s);
        Ok(())
    }
}

/// The rig's reading of an observation of the controlled point.
fn reading_of(observation: &Observation, point_local_m: [f64; 2]) -> PoseReading {
    match observation {
        Observation::Tracked(t) => PoseReading::Tracked {
            pose: t.pose_o.point(point_local_m),
            stamp_s: t.timestamp_s,
        },
        Observation::NotTracked {
            timestamp_s,
            reason,
        } => PoseReading::NotTracked {
            stamp_s: *timestamp_s,
            reason: reason.clone(),
        },
    }
}

impl Finger for TwinRig {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError> {
        self.twin.command_steer(theta_rad);
        Ok(())
    }

    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError> {
        self.twin.set_erm(freq_hz, spin);
        Ok(())
    }

    fn stop_erm(&mut self) -> Result<(), RigError> {
        self.twin.set_erm(0.0, Spin::Ccw);
        Ok(())
    }

    fn set_erm_duty_cycle(&mut self, duty_cycle: f64, period_s: f64) -> Result<(), RigError> {
        self.twin
            .set_erm_duty_cycle(duty_cycle, period_s)
            .map_err(|e| RigError::Setup(e.to_string()))
    }

    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError> {
        Ok(FingerTelemetry {
            steer_rad: self.twin.steer_rad(),
            erm_hz: self.twin.erm_speed_hz(),
            homed: true,
            faulted: false,
        })
    }
}

impl PoseSource for TwinRig {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError> {
        Ok(self.latest.clone())
    }

    fn frame_hz(&self) -> f64 {
        self.frame_hz
    }

    fn latest_markers(&self) -> Option<FrameMarkers> {
        self.latest_markers.clone()
    }

    fn sync_frames(&mut self) -> Result<(), RigError> {
        let now = self.twin.sim_time_s();
        self.schedule = FrameSchedule::new(now, self.twin.timestep_s(), 1.0 / self.frame_hz);
        self.capture_frame()
    }

    fn camera_shot(&self) -> Option<CameraShot<'_>> {
        let tracking = self.tracking.as_ref()?;
        let (frame, detections) = match &self.thread_shot {
            Some(shot) => (&shot.frame, shot.detections.as_slice()),
            None => (tracking.last_frame()?, tracking.last_detections()),
        };
        let (position, rotation) = tracking.camera().pose_world(&self.twin);
        Some(CameraShot {
            width: frame.width,
            height: frame.height,
            rgb8: &frame.rgb,
            window: frame.window,
            intrinsics: tracking.camera().intrinsics().pinhole(),
            detections,
            pose_world: Some(crate::sim::pose3(&position, &rotation)),
        })
    }
}

impl Clock for TwinRig {
    fn now_s(&self) -> f64 {
        self.twin.sim_time_s()
    }

    /// Steps the physics to `t_s`, taking a camera frame at each frame time passed.
    fn wait_until(&mut self, t_s: f64) -> Result<(), RigError> {
        loop {
            let steps = self.schedule.steps_towards(self.twin.sim_time_s(), t_s);
            if steps == 0 {
                break;
            }
            // The same steps as `step_n`; every few, the forces are read for the frame's means.
            let (mut sums, mut samples, mut step) = (self.force_sums, self.force_samples, 0u64);
            self.twin.step_n_observed(steps, |twin| {
                step += 1;
                if step.is_multiple_of(FORCE_SAMPLE_EVERY_STEPS) {
                    sums[0] += twin.ball_normal_force_n();
                    sums[1] += twin.pad_normal_force_n();
                    sums[2] += twin.sleeve_force_n();
                    samples += 1;
                }
            })?;
            (self.force_sums, self.force_samples) = (sums, samples);
            if self.schedule.due(self.twin.sim_time_s()) {
                self.capture_frame()?;
            }
            if let Some(view) = &mut self.view {
                if !view.running() {
                    return Err(RigError::Stopped("the viewer window was closed".into()));
                }
                let grip = self.frame_forces.map(|f| f[0]);
                view.show(&mut self.twin, grip)?;
            }
        }
        Ok(())
    }
}

impl Rig for TwinRig {
    fn name(&self) -> &'static str {
        "twin"
    }

    fn true_pose(&self) -> Option<PlanarPose> {
        Some(self.twin.object_point_o(self.point_local_m))
    }

    fn scene(&self) -> Option<SceneGeometry> {
        Some(
            self.scene
                .get_or_init(|| crate::scene_geometry(self.twin.model()))
                .clone(),
        )
    }

    fn world(&self) -> Option<WorldView> {
        Some(WorldView {
            frame_o_world: self.twin.frame_o_pose(),
            body_poses: crate::body_poses(self.twin.data()),
            grip_force_n: Some(self.twin.static_grip_n()),
            ball_normal_force_n: self.frame_forces.map(|f| f[0]),
            pad_normal_force_n: self.frame_forces.map(|f| f[1]),
            sleeve_force_n: self.frame_forces.map(|f| f[2]),
        })
    }
}
