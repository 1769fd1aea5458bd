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
    adaptive: Option<vfm_core::control::AdaptiveDrive>,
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
        if let Some(drive) = adaptive {
            controller = controller.with_adaptive_drive(drive);
        }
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

/// Table 5.1 in the twin: both strategies' summaries and the run's set-up, as results.json has it.
#[derive(Debug, Clone, Serialize)]
pub struct GoalsResults {
    pub direct: StrategySummary,
    pub via_origin: StrategySummary,
    /// 1 - mean orientation change via origin / direct (the thesis: 0.62).
    pub orientation_reduction: f64,
    pub trials: usize,
    pub seed: u64,
    pub goal_radius_mm: f64,
    pub rig: String,
    pub pose: String,
    /// The drive eased off near each goal (`--adaptive`), with its settings; `None`: the
    /// thesis' drive and 2 mm tolerance.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adaptive_drive: Option<AdaptiveDriveSettings>,
    /// Noise added to ground-truth poses (`--pose-noise-mm`, `--pose-noise-deg`): σ in mm and deg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pose_noise_mm_deg: Option<[f64; 2]>,
    /// How the MuJoCo twin's full scene held its arm (`--arm`: `fixed` or `servoed`); `None`
    /// elsewhere.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub arm: Option<String>,
    /// The MuJoCo twin's pad contact (`--pad-contact`: `mujoco` or `exact`); `None` elsewhere.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pad_contact: Option<String>,
    /// How long the two chains took (wall s, side by side) on how many cores: what a run of
    /// Table 5.1 costs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_time_s: Option<f64>,
    pub cores: usize,
}

/// [`vfm_core::control::AdaptiveDrive`] as results.json records it.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct AdaptiveDriveSettings {
    pub slow_within_mm: f64,
    pub full_hz: f64,
    pub min_hz: f64,
    pub tolerance_mm: f64,
}

impl From<vfm_core::control::AdaptiveDrive> for AdaptiveDriveSettings {
    fn from(a: vfm_core::control::AdaptiveDrive) -> Self {
        Self {
            slow_within_mm: a.slow_within_m * 1e3,
            full_hz: a.full_hz,
            min_hz: a.min_hz,
            tolerance_mm: a.tolerance_m * 1e3,
        }
    }
}

impl GoalsResults {
    /// The summaries of the two chains of trials.
    pub fn of(
        direct: &[GoalTrial],
        via_origin: &[GoalTrial],
        seed: u64,
        goal_radius_mm: f64,
        rig: &str,
        pose: &str,
    ) -> Self {
        let (direct_summary, via_summary) =
            (StrategySummary::of(direct), StrategySummary::of(via_origin));
        Self {
            orientation_reduction: 1.0
                - via_summary.orientation_change_deg.mean
                    / direct_summary.orientation_change_deg.mean,
            direct: direct_summary,
            via_origin: via_summary,
            trials: direct.len(),
            seed,
            goal_radius_mm,
            rig: rig.to_string(),
            pose: pose.to_string(),
            adaptive_drive: None,
            pose_noise_mm_deg: None,
            arm: None,
            pad_contact: None,
            wall_time_s: None,
            cores: 1,
        }
    }

    /// `report.md`: the table beside the thesis' Table 5.1. `rest_frames`: how many frames at rest
    /// each start and end orientation is the mean of.
    pub fn report(&self, rest_frames: usize) -> String {
        use std::fmt::Write as _;
        let columns = |row: crate::thesis::GoalControlRow| {
            [row.error_mm, row.orientation_change_deg, row.path_length_mm]
        };
        let row = |name: &str, ours: &StrategySummary, thesis: [[f64; 2]; 3]| {
            format!(
                "| {name} | {} | {} | {} | {} | {} | {} | {}/{} |\n",
                ours.error_mm,
                MeanStd::thesis(thesis[0]),
                ours.orientation_change_deg,
                MeanStd::thesis(thesis[1]),
                ours.path_length_mm,
                MeanStd::thesis(thesis[2]),
                ours.reached,
                ours.trials
            )
        };
        let adaptive = self.adaptive_drive.map_or(String::new(), |a| {
            format!(
                "Adaptive drive: {:.0} Hz, easing to {:.0} Hz within {:.0} mm of each goal, reached \
                 within {:.1} mm (the thesis: 2 mm at full drive).\n\n",
                a.full_hz, a.min_hz, a.slow_within_mm, a.tolerance_mm
            )
        });
        let noise = self.pose_noise_mm_deg.map_or(String::new(), |[mm, deg]| {
            format!(
                "Ground-truth poses with Gaussian noise of {mm} mm per axis and {deg}° (a tracker \
                 as noisy as the thesis' ArUco, ~1.5 mm and 1°).\n\n"
            )
        });
        let arm = self
            .arm
            .as_ref()
            .map_or(String::new(), |arm| format!(", arm `{arm}`"));
        let arm = match &self.pad_contact {
            Some(contact) => format!("{arm}, pad contact `{contact}`"),
            None => arm,
        };
        let mut report = format!(
            "# Table 5.1 in the twin\n\n{} trials, seed {}, goals uniform within {:.0} mm of O, \
             rig `{}`, pose `{}`{arm}.\n\n{adaptive}{noise}\
             | strategy | error (mm) | thesis | orientation change (deg) | thesis | path length (mm) \
             | thesis | reached |\n|---|---|---|---|---|---|---|---|\n",
            self.trials, self.seed, self.goal_radius_mm, self.rig, self.pose
        );
        report += &row(
            "direct",
            &self.direct,
            columns(crate::thesis::TABLE_5_1_DIRECT),
        );
        report += &row(
            "via origin",
            &self.via_origin,
            columns(crate::thesis::TABLE_5_1_VIA_ORIGIN),
        );
        let _ = writeln!(
            report,
            "\nVia the origin cuts the mean orientation change by {:.0} % (thesis: 62 %).",
            self.orientation_reduction * 100.0
        );
        if let (Some(d), Some(v)) = (
            &self.direct.true_orientation_change_deg,
            &self.via_origin.true_orientation_change_deg,
        ) {
            let _ = writeln!(
                report,
                "Ground truth: {d} direct, {v} via the origin, a {:.0} % cut. Start and end \
                 orientation are each the mean of {rest_frames} frames at rest.",
                (1.0 - v.mean / d.mean) * 100.0,
            );
        }
        if let Some(wall_s) = self.wall_time_s {
            let _ = writeln!(
                report,
                "\nThe two chains took {wall_s:.0} s of wall time side by side, on {} cores.",
                self.cores
            );
        }
        report
    }
}

/// `trials.csv`: one row per trial.
pub fn trials_csv<'a>(trials: impl IntoIterator<Item = &'a GoalTrial>) -> String {
    use std::fmt::Write as _;
    let mut csv = String::from(
        "trial,strategy,goal_x_mm,goal_y_mm,reached,error_mm,true_error_mm,orientation_change_deg,\
         true_orientation_change_deg,path_length_mm,time_s\n",
    );
    let optional = |v: Option<f64>| v.map(|e| format!("{e:.3}")).unwrap_or_default();
    for t in trials {
        let _ = writeln!(
            csv,
            "{},{:?},{:.3},{:.3},{},{:.3},{},{:.3},{},{:.3},{:.3}",
            t.trial,
            t.strategy,
            t.goal_mm[0],
            t.goal_mm[1],
            t.reached,
            t.error_mm,
            optional(t.true_error_mm),
            t.orientation_change_deg,
            optional(t.true_orientation_change_deg),
            t.path_length_mm,
            t.time_s
        );
    }
    csv
}
