//! The VFM's interface layer: the capability traits every rig implements (a finger, a pose source,
//! a clock), the value types they exchange, the safety wrapper, the one run loop with its observer,
//! the pure controllers, and fakes for tests. It knows no backend: no MuJoCo, OpenCV, Rerun or
//! serial port is in its dependency tree, so a backend can never leak into a controller or the
//! loop.

pub mod control;
mod error;
pub mod fake;
mod finger;
mod pose;
mod pose_source;
mod rig;
mod run;
mod safety;
mod scene;
mod schedule;

pub use error::RigError;
pub use finger::{
    check_erm_duty_cycle, Finger, FingerTelemetry, LinkCounters, Spin, MAX_ERM_PULSE_PERIOD_S,
    MIN_ERM_PULSE_PERIOD_S,
};
pub use pose::{wrap_pi, PlanarPose, Pose3};
pub use pose_source::{
    CameraShot, FrameMarkers, MarkerDetection, NotTracked, PinholeIntrinsics, PoseReading,
    PoseSource, SensorWindow,
};
pub use rig::{Clock, Rig, WorldView};
pub use run::{
    run_controller, run_controller_observed, FrameRecord, NullObserver, RunObserver, RunReport,
    RunSettings, RunStart, DEFAULT_ERM_STEER_TOLERANCE_DEG, MAX_ERM_HZ, MIN_ERM_HZ,
};
pub use safety::{SafeRig, SafetyEvent};
pub use scene::{GeomShape, SceneBody, SceneGeom, SceneGeometry};
pub use schedule::FrameSchedule;
