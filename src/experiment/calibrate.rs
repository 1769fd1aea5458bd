//! Calibration of the twin's unstated parameters against measured speeds: the pad-object friction
//! of each object, fitted on the reduced-order model (cheap), to the thesis' Table 5.3 velocities by
//! default or to a CSV of speeds measured on the real rig.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::rig::{ReducedRig, SafeRig};
use crate::twin::params::ParamsFile;
use crate::twin::reduced::{ReducedModel, ReducedParams};
use crate::twin::{ModelSource, ObjectKind};

use super::mechanism::{random_step_velocity, StepProtocol};

#[derive(Debug, thiserror::Error)]
pub enum CalibrationError {
    #[error("cannot read targets {path}: {reason}")]
    Unreadable { path: PathBuf, reason: String },
    #[error("targets {path} line {line}: {reason}")]
    Malformed { path: PathBuf, line: usize, reason: String },
    #[error(transparent)]
    Twin(#[from] crate::twin::TwinError),
    #[error(transparent)]
    Rig(#[from] crate::rig::RigError),
}

/// A measured speed to fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedTarget {
    pub object: ObjectKind,
    pub velocity_mm_s: f64,
}

/// Table 5.3's mean velocities (the cardboard did not translate: no target).
pub fn thesis_targets() -> Vec<SpeedTarget> {
    [
        (ObjectKind::UtilityKnife, 9.7),
        (ObjectKind::Ruler, 1.95),
        (ObjectKind::IdCard, 12.95),
        (ObjectKind::PaperSheet, 1.41),
        (ObjectKind::Paperboard, 1.84),
    ]
    .into_iter()
    .map(|(object, velocity_mm_s)| SpeedTarget { object, velocity_mm_s })
    .collect()
}

/// Reads `object,velocity_mm_s` rows (a header line and `#` comments allowed).
pub fn read_targets_csv(path: &Path) -> Result<Vec<SpeedTarget>, CalibrationError> {
    let text = std::fs::read_to_string(path).map_err(|e| CalibrationError::Unreadable { path: path.into(), reason: e.to_string() })?;
    let mut targets = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || (i == 0 && line.starts_with("object")) {
            continue;
        }
        let malformed = |reason: String| CalibrationError::Malformed { path: path.into(), line: i + 1, reason };
        let (name, value) = line.split_once(',').ok_or_else(|| malformed(format!("expected `object,velocity_mm_s`, got `{line}`")))?;
        let object: ObjectKind = name.trim().parse().map_err(|e: crate::twin::TwinError| malformed(e.to_string()))?;
        let velocity_mm_s: f64 = value.trim().parse().map_err(|_| malformed(format!("`{}` is not a number", value.trim())))?;
        if !(velocity_mm_s.is_finite() && velocity_mm_s >= 0.0) {
            return Err(malformed(format!("velocity {velocity_mm_s} must be >= 0")));
        }
        targets.push(SpeedTarget { object, velocity_mm_s });
    }
    if targets.is_empty() {
        return Err(CalibrationError::Malformed { path: path.into(), line: 0, reason: "no targets".into() });
    }
    Ok(targets)
}

/// Operating point of the protocol the targets were measured with.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct OperatingPoint {
    pub freq_hz: f64,
    pub grip_n: f64,
    pub protocol: StepProtocol,
}

/// Mean random-step speed (mm/s) of `object` on the reduced model with the given friction.
pub fn reduced_speed(source: &ModelSource, object: ObjectKind, friction: f64, op: &OperatingPoint) -> Result<f64, CalibrationError> {
    let mut params = ReducedParams::from_model(source, object)?;
    params.friction = friction;
    let model = ReducedModel::new(params, op.grip_n, 0.0);
    let mut rig = SafeRig::new(ReducedRig::new(model, 30.0, [0.0, 0.0]));
    let settings = crate::rig::RunSettings { freq_hz: op.freq_hz, ..Default::default() };
    let protocol = protocol_within_grasp(source, object, &op.protocol)?;
    Ok(random_step_velocity(&mut rig, &protocol, &settings, None)?.velocity_mm_s.mean)
}

/// The protocol with its random walk kept inside `object`'s grasp (a narrow ruler leaves it past ±8 mm).
pub fn protocol_within_grasp(source: &ModelSource, object: ObjectKind, protocol: &StepProtocol) -> Result<StepProtocol, CalibrationError> {
    let reach = crate::twin::scene::grasp_reach_m(source, object)?;
    Ok(StepProtocol { recentre_m: protocol.recentre_m.min(0.6 * reach), ..*protocol })
}

/// One object's fit.
#[derive(Debug, Clone, Serialize)]
pub struct FrictionFit {
    pub object: ObjectKind,
    pub friction: f64,
    pub target_mm_s: f64,
    pub predicted_mm_s: f64,
    /// (predicted - target) / target.
    pub relative_residual: f64,
    /// The MuJoCo twin's speed with the friction it ends with, when confirmed.
    pub mujoco_mm_s: Option<f64>,
    /// The friction after the search in MuJoCo (the value written), when confirmed.
    pub mujoco_friction: Option<f64>,
    /// Every MuJoCo evaluation of that search.
    pub mujoco_probes: Vec<FrictionProbe>,
}

impl FrictionFit {
    /// The value the calibrated file gets: MuJoCo's where it was searched, else the reduced model's.
    pub fn final_friction(&self) -> f64 {
        self.mujoco_friction.unwrap_or(self.friction)
    }
}

/// One evaluation of the search in MuJoCo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrictionProbe {
    pub friction: f64,
    pub speed_mm_s: f64,
}

/// Friction range searched in MuJoCo (TPU on steel, plastics and paper, generously).
pub const MUJOCO_FRICTION_RANGE: (f64, f64) = (0.05, 1.5);

/// Searches the friction again with MuJoCo's speed, from the reduced model's fit: the two agree on the
/// disk but not on every object (the pad lifts off for part of each cycle and the reduced model has no
/// impacts), and MuJoCo is the reference. Above the speed's peak at very low friction, more friction
/// means more stick and less drift, so the search steps ×1.4 from the start until the target is
/// bracketed, then bisects in log μ. Returns the probe nearest the target and all probes.
pub fn refine_friction_in_mujoco<E>(
    target_mm_s: f64,
    start: f64,
    tolerance: f64,
    max_evaluations: usize,
    mut speed_at: impl FnMut(f64) -> Result<f64, E>,
) -> Result<(FrictionProbe, Vec<FrictionProbe>), E> {
    let (min, max) = MUJOCO_FRICTION_RANGE;
    let mut probes: Vec<FrictionProbe> = Vec::new();
    let mut probe = |mu: f64, probes: &mut Vec<FrictionProbe>| -> Result<FrictionProbe, E> {
        let p = FrictionProbe { friction: mu, speed_mm_s: speed_at(mu)? };
        probes.push(p);
        Ok(p)
    };
    let close_enough = |p: &FrictionProbe| (p.speed_mm_s / target_mm_s - 1.0).abs() <= tolerance;
    let first = probe(start.clamp(min, max), &mut probes)?;
    // too fast: below the target's friction; too slow: above it
    let (mut too_fast, mut too_slow) = if first.speed_mm_s > target_mm_s { (Some(first), None) } else { (None, Some(first)) };
    while !close_enough(probes.last().unwrap()) && probes.len() < max_evaluations {
        let next_mu = match (too_fast, too_slow) {
            (Some(a), Some(b)) => (a.friction * b.friction).sqrt(),
            (Some(a), None) if a.friction < max => (a.friction * 1.4).min(max),
            (None, Some(b)) if b.friction > min => (b.friction / 1.4).max(min),
            _ => break, // the range's end without a bracket: the target is out of reach
        };
        let p = probe(next_mu, &mut probes)?;
        if p.speed_mm_s > target_mm_s {
            too_fast = Some(p);
        } else {
            too_slow = Some(p);
        }
    }
    let best = *probes
        .iter()
        .min_by(|a, b| (a.speed_mm_s - target_mm_s).abs().total_cmp(&(b.speed_mm_s - target_mm_s).abs()))
        .expect("one probe at least");
    Ok((best, probes))
}

/// Coarse grid then two finer passes around the best value: the speed is not monotonic in the
/// friction (too little: no grip in the stick phase; too much: no slip), so no bisection.
pub fn fit_friction(target: SpeedTarget, mut speed_at: impl FnMut(f64) -> Result<f64, CalibrationError>) -> Result<FrictionFit, CalibrationError> {
    let mut best = (f64::INFINITY, 0.5, 0.0);
    let mut consider = |mu: f64, best: &mut (f64, f64, f64)| -> Result<(), CalibrationError> {
        let v = speed_at(mu)?;
        let miss = (v - target.velocity_mm_s).abs();
        if miss < best.0 {
            *best = (miss, mu, v);
        }
        Ok(())
    };
    // TPU against plastics, metal and paper: 0.15..1.2 (a fit outside that is a model gap, not a value).
    for i in 0..=21 {
        consider(0.15 + 0.05 * f64::from(i), &mut best)?;
    }
    for step in [0.01, 0.002] {
        let centre = best.1;
        for k in -4..=4 {
            let mu = centre + step * f64::from(k);
            if (0.15..=1.2).contains(&mu) {
                consider(mu, &mut best)?;
            }
        }
    }
    let (_, friction, predicted) = best;
    Ok(FrictionFit {
        object: target.object,
        friction,
        target_mm_s: target.velocity_mm_s,
        predicted_mm_s: predicted,
        relative_residual: (predicted - target.velocity_mm_s) / target.velocity_mm_s.max(1e-9),
        mujoco_mm_s: None,
        mujoco_friction: None,
        mujoco_probes: Vec::new(),
    })
}

/// The parameter file with the fitted frictions written in (and where they came from).
pub fn calibrated_params(base: &str, fits: &[FrictionFit], what: &str) -> Result<String, CalibrationError> {
    let mut file = ParamsFile::parse(base)?;
    for fit in fits {
        if let Some(entry) = file.objects.get_mut(fit.object.file_stem()) {
            entry.tangential = (fit.final_friction() * 1000.0).round() / 1000.0;
            entry.source = match (fit.mujoco_friction, fit.mujoco_mm_s) {
                (Some(_), Some(v)) => format!(
                    "calibrated by `vfm calibrate` to {what}: {:.2} mm/s (reduced-model fit {:.3}, then searched in MuJoCo: {v:.2} mm/s)",
                    fit.target_mm_s, fit.friction
                ),
                _ => format!("calibrated by `vfm calibrate` on the reduced model to {what}: {:.2} mm/s", fit.target_mm_s),
            };
        }
    }
    Ok(serde_json::to_string_pretty(&file).expect("params serialize") + "\n")
}
