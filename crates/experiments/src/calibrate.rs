//! Calibration of the twin's unstated parameters against measured speeds, fitted on the reduced-order
//! model (cheap) and searched again in MuJoCo: the ERM's eccentric mass and the bending plate's
//! stiffness to fig. 5.4 curves measured on the rig (the thesis gives none in numbers), the pad-object
//! friction of each object to the thesis' Table 5.3 velocities by default or to a CSV of speeds
//! measured on the real rig, and fig. 5.5's two grips to its thresholds.

use std::path::{Path, PathBuf};

use serde::Serialize;

use vfm_core::SafeRig;
use vfm_twin::params::ParamsFile;
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::ReducedRig;
use vfm_twin::{ModelSource, ObjectKind};

use crate::mechanism::{random_step_velocity, StepProtocol};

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

/// A measured speed to fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedTarget {
    pub object: ObjectKind,
    pub velocity_mm_s: f64,
}

/// Table 5.3's mean velocities (the cardboard did not translate: no target).
pub fn thesis_targets() -> Vec<SpeedTarget> {
    ObjectKind::ALL
        .into_iter()
        .filter_map(|object| {
            crate::thesis::table_5_3(object).map(|row| SpeedTarget {
                object,
                velocity_mm_s: row.velocity_mm_s[0],
            })
        })
        .collect()
}

/// Reads `object,velocity_mm_s` rows (a header line and `#` comments allowed).
pub fn read_targets_csv(path: &Path) -> Result<Vec<SpeedTarget>, CalibrationError> {
    let text = std::fs::read_to_string(path).map_err(|e| CalibrationError::Unreadable {
        path: path.into(),
        reason: e.to_string(),
    })?;
    let mut targets = Vec::new();
    let mut lines_of: Vec<(ObjectKind, usize)> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || (i == 0 && line.starts_with("object")) {
            continue;
        }
        let malformed = |reason: String| CalibrationError::Malformed {
            path: path.into(),
            line: i + 1,
            reason,
        };
        let (name, value) = line
            .split_once(',')
            .ok_or_else(|| malformed(format!("expected `object,velocity_mm_s`, got `{line}`")))?;
        let object: ObjectKind = name
            .trim()
            .parse()
            .map_err(|e: vfm_twin::TwinError| malformed(e.to_string()))?;
        let velocity_mm_s: f64 = value
            .trim()
            .parse()
            .map_err(|_| malformed(format!("`{}` is not a number", value.trim())))?;
        if !(velocity_mm_s.is_finite() && velocity_mm_s > 0.0) {
            return Err(malformed(format!("velocity {velocity_mm_s} must be > 0 (an object that does not move leaves no friction to fit)")));
        }
        if let Some(first) = lines_of.iter().find(|(o, _)| *o == object).map(|(_, l)| *l) {
            return Err(malformed(format!(
                "`{object}` already has a target on line {first}"
            )));
        }
        lines_of.push((object, i + 1));
        targets.push(SpeedTarget {
            object,
            velocity_mm_s,
        });
    }
    if targets.is_empty() {
        return Err(CalibrationError::Malformed {
            path: path.into(),
            line: 0,
            reason: "no targets".into(),
        });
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

/// The protocol with its random walk kept inside `object`'s grasp (a narrow ruler leaves it past ±8 mm).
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
    /// The object's net speed per step at that friction (mm/s): below
    /// [`TRANSLATES_ABOVE_MM_S`](crate::mechanism::TRANSLATES_ABOVE_MM_S) it does not translate, and the
    /// speed matched is the estimator's floor (a point stuck to the pad reads ~1.6 mm/s per frame).
    pub mujoco_net_mm_s: Option<f64>,
}

impl FrictionFit {
    /// Confirmed in MuJoCo, and the object does not translate there: the target was matched by the
    /// per-frame estimator's floor, not by motion.
    pub fn holds_in_mujoco(&self) -> bool {
        self.mujoco_net_mm_s
            .is_some_and(|v| v <= crate::mechanism::TRANSLATES_ABOVE_MM_S)
    }
}

/// A fit further than this from its target (relative) did not reach it: the issue's ±25 %.
pub const REACH_TOLERANCE: f64 = 0.25;

impl FrictionFit {
    /// Where no friction searched comes within [`REACH_TOLERANCE`] of the target: the speeds and μ
    /// searched (MuJoCo's search, else the reduced model's fit).
    pub fn out_of_reach(&self) -> Option<String> {
        match self.mujoco_mm_s {
            Some(v) if (v / self.target_mm_s - 1.0).abs() > REACH_TOLERANCE => {
                let (lo, hi) = self
                    .mujoco_probes
                    .iter()
                    .fold((f64::MAX, f64::MIN), |(lo, hi), p| {
                        (lo.min(p.speed_mm_s), hi.max(p.speed_mm_s))
                    });
                let (mu_lo, mu_hi) = self
                    .mujoco_probes
                    .iter()
                    .fold((f64::MAX, f64::MIN), |(lo, hi), p| {
                        (lo.min(p.friction), hi.max(p.friction))
                    });
                Some(format!(
                    "{lo:.1}–{hi:.1} mm/s for μ {mu_lo:.2}–{mu_hi:.2} in MuJoCo, target {:.2}",
                    self.target_mm_s
                ))
            }
            None if self.relative_residual.abs() > REACH_TOLERANCE => Some(format!(
                "{:.2} mm/s at best on the reduced model (μ {:.3}), target {:.2}",
                self.predicted_mm_s, self.friction, self.target_mm_s
            )),
            _ => None,
        }
    }

    /// The value the calibrated file gets: MuJoCo's where it was searched, else the reduced model's.
    pub fn final_friction(&self) -> f64 {
        self.mujoco_friction.unwrap_or(self.friction)
    }
}

/// The pad's resonance along ξ with `object` stuck to it, on the bending plate (Hz):
/// √(k_ξ / (m_pad + M)) / 2π. In the twin the drift is this resonance driven by the ERM, so where it
/// sits against the ERM's frequency sets how fast an object drifts, whatever its friction.
pub fn loaded_plate_resonance_hz(
    source: &ModelSource,
    object: ObjectKind,
) -> Result<f64, CalibrationError> {
    let p = ReducedParams::from_model(source, object)?;
    Ok((p.plate_stiffness_n_m / (p.pad_mass_kg + p.object_mass_kg)).sqrt() / std::f64::consts::TAU)
}

/// Sheets this thin or thinner bend under the pad and the ball; the twin's objects are rigid plates.
const FLEXIBLE_SHEET_MAX_THICKNESS_MM: f64 = 0.05;

/// Table 5.3's stiff thin plates, whose speeds the thesis measured falling with their mass.
const RIGID_PLATES: [ObjectKind; 3] = [
    ObjectKind::UtilityKnife,
    ObjectKind::Ruler,
    ObjectKind::IdCard,
];

/// For each object whose target the fit did not match (out of reach, or matched without motion): the
/// physics the twin lacks, with the numbers that show it, measured on `source` (the file fitted). The
/// issue asks for this instead of a tuned-away number.
pub fn missing_physics(
    fits: &[FrictionFit],
    source: &ModelSource,
    freq_hz: f64,
) -> Result<Vec<String>, CalibrationError> {
    let mut notes = Vec::new();
    let matched: Vec<&FrictionFit> = fits
        .iter()
        .filter(|f| f.out_of_reach().is_none() && !f.holds_in_mujoco())
        .collect();
    // each resonance compiles the object's scene: once per object, and only if some target is out of reach
    let mut resonances: Vec<(ObjectKind, f64)> = Vec::new();
    if fits
        .iter()
        .any(|f| f.out_of_reach().is_some() && !f.holds_in_mujoco())
    {
        for fit in fits {
            resonances.push((fit.object, loaded_plate_resonance_hz(source, fit.object)?));
        }
    }
    let resonance_of = |object: ObjectKind| {
        resonances
            .iter()
            .find(|(o, _)| *o == object)
            .map_or(f64::NAN, |(_, hz)| *hz)
    };
    for fit in fits {
        let (thickness_mm, mass_g) = fit.object.thesis_thickness_mm_and_mass_g();
        if fit.holds_in_mujoco() {
            notes.push(if thickness_mm <= FLEXIBLE_SHEET_MAX_THICKNESS_MM {
                format!(
                    "{}: its flexibility. The twin's {thickness_mm} mm sheet is a rigid plate, which the pad's \
                     vibration does not break loose at the friction written; the real sheet bends around the pad \
                     and the ball and moves as a membrane, which no rigid body reproduces.",
                    fit.object
                )
            } else {
                format!(
                    "{}: it holds in the twin at the friction written (net {:.2} mm/s per step) where the rig moved it; \
                     the drive does not break its stick at this grip, and the report cannot name a term that would.",
                    fit.object,
                    fit.mujoco_net_mm_s.unwrap_or_default()
                )
            });
            continue;
        }
        let Some(reach) = fit.out_of_reach() else {
            continue;
        };
        // MuJoCo's probes where it was searched, else the reduced model's closest point only
        let speeds: Vec<f64> = if fit.mujoco_probes.is_empty() {
            vec![fit.predicted_mm_s]
        } else {
            fit.mujoco_probes.iter().map(|p| p.speed_mm_s).collect()
        };
        let (too_fast, too_slow) = (
            speeds.iter().all(|&v| v > fit.target_mm_s),
            speeds.iter().all(|&v| v < fit.target_mm_s),
        );
        let own = resonance_of(fit.object);
        let others: Vec<String> = matched
            .iter()
            .map(|o| format!("{} {:.0} Hz", o.object, resonance_of(o.object)))
            .collect();
        let resonance = format!(
            "In the twin the drift is the resonance of the pad and the object stuck to it on the bending plate along ξ, \
             √(k_ξ/(m_pad + M))/2π: {own:.0} Hz with its {mass_g} g against the ERM's {freq_hz} Hz ({})",
            if others.is_empty() { "no object matched to compare".to_string() } else { others.join(", ") }
        );
        if !too_fast && !too_slow {
            notes.push(format!(
                "{}: out of reach ({reach}): its speed jumps across the target between frictions searched, between \
                 sticking and sliding, so no friction within ±{:.0} % was found; a finer search may find a fit on that \
                 cliff, not a mechanism. {resonance}.",
                fit.object,
                REACH_TOLERANCE * 100.0
            ));
            continue;
        }
        let drift = if fit.mujoco_probes.is_empty() {
            format!(
                "{:.1} mm/s at the reduced model's closest friction (μ {:.3})",
                fit.predicted_mm_s, fit.friction
            )
        } else {
            let (lo, hi) = speeds
                .iter()
                .fold((f64::MAX, f64::MIN), |(lo, hi), &v| (lo.min(v), hi.max(v)));
            format!("{lo:.1}–{hi:.1} mm/s in MuJoCo at every friction searched")
        };
        // How the thesis' rigid plates slow with their mass (knife -> ruler as M⁻², to the digit): what the
        // matched rigid plate nearest in mass says this object should do.
        let scaling = matched
            .iter()
            .filter(|f| RIGID_PLATES.contains(&f.object))
            .min_by(|a, b| {
                let d = |f: &FrictionFit| (f.object.thesis_thickness_mm_and_mass_g().1 / mass_g).ln().abs();
                d(a).total_cmp(&d(b))
            })
            .map(|r| {
                let m_ref = r.object.thesis_thickness_mm_and_mass_g().1;
                format!(
                    " Scaled from {}'s target as M⁻² (how the thesis' knife, ruler and ID card slow with their mass): \
                     {:.2} mm/s × ({m_ref} / {mass_g})² = {:.2} mm/s (target {:.2}).",
                    r.object,
                    r.target_mm_s,
                    r.target_mm_s * (m_ref / mass_g).powi(2),
                    fit.target_mm_s
                )
            })
            .unwrap_or_default();
        notes.push(format!(
            "{}: the finger's dependence on the object's mass. {resonance}, so it drifts {} its target, at {drift}: \
             friction acts only while it slips and does not move that resonance.{scaling} A single plate \
             resonance ties the drift to where the mass puts it, not to a steady fall with mass (the thesis' \
             unknown map Γ of the finger's structure, eq. 4.4, is what is missing); a fig. 5.4 curve measured on the \
             rig (`--frequency-targets`) refits the ERM and the plate.",
            fit.object,
            if too_fast { "faster than" } else { "slower than" },
        ));
    }
    Ok(notes)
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
        let p = FrictionProbe {
            friction: mu,
            speed_mm_s: speed_at(mu)?,
        };
        probes.push(p);
        Ok(p)
    };
    let close_enough = |p: &FrictionProbe| (p.speed_mm_s / target_mm_s - 1.0).abs() <= tolerance;
    let first = probe(start.clamp(min, max), &mut probes)?;
    // too fast: below the target's friction; too slow: above it
    let (mut too_fast, mut too_slow) = if first.speed_mm_s > target_mm_s {
        (Some(first), None)
    } else {
        (None, Some(first))
    };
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
        .min_by(|a, b| {
            (a.speed_mm_s - target_mm_s)
                .abs()
                .total_cmp(&(b.speed_mm_s - target_mm_s).abs())
        })
        .expect("one probe at least");
    Ok((best, probes))
}

/// Coarse grid then two finer passes around the best value: the speed is not monotonic in the
/// friction (too little: no grip in the stick phase; too much: no slip), so no bisection.
pub fn fit_friction(
    target: SpeedTarget,
    mut speed_at: impl FnMut(f64) -> Result<f64, CalibrationError>,
) -> Result<FrictionFit, CalibrationError> {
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
        mujoco_net_mm_s: None,
    })
}

/// A friction as the file stores it (three decimals): a probe runs exactly what would be written.
fn written_friction(friction: f64) -> f64 {
    (friction * 1000.0).round() / 1000.0
}

/// `base` with one object's friction set to `friction`: a probe of the search (no source change).
pub fn params_with_friction(
    base: &str,
    object: ObjectKind,
    friction: f64,
) -> Result<String, CalibrationError> {
    let mut file = ParamsFile::parse(base)?;
    if let Some(entry) = file.objects.get_mut(object.file_stem()) {
        entry.tangential = written_friction(friction);
    }
    Ok(serde_json::to_string_pretty(&file).expect("params serialize") + "\n")
}

/// The parameter file with the fitted frictions written in (and where they came from); a target out of
/// reach keeps the starting friction, saying so.
pub fn calibrated_params(
    base: &str,
    fits: &[FrictionFit],
    what: &str,
) -> Result<String, CalibrationError> {
    let mut file = ParamsFile::parse(base)?;
    for fit in fits {
        if let Some(entry) = file.objects.get_mut(fit.object.file_stem()) {
            if let Some(reach) = fit.out_of_reach() {
                // No friction reaches the target: keep the starting value rather than write a probe.
                entry.source = format!("not calibrated: `vfm calibrate` found no friction within ±25 % of {what} ({reach}); kept from the file it started from. Was: {}", entry.source);
                continue;
            }
            entry.tangential = written_friction(fit.final_friction());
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

/// Fig. 5.5's thresholds, the targets of the grip fit: the thesis' low grip drove the object up the
/// slope to 25° and let it slide above; the higher grip gave continuous motion to 60° and none above.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InclinationThresholds {
    pub slide_above_deg: f64,
    pub stop_above_deg: f64,
    /// "Above" is tested this far above each threshold (deg).
    pub margin_deg: f64,
}

impl InclinationThresholds {
    pub const THESIS: Self = Self {
        slide_above_deg: crate::thesis::FIG_5_5_SLIDE_ABOVE_DEG,
        stop_above_deg: crate::thesis::FIG_5_5_STOP_ABOVE_DEG,
        margin_deg: 5.0,
    };
}

/// One straight uphill drive of the grip search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GripProbe {
    pub grip_n: f64,
    pub angle_deg: f64,
    /// Driven up the slope (continuous motion); false: gravity won (slid, or slid out of the grasp).
    pub climbs: bool,
}

/// A grip fitted to one threshold: the object climbs at `climbs_deg` and not at `fails_deg`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GripFit {
    pub climbs_deg: f64,
    pub fails_deg: f64,
    /// The least grip found that climbs at `climbs_deg`, and the most that still loses to gravity at
    /// `fails_deg`: the window of grips with the threshold between the two angles (if lower < upper).
    pub window_n: (Option<f64>, Option<f64>),
    /// The fitted grip: the window's geometric middle (robust to either edge's noise), else the edge found.
    pub grip_n: Option<f64>,
    /// Whether the fitted grip was checked to climb at `climbs_deg` and lose at `fails_deg`.
    pub reached: bool,
    /// Whether the grip was found by the scan of [`SCAN_GRIPS`] grips above inverted edges, not as the
    /// window's middle.
    pub found_by_scan: bool,
    pub probes: Vec<GripProbe>,
}

/// Grips tried, each at both angles, when the two edges come out inverted (the least grip that climbs at
/// the lower angle above the most that loses at the upper one): where the disk hops, at a grip of a few
/// times its weight, whether it climbs is not monotonic in the grip (MuJoCo's disk at 30°: climbs at
/// 0.049 N, loses at 0.051 and 0.052, climbs at 0.055), so a window can lie just above the edges.
pub const SCAN_GRIPS: usize = 6;

/// Grip range of the search (N): from a touch to a firm hold of a 15 g disk.
pub const GRIP_RANGE_N: (f64, f64) = (0.01, 1.0);

/// The grip at which the object starts to climb at `angle_deg`: more grip holds it against gravity,
/// so (below the grip that stops the drive altogether, outside the range) "climbs" turns from false
/// to true once as the grip rises. Brackets it from `start` in growing steps (×1.25, ×1.25², ×1.25⁴,
/// ...; or from the range's ends), then bisects in log grip to `relative_tolerance`. Returns (most grip that fails, least
/// that climbs).
fn climb_boundary<E>(
    angle_deg: f64,
    start: Option<f64>,
    relative_tolerance: f64,
    max_evaluations: usize,
    probe: &mut impl FnMut(f64, f64) -> Result<bool, E>,
) -> Result<(Option<f64>, Option<f64>), E> {
    let (min, max) = GRIP_RANGE_N;
    let (mut fails, mut climbs): (Option<f64>, Option<f64>) = (None, None);
    let record = |g: f64, up: bool, fails: &mut Option<f64>, climbs: &mut Option<f64>| {
        if up {
            *climbs = Some(climbs.map_or(g, |c| c.min(g)));
        } else {
            *fails = Some(fails.map_or(g, |f| f.max(g)));
        }
    };
    let first = start.map_or(min, |s| s.clamp(min, max));
    let up = probe(first, angle_deg)?;
    record(first, up, &mut fails, &mut climbs);
    let mut evaluations = 1;
    // Galloping from the start: ×1.25, then ×1.25², ×1.25⁴, ... until the edge is bracketed.
    let mut step = 1.25f64;
    if start.is_none() && !up && evaluations < max_evaluations {
        let up = probe(max, angle_deg)?;
        record(max, up, &mut fails, &mut climbs);
        evaluations += 1;
    }
    while evaluations < max_evaluations {
        let next = match (fails, climbs) {
            (Some(f), Some(c)) if c / f > 1.0 + relative_tolerance => (f * c).sqrt(),
            (Some(_), Some(_)) => break,
            (Some(f), None) if f < max => (f * step).min(max),
            (None, Some(c)) if c > min => (c / step).max(min),
            _ => break, // the range's end without a bracket
        };
        if fails.is_none() || climbs.is_none() {
            step *= step;
        }
        let up = probe(next, angle_deg)?;
        record(next, up, &mut fails, &mut climbs);
        evaluations += 1;
    }
    Ok((fails, climbs))
}

/// Searches a grip whose slide threshold lies between `climbs_deg` and `fails_deg` (below
/// `fails_deg`): the boundary grip at each angle ([`climb_boundary`], `max_evaluations` drives each,
/// the lower angle's search starting from the upper's), then the window's geometric middle, checked
/// at both angles (two more drives).
pub fn fit_threshold_grip<E>(
    climbs_deg: f64,
    fails_deg: f64,
    start: Option<f64>,
    relative_tolerance: f64,
    max_evaluations: usize,
    mut climbs: impl FnMut(f64, f64) -> Result<bool, E>,
) -> Result<GripFit, E> {
    let mut probes = Vec::new();
    let mut probe = |grip_n: f64, angle_deg: f64| -> Result<bool, E> {
        let up = climbs(grip_n, angle_deg)?;
        probes.push(GripProbe {
            grip_n,
            angle_deg,
            climbs: up,
        });
        Ok(up)
    };
    let (upper, _) = climb_boundary(
        fails_deg,
        start,
        relative_tolerance,
        max_evaluations,
        &mut probe,
    )?;
    let (_, lower) = climb_boundary(
        climbs_deg,
        upper.or(start),
        relative_tolerance,
        max_evaluations,
        &mut probe,
    )?;
    let (grip_n, reached, found_by_scan) = match (lower, upper) {
        (Some(lo), Some(hi)) if lo < hi => {
            let grip = (lo * hi).sqrt();
            let reached = probe(grip, climbs_deg)? && !probe(grip, fails_deg)?;
            (Some(grip), reached, false)
        }
        (Some(lo), Some(hi)) => {
            // inverted edges: scan up from the lower edge to 1.25× the higher, ascending (the least grip wins)
            let (from, to) = (lo.min(hi), lo.max(hi) * 1.25);
            let mut found = None;
            for k in 1..=SCAN_GRIPS {
                let grip = from * (to / from).powf(k as f64 / SCAN_GRIPS as f64);
                if !probe(grip, fails_deg)? && probe(grip, climbs_deg)? {
                    found = Some(grip);
                    break;
                }
            }
            match found {
                Some(grip) => (Some(grip), true, true),
                None => (upper.or(lower), false, false),
            }
        }
        _ => (upper.or(lower), false, false),
    };
    Ok(GripFit {
        climbs_deg,
        fails_deg,
        window_n: (lower, upper),
        grip_n,
        reached,
        found_by_scan,
        probes,
    })
}

/// The parameter file with the fitted fig. 5.5 grips written in (those fitted; the rest kept).
pub fn with_inclination_grips(
    params: &str,
    low: &GripFit,
    high: &GripFit,
    what: &str,
) -> Result<String, CalibrationError> {
    let mut file = ParamsFile::parse(params)?;
    for (fit, entry, role) in [
        (
            low,
            &mut file.mechanism.inclination_low_grip_n,
            "the low grip: climbs",
        ),
        (
            high,
            &mut file.mechanism.inclination_high_grip_n,
            "the higher grip: continuous motion",
        ),
    ] {
        if let Some(grip) = fit.grip_n {
            // 0.1 mN: well inside a window a few % wide at 0.05 N
            entry.value = (grip * 1e4).round() / 1e4;
            entry.source = format!(
                "calibrated by `vfm calibrate` to {what}: {role} at {:.0} deg{}, gravity wins at {:.0} deg (uphill drives, searched in the twin)",
                fit.climbs_deg,
                if fit.reached { "" } else { " NOT reached" },
                fit.fails_deg
            );
        }
    }
    Ok(serde_json::to_string_pretty(&file).expect("params serialize") + "\n")
}

/// One point of a measured fig. 5.4 curve: an object's random-step speed at one ERM frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrequencyTarget {
    pub object: ObjectKind,
    pub freq_hz: f64,
    pub velocity_mm_s: f64,
}

/// Reads fig. 5.4 curves: a header line naming the columns `freq_hz` and `velocity_mm_s` (or
/// `velocity_mean_mm_s`, as `vfm experiment frequency` writes its points.csv, so a run on the real rig
/// is a target file as it stands) and optionally `object` (else every row is the disk, fig. 5.4's
/// object); other columns ignored, `#` comments allowed.
pub fn read_frequency_targets_csv(path: &Path) -> Result<Vec<FrequencyTarget>, CalibrationError> {
    let text = std::fs::read_to_string(path).map_err(|e| CalibrationError::Unreadable {
        path: path.into(),
        reason: e.to_string(),
    })?;
    let malformed = |line: usize, reason: String| CalibrationError::Malformed {
        path: path.into(),
        line,
        reason,
    };
    // a byte-order mark (a spreadsheet's re-save) would hide the first column's name
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = rows.next().ok_or_else(|| {
        malformed(
            0,
            "empty: expected a header `freq_hz,velocity_mm_s` and rows".into(),
        )
    })?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let column = |names: &[&str]| columns.iter().position(|c| names.contains(c));
    let (Some(freq_col), Some(speed_col)) = (
        column(&["freq_hz"]),
        column(&["velocity_mm_s", "velocity_mean_mm_s"]),
    ) else {
        return Err(malformed(header_line, format!("the header must name `freq_hz` and `velocity_mm_s` (or `velocity_mean_mm_s`), got `{header}`")));
    };
    let object_col = column(&["object"]);
    let mut targets: Vec<(FrequencyTarget, usize)> = Vec::new();
    for (line, row) in rows {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        let number = |col: usize, what: &str| -> Result<f64, CalibrationError> {
            let cell = cells
                .get(col)
                .ok_or_else(|| malformed(line, format!("no `{what}` cell in `{row}`")))?;
            cell.parse::<f64>()
                .map_err(|_| malformed(line, format!("{what} `{cell}` is not a number")))
        };
        let (freq_hz, velocity_mm_s) =
            (number(freq_col, "freq_hz")?, number(speed_col, "velocity")?);
        let object = match object_col {
            Some(col) => {
                let name = cells
                    .get(col)
                    .ok_or_else(|| malformed(line, format!("no `object` cell in `{row}`")))?;
                name.parse()
                    .map_err(|e: vfm_twin::TwinError| malformed(line, e.to_string()))?
            }
            None => ObjectKind::Disk,
        };
        if !(freq_hz.is_finite() && freq_hz > 0.0) {
            return Err(malformed(
                line,
                format!("freq_hz {freq_hz} must be > 0 (the ERM running)"),
            ));
        }
        if !(velocity_mm_s.is_finite() && velocity_mm_s > 0.0) {
            return Err(malformed(line, format!("velocity {velocity_mm_s} must be > 0 (a curve point without motion fits nothing)")));
        }
        if let Some((_, first)) = targets
            .iter()
            .find(|(t, _)| t.freq_hz == freq_hz && t.object == object)
        {
            return Err(malformed(
                line,
                format!("{object} at {freq_hz} Hz already has a speed on line {first}"),
            ));
        }
        targets.push((
            FrequencyTarget {
                object,
                freq_hz,
                velocity_mm_s,
            },
            line,
        ));
    }
    if targets.is_empty() {
        return Err(malformed(
            header_line,
            "a header and no rows: no frequency point to fit".into(),
        ));
    }
    Ok(targets.into_iter().map(|(t, _)| t).collect())
}

/// The two mechanism values a frequency curve separates: the ERM's eccentric mass (its force grows as
/// m·l·ω², scaling the whole curve) and the bending plate's stiffness along ξ (where the pad and the
/// object stuck to it resonate, which shapes the curve's rise).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mechanism {
    pub erm_eccentric_mass_kg: f64,
    pub plate_stiffness_n_m: f64,
}

impl Mechanism {
    /// What the search may reach: a 0.05–3 g rotor (10 mm coin motors carry ~0.1–1 g) and a plate from a
    /// strip that barely holds the pad (1e3 N/m) to one ten times the shipped 2e4 N/m.
    pub const ERM_RANGE_KG: (f64, f64) = (0.05e-3, 3e-3);
    pub const PLATE_RANGE_N_M: (f64, f64) = (1e3, 2e5);

    /// The values in a parameter file.
    pub fn of_params(params: &str) -> Result<Self, CalibrationError> {
        let file = ParamsFile::parse(params)?;
        Ok(Self {
            erm_eccentric_mass_kg: file.mechanism.erm_eccentric_mass_kg.value,
            plate_stiffness_n_m: file.mechanism.plate_stiffness_n_m.value,
        })
    }

    /// Four significant digits, as the file stores them: a probe runs exactly what would be written.
    fn written(self) -> Self {
        let round = |v: f64| {
            let scale = 10f64.powi(3 - v.abs().log10().floor() as i32);
            (v * scale).round() / scale
        };
        Self {
            erm_eccentric_mass_kg: round(self.erm_eccentric_mass_kg),
            plate_stiffness_n_m: round(self.plate_stiffness_n_m),
        }
    }

    fn scaled(self, erm_factor: f64, plate_factor: f64) -> Self {
        let (e, p) = (Self::ERM_RANGE_KG, Self::PLATE_RANGE_N_M);
        Self {
            erm_eccentric_mass_kg: (self.erm_eccentric_mass_kg * erm_factor).clamp(e.0, e.1),
            plate_stiffness_n_m: (self.plate_stiffness_n_m * plate_factor).clamp(p.0, p.1),
        }
        .written()
    }

    fn at_range_edge(self) -> bool {
        let (e, p) = (Self::ERM_RANGE_KG, Self::PLATE_RANGE_N_M);
        let near = |v: f64, edge: f64| (v / edge - 1.0).abs() < 1e-3;
        near(self.erm_eccentric_mass_kg, e.0)
            || near(self.erm_eccentric_mass_kg, e.1)
            || near(self.plate_stiffness_n_m, p.0)
            || near(self.plate_stiffness_n_m, p.1)
    }
}

/// `base` with the ERM's mass and the plate's stiffness set (a probe of the search: sources unchanged).
pub fn params_with_mechanism(base: &str, mechanism: Mechanism) -> Result<String, CalibrationError> {
    let mut file = ParamsFile::parse(base)?;
    let m = mechanism.written();
    file.mechanism.erm_eccentric_mass_kg.value = m.erm_eccentric_mass_kg;
    file.mechanism.plate_stiffness_n_m.value = m.plate_stiffness_n_m;
    Ok(serde_json::to_string_pretty(&file).expect("params serialize") + "\n")
}

/// The fitted ERM mass and plate stiffness written in, each saying where it came from.
pub fn calibrated_mechanism_params(
    base: &str,
    fit: &MechanismFit,
    what: &str,
) -> Result<String, CalibrationError> {
    let mut file = ParamsFile::parse(base)?;
    let m = fit.fitted.written();
    let how = format!(
        "calibrated by `vfm calibrate` to {what} ({} points, {:.0}–{:.0} Hz; RMS speed residual {:.1} % on the reduced model{})",
        fit.targets.len(),
        fit.targets.iter().map(|t| t.freq_hz).fold(f64::MAX, f64::min),
        fit.targets.iter().map(|t| t.freq_hz).fold(f64::MIN, f64::max),
        fit.rms_relative_residual() * 100.0,
        fit.mujoco_rms_relative_residual().map(|(r, n)| format!(", {:.1} % in MuJoCo over {n} of {} points", r * 100.0, fit.targets.len())).unwrap_or_default()
    );
    let erm = &mut file.mechanism.erm_eccentric_mass_kg;
    erm.source = format!("{how}. Was {} kg: {}", erm.value, erm.source);
    erm.value = m.erm_eccentric_mass_kg;
    let plate = &mut file.mechanism.plate_stiffness_n_m;
    plate.source = format!("{how}. Was {} N/m: {}", plate.value, plate.source);
    plate.value = m.plate_stiffness_n_m;
    Ok(serde_json::to_string_pretty(&file).expect("params serialize") + "\n")
}

/// One evaluation of the mechanism search: the speeds at every target frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MechanismProbe {
    pub mechanism: Mechanism,
    pub speeds_mm_s: Vec<f64>,
    /// Mean squared log ratio of speed to target (the search's objective: relative, so a 4 mm/s point
    /// weighs as much as a 60 mm/s one).
    pub misfit: f64,
}

/// The fit of the ERM and the plate to a frequency curve.
#[derive(Debug, Clone, Serialize)]
pub struct MechanismFit {
    pub targets: Vec<FrequencyTarget>,
    pub start: Mechanism,
    pub fitted: Mechanism,
    /// The reduced model's speeds at the fitted values, one per target.
    pub reduced_mm_s: Vec<f64>,
    pub evaluations: usize,
    /// The best value found lies beyond the coarse grid's reach (two octaves from the start) or at the
    /// range's end: the curve may want values beyond, and the fit is a bound, not a minimum.
    pub at_search_edge: bool,
    /// A pattern search stopped on its evaluation budget before its finest step: not converged.
    pub budget_exhausted: bool,
    /// The spread of values the data do not tell apart: every probe whose misfit is within twice the
    /// best's plus 1e-4 (a 1 % RMS floor), as (least, most) ERM mass (kg) and plate stiffness (N/m). The
    /// ERM's force and the plate's stiffness trade along a ridge (the pad's swing goes as F0/k); curves
    /// of two objects of different mass narrow it, one object leaves it wide.
    pub equally_good_erm_kg: (f64, f64),
    pub equally_good_plate_n_m: (f64, f64),
    /// MuJoCo's speeds at the fitted values, one per target, when confirmed (null: the object left the
    /// grasp there, too fast for the random walk to keep it).
    pub mujoco_mm_s: Option<Vec<Option<f64>>>,
}

/// RMS of (speed / target − 1) over the targets with a speed, and how many had one (None: none had).
fn rms_relative(speeds: &[Option<f64>], targets: &[FrequencyTarget]) -> Option<(f64, usize)> {
    let residuals: Vec<f64> = speeds
        .iter()
        .zip(targets)
        .filter_map(|(v, t)| v.map(|v| v / t.velocity_mm_s - 1.0))
        .collect();
    (!residuals.is_empty()).then(|| {
        (
            (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len() as f64).sqrt(),
            residuals.len(),
        )
    })
}

impl MechanismFit {
    pub fn rms_relative_residual(&self) -> f64 {
        rms_relative(
            &self
                .reduced_mm_s
                .iter()
                .map(|v| Some(*v))
                .collect::<Vec<_>>(),
            &self.targets,
        )
        .map_or(f64::NAN, |(r, _)| r)
    }

    /// MuJoCo's RMS relative residual and the number of targets it covers (those whose object stayed
    /// in the grasp); None if not confirmed or no object stayed.
    pub fn mujoco_rms_relative_residual(&self) -> Option<(f64, usize)> {
        self.mujoco_mm_s
            .as_ref()
            .and_then(|v| rms_relative(v, &self.targets))
    }

    /// MuJoCo against the reduced model at the fitted values: the mean of MuJoCo / reduced − 1 where
    /// both have a speed.
    pub fn mujoco_against_reduced(&self) -> Option<f64> {
        let ratios: Vec<f64> = self
            .mujoco_mm_s
            .as_ref()?
            .iter()
            .zip(&self.reduced_mm_s)
            .filter_map(|(m, r)| m.map(|m| m / r - 1.0))
            .collect();
        (!ratios.is_empty()).then(|| ratios.iter().sum::<f64>() / ratios.len() as f64)
    }
}

/// Most evaluations of one pattern search of [`fit_mechanism`].
pub const PATTERN_SEARCH_BUDGET: usize = 120;

/// At most how many evaluations [`fit_mechanism`] makes: the grid, and up to six pattern searches that
/// may each pass their budget by one batch.
pub const MECHANISM_FIT_MAX_EVALUATIONS: usize = 81 + 6 * (PATTERN_SEARCH_BUDGET + 8);

/// Fits the ERM's eccentric mass and the plate's stiffness to a frequency curve: a 9 × 9 grid of
/// factors 2^(i/2) (¼× to 4×) about `start`, then a pattern search from each of its three best local
/// minima and its three best cells 0.6 octave apart (the 8 neighbours in log scale, moving to the best if better, halving the step when
/// none is, from 2^¼ down to 2^(1/64), ~1 %). A grid first, not a descent: the drift is a resonance,
/// and the misfit has separate valleys either side of it and along the ridge on which the ERM's force
/// and the plate trade. `speeds_at` gives the speed at every target.
pub fn fit_mechanism<E: Send>(
    targets: &[FrequencyTarget],
    start: Mechanism,
    speeds_at: impl Fn(Mechanism) -> Result<Vec<f64>, E> + Sync,
) -> Result<(MechanismFit, Vec<MechanismProbe>), E> {
    use rayon::prelude::*;
    let misfit = |speeds: &[f64]| {
        speeds
            .iter()
            .zip(targets)
            .map(|(v, t)| (v.max(0.01) / t.velocity_mm_s).ln().powi(2))
            .sum::<f64>()
            / targets.len() as f64
    };
    let mut probes: Vec<MechanismProbe> = Vec::new();
    let evaluate =
        |candidates: Vec<Mechanism>, probes: &mut Vec<MechanismProbe>| -> Result<(), E> {
            let mut fresh: Vec<Mechanism> = Vec::new();
            for m in candidates {
                if !probes.iter().any(|p| p.mechanism == m) && !fresh.contains(&m) {
                    fresh.push(m);
                }
            }
            let found: Vec<MechanismProbe> = fresh
                .into_par_iter()
                .map(|mechanism| {
                    speeds_at(mechanism).map(|speeds_mm_s| MechanismProbe {
                        mechanism,
                        misfit: misfit(&speeds_mm_s),
                        speeds_mm_s,
                    })
                })
                .collect::<Result<_, E>>()?;
            probes.extend(found);
            Ok(())
        };
    let start = start.written();
    let grid = |centre: Mechanism, step: f64, reach: i32| -> Vec<Mechanism> {
        (-reach..=reach)
            .flat_map(|i| (-reach..=reach).map(move |j| (i, j)))
            .map(|(i, j)| {
                centre.scaled(
                    2f64.powf(f64::from(i) * step),
                    2f64.powf(f64::from(j) * step),
                )
            })
            .collect()
    };
    // the coarse grid, cell (i, j) at factors 2^(i/2) and 2^(j/2), i and j in −4..=4
    let coarse =
        |i: i32, j: i32| start.scaled(2f64.powf(f64::from(i) * 0.5), 2f64.powf(f64::from(j) * 0.5));
    evaluate(grid(start, 0.5, 4), &mut probes)?;
    // The ridge holds more than one valley: a pattern search from each of the coarse grid's three best
    // local minima (cells whose neighbours on the grid are all worse) ...
    let misfit_of = |m: Mechanism, probes: &[MechanismProbe]| {
        probes
            .iter()
            .find(|p| p.mechanism == m)
            .map_or(f64::INFINITY, |p| p.misfit)
    };
    let mut minima: Vec<(f64, Mechanism)> = Vec::new();
    for i in -4..=4 {
        for j in -4..=4 {
            let (cell, here) = (coarse(i, j), misfit_of(coarse(i, j), &probes));
            let neighbours = (i - 1..=i + 1)
                .flat_map(|a| (j - 1..=j + 1).map(move |b| (a, b)))
                .filter(|&(a, b)| (a, b) != (i, j) && a.abs() <= 4 && b.abs() <= 4);
            let lowest = neighbours
                .map(|(a, b)| coarse(a, b))
                .filter(|n| *n != cell)
                .all(|n| misfit_of(n, &probes) > here);
            if lowest && !minima.iter().any(|(_, m)| *m == cell) {
                minima.push((here, cell));
            }
        }
    }
    minima.sort_by(|a, b| a.0.total_cmp(&b.0));
    // and from the three best cells at least 0.6 octave apart: a narrow valley across the grid's lines
    // need not hold a local minimum of the grid
    let mut ranked: Vec<&MechanismProbe> = probes.iter().collect();
    ranked.sort_by(|a, b| a.misfit.total_cmp(&b.misfit));
    let ratio = |v: f64, c: f64| (v / c).log2().abs();
    let apart = |a: &Mechanism, b: &Mechanism| {
        ratio(a.erm_eccentric_mass_kg, b.erm_eccentric_mass_kg) > 0.6
            || ratio(a.plate_stiffness_n_m, b.plate_stiffness_n_m) > 0.6
    };
    let mut best_apart: Vec<Mechanism> = Vec::new();
    for p in ranked {
        if best_apart.len() < 3 && best_apart.iter().all(|m| apart(m, &p.mechanism)) {
            best_apart.push(p.mechanism);
        }
    }
    let mut starts: Vec<Mechanism> = minima.iter().take(3).map(|(_, m)| *m).collect();
    for m in best_apart {
        if !starts.contains(&m) {
            starts.push(m);
        }
    }
    let mut budget_exhausted = false;
    for first in starts {
        let (mut centre, mut step) = (first, 0.25);
        // each batch is at most 8 probes, so a search may pass its budget by up to 7
        let budget = probes.len() + PATTERN_SEARCH_BUDGET;
        while step >= 1.0 / 64.0 {
            if probes.len() >= budget {
                budget_exhausted = true;
                break;
            }
            let local = grid(centre, step, 1);
            evaluate(local.clone(), &mut probes)?;
            // the best among this search's own neighbourhood: each start descends its own valley
            let best = probes
                .iter()
                .filter(|p| local.contains(&p.mechanism))
                .min_by(|a, b| a.misfit.total_cmp(&b.misfit))
                .expect("evaluated")
                .mechanism;
            if best == centre {
                step /= 2.0;
            }
            centre = best;
        }
    }
    let best = probes
        .iter()
        .min_by(|a, b| a.misfit.total_cmp(&b.misfit))
        .expect("one probe at least")
        .clone();
    let good: Vec<&MechanismProbe> = probes
        .iter()
        .filter(|p| p.misfit <= 2.0 * best.misfit + 1e-4)
        .collect();
    let span = |value: fn(&Mechanism) -> f64| {
        good.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(value(&p.mechanism)), hi.max(value(&p.mechanism)))
        })
    };
    let fit = MechanismFit {
        equally_good_erm_kg: span(|m| m.erm_eccentric_mass_kg),
        equally_good_plate_n_m: span(|m| m.plate_stiffness_n_m),
        targets: targets.to_vec(),
        start: start.written(),
        fitted: best.mechanism,
        reduced_mm_s: best.speeds_mm_s.clone(),
        evaluations: probes.len(),
        at_search_edge: {
            ratio(
                best.mechanism.erm_eccentric_mass_kg,
                start.erm_eccentric_mass_kg,
            ) > 1.99
                || ratio(
                    best.mechanism.plate_stiffness_n_m,
                    start.plate_stiffness_n_m,
                ) > 1.99
                || best.mechanism.at_range_edge()
        },
        budget_exhausted,
        mujoco_mm_s: None,
    };
    Ok((fit, probes))
}

/// Each target's random-step speed (fig. 5.4's protocol: its object, its frequency) on the reduced model
/// built from `params` (a parameter file's text) with `mechanism` written in.
pub fn reduced_frequency_speeds(
    params: &str,
    mechanism: Mechanism,
    grip_n: f64,
    targets: &[FrequencyTarget],
    protocol: &StepProtocol,
) -> Result<Vec<f64>, CalibrationError> {
    let source = ModelSource::WithParams {
        base: Box::new(ModelSource::Embedded),
        params_json: params_with_mechanism(params, mechanism)?,
        path: None,
    };
    let mut built: Vec<(ObjectKind, ReducedParams, StepProtocol)> = Vec::new();
    targets
        .iter()
        .map(|target| {
            if !built.iter().any(|(o, ..)| *o == target.object) {
                built.push((
                    target.object,
                    ReducedParams::from_model(&source, target.object)?,
                    protocol_within_grasp(&source, target.object, protocol)?,
                ));
            }
            let (_, reduced, protocol) = built
                .iter()
                .find(|(o, ..)| *o == target.object)
                .expect("built above");
            let mut rig = SafeRig::new(ReducedRig::new(
                ReducedModel::new(*reduced, grip_n, 0.0),
                30.0,
                [0.0, 0.0],
            ));
            let settings = vfm_core::RunSettings {
                freq_hz: target.freq_hz,
                ..Default::default()
            };
            Ok(random_step_velocity(&mut rig, protocol, &settings, None)?
                .velocity_mm_s
                .mean)
        })
        .collect()
}
