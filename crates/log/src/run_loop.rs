//! The run loop's observer: one record per control frame, logged the same way for every rig. What a
//! rig has beyond the record (its camera frame, its simulated world) it offers through the core
//! traits; nothing here knows which backend it is.

use vfm_core::{FrameRecord, PlanarPose, Rig, RunObserver, RunStart};

use super::{CameraView, ControlView, EventLevel, LowPass, Recorder, Signals};

/// The measured velocity is differenced from frame to frame and low-passed at this cut-off (Hz):
/// webcam poses jitter by ~0.3 mm, 9 mm/s at 30 Hz unfiltered.
const VELOCITY_CUTOFF_HZ: f64 = 2.0;

/// The object's velocity in frame O from its measured positions (mm/s), low-passed.
#[derive(Debug, Clone)]
pub struct PoseVelocity {
    last: Option<(f64, [f64; 2])>,
    filters: [LowPass; 2],
}

impl Default for PoseVelocity {
    /// At the run loop's cut-off, [`VELOCITY_CUTOFF_HZ`].
    fn default() -> Self {
        Self::new(VELOCITY_CUTOFF_HZ)
    }
}

impl PoseVelocity {
    /// Low-passed at `cutoff_hz` (> 0).
    pub fn new(cutoff_hz: f64) -> Self {
        Self {
            last: None,
            filters: [LowPass::new(cutoff_hz); 2],
        }
    }

    /// Feeds a position (mm) measured at `stamp_s`; the filtered velocity once two distinct frames
    /// were seen. A repeated stamp (the same frame again) changes nothing.
    pub fn update(&mut self, stamp_s: f64, position_mm: [f64; 2]) -> Option<[f64; 2]> {
        match self.last {
            Some((t, p)) if stamp_s > t + 1e-9 => {
                let dt = stamp_s - t;
                self.last = Some((stamp_s, position_mm));
                Some([
                    self.filters[0].update((position_mm[0] - p[0]) / dt, dt),
                    self.filters[1].update((position_mm[1] - p[1]) / dt, dt),
                ])
            }
            Some(_) => self.filters[0]
                .value()
                .zip(self.filters[1].value())
                .map(|(x, y)| [x, y]),
            None => {
                self.last = Some((stamp_s, position_mm));
                None
            }
        }
    }
}

/// Logs a run to a [`Recorder`] (a disabled one costs nothing).
pub struct RunLogger<'a> {
    recorder: &'a mut Recorder,
    /// The path being tracked, if any, for the viewer (frame O, m).
    path_m: Vec<[f64; 2]>,
    /// Whether the last frame was tracked: events mark the changes, not every frame.
    tracked: Option<bool>,
    velocity: PoseVelocity,
    /// The rig's clock at the first run's first frame: later runs (a path's approach and the path,
    /// a demo's goal and its path) go on the timeline where they happened, after it.
    origin_s: Option<f64>,
    /// This run's start on the recording's timeline (0 for the first run: its times are the
    /// JSON's).
    run_offset_s: f64,
    /// The rig that started the current run, announced at its first frame.
    starting: Option<&'static str>,
}

impl<'a> RunLogger<'a> {
    pub fn new(recorder: &'a mut Recorder) -> Self {
        Self {
            recorder,
            path_m: Vec::new(),
            tracked: None,
            velocity: PoseVelocity::default(),
            origin_s: None,
            run_offset_s: 0.0,
            starting: None,
        }
    }

    /// Shows `path_m` (frame O, m) as the planned path, with the current goal as its carrot.
    pub fn with_path(mut self, path_m: &[[f64; 2]]) -> Self {
        self.set_path(path_m);
        self
    }

    /// [`Self::with_path`] for the next run of the same logger (runs after the first follow it on
    /// the timeline).
    pub fn set_path(&mut self, path_m: &[[f64; 2]]) {
        self.path_m = path_m.to_vec();
    }
}

impl RunObserver for RunLogger<'_> {
    fn on_start(&mut self, start: &RunStart) {
        if !self.recorder.is_enabled() {
            return;
        }
        if let Some(scene) = &start.scene {
            self.recorder.log_scene_static(scene);
        }
        // Announced at the run's first frame, on its time.
        self.starting = Some(start.rig);
    }

    fn on_frame(&mut self, record: &FrameRecord, rig: &dyn Rig) {
        let recorder = &mut *self.recorder;
        if !recorder.is_enabled() {
            return;
        }
        if record.index == 0 {
            let run_start_s = rig.now_s() - record.t_s;
            let origin_s = *self.origin_s.get_or_insert(run_start_s);
            self.run_offset_s = run_start_s - origin_s;
        }
        recorder.set_time(self.run_offset_s + record.t_s, record.index as i64);
        if let Some(rig_name) = self.starting.take() {
            recorder.log_event(
                EventLevel::Info,
                &format!("run started on the {rig_name} rig"),
            );
        }
        let world = rig.world();
        if let Some(world) = &world {
            recorder.log_body_poses(&world.body_poses);
            recorder.log_frame_o(world.frame_o_world);
        }
        let pose = |p: Option<[f64; 2]>, yaw: Option<f64>| {
            p.map(|p| PlanarPose {
                x_m: p[0] * 1e-3,
                y_m: p[1] * 1e-3,
                yaw_rad: yaw.unwrap_or(0.0).to_radians(),
            })
        };
        let estimate = pose(record.measured_mm, record.measured_yaw_deg);
        let truth = pose(record.true_mm, record.true_yaw_deg);
        recorder.log_object_pose(truth, estimate);
        if let Some(shot) = rig.camera_shot() {
            let k = shot.intrinsics;
            // a window of the sensor is shown at its place in the whole frame, black around it
            let pasted = shot
                .window
                .map(|window| (window, window.paste_rgb8(shot.rgb8, shot.width)));
            let (width, height, rgb8) = match &pasted {
                Some((w, rgb)) => (w.sensor_width, w.sensor_height, rgb.as_slice()),
                None => (shot.width, shot.height, shot.rgb8),
            };
            recorder.log_camera(&CameraView {
                width,
                height,
                rgb8: Some(rgb8),
                fx: k.fx,
                fy: k.fy,
                cx: k.cx,
                cy: k.cy,
                detections: shot.detections,
                pose_world: shot.pose_world,
            });
        }
        match (&record.not_tracked, self.tracked) {
            (Some(reason), Some(true) | None) => {
                recorder.log_event(EventLevel::Warn, &format!("tracking lost: {reason}"))
            }
            (None, Some(false)) => recorder.log_event(EventLevel::Info, "tracking regained"),
            _ => {}
        }
        self.tracked = Some(record.not_tracked.is_none());
        let goal_m = record.goal_mm.map(|g| [g[0] * 1e-3, g[1] * 1e-3]);
        recorder.log_control(&ControlView {
            goal_m,
            via_m: None,
            carrot_m: if self.path_m.is_empty() { None } else { goal_m },
            path_m: &self.path_m,
            controlled_point_m: estimate.map(|p| [p.x_m, p.y_m]),
            steer_rad: record.steer_deg.to_radians(),
            erm_on: record.erm_on,
        });
        let error_mm = match (record.measured_mm, record.goal_mm) {
            (Some(p), Some(g)) => Some((p[0] - g[0]).hypot(p[1] - g[1])),
            _ => None,
        };
        let velocity = record
            .measured_mm
            .and_then(|p| self.velocity.update(record.pose_stamp_s, p));
        let spin = if record.erm_on {
            record.spin.sign() as i8
        } else {
            0
        };
        recorder.log_signals(&Signals {
            position_error_mm: error_mm,
            steer_commanded_rad: Some(record.steer_deg.to_radians()),
            steer_measured_rad: Some(record.steer_measured_deg.to_radians()),
            erm_commanded_hz: Some(record.erm_commanded_hz),
            erm_measured_hz: Some(record.erm_measured_hz),
            erm_spin: Some(spin),
            grip_force_n: world.as_ref().and_then(|w| w.grip_force_n),
            ball_normal_force_n: world.as_ref().and_then(|w| w.ball_normal_force_n),
            pad_normal_force_n: world.as_ref().and_then(|w| w.pad_normal_force_n),
            sleeve_force_n: world.as_ref().and_then(|w| w.sleeve_force_n),
            object_velocity_mm_s: velocity,
            erm_duty_cycle: Some(record.erm_duty_cycle),
            yaw_measured_deg: record.measured_yaw_deg,
            yaw_true_deg: record.true_yaw_deg,
            yaw_goal_deg: record.goal_yaw_deg,
        });
        if let Some(link) = &record.link {
            recorder.log_link_stats(link);
        }
    }
}

/// Logs the end of a run and what the safety wrapper did.
pub fn log_run_end(recorder: &mut Recorder, reached: bool, safety_events: &[String]) {
    if !recorder.is_enabled() {
        return;
    }
    for event in safety_events {
        recorder.log_event(EventLevel::Warn, event);
    }
    recorder.log_event(
        if reached {
            EventLevel::Info
        } else {
            EventLevel::Warn
        },
        if reached {
            "goal reached"
        } else {
            "goal not reached"
        },
    );
    recorder.flush();
}
