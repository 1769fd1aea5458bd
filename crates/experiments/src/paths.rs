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
