//! [`TwinLogger`]: logs an open-loop twin run (`vfm sim`) through the [`Recorder`]'s rig-agnostic
//! calls, decimating physics-rate signals; also the worked example of what a run loop calls on the
//! twin.

use vfm_log::{
    ControlView, Decimator, EventLevel, LogError, LowPass, PoseVelocity, Recorder, Signals,
    MAX_SCALAR_RATE_HZ,
};
use vfm_twin::Twin;

use crate::drift::{DriftObserver, DriftRun, DriftSummary};

/// How often each stream is logged during a twin run (Hz of simulated time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwinLogRates {
    /// Body transforms (one row per moving body).
    pub bodies_hz: f64,
    /// Object pose and frame O.
    pub poses_hz: f64,
    /// Time series; at most [`MAX_SCALAR_RATE_HZ`] for people, more only for benchmarks.
    pub signals_hz: f64,
    /// The control overlay (θ arrow, trail): the run loop's 30 Hz.
    pub control_hz: f64,
    /// Cut-off of the low-pass on the pad's contact normal force and the sleeve force.
    pub force_cutoff_hz: f64,
    /// Rate at which the forces are fed to their low-pass (Hz, at most the physics rate): reading
    /// MuJoCo's contact forces at every 20 µs step is a needless cost; 10 kHz still averages ~80
    /// samples per time constant.
    pub force_sample_hz: f64,
    /// Cut-off of the low-pass on the object velocity (differenced at every sample).
    pub velocity_cutoff_hz: f64,
}

impl Default for TwinLogRates {
    fn default() -> Self {
        Self {
            // The arm and gripper barely move in a drift run and the pad's and rotor's motion is
            // far beyond what a recording can show: the run loop's 30 Hz is enough, and bodies are
            // most of the rows.
            bodies_hz: 30.0,
            poses_hz: 100.0,
            signals_hz: MAX_SCALAR_RATE_HZ,
            control_hz: 30.0,
            // Well below the 150-250 Hz ERM so the force shows the grip's slow changes, not the
            // vibration.
            force_cutoff_hz: 20.0,
            force_sample_hz: 10_000.0,
            velocity_cutoff_hz: 10.0,
        }
    }
}

impl TwinLogRates {
    fn validate(&self) -> Result<(), LogError> {
        for (name, v) in [
            ("bodies_hz", self.bodies_hz),
            ("poses_hz", self.poses_hz),
            ("signals_hz", self.signals_hz),
            ("control_hz", self.control_hz),
            ("force_cutoff_hz", self.force_cutoff_hz),
            ("force_sample_hz", self.force_sample_hz),
            ("velocity_cutoff_hz", self.velocity_cutoff_hz),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(LogError::InvalidSetting(format!(
                    "{name} must be > 0 (got {v})"
                )));
            }
        }
        Ok(())
    }
}

/// A [`DriftObserver`] that logs the run: scene, body transforms, frame O, the true object pose,
/// the θ arrow and trail, and the time series. Disabled recorder: it asks for no per-step calls and
/// costs nothing.
pub struct TwinLogger<'a> {
    recorder: &'a mut Recorder,
    rates: TwinLogRates,
    bodies: Decimator,
    poses: Decimator,
    signals: Decimator,
    control: Decimator,
    pad_force: LowPass,
    ball_force: LowPass,
    sleeve_force: LowPass,
    velocity: PoseVelocity,
    /// The filtered velocity at the last sample (mm/s in O).
    last_velocity: Option<[f64; 2]>,
    run: Option<DriftRun>,
    timestep_s: f64,
    /// The forces are read every this many steps.
    force_every_steps: usize,
    steps: usize,
    frame: i64,
    /// With [`TwinLogger::with_camera`]: the overhead camera at its 30 Hz through the ArUco
    /// tracker.
    camera_wanted: bool,
    camera: Option<vfm_twin::camera::TwinTracking>,
}

impl<'a> TwinLogger<'a> {
    pub fn new(recorder: &'a mut Recorder, rates: TwinLogRates) -> Result<Self, LogError> {
        rates.validate()?;
        Ok(Self {
            recorder,
            rates,
            bodies: Decimator::new(rates.bodies_hz),
            poses: Decimator::new(rates.poses_hz),
            signals: Decimator::new(rates.signals_hz),
            control: Decimator::new(rates.control_hz),
            pad_force: LowPass::new(rates.force_cutoff_hz),
            ball_force: LowPass::new(rates.force_cutoff_hz),
            sleeve_force: LowPass::new(rates.force_cutoff_hz),
            velocity: PoseVelocity::new(rates.velocity_cutoff_hz),
            last_velocity: None,
            run: None,
            timestep_s: 0.0,
            force_every_steps: 1,
            steps: 0,
            frame: 0,
            camera_wanted: false,
            camera: None,
        })
    }

    /// Also renders the overhead camera at 30 Hz (clean frames) and logs each frame, its detected
    /// markers and the pose the tracker measured next to the truth.
    pub fn with_camera(mut self) -> Self {
        self.camera_wanted = true;
        self
    }

    pub fn rates(&self) -> TwinLogRates {
        self.rates
    }

    /// The recorder, e.g. to log extra streams (camera frames) at the current time.
    pub fn recorder(&mut self) -> &mut Recorder {
        self.recorder
    }
}

impl DriftObserver for TwinLogger<'_> {
    fn on_start(&mut self, twin: &Twin, run: &DriftRun) {
        if !self.recorder.is_enabled() {
            return;
        }
        self.run = Some(*run);
        self.timestep_s = twin.timestep_s();
        self.force_every_steps = ((1.0 / self.rates.force_sample_hz) / self.timestep_s)
            .round()
            .max(1.0) as usize;
        self.recorder.set_time(twin.sim_time_s(), 0);
        // The camera only with its frames: a pinhole without an image blanked every time series
        // plot of the 0.36 web viewer's page.
        if self.camera_wanted {
            match vfm_twin::camera::TwinTracking::new(twin, vfm_vision::Degradation::CLEAN, 1) {
                Ok(tracking) => self.camera = Some(tracking),
                Err(e) => self
                    .recorder
                    .log_event(EventLevel::Warn, &format!("no camera: {e}")),
            }
        }
        self.recorder
            .log_scene_static(&vfm_twin::scene_geometry(twin.model()));
        let spin = if run.spin.sign() > 0.0 { "ccw" } else { "cw" };
        self.recorder.log_event(
            EventLevel::Info,
            &format!(
                "{} gripped at f_b = {:.3} N; ERM on at {:.0} Hz {spin}, θ = {:.1}°",
                twin.config().object,
                twin.static_grip_n(),
                run.freq_hz,
                run.steer_rad.to_degrees()
            ),
        );
    }

    fn wants_every_step(&self) -> bool {
        self.recorder.is_enabled()
    }

    fn on_step(&mut self, twin: &Twin) {
        self.steps += 1;
        if self.steps.is_multiple_of(self.force_every_steps) {
            let dt = self.timestep_s * self.force_every_steps as f64;
            self.pad_force.update(twin.pad_normal_force_n(), dt);
            self.ball_force.update(twin.ball_normal_force_n(), dt);
            self.sleeve_force.update(twin.sleeve_force_n(), dt);
        }
    }

    fn on_sample_render(&mut self, twin: &mut Twin) {
        let Some(tracking) = self.camera.as_mut() else {
            return;
        };
        let observation = match tracking.poll(twin) {
            Ok(Some(observation)) => observation,
            Ok(None) => return,
            Err(e) => {
                self.recorder
                    .log_event(EventLevel::Warn, &format!("camera: {e}"));
                self.camera = None;
                return;
            }
        };
        let Some(frame) = tracking.last_frame() else {
            return;
        };
        let k = tracking.camera().intrinsics().pinhole();
        let (position, rotation) = tracking.camera().pose_world(twin);
        self.recorder.set_time(twin.sim_time_s(), self.frame);
        self.recorder.log_camera(&vfm_log::CameraView {
            width: frame.width,
            height: frame.height,
            rgb8: Some(&frame.rgb),
            fx: k.fx,
            fy: k.fy,
            cx: k.cx,
            cy: k.cy,
            detections: tracking.last_detections(),
            pose_world: Some(vfm_twin::sim::pose3(&position, &rotation)),
        });
        let estimate = observation.tracked().map(|t| t.pose_o);
        self.recorder
            .log_object_pose(Some(twin.object_pose_o()), estimate);
    }

    fn on_sample(&mut self, twin: &Twin) {
        if !self.recorder.is_enabled() {
            return;
        }
        let t = twin.sim_time_s();
        let pose = twin.object_pose_o();
        self.last_velocity = self.velocity.update(t, [pose.x_m * 1e3, pose.y_m * 1e3]);
        let (bodies, poses, signals, control) = (
            self.bodies.due(t),
            self.poses.due(t),
            self.signals.due(t),
            self.control.due(t),
        );
        if !(bodies || poses || signals || control) {
            return;
        }
        self.recorder.set_time(t, self.frame);
        self.frame += 1;
        if bodies {
            self.recorder
                .log_body_poses(&vfm_twin::body_poses(twin.data()));
        }
        if poses {
            self.recorder.log_frame_o(twin.frame_o_pose());
            self.recorder.log_object_pose(Some(pose), None);
        }
        let run = self.run.expect("on_start ran");
        let erm_on = run.freq_hz > 0.0;
        if control {
            self.recorder.log_control(&ControlView {
                controlled_point_m: Some([pose.x_m, pose.y_m]),
                steer_rad: run.steer_rad,
                erm_on,
                ..ControlView::default()
            });
        }
        if signals {
            let velocity = self.last_velocity;
            self.recorder.log_signals(&Signals {
                steer_commanded_rad: Some(run.steer_rad),
                steer_measured_rad: Some(twin.steer_rad()),
                erm_commanded_hz: Some(run.spin.sign() * run.freq_hz),
                erm_measured_hz: Some(twin.erm_speed_hz()),
                erm_spin: Some(if erm_on { run.spin.sign() as i8 } else { 0 }),
                grip_force_n: Some(twin.static_grip_n()),
                ball_normal_force_n: self.ball_force.value(),
                pad_normal_force_n: self.pad_force.value(),
                sleeve_force_n: self.sleeve_force.value(),
                object_velocity_mm_s: velocity,
                position_error_mm: None,
                ..Signals::default()
            });
        }
    }

    fn on_end(&mut self, twin: &Twin, summary: &DriftSummary) {
        if !self.recorder.is_enabled() {
            return;
        }
        self.recorder.log_event(
            EventLevel::Info,
            &format!(
                "run ended at t = {:.3} s: {:.2} mm/s towards {:.1}°, rotation {:.3}°",
                twin.sim_time_s(),
                summary.speed_mm_s,
                summary.drift_direction_deg,
                summary.rotation_deg
            ),
        );
        self.recorder.flush();
    }
}
