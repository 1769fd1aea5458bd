//! Table 5.2: tracking the 15 × 15 mm rectangle and the 9 mm circle by follow-the-carrot.

use serde::Serialize;

use vfm_core::control::{CarrotController, GoalController, Path, GOAL_TOLERANCE_M};
use vfm_core::{run_controller_observed, Rig, RigError, RunObserver, RunReport, RunSettings};

/// RMS distance (mm) of the measured trajectory from the path.
pub fn tracking_rmse_mm(path: &Path, report: &RunReport) -> f64 {
    let d: Vec<f64> = report
        .frames
        .iter()
        .filter_map(|f| f.measured_mm)
        .map(|p| path.distance_to_m([p[0] * 1e-3, p[1] * 1e-3]) * 1e3)
        .collect();
    if d.is_empty() {
        f64::NAN
    } else {
        (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt()
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct TrackResult {
    pub path: String,
    pub completed: bool,
    pub rmse_mm: f64,
    pub orientation_change_deg: f64,
    pub path_length_mm: f64,
    pub time_s: f64,
    #[serde(skip)]
    pub report: RunReport,
}

/// Moves onto the path's first point, then tracks it: the RMSE measures the tracking, not the
/// approach. `observer` sees both runs (a viewer shows `path.points_m` from the caller).
pub fn track_path(
    rig: &mut dyn Rig,
    path: &Path,
    settings: &RunSettings,
    observer: &mut dyn RunObserver,
) -> Result<TrackResult, RigError> {
    let start = path.points_m[0];
    let approach = run_controller_observed(
        rig,
        &mut GoalController::direct(start, GOAL_TOLERANCE_M),
        start,
        settings,
        observer,
        |_| {},
    )?;
    if !approach.reached {
        return Err(RigError::Setup(format!(
            "could not reach the path's start ({:.1}, {:.1}) mm within {} s",
            start[0] * 1e3,
            start[1] * 1e3,
            settings.timeout_s
        )));
    }
    let mut controller = CarrotController::new(path, GOAL_TOLERANCE_M);
    let end = if path.closed {
        path.points_m[0]
    } else {
        *path.points_m.last().expect("a path has points")
    };
    let report = run_controller_observed(rig, &mut controller, end, settings, observer, |_| {})?;
    Ok(TrackResult {
        path: path.name.clone(),
        completed: report.reached,
        rmse_mm: tracking_rmse_mm(path, &report),
        orientation_change_deg: report.orientation_change_deg,
        path_length_mm: report.path_length_mm,
        time_s: report.time_s,
        report,
    })
}

/// One path's row of Table 5.2 in the twin.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PathSummary {
    pub rmse_mm: crate::MeanStd,
    pub orientation_change_deg: crate::MeanStd,
    pub completed: usize,
    pub runs: usize,
}

/// One tracking run of `vfm experiment paths`.
#[derive(Debug, Clone, Copy)]
pub struct PathRun {
    /// 0: the rectangle, 1: the circle.
    pub shape: usize,
    pub rmse_mm: f64,
    pub orientation_change_deg: f64,
    pub completed: bool,
}

/// Table 5.2 in the twin, as results.json has it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PathsResults {
    pub rectangle: PathSummary,
    pub circle: PathSummary,
    pub rig: String,
    pub pose: String,
}

impl PathsResults {
    pub fn of(runs: &[PathRun], rig: &str, pose: &str) -> Self {
        let summary = |shape: usize| {
            let mine: Vec<&PathRun> = runs.iter().filter(|r| r.shape == shape).collect();
            PathSummary {
                rmse_mm: crate::MeanStd::of(&mine.iter().map(|r| r.rmse_mm).collect::<Vec<_>>()),
                orientation_change_deg: crate::MeanStd::of(
                    &mine
                        .iter()
                        .map(|r| r.orientation_change_deg)
                        .collect::<Vec<_>>(),
                ),
                completed: mine.iter().filter(|r| r.completed).count(),
                runs: mine.len(),
            }
        };
        Self {
            rectangle: summary(0),
            circle: summary(1),
            rig: rig.to_string(),
            pose: pose.to_string(),
        }
    }

    /// `report.md`: the table beside the thesis' Table 5.2.
    pub fn report(&self, runs_per_path: usize) -> String {
        let [rect, circle] = [
            crate::thesis::TABLE_5_2_RECTANGLE_RMSE_MM,
            crate::thesis::TABLE_5_2_CIRCLE_RMSE_MM,
        ];
        format!(
            "# Table 5.2 in the twin\n\n{runs_per_path} runs per path, rig `{}`, pose `{}`, 60 points \
             per path.\n\n\
             | path | size (mm) | tracking RMSE (mm) | thesis | completed |\n|---|---|---|---|---|\n\
             | rectangle | 15 × 15 | {} | {:.2} ± {:.2} | {}/{} |\n\
             | circle | 9 (radius) | {} | {:.2} ± {:.2} | {}/{} |\n",
            self.rig,
            self.pose,
            self.rectangle.rmse_mm,
            rect[0],
            rect[1],
            self.rectangle.completed,
            self.rectangle.runs,
            self.circle.rmse_mm,
            circle[0],
            circle[1],
            self.circle.completed,
            self.circle.runs
        )
    }
}

/// `runs.csv`: one row per run; `names[shape]` names the path.
pub fn runs_csv(runs: &[PathRun], names: &[&str]) -> String {
    use std::fmt::Write as _;
    let mut csv = String::from("path,rmse_mm,orientation_change_deg,completed\n");
    for r in runs {
        let _ = writeln!(
            csv,
            "{},{:.4},{:.3},{}",
            names[r.shape], r.rmse_mm, r.orientation_change_deg, r.completed
        );
    }
    csv
}
