//! A fake rig for tests and examples: an ideal stick-slip plant (the object slides along θ at a set
//! speed while the ERM runs), a shaft that turns at a finite rate, and a camera that can be noisy
//! or freeze. It runs on simulated time and needs no backend.

use crate::{
    Clock, Finger, FingerTelemetry, PlanarPose, PoseReading, PoseSource, Rig, RigError, Spin,
};

/// How the fake behaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FakeRigSettings {
    /// The object's start pose in frame O.
    pub object_start: PlanarPose,
    /// How fast the object slides along θ (Ccw) or θ + 180° (Cw) while the ERM runs (m/s); 0: it
    /// stays put.
    pub drift_speed_m_s: f64,
    /// How fast the shaft turns towards the command (rad/s); `None`: at once.
    pub shaft_rate_rad_s: Option<f64>,
    /// The camera's frame rate (Hz).
    pub frame_hz: f64,
    /// Yaw noise: the measured yaw alternates ± this from frame to frame (rad).
    pub yaw_noise_rad: f64,
    /// From this time on the camera delivers no new frame: the pose keeps its old stamp (s).
    pub camera_freezes_at_s: Option<f64>,
    /// Each pose reading takes this much of the rig's time (s): a slow tracker on a wall clock.
    pub pose_read_s: f64,
}

impl Default for FakeRigSettings {
    fn default() -> Self {
        Self {
            object_start: PlanarPose {
                x_m: 0.0,
                y_m: 0.0,
                yaw_rad: 0.0,
            },
            drift_speed_m_s: 0.0,
            shaft_rate_rad_s: None,
            frame_hz: 30.0,
            yaw_noise_rad: 0.0,
            camera_freezes_at_s: None,
            pose_read_s: 0.0,
        }
    }
}

/// The fake rig.
#[derive(Debug, Clone)]
pub struct FakeRig {
    settings: FakeRigSettings,
    now_s: f64,
    object: PlanarPose,
    shaft_rad: f64,
    command_rad: f64,
    erm: Option<(f64, Spin)>,
    /// The largest |shaft − command| at any moment the ERM was switched on (deg).
    worst_erm_on_steer_error_deg: f64,
}

impl FakeRig {
    pub fn new(settings: FakeRigSettings) -> Self {
        Self {
            settings,
            now_s: 0.0,
            object: settings.object_start,
            shaft_rad: 0.0,
            command_rad: 0.0,
            erm: None,
            worst_erm_on_steer_error_deg: 0.0,
        }
    }

    /// Whether the ERM is running now.
    pub fn erm_running(&self) -> bool {
        self.erm.is_some()
    }

    /// The largest angle between the shaft and its command at any moment the ERM was switched on
    /// (deg).
    pub fn worst_erm_on_steer_error_deg(&self) -> f64 {
        self.worst_erm_on_steer_error_deg
    }

    fn frame_index(&self, t_s: f64) -> u64 {
        (t_s * self.settings.frame_hz + 1e-9).floor() as u64
    }
}

impl Finger for FakeRig {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError> {
        self.command_rad = theta_rad;
        if self.settings.shaft_rate_rad_s.is_none() {
            self.shaft_rad = theta_rad;
        }
        Ok(())
    }

    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError> {
        let error_deg = crate::wrap_pi(self.shaft_rad - self.command_rad)
            .abs()
            .to_degrees();
        self.worst_erm_on_steer_error_deg = self.worst_erm_on_steer_error_deg.max(error_deg);
        self.erm = (freq_hz > 0.0).then_some((freq_hz, spin));
        Ok(())
    }

    fn stop_erm(&mut self) -> Result<(), RigError> {
        self.erm = None;
        Ok(())
    }

    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError> {
        let erm_hz = self.erm.map_or(0.0, |(hz, spin)| hz * spin.sign());
        Ok(FingerTelemetry {
            steer_rad: self.shaft_rad,
            erm_hz,
            homed: true,
            faulted: false,
        })
    }
}

impl PoseSource for FakeRig {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError> {
        if self.settings.pose_read_s > 0.0 {
            self.wait_until(self.now_s + self.settings.pose_read_s)?;
        }
        let stamp_s = match self.settings.camera_freezes_at_s {
            Some(frozen) if self.now_s > frozen => frozen,
            _ => self.now_s,
        };
        let noise = if self.frame_index(self.now_s).is_multiple_of(2) {
            1.0
        } else {
            -1.0
        } * self.settings.yaw_noise_rad;
        Ok(PoseReading::Tracked {
            pose: PlanarPose {
                yaw_rad: self.object.yaw_rad + noise,
                ..self.object
            },
            stamp_s,
        })
    }

    fn frame_hz(&self) -> f64 {
        self.settings.frame_hz
    }
}

impl Clock for FakeRig {
    fn now_s(&self) -> f64 {
        self.now_s
    }

    fn wait_until(&mut self, t_s: f64) -> Result<(), RigError> {
        let dt = (t_s - self.now_s).max(0.0);
        if let Some(rate) = self.settings.shaft_rate_rad_s {
            let max_turn = rate * dt;
            self.shaft_rad += (self.command_rad - self.shaft_rad).clamp(-max_turn, max_turn);
        }
        if let Some((_, spin)) = self.erm {
            let step = self.settings.drift_speed_m_s * dt * spin.sign();
            self.object.x_m += step * self.shaft_rad.cos();
            self.object.y_m += step * self.shaft_rad.sin();
        }
        self.now_s = self.now_s.max(t_s);
        Ok(())
    }
}

impl Rig for FakeRig {
    fn name(&self) -> &'static str {
        "fake"
    }

    fn true_pose(&self) -> Option<PlanarPose> {
        Some(self.object)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{GoalController, GOAL_TOLERANCE_M};
    use crate::{run_controller, RunSettings};

    #[test]
    fn the_goal_controller_drives_the_ideal_plant_to_its_goal() {
        let mut rig = FakeRig::new(FakeRigSettings {
            drift_speed_m_s: 10e-3,
            ..Default::default()
        });
        let goal = [12e-3, -5e-3];
        let settings = RunSettings {
            timeout_s: 5.0,
            ..Default::default()
        };
        let report = run_controller(
            &mut rig,
            &mut GoalController::direct(goal, GOAL_TOLERANCE_M),
            goal,
            &settings,
            |_| {},
        )
        .unwrap();
        assert!(report.reached, "{report:?}");
        assert!(
            report.final_error_mm < 2.0,
            "final error {} mm",
            report.final_error_mm
        );
        assert!(!rig.erm_running(), "the loop leaves the ERM off");
    }

    /// On a clock that runs while the loop works (the hardware's), the timeout is the clock's
    /// seconds, not a count of frames, and frames that overran their slot are counted.
    #[test]
    fn the_timeout_is_the_rig_clock_s_and_late_frames_are_counted() {
        let mut rig = FakeRig::new(FakeRigSettings {
            pose_read_s: 0.1, // three 30 Hz periods per frame
            ..Default::default()
        });
        let goal = [50e-3, 0.0]; // never reached: the object does not move
        let settings = RunSettings {
            timeout_s: 2.0,
            ..Default::default()
        };
        let report = run_controller(
            &mut rig,
            &mut GoalController::direct(goal, GOAL_TOLERANCE_M),
            goal,
            &settings,
            |_| {},
        )
        .unwrap();
        assert!(!report.reached);
        let last_s = report.frames.last().unwrap().t_s;
        assert!(
            (1.8..2.2).contains(&last_s),
            "the last frame at {last_s} s of a 2 s timeout"
        );
        let frames = report.frames.len() as u64;
        assert!((18..=22).contains(&frames), "{frames} frames");
        assert!(
            report.late_frames + 2 >= frames,
            "{} late of {frames}",
            report.late_frames
        );
    }
}
