//! The hardware rig's pose source: a webcam (or a recorded video) through the same ArUco tracker the
//! twin's rendered frames go through. Frames are stamped with the rig's wall clock when grabbed; a
//! camera that stops delivering, or a finished video, reads as "not tracked", never as a stale pose.

use std::time::Instant;

use crate::twin::sim::PlanarPose;
use crate::vision::tracker::Observation;
use crate::vision::{ObjectTracker, VideoSource};

use super::{PoseReading, PoseSource, RigError};

pub struct WebcamPoses {
    source: VideoSource,
    tracker: ObjectTracker,
    clock_start: Instant,
    frame_hz: f64,
    /// Controlled point on the object (m, object frame).
    point_local_m: [f64; 2],
}

impl WebcamPoses {
    /// `clock_start` must be the rig's clock origin, so pose stamps and the run loop share one clock.
    pub fn new(source: VideoSource, tracker: ObjectTracker, clock_start: Instant, frame_hz: f64, point_local_m: [f64; 2]) -> Self {
        Self { source, tracker, clock_start, frame_hz, point_local_m }
    }
}

impl PoseSource for WebcamPoses {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError> {
        let stamp_s = self.clock_start.elapsed().as_secs_f64();
        let frame = match self.source.next_frame() {
            Ok(Some((frame, _))) => frame,
            Ok(None) => return Ok(PoseReading::NotTracked { stamp_s, reason: "the video ended".into() }),
            Err(e) => return Ok(PoseReading::NotTracked { stamp_s, reason: format!("camera: {e}") }),
        };
        let observed = self.tracker.observe(&frame, stamp_s).map_err(|e| RigError::Setup(format!("tracker: {e}")))?;
        Ok(match observed {
            Observation::Tracked(t) => {
                let p = t.pose_o.point(self.point_local_m);
                PoseReading::Tracked { pose: PlanarPose { x_m: p.x_m, y_m: p.y_m, yaw_rad: p.yaw_rad }, stamp_s: t.timestamp_s }
            }
            Observation::NotTracked { timestamp_s, reason } => PoseReading::NotTracked { stamp_s: timestamp_s, reason: format!("{reason:?}") },
        })
    }

    fn frame_hz(&self) -> f64 {
        self.frame_hz
    }
}
