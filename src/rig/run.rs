//! The one run loop: at every camera frame, read the pose, step the controller, command the finger.
//! The clock is the rig's, so the twin (simulated time) and the hardware (wall time) run the same code.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use serde::Serialize;

use crate::control::{distance_m, Controller, Observation};
use crate::twin::Spin;

use super::{PoseReading, Rig, RigError};

/// How to run a controller.
#[derive(Debug, Clone)]
pub struct RunSettings {
    pub freq_hz: f64,
    pub spin: Spin,
    /// Give up after this long (s).
    pub timeout_s: f64,
    /// After the controller finishes, wait this long with the ERM off before the final measurement (s).
    pub settle_s: f64,
    /// Set by a Ctrl-C handler: the loop stops the ERM and returns `Interrupted`.
    pub interrupt: Option<Arc<AtomicBool>>,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self { freq_hz: 200.0, spin: Spin::Ccw, timeout_s: 30.0, settle_s: 0.1, interrupt: None }
    }
}

/// One control frame, as the loop saw and did it.
#[derive(Debug, Clone, Serialize)]
pub struct FrameRecord {
    pub t_s: f64,
    /// Controlled point and object yaw as measured by the pose source (None: not tracked).
    pub measured_mm: Option<[f64; 2]>,
    pub measured_yaw_deg: Option<f64>,
    /// Ground truth where the rig knows it (the twin).
    pub true_mm: Option<[f64; 2]>,
    pub true_yaw_deg: Option<f64>,
    pub goal_mm: Option<[f64; 2]>,
    pub steer_deg: f64,
    pub erm_on: bool,
}

/// The outcome of one run.
#[derive(Debug, Clone, Serialize)]
pub struct RunReport {
    pub rig: String,
    pub reached: bool,
    /// Distance from the controlled point to the final goal after settling, as measured (mm).
    pub final_error_mm: f64,
    /// The same from ground truth, where known (mm).
    pub final_true_error_mm: Option<f64>,
    /// Length of the measured trajectory of the controlled point (mm).
    pub path_length_mm: f64,
    /// |yaw change| of the object over the run, as measured (deg).
    pub orientation_change_deg: f64,
    pub time_s: f64,
    pub frames: Vec<FrameRecord>,
}

fn point_of(reading: &PoseReading) -> Option<(f64, f64, f64)> {
    match reading {
        PoseReading::Tracked { pose, .. } => Some((pose.x_m, pose.y_m, pose.yaw_rad)),
        PoseReading::NotTracked { .. } => None,
    }
}

/// Runs `controller` on `rig` until it finishes or times out, then stops the ERM and settles.
/// `final_goal_m` is what the final error is measured against.
pub fn run_controller(
    rig: &mut dyn Rig,
    controller: &mut dyn Controller,
    final_goal_m: [f64; 2],
    settings: &RunSettings,
    on_frame: impl FnMut(&FrameRecord),
) -> Result<RunReport, RigError> {
    run_controller_logged(rig, controller, final_goal_m, settings, &mut crate::log::Recorder::disabled(), &[], on_frame)
}

/// [`run_controller`], logging every frame to `recorder` (a disabled one costs nothing); `path_m` is
/// the path being tracked, if any, for the viewer.
pub fn run_controller_logged(
    rig: &mut dyn Rig,
    controller: &mut dyn Controller,
    final_goal_m: [f64; 2],
    settings: &RunSettings,
    recorder: &mut crate::log::Recorder,
    path_m: &[[f64; 2]],
    mut on_frame: impl FnMut(&FrameRecord),
) -> Result<RunReport, RigError> {
    crate::log::log_run_start(recorder, rig);
    let mut frame_index = 0i64;
    let start_s = rig.now_s();
    let period_s = 1.0 / rig.frame_hz();
    let mut frames = Vec::new();
    let mut t = start_s;
    let outcome = loop {
        if settings.interrupt.as_ref().is_some_and(|flag| flag.load(Ordering::SeqCst)) {
            break Err(RigError::Interrupted);
        }
        let reading = rig.latest_pose()?;
        let measured = point_of(&reading);
        let observation = Observation { time_s: reading.stamp_s(), point_m: measured.map(|(x, y, _)| [x, y]) };
        let command = controller.step(&observation);
        rig.steer(command.steer_rad)?;
        if command.erm_on {
            rig.set_erm(settings.freq_hz, settings.spin)?;
        } else {
            rig.stop_erm()?;
        }
        let truth = rig.true_pose();
        let record = FrameRecord {
            t_s: t - start_s,
            measured_mm: measured.map(|(x, y, _)| [x * 1e3, y * 1e3]),
            measured_yaw_deg: measured.map(|(_, _, yaw)| yaw.to_degrees()),
            true_mm: truth.map(|p| [p.x_m * 1e3, p.y_m * 1e3]),
            true_yaw_deg: truth.map(|p| p.yaw_rad.to_degrees()),
            goal_mm: controller.current_goal_m().map(|g| [g[0] * 1e3, g[1] * 1e3]),
            steer_deg: command.steer_rad.to_degrees(),
            erm_on: command.erm_on,
        };
        crate::log::log_run_frame(recorder, frame_index, &record, rig, path_m, settings.freq_hz);
        frame_index += 1;
        on_frame(&record);
        frames.push(record);
        if controller.finished() {
            break Ok(true);
        }
        if t - start_s >= settings.timeout_s {
            break Ok(false);
        }
        t += period_s;
        rig.wait_until(t)?;
    };
    // Every exit stops the ERM; an error while stopping must not hide the first one.
    let stopped = rig.stop_erm();
    let reached = outcome?;
    stopped?;
    rig.wait_until(t + settings.settle_s)?;
    let final_reading = rig.latest_pose()?;
    let final_point = point_of(&final_reading)
        .or_else(|| frames.iter().rev().find_map(|f| f.measured_mm.map(|p| (p[0] * 1e-3, p[1] * 1e-3, 0.0))));
    let final_error_mm = final_point.map(|(x, y, _)| distance_m([x, y], final_goal_m) * 1e3).unwrap_or(f64::NAN);
    let final_true_error_mm = rig.true_pose().map(|p| distance_m([p.x_m, p.y_m], final_goal_m) * 1e3);
    let measured: Vec<[f64; 2]> = frames.iter().filter_map(|f| f.measured_mm).collect();
    let path_length_mm = measured.windows(2).map(|w| distance_m(w[0], w[1])).sum();
    let yaws: Vec<f64> = frames.iter().filter_map(|f| f.measured_yaw_deg).collect();
    let final_yaw = point_of(&final_reading).map(|(_, _, yaw)| yaw.to_degrees()).or(yaws.last().copied());
    let orientation_change_deg = match (yaws.first(), final_yaw) {
        (Some(a), Some(b)) => (b - a).abs(),
        _ => 0.0,
    };
    Ok(RunReport {
        rig: rig.name().to_string(),
        reached,
        final_error_mm,
        final_true_error_mm,
        path_length_mm,
        orientation_change_deg,
        time_s: rig.now_s() - start_s,
        frames,
    })
}
