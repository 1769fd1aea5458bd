//! The reduced-order model behind the rig traits (`--model reduced`): the same protocols and
//! controllers run on it, hundreds of times faster than MuJoCo. Poses are its ground truth at the
//! camera's frame times, the object's yaw included.

use vfm_core::{
    Clock, Finger, FingerTelemetry, FrameSchedule, PlanarPose, PoseReading, PoseSource, Rig,
    RigError, Spin,
};

use crate::reduced::ReducedModel;

pub struct ReducedRig {
    model: ReducedModel,
    frame_hz: f64,
    /// Frames by step index, each taken at its control tick.
    schedule: FrameSchedule,
    latest: PoseReading,
    /// Controlled point on the object (m, object frame).
    point_local_m: [f64; 2],
}

impl ReducedRig {
    pub fn new(model: ReducedModel, frame_hz: f64, point_local_m: [f64; 2]) -> Self {
        let t = model.time_s();
        let mut schedule = FrameSchedule::new(t, model.timestep_s(), 1.0 / frame_hz);
        schedule.taken(t);
        let mut rig = Self {
            model,
            frame_hz,
            schedule,
            latest: PoseReading::NotTracked {
                stamp_s: t,
                reason: vfm_core::NotTracked::NoFrame,
            },
            point_local_m,
        };
        rig.latest = PoseReading::Tracked {
            pose: rig.point(),
            stamp_s: t,
        };
        rig
    }

    fn point(&self) -> PlanarPose {
        self.model.object_pose().point(self.point_local_m)
    }

    pub fn model(&self) -> &ReducedModel {
        &self.model
    }
}

impl Finger for ReducedRig {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError> {
        self.model.command_steer(theta_rad);
        Ok(())
    }
    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError> {
        self.model.set_erm(freq_hz, spin);
        Ok(())
    }
    fn stop_erm(&mut self) -> Result<(), RigError> {
        self.model.set_erm(0.0, Spin::Ccw);
        Ok(())
    }
    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError> {
        Ok(FingerTelemetry {
            steer_rad: self.model.steer_rad(),
            erm_hz: self.model.erm_speed_hz(),
            homed: true,
            faulted: false,
        })
    }
}

impl PoseSource for ReducedRig {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError> {
        Ok(self.latest.clone())
    }
    fn frame_hz(&self) -> f64 {
        self.frame_hz
    }
    fn sync_frames(&mut self) -> Result<(), RigError> {
        let now = self.model.time_s();
        self.schedule = FrameSchedule::new(now, self.model.timestep_s(), 1.0 / self.frame_hz);
        self.schedule.taken(now);
        self.latest = PoseReading::Tracked {
            pose: self.point(),
            stamp_s: now,
        };
        Ok(())
    }
}

impl Clock for ReducedRig {
    fn now_s(&self) -> f64 {
        self.model.time_s()
    }
    fn wait_until(&mut self, t_s: f64) -> Result<(), RigError> {
        loop {
            let steps = self.schedule.steps_towards(self.model.time_s(), t_s);
            if steps == 0 {
                break;
            }
            for _ in 0..steps {
                self.model.step();
            }
            let now = self.model.time_s();
            if self.schedule.due(now) {
                self.latest = PoseReading::Tracked {
                    pose: self.point(),
                    stamp_s: now,
                };
                self.schedule.taken(now);
            }
        }
        Ok(())
    }
}

impl Rig for ReducedRig {
    fn name(&self) -> &'static str {
        "reduced"
    }
    fn true_pose(&self) -> Option<PlanarPose> {
        Some(self.point())
    }
}
