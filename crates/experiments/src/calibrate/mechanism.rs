//! The ERM's eccentric mass and the bending plate's stiffness, fitted to fig. 5.4 curves.

use serde::Serialize;

use vfm_core::SafeRig;
use vfm_twin::params::ParamsFile;
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::ReducedRig;
use vfm_twin::{ModelSource, ObjectKind};

use crate::mechanism::{random_step_velocity, StepProtocol};

use super::*;

/// The two mechanism values a frequency curve separates: the ERM's eccentric mass (its force grows
/// as m·l·ω², scaling the whole curve) and the bending plate's stiffness along ξ (where the pad and
/// the object stuck to it resonate, which shapes the curve's rise).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mechanism {
    pub erm_eccentric_mass_kg: f64,
    pub plate_stiffness_n_m: f64,
}

impl Mechanism {
    /// What the search may reach: a 0.05–3 g rotor (10 mm coin motors carry ~0.1–1 g) and a plate
    /// from a strip that barely holds the pad (1e3 N/m) to one ten times the shipped 2e4 N/m.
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

    /// Four significant digits, as the file stores them: a probe runs exactly what would be
    /// written.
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

/// `base` with the ERM's mass and the plate's stiffness set (a probe of the search: sources
/// unchanged).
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
    /// Mean squared log ratio of speed to target (the search's objective: relative, so a 4 mm/s
    /// point weighs as much as a 60 mm/s one).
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
    /// The best value found lies beyond the coarse grid's reach (two octaves from the start) or at
    /// the range's end: the curve may want values beyond, and the fit is a bound, not a minimum.
    pub at_search_edge: bool,
    /// A pattern search stopped on its evaluation budget before its finest step: not converged.
    pub budget_exhausted: bool,
    /// The spread of values the data do not tell apart: every probe whose misfit is within twice
    /// the best's plus 1e-4 (a 1 % RMS floor), as (least, most) ERM mass (kg) and plate stiffness
    /// (N/m). The ERM's force and the plate's stiffness trade along a ridge (the pad's swing goes
    /// as F0/k); curves of two objects of different mass narrow it, one object leaves it wide.
    pub equally_good_erm_kg: (f64, f64),
    pub equally_good_plate_n_m: (f64, f64),
    /// MuJoCo's speeds at the fitted values, one per target, when confirmed (null: the object left
    /// the grasp there, too fast for the random walk to keep it).
    pub mujoco_mm_s: Option<Vec<Option<f64>>>,
}

/// RMS of (speed / target − 1) over the targets with a speed, and how many had one (None: none
/// had).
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

    /// MuJoCo's RMS relative residual and the number of targets it covers (those whose object
    /// stayed in the grasp); None if not confirmed or no object stayed.
    pub fn mujoco_rms_relative_residual(&self) -> Option<(f64, usize)> {
        self.mujoco_mm_s
            .as_ref()
            .and_then(|v| rms_relative(v, &self.targets))
    }

    /// MuJoCo against the reduced model at the fitted values: the mean of MuJoCo / reduced − 1
    /// where both have a speed.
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

/// At most how many evaluations [`fit_mechanism`] makes: the grid, and up to six pattern searches
/// that may each pass their budget by one batch.
pub const MECHANISM_FIT_MAX_EVALUATIONS: usize = 81 + 6 * (PATTERN_SEARCH_BUDGET + 8);

/// Fits the ERM's eccentric mass and the plate's stiffness to a frequency curve: a 9 × 9 grid of
/// factors 2^(i/2) (¼× to 4×) about `start`, then a pattern search from each of its three best
/// local minima and its three best cells 0.6 octave apart (the 8 neighbours in log scale, moving to
/// the best if better, halving the step when none is, from 2^¼ down to 2^(1/64), ~1 %). A grid
/// first, not a descent: the drift is a resonance, and the misfit has separate valleys either side
/// of it and along the ridge on which the ERM's force and the plate trade. `speeds_at` gives the
/// speed at every target.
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
    // The ridge holds more than one valley: a pattern search from each of the coarse grid's three
    // best local minima (cells whose neighbours on the grid are all worse) ...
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
    // and from the three best cells at least 0.6 octave apart: a narrow valley across the grid's
    // lines need not hold a local minimum of the grid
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

/// Each target's random-step speed (fig. 5.4's protocol: its object, its frequency) on the reduced
/// model built from `params` (a parameter file's text) with `mechanism` written in.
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
