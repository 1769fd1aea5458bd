//! The run loop's observer: one record per control frame, logged the same way for every rig. What a
//! rig has beyond the record (its camera frame, its simulated world) it offers through the core
//! traits; nothing here knows which backend it is.

use vfm_core::{FrameRecord, PlanarPose, Rig, RunObserver, RunStart};

use super::{CameraView, ControlView, EventLevel, Recorder, Signals};

/// Logs a run to a [`Recorder`] (a disabled one costs nothing).
pub struct RunLogger<'a> {
    recorder: &'a mut Recorder,
    /// The path being tracked, if any, for the viewer (frame O, m).
    path_m: Vec<[f64; 2]>,
    /// Whether the last frame was tracked: events mark the changes, not every frame.
    tracked: Option<bool>,
}

impl<'a> RunLogger<'a> {
    pub fn new(recorder: &'a mut Recorder) -> Self {
        Self {
            recorder,
            path_m: Vec::new(),
            tracked: None,
        }
    }

    /// Shows `path_m` (frame O, m) as the planned path, with the current goal as its carrot.
    pub fn with_path(mut self, path_m: &[[f64; 2]]) -> Self {
        self.path_m = path_m.to_vec();
        self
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
        self.recorder.log_event(
            EventLevel::Info,
            &format!("run started on the {} rig", start.rig),
        );
    }

    fn on_frame(&mut self, record: &FrameRecord, rig: &dyn Rig) {
        let recorder = &mut *self.recorder;
        if !recorder.is_enabled() {
            return;
        }
        recorder.set_time(record.t_s, record.index as i64);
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
            recorder.log_camera(&CameraView {
                width: shot.width,
                height: shot.height,
                rgb8: Some(shot.rgb8),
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
            grip_force_n: world.and_then(|w| w.grip_force_n),
            pad_normal_force_n: None,
            object_velocity_mm_s: None,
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
