//! Full-state goals (beyond the thesis): random positions and orientations, each trial starting
//! where the last ended (`vfm experiment full-state`).

use rand::{Rng, SeedableRng};
use serde::Serialize;

use vfm_core::control::{AdaptiveDrive, FullStateController, FullStateSettings};
use vfm_core::{wrap_pi, Rig, RigError, RunSettings};

use crate::MeanStd;

/// Goals: positions uniform within this radius of O (m), orientations uniform within ±this (rad).
pub const DEFAULT_GOAL_RADIUS_M: f64 = 0.015;
pub const DEFAULT_MAX_PHI_RAD: f64 = std::f64::consts::FRAC_PI_4;
/// A trial succeeds when the object rests within these of its goal.
pub const SUCCESS_POSITION_M: f64 = 2e-3;
pub const SUCCESS_ORIENTATION_RAD: f64 = 3.0 * std::f64::consts::PI / 180.0;

/// A position (m) and an orientation φ (rad), in frame O.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FullStateGoal {
    pub point_m: [f64; 2],
    pub yaw_rad: f64,
}

/// `trials` goals from `seed`: positions uniform in a disk of `radius_m`, φ uniform in ±`max_phi_rad`.
pub fn random_full_state_goals(
    trials: usize,
    seed: u64,
    radius_m: f64,
    max_phi_rad: f64,
) -> Vec<FullStateGoal> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    (0..trials)
        .map(|_| {
            let r = radius_m * rng.gen::<f64>().sqrt();
            let a = rng.gen_range(0.0..std::f64::consts::TAU);
            FullStateGoal {
                point_m: [r * a.cos(), r * a.sin()],
                yaw_rad: rng.gen_range(-max_phi_rad..=max_phi_rad),
            }
        })
        .collect()
}

#[derive(Debug, Clone, Serialize)]
pub struct FullStateTrial {
    pub trial: usize,
    pub goal_mm: [f64; 2],
    pub goal_phi_deg: f64,
    /// The controller reported the goal reached before the run's timeout.
    pub reached: bool,
    /// At rest after the run: the distance to the goal and |φ − goal|, as measured and from
    /// ground truth where the rig knows it.
    pub error_mm: f64,
    pub true_error_mm: Option<f64>,
    pub orientation_error_deg: f64,
    pub true_orientation_error_deg: Option<f64>,
    /// Within 2 mm and 3° (by ground truth where known, else as measured).
    pub success: bool,
    pub path_length_mm: f64,
    pub time_s: f64,
}

/// Runs the goals on one rig, trial after trial from where the last one ended.
pub fn run_full_state_trials(
    rig: &mut dyn Rig,
    goals: &[(usize, FullStateGoal)],
    controller_settings: FullStateSettings,
    adaptive: Option<AdaptiveDrive>,
    settings: &RunSettings,
    observer: &mut dyn vfm_core::RunObserver,
    mut on_trial: impl FnMut(&FullStateTrial),
) -> Result<Vec<FullStateTrial>, RigError> {
    let mut trials = Vec::with_capacity(goals.len());
    for &(index, goal) in goals {
        let mut controller =
            FullStateController::new(goal.point_m, goal.yaw_rad, controller_settings);
        if let Some(drive) = adaptive {
            controller = controller.with_adaptive_drive(drive);
        }
        let report = vfm_core::run_controller_observed(
            rig,
            &mut controller,
            goal.point_m,
            settings,
            observer,
            |_| {},
        )?;
        let off = |yaw_deg: f64| {
            wrap_pi(yaw_deg.to_radians() - goal.yaw_rad)
                .abs()
                .to_degrees()
        };
        let orientation_error_deg = report.final_yaw_deg.map_or(f64::NAN, off);
        let true_orientation_error_deg = report.final_true_yaw_deg.map(off);
        let judged = (
            report.final_true_error_mm.unwrap_or(report.final_error_mm),
            true_orientation_error_deg.unwrap_or(orientation_error_deg),
        );
        let trial = FullStateTrial {
            trial: index,
            goal_mm: [goal.point_m[0] * 1e3, goal.point_m[1] * 1e3],
            goal_phi_deg: goal.yaw_rad.to_degrees(),
            reached: report.reached,
            error_mm: report.final_error_mm,
            true_error_mm: report.final_true_error_mm,
            orientation_error_deg,
            true_orientation_error_deg,
            success: judged.0 <= SUCCESS_POSITION_M * 1e3
                && judged.1 <= SUCCESS_ORIENTATION_RAD.to_degrees(),
            path_length_mm: report.path_length_mm,
            time_s: report.time_s,
        };
        on_trial(&trial);
        trials.push(trial);
    }
    Ok(trials)
}

/// What results.json holds.
#[derive(Debug, Clone, Serialize)]
pub struct FullStateResults {
    pub trials: usize,
    pub successes: usize,
    pub success_rate: f64,
    /// The bar a trial is judged by (mm, deg).
    pub success_position_mm: f64,
    pub success_orientation_deg: f64,
    pub reached: usize,
    pub position_error_mm: MeanStd,
    pub true_position_error_mm: Option<MeanStd>,
    pub orientation_error_deg: MeanStd,
    pub true_orientation_error_deg: Option<MeanStd>,
    pub time_s: MeanStd,
    pub path_length_mm: MeanStd,
    pub seed: u64,
    pub goal_radius_mm: f64,
    pub max_phi_deg: f64,
    pub orbit_radius_mm: f64,
    /// Independent chains of trials run side by side (each from the rig's start).
    pub chains: usize,
    pub rig: String,
    pub pose: String,
    /// The MuJoCo twin's pad contact (`--pad-contact`: `mujoco` or `exact`); `None` elsewhere.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pad_contact: Option<String>,
}

impl FullStateResults {
    #[allow(clippy::too_many_arguments)]
    pub fn of(
        trials: &[FullStateTrial],
        seed: u64,
        goal_radius_mm: f64,
        max_phi_deg: f64,
        orbit_radius_mm: f64,
        chains: usize,
        rig: &str,
        pose: &str,
    ) -> Self {
        let pick = |f: fn(&FullStateTrial) -> f64| trials.iter().map(f).collect::<Vec<_>>();
        let known = |f: fn(&FullStateTrial) -> Option<f64>| {
            trials
                .iter()
                .map(f)
                .collect::<Option<Vec<f64>>>()
                .map(|v| MeanStd::of(&v))
        };
        let successes = trials.iter().filter(|t| t.success).count();
        Self {
            trials: trials.len(),
            successes,
            success_rate: successes as f64 / trials.len().max(1) as f64,
            success_position_mm: SUCCESS_POSITION_M * 1e3,
            success_orientation_deg: SUCCESS_ORIENTATION_RAD.to_degrees(),
            reached: trials.iter().filter(|t| t.reached).count(),
            position_error_mm: MeanStd::of(&pick(|t| t.error_mm)),
            true_position_error_mm: known(|t| t.true_error_mm),
            orientation_error_deg: MeanStd::of(&pick(|t| t.orientation_error_deg)),
            true_orientation_error_deg: known(|t| t.true_orientation_error_deg),
            time_s: MeanStd::of(&pick(|t| t.time_s)),
            path_length_mm: MeanStd::of(&pick(|t| t.path_length_mm)),
            seed,
            goal_radius_mm,
            max_phi_deg,
            orbit_radius_mm,
            chains,
            rig: rig.to_string(),
            pose: pose.to_string(),
            pad_contact: None,
        }
    }

    /// `report.md`.
    pub fn report(&self) -> String {
        let truth = |v: &Option<MeanStd>| v.as_ref().map_or("—".to_string(), |m| m.to_string());
        let contact = self
            .pad_contact
            .as_ref()
            .map_or(String::new(), |c| format!(", pad contact `{c}`"));
        format!(
            "# Full-state goals in the twin\n\n{} trials, seed {}: positions uniform within {:.0} mm \
             of O, orientations within ±{:.0}°, each trial from where the last ended ({} chains side \
             by side); rig `{}`, pose `{}`{contact}. The COM is circled about O on a {:.0} mm circle until φ \
             is within 1°, then brought to the goal through O.\n\n\
             | | measured | ground truth |\n|---|---|---|\n\
             | position error (mm) | {} | {} |\n\
             | orientation error (deg) | {} | {} |\n\
             | time (s) | {} | |\n\
             | path length (mm) | {} | |\n\n\
             Success (at rest within {:.0} mm and {:.0}°, by ground truth where known): {}/{} \
             ({:.0} %); the controller reported {} reached.\n",
            self.trials,
            self.seed,
            self.goal_radius_mm,
            self.max_phi_deg,
            self.chains,
            self.rig,
            self.pose,
            self.orbit_radius_mm,
            self.position_error_mm,
            truth(&self.true_position_error_mm),
            self.orientation_error_deg,
            truth(&self.true_orientation_error_deg),
            self.time_s,
            self.path_length_mm,
            self.success_position_mm,
            self.success_orientation_deg,
            self.successes,
            self.trials,
            self.success_rate * 100.0,
            self.reached,
        )
    }
}

/// `trials.csv`: one row per trial.
pub fn full_state_csv<'a>(trials: impl IntoIterator<Item = &'a FullStateTrial>) -> String {
    use std::fmt::Write as _;
    let mut csv = String::from(
        "trial,goal_x_mm,goal_y_mm,goal_phi_deg,reached,error_mm,true_error_mm,\
         orientation_error_deg,true_orientation_error_deg,success,path_length_mm,time_s\n",
    );
    let optional = |v: Option<f64>| v.map(|e| format!("{e:.3}")).unwrap_or_default();
    for t in trials {
        let _ = writeln!(
            csv,
            "{},{:.3},{:.3},{:.3},{},{:.3},{},{:.3},{},{},{:.3},{:.3}",
            t.trial,
            t.goal_mm[0],
            t.goal_mm[1],
            t.goal_phi_deg,
            t.reached,
            t.error_mm,
            optional(t.true_error_mm),
            t.orientation_error_deg,
            optional(t.true_orientation_error_deg),
            t.success,
            t.path_length_mm,
            t.time_s
        );
    }
    csv
}
