//! Table 5.1: random goals, each trial starting where the last ended, directly or via the origin.

use rand::{Rng, SeedableRng};
use serde::Serialize;

use vfm_core::control::{GoalController, GOAL_TOLERANCE_M};
use vfm_core::{Rig, RigError, RunSettings};

use crate::MeanStd;

/// Goals are drawn uniformly in a disk of this radius around O (m) unless told otherwise: the
/// thesis does not state its workspace; from 20 mm the pad stays on the disk's contact face from
/// any goal to any other. (A wider one does not help the via-origin comparison: at 25 mm the paths
/// are longer and the twin's direction skew turns the object more on the way through O.)
pub const DEFAULT_GOAL_RADIUS_M: f64 = 0.020;

/// The thesis' strategies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    Direct,
    ViaOrigin,
}

/// The same goal sequence for both strategies (a paired comparison), from a seed: uniform in a disk
/// of `radius_m` around O.
pub fn random_goals(trials: usize, seed: u64, radius_m: f64) -> Vec<[f64; 2]> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    (0..trials)
        .map(|_| {
            let r = radius_m * rng.gen::<f64>().sqrt();
            let a = rng.gen_range(0.0..std::f64::consts::TAU);
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

#[derive(Debug, Clone, Serialize)]
pub struct GoalTrial {
    pub trial: usize,
    pub strategy: Strategy,
    pub goal_mm: [f64; 2],
    pub reached: bool,
    pub error_mm: f64,
    pub true_error_mm: Option<f64>,
    pub orientation_change_deg: f64,
    pub true_orientation_change_deg: Option<f64>,
    pub path_length_mm: f64,
    pub time_s: f64,
}

/// Runs the goal sequence on one rig, trial after trial from where the last one ended.
pub fn run_goal_trials(
    rig: &mut dyn Rig,
    strategy: Strategy,
    goals: &[[f64; 2]],
    settings: &RunSettings,
    observer: &mut dyn vfm_core::RunObserver,
    mut on_trial: impl FnMut(&GoalTrial),
) -> Result<Vec<GoalTrial>, RigError> {
    let mut trials = Vec::with_capacity(goals.len());
    for (i, &goal) in goals.iter().enumerate() {
        let mut controller = match strategy {
            Strategy::Direct => GoalController::direct(goal, GOAL_TOLERANCE_M),
            Strategy::ViaOrigin => GoalController::via_origin(goal, GOAL_TOLERANCE_M),
        };
        let report = vfm_core::run_controller_observed(
            rig,
            &mut controller,
            goal,
            settings,
            observer,
            |_| {},
        )?;
        let trial = GoalTrial {
            trial: i,
            strategy,
            goal_mm: [goal[0] * 1e3, goal[1] * 1e3],
            reached: report.reached,
            error_mm: report.final_error_mm,
            true_error_mm: report.final_true_error_mm,
            orientation_change_deg: report.orientation_change_deg,
            true_orientation_change_deg: report.true_orientation_change_deg,
            path_length_mm: report.path_length_mm,
            time_s: report.time_s,
        };
        on_trial(&trial);
        trials.push(trial);
    }
    Ok(trials)
}

/// One strategy's row of Table 5.1.
#[derive(Debug, Clone, Serialize)]
pub struct StrategySummary {
    pub error_mm: MeanStd,
    pub orientation_change_deg: MeanStd,
    /// The orientation change from ground truth, where the rig knows it (the twin).
    pub true_orientation_change_deg: Option<MeanStd>,
    pub path_length_mm: MeanStd,
    pub trials: usize,
    pub reached: usize,
}

impl StrategySummary {
    pub fn of(trials: &[GoalTrial]) -> Self {
        let pick = |f: fn(&GoalTrial) -> f64| trials.iter().map(f).collect::<Vec<_>>();
        Self {
            error_mm: MeanStd::of(&pick(|t| t.error_mm)),
            orientation_change_deg: MeanStd::of(&pick(|t| t.orientation_change_deg)),
            true_orientation_change_deg: trials
                .iter()
                .map(|t| t.true_orientation_change_deg)
                .collect::<Option<Vec<f64>>>()
                .map(|v| MeanStd::of(&v)),
            path_length_mm: MeanStd::of(&pick(|t| t.path_length_mm)),
            trials: trials.len(),
            reached: trials.iter().filter(|t| t.reached).count(),
        }
    }
}
