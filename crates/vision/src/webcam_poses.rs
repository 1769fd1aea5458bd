//! The hardware rig's pose source: a webcam (or a recorded video) through the same ArUco tracker
//! the twin's rendered frames go through. Frames are stamped with the rig's wall clock when
//! grabbed; a camera that stops delivering, or a finished video, reads as "not tracked", never as a
//! stale pose.

use std::time::Instant;

use vfm_core::{CameraShot, MarkerDetection, NotTracked, PoseReading, PoseSource, RigError};

use crate::tracker::Observation;
use crate::{Frame, ObjectTracker, VideoSource, VisionError};

pub struct WebcamPoses {
    source: VideoSource,
    tracker: ObjectTracker,
    clock_start: Instant,
    frame_hz: f64,
    /// Controlled point on the object (m, object frame).
    point_local_m: [f64; 2],
    /// The last frame and what was detected in it, for viewers.
    last_frame: Option<Frame>,
    last_detections: Vec<MarkerDetection>,
    last_markers: Option<vfm_core::FrameMarkers>,
}

impl WebcamPoses {
    /// `clock_start` must be the rig's clock origin, so pose stamps and the run loop share one
    /// clock.
    pub fn new(
        source: VideoSource,
        tracker: ObjectTracker,
        clock_start: Instant,
        frame_hz: f64,
        point_local_m: [f64; 2],
    ) -> Self {
        Self {
            source,
            tracker,
            clock_start,
            frame_hz,
            point_local_m,
            last_frame: None,
            last_detections: Vec::new(),
            last_markers: None,
        }
    }
}

impl PoseSource for WebcamPoses {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError> {
        let stamp_s = self.clock_start.elapsed().as_secs_f64();
        self.last_markers = None;
        let frame = match self.source.next_frame() {
            Ok(Some((frame, _))) => frame,
            Ok(None) => {
                return Ok(PoseReading::NotTracked {
                    stamp_s,
                    reason: NotTracked::VideoEnded,
                })
            }
            Err(e @ VisionError::CorruptImage { .. }) => {
                return Ok(PoseReading::NotTracked {
                    stamp_s,
                    reason: NotTracked::CorruptFrame {
                        detail: e.to_string(),
                    },
                })
            }
            Err(e) => {
                return Ok(PoseReading::NotTracked {
                    stamp_s,
                    reason: NotTracked::CameraFailed {
                        detail: e.to_string(),
                    },
                })
            }
        };
        // The pose is as old as the frame's capture, not as the moment it was read.
        let stamp_s = self
            .source
            .last_capture()
            .saturating_duration_since(self.clock_start)
            .as_secs_f64();
        let observed = self
            .tracker
            .observe(&frame, stamp_s)
            .map_err(RigError::backend)?;
        self.last_detections = self
            .tracker
            .last_detections()
            .iter()
            .map(MarkerDetection::from)
            .collect();
        self.last_frame = Some(frame);
        self.last_markers = Some(observed.frame_markers(self.tracker.last_detections()));
        Ok(match observed {
            Observation::Tracked(t) => PoseReading::Tracked {
                pose: t.pose_o.point(self.point_local_m),
                stamp_s: t.timestamp_s,
            },
            Observation::NotTracked {
                timestamp_s,
                reason,
            } => PoseReading::NotTracked {
                stamp_s: timestamp_s,
                reason,
            },
        })
    }

    fn frame_hz(&self) -> f64 {
        self.frame_hz
    }

    fn latest_markers(&self) -> Option<vfm_core::FrameMarkers> {
        self.last_markers.clone()
    }

    fn camera_shot(&self) -> Option<CameraShot<'_>> {
        let frame = self.last_frame.as_ref()?;
        Some(CameraShot {
            width: frame.width,
            height: frame.height,
            rgb8: &frame.rgb,
            window: frame.window,
            intrinsics: self.tracker.intrinsics().pinhole(),
            detections: &self.last_detections,
            pose_world: None,
        })
    }
}
