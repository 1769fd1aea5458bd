//! The MuJoCo twin: the scene, the ERM and steering actuators, the arm's pose, and stepping; the
//! twin's camera; the reduced-order model; and both behind the rig traits of `vfm-core`.

pub mod arm;
pub mod camera;
pub mod export;
pub mod names;
pub mod objects;
pub mod pad_contact;
pub mod params;
pub mod reduced;
mod reduced_rig;
mod rig;
pub mod scene;
mod scene_geometry;
pub mod sim;
pub mod view;

use std::path::PathBuf;

pub use objects::ObjectKind;
pub use pad_contact::PadContact;
pub use params::{default_grip_n, inclination_grips_n, MechanismParams, ParamsFile};
pub use reduced_rig::ReducedRig;
pub use rig::{PoseMode, TwinRig};
pub use scene::{ModelSource, SceneKind};
pub use scene_geometry::{body_poses, scene_geometry};
pub use sim::{ArmMode, Grip, Twin, TwinConfig};

/// What can go wrong building or stepping the twin.
#[derive(Debug, thiserror::Error)]
pub enum TwinError {
    #[error("unknown object `{name}` (known: {known})")]
    UnknownObject { name: String, known: String },
    #[error("cannot read model file {path}: {reason}")]
    ModelFile { path: PathBuf, reason: String },
    #[error("cannot write {path}: {reason}")]
    WriteFile { path: PathBuf, reason: String },
    #[error("MuJoCo cannot compile {scene}: {reason}")]
    ModelCompile { scene: String, reason: String },
    #[error("model is missing the {kind} `{name}` the twin drives")]
    MissingName { kind: &'static str, name: String },
    #[error("twin parameters: {reason}")]
    Params { reason: String },
    #[error("gen3.urdf: {reason}")]
    Urdf { reason: String },
    #[error("invalid setting: {0}")]
    InvalidSetting(String),
    #[error("the object slid out of the grasp at t = {time_s:.3} s (centre at ({x_mm:.1}, {y_mm:.1}) mm from O: the pad is past its edge)")]
    ObjectLost { time_s: f64, x_mm: f64, y_mm: f64 },
    #[error("simulation diverged at t = {time_s:.4} s: {reason}")]
    Diverged { time_s: f64, reason: String },
}

impl From<TwinError> for vfm_core::RigError {
    /// The object leaving the grasp is an outcome protocols look for; everything else stays typed
    /// inside.
    fn from(error: TwinError) -> Self {
        match error {
            TwinError::ObjectLost { time_s, x_mm, y_mm } => {
                vfm_core::RigError::ObjectLost { time_s, x_mm, y_mm }
            }
            other => vfm_core::RigError::backend(other),
        }
    }
}
