//! The rig: small capability traits (finger, pose source, clock), their backends (the twin; the real
//! finger over serial), the safety wrapper around any of them, and the one run loop.

mod hardware;
mod reduced_rig;
mod run;
mod safety;
mod twin_rig;
mod webcam;

pub use hardware::{HardwareRig, SerialFinger, VirtualFingerRig};
pub use reduced_rig::ReducedRig;
pub use run::{run_controller, run_controller_logged, FrameRecord, RunReport, RunSettings, DEFAULT_ERM_STEER_TOLERANCE_DEG};
pub use safety::{SafeRig, SafetyEvent};
pub use twin_rig::{PoseMode, TwinRig};
pub use webcam::WebcamPoses;

use crate::twin::sim::PlanarPose;
use crate::twin::Spin;

/// A camera frame and where it was taken from, for logging.
pub struct CameraSnapshot<'a> {
    pub frame: &'a crate::vision::Frame,
    pub intrinsics: &'a crate::vision::CameraIntrinsics,
    pub pose_world: (nalgebra::Vector3<f64>, nalgebra::Matrix3<f64>),
}

/// What the finger reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FingerTelemetry {
    pub steer_rad: f64,
    /// ERM speed (Hz, signed).
    pub erm_hz: f64,
    pub homed: bool,
    pub faulted: bool,
}

/// The finger: steer, vibrate, stop, report.
pub trait Finger {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError>;
    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError>;
    fn stop_erm(&mut self) -> Result<(), RigError>;
    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError>;
}

/// The latest object pose, with the time of the frame it came from.
#[derive(Debug, Clone, PartialEq)]
pub enum PoseReading {
    Tracked { pose: PlanarPose, stamp_s: f64 },
    NotTracked { stamp_s: f64, reason: String },
}

impl PoseReading {
    pub fn stamp_s(&self) -> f64 {
        match self {
            PoseReading::Tracked { stamp_s, .. } | PoseReading::NotTracked { stamp_s, .. } => *stamp_s,
        }
    }
}

/// Where object poses come from (rendered camera, ground truth, webcam).
pub trait PoseSource {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError>;
    /// The camera frame rate (Hz): the loop runs at it.
    fn frame_hz(&self) -> f64;
}

/// Time: simulated (the twin steps its physics to reach it) or wall time (hardware sleeps).
pub trait Clock {
    fn now_s(&self) -> f64;
    fn wait_until(&mut self, t_s: f64) -> Result<(), RigError>;
}

/// Everything the run loop needs.
pub trait Rig: Finger + PoseSource + Clock {
    /// Short name for reports (`twin`, `hardware`).
    fn name(&self) -> &'static str;
    /// Ground truth of the object's pose, where the rig knows it (the twin).
    fn true_pose(&self) -> Option<PlanarPose> {
        None
    }
    /// The MuJoCo twin behind the rig, if any (for logging its 3-D scene).
    fn twin(&self) -> Option<&crate::twin::Twin> {
        None
    }
    /// The serial link's counters, where the rig has a link (hardware, virtual finger).
    fn link_stats(&self) -> Option<vfm_link::LinkStats> {
        None
    }
    /// The last camera frame the pose source tracked, its intrinsics and the camera's world pose
    /// (OpenCV axes), where the rig has them (for the viewer).
    fn camera_view(&self) -> Option<CameraSnapshot<'_>> {
        None
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RigError {
    #[error(transparent)]
    Twin(#[from] crate::twin::TwinError),
    #[error(transparent)]
    Link(#[from] vfm_link::LinkError),
    #[error("finger fault: {0}")]
    Fault(String),
    #[error("{0}")]
    Setup(String),
    #[error("interrupted (Ctrl-C)")]
    Interrupted,
}
