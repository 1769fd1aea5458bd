//! The camera pipeline, backend-agnostic: an image and the camera's intrinsics in, marker poses and
//! the object's pose in frame O out. The same code reads frames rendered by the twin and a real
//! webcam; it knows nothing of MuJoCo (the twin's camera renders into [`Frame`]s in `vfm-twin`).

pub mod calibrate;
pub mod checks;
pub mod degrade;
pub mod detector;
pub mod edges;
pub mod frame;
pub mod intrinsics;
pub mod layout;
pub mod markers;
pub mod mjpeg;
pub mod sheet;
pub mod tracker;
pub mod webcam;
mod webcam_poses;

use std::path::PathBuf;

pub use degrade::Degradation;
pub use detector::{DetectedMarker, MarkerDetector, MarkerPose};
pub use frame::{Frame, SensorWindow};
pub use intrinsics::CameraIntrinsics;
pub use layout::{MarkerLayout, ObjectBoard, ObjectMarker, ReferenceMarker};
pub use tracker::{ObjectTracker, Observation, Tracked};
pub use vfm_core::{NotTracked, PlanarPose};
pub use webcam::{VideoInput, VideoSource};
pub use webcam_poses::WebcamPoses;

/// What can go wrong in the camera pipeline. Detection failures are not errors: they are
/// [`Observation::NotTracked`] results.
#[derive(Debug, thiserror::Error)]
pub enum VisionError {
    #[error("cannot read {path}: {reason}")]
    Read { path: PathBuf, reason: String },
    #[error("cannot write {path}: {reason}")]
    Write { path: PathBuf, reason: String },
    #[error("{path} is not a valid {what}: {reason}")]
    Parse {
        path: PathBuf,
        what: &'static str,
        reason: String,
    },
    #[error(
        "cannot decode image {path}: not a readable image file (corrupt or unsupported format)"
    )]
    CorruptImage { path: PathBuf },
    #[error("image is {got_w}x{got_h} but the intrinsics are for {want_w}x{want_h}")]
    ImageSize {
        got_w: u32,
        got_h: u32,
        want_w: u32,
        want_h: u32,
    },
    #[error("bad image buffer: {0}")]
    BadBuffer(String),
    #[error("invalid setting: {0}")]
    InvalidSetting(String),
    #[error("cannot open video source {source_name}: {reason}")]
    VideoOpen { source_name: String, reason: String },
    #[error("calibration failed: {0}")]
    Calibration(String),
    #[error("OpenCV: {0}")]
    OpenCv(#[from] opencv::Error),
}
