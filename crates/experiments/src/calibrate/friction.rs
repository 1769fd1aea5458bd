//! The pad-object friction of each object, fitted to its target speed on the reduced model and
//! searched again in MuJoCo; and, where no friction reaches a target, the physics the twin lacks.

use serde::Serialize;

use vfm_twin::params::ParamsFile;
use vfm_twin::reduced::ReducedParams;
use vfm_twin::{ModelSource, ObjectKind};

use super::*;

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
    /// [`TRANSLATES_ABOVE_MM_S`](crate::mechanism::TRANSLATES_ABOVE_MM_S) it does not translate,
    /// and the speed matched is the estimator's floor (a point stuck to the pad reads ~1.6 mm/s per
    /// frame).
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

    /// The value the calibrated file gets: MuJoCo's where it was searched, else the reduced
    /// model's.
    pub fn final_friction(&self) -> f64 {
        self.mujoco_friction.unwrap_or(self.friction)
    }
}

/// The pad's resonance along ξ with `object` stuck to it, on the bending plate (Hz):
/// √(k_ξ / (m_pad + M)) / 2π. In the twin the drift is this resonance driven by the ERM, so where it sits against
/// the ERM's frequency sets how fast an object drifts, whatever its friction.
pub fn loaded_plate_resonance_hz(
    source: &ModelSource,
    object: ObjectKind,
) -> Result<f64, CalibrationError> {
    let p = ReducedParams::from_model(source, object)?;
    Ok((p.plate_stiffness_n_m / (p.pad_mass_kg + p.object_mass_kg)).sqrt() / std::f64::consts::TAU)
}

/// Sheets this thin or thinner bend under the pad and the ball; the twin's objects are rigid
/// plates.
const FLEXIBLE_SHEET_MAX_THICKNESS_MM: f64 = 0.05;

/// Table 5.3's stiff thin plates, whose speeds the thesis measured falling with their mass.
const RIGID_PLATES: [ObjectKind; 3] = [
    ObjectKind::UtilityKnife,
    ObjectKind::Ruler,
    ObjectKind::IdCard,
];

/// For each object whose target the fit did not match (out of reach, or matched without motion):
/// the physics the twin lacks, with the numbers that show it, measured on `source` (the file
/// fitted). The issue asks for this instead of a tuned-away number.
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
    // each resonance compiles the object's scene: once per object, and only if some target is out
    // of reach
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
        // How the thesis' rigid plates slow with their mass (knife -> ruler as M⁻², to the digit):
        // what the matched rigid plate nearest in mass says this object should do.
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

/// Searches the friction again with MuJoCo's speed, from the reduced model's fit: the two agree on
/// the disk but not on every object (the pad lifts off for part of each cycle and the reduced model
/// has no impacts), and MuJoCo is the reference. Above the speed's peak at very low friction, more
/// friction means more stick and less drift, so the search steps ×1.4 from the start until the
/// target is bracketed, then bisects in log μ. Returns the probe nearest the target and all probes.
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
    // TPU against plastics, metal and paper: 0.15..1.2 (a fit outside that is a model gap, not a
    // value).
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

/// The parameter file with the fitted frictions written in (and where they came from); a target out
/// of reach keeps the starting friction, saying so.
pub fn calibrated_params(
    base: &str,
    fits: &[FrictionFit],
    what: &str,
) -> Result<String, CalibrationError> {
    let mut file = ParamsFile::parse(base)?;
    for fit in fits {
        if let Some(entry) = file.objects.get_mut(fit.object.file_stem()) {
            if let Some(reach) = fit.out_of_reach() {
                // No friction reaches the target: keep the starting value rather than write a
                // probe.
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
    // The file says what made it: the one it started from may call itself the uncalibrated set.
    let started_from = file.about.split(" Twin parameters").next().unwrap_or("");
    file.about = format!(
        "Written by `vfm calibrate`, fitted to {what}; each fitted value's source names its fit, \
         'assumed' where none did.{}",
        file.about
            .strip_prefix(started_from)
            .filter(|_| !started_from.is_empty())
            .unwrap_or(&format!(" It started from a file about: {}", file.about))
    );
    file.version = vfm_twin::params::PARAMS_VERSION;
    Ok(serde_json::to_string_pretty(&file).expect("params serialize") + "\n")
}
