//! Calibration of the twin's unstated parameters against measured speeds, fitted on the
//! reduced-order model (cheap) and searched again in MuJoCo: the ERM's eccentric mass and the
//! bending plate's stiffness to fig. 5.4 curves measured on the rig (the thesis gives none in
//! numbers), the pad-object friction of each object to the thesis' Table 5.3 velocities by default
//! or to a CSV of speeds measured on the real rig, and fig. 5.5's two grips to its thresholds.

use std::path::PathBuf;

use serde::Serialize;

use vfm_core::SafeRig;
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::ReducedRig;
use vfm_twin::{ModelSource, ObjectKind};

use crate::mechanism::{random_step_velocity, StepProtocol};

mod friction;
mod grip;
mod mechanism;
mod report;
mod targets;

pub use friction::*;
pub use grip::*;
pub use mechanism::*;
pub use report::*;
pub use targets::*;

#[derive(Debug, thiserror::Error)]
pub enum CalibrationError {
    #[error("cannot read targets {path}: {reason}")]
    Unreadable { path: PathBuf, reason: String },
    #[error("targets {path} line {line}: {reason}")]
    Malformed {
        path: PathBuf,
        line: usize,
        reason: String,
    },
    #[error(transparent)]
    Twin(#[from] vfm_twin::TwinError),
    #[error(transparent)]
    Rig(#[from] vfm_core::RigError),
}

/// Operating point of the protocol the targets were measured with.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct OperatingPoint {
    pub freq_hz: f64,
    pub grip_n: f64,
    pub protocol: StepProtocol,
}

/// Mean random-step speed (mm/s) of `object` on the reduced model with the given friction.
pub fn reduced_speed(
    source: &ModelSource,
    object: ObjectKind,
    friction: f64,
    op: &OperatingPoint,
) -> Result<f64, CalibrationError> {
    let mut params = ReducedParams::from_model(source, object)?;
    params.friction = friction;
    let model = ReducedModel::new(params, op.grip_n, 0.0);
    let mut rig = SafeRig::new(ReducedRig::new(model, 30.0, [0.0, 0.0]));
    let settings = vfm_core::RunSettings {
        freq_hz: op.freq_hz,
        ..Default::default()
    };
    let protocol = protocol_within_grasp(source, object, &op.protocol)?;
    Ok(random_step_velocity(&mut rig, &protocol, &settings, None)?
        .velocity_mm_s
        .mean)
}

/// The protocol with its random walk kept inside `object`'s grasp (a narrow ruler leaves it past ±8
/// mm).
pub fn protocol_within_grasp(
    source: &ModelSource,
    object: ObjectKind,
    protocol: &StepProtocol,
) -> Result<StepProtocol, CalibrationError> {
    let reach = vfm_twin::scene::grasp_reach_m(source, object)?;
    Ok(StepProtocol {
        recentre_m: protocol.recentre_m.min(0.6 * reach),
        ..*protocol
    })
}
