//! The twin as a rig: the finger's commands drive the MuJoCo actuators, poses come at the camera's
//! frame rate (ground truth for now; the rendered-camera pipeline plugs in as another `PoseMode`),
//! and the clock is simulated time.

use crate::twin::sim::PlanarPose;
use crate::twin::{Spin, Twin};

use super::{Clock, Finger, FingerTelemetry, PoseReading, PoseSource, Rig, RigError};

/// How the twin's pose source sees the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PoseMode {
    /// MuJoCo's ground truth, sampled at the camera's frame times (separates control from vision error).
    Truth,
}

/// The twin behind the rig traits.
pub struct TwinRig {
    twin: Twin,
    mode: PoseMode,
    frame_hz: f64,
    next_frame_s: f64,
    latest: PoseReading,
    /// Controlled point on the object, in the object's frame (m): what the pose readings report.
    point_local_m: [f64; 2],
}

impl TwinRig {
    pub fn new(twin: Twin, mode: PoseMode, frame_hz: f64, point_local_m: [f64; 2]) -> Self {
        let now = twin.sim_time_s();
        let mut rig = Self {
            twin,
            mode,
            frame_hz,
            next_frame_s: now,
            latest: PoseReading::NotTracked { stamp_s: now, reason: "no frame yet".into() },
            point_local_m,
        };
        rig.capture_frame();
        rig
    }

    pub fn twin(&self) -> &Twin {
        &self.twin
    }

    pub fn twin_mut(&mut self) -> &mut Twin {
        &mut self.twin
    }

    fn capture_frame(&mut self) {
        let stamp_s = self.twin.sim_time_s();
        self.latest = match self.mode {
            PoseMode::Truth => PoseReading::Tracked { pose: self.twin.object_point_o(self.point_local_m), stamp_s },
        };
        self.next_frame_s = stamp_s + 1.0 / self.frame_hz;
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

    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError> {
        Ok(FingerTelemetry { steer_rad: self.twin.steer_rad(), erm_hz: self.twin.erm_speed_hz(), homed: true, faulted: false })
    }
}

impl PoseSource for TwinRig {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError> {
        Ok(self.latest.clone())
    }

    fn frame_hz(&self) -> f64 {
        self.frame_hz
    }
}

impl Clock for TwinRig {
    fn now_s(&self) -> f64 {
        self.twin.sim_time_s()
    }

    /// Steps the physics to `t_s`, taking a camera frame at each frame time passed.
    fn wait_until(&mut self, t_s: f64) -> Result<(), RigError> {
        let dt = self.twin.timestep_s();
        while self.twin.sim_time_s() + 0.5 * dt < t_s {
            let until = self.next_frame_s.min(t_s);
            let steps = ((until - self.twin.sim_time_s()) / dt).round().max(1.0) as usize;
            self.twin.step_n(steps)?;
            if self.twin.sim_time_s() + 0.5 * dt >= self.next_frame_s {
                self.capture_frame();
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
}
