//! The one run loop: at every camera frame, read the pose, step the controller, command the finger.
//! The clock is the rig's, so the twin (simulated time) and the hardware (wall time) run the same
//! code. What the loop saw and did goes to a [`RunObserver`] (the Rerun logger is one): the loop
//! never logs.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use serde::Serialize;

use crate::control::{distance_m, Controller, Observation};
use crate::{wrap_pi, LinkCounters, NotTracked, PoseReading, Rig, RigError, SceneGeometry, Spin};

/// The ERM frequencies a controller may ask for (Hz): the finger's range.
pub const MIN_ERM_HZ: f64 = 50.0;
pub const MAX_ERM_HZ: f64 = 300.0;

/// The shaft must be this close to the commanded θ before the ERM runs (deg).
pub const DEFAULT_ERM_STEER_TOLERANCE_DEG: f64 = 10.0;

/// How to run a controller.
#[derive(Debug, Clone)]
pub struct RunSettings {
    pub freq_hz: f64,
    pub spin: Spin,
    /// The ERM's duty cycle (0 < d ≤ 1; 1: continuous) and pulse period (s), unless a command
    /// asks for another duty cycle.
    pub erm_duty_cycle: f64,
    pub erm_pulse_period_s: f64,
    /// Give up after this long (s).
    pub timeout_s: f64,
    /// After the controller finishes, wait this long with the ERM off before the final measurement
    /// (s).
    pub settle_s: f64,
    /// The start and the final pose are each the mean of this many camera frames of the object at
    /// rest (ERM off): one frame's noise (webcam: ~0.5°) is as large as a via-origin move's
    /// rotation.
    pub rest_frames: usize,
    /// Set by a Ctrl-C handler: the loop stops the ERM and returns `Interrupted`.
    pub interrupt: Option<Arc<AtomicBool>>,
    /// The ERM waits while the shaft is further than this from the commanded θ (deg; None: it runs
    /// at once). Vibrating while the shaft swings drives the object sideways, off the line through
    /// its COM, and turns it: most of the orientation change of a via-origin move came from those
    /// swings.
    pub erm_steer_tolerance_deg: Option<f64>,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            freq_hz: 200.0,
            spin: Spin::Ccw,
            erm_duty_cycle: 1.0,
            erm_pulse_period_s: 0.1,
            timeout_s: 30.0,
            settle_s: 0.1,
            rest_frames: 5,
            interrupt: None,
            erm_steer_tolerance_deg: Some(DEFAULT_ERM_STEER_TOLERANCE_DEG),
        }
    }
}

/// One control frame, as the loop saw and did it: the same record on every rig.
#[derive(Debug, Clone, Serialize)]
pub struct FrameRecord {
    /// Control frame number, from 0.
    pub index: u64,
    /// Time since the run's start (s); the start is the first control frame (after the rest
    /// frames).
    pub t_s: f64,
    /// Controlled point and object yaw as measured by the pose source (None: not tracked).
    pub measured_mm: Option<[f64; 2]>,
    pub measured_yaw_deg: Option<f64>,
    /// Ground truth where the rig knows it (the twin).
    pub true_mm: Option<[f64; 2]>,
    pub true_yaw_deg: Option<f64>,
    pub goal_mm: Option<[f64; 2]>,
    /// The goal's orientation φ (deg), for full-state goals.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_yaw_deg: Option<f64>,
    /// Commanded steering angle θ (deg).
    pub steer_deg: f64,
    pub erm_on: bool,
    /// Time stamp of the frame the pose came from, on the run's time axis (s).
    pub pose_stamp_s: f64,
    /// How old that frame was when the controller used it (ms): the rig's clock at the tick less
    /// the frame's stamp. The twin takes each frame at its tick (≤ half a physics step); a webcam
    /// adds its exposure, transfer and tracking time.
    pub pose_latency_ms: f64,
    /// Why the pose source had no pose this frame.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub not_tracked: Option<NotTracked>,
    /// θ as the finger measures it (deg).
    pub steer_measured_deg: f64,
    /// The ERM frequency commanded this frame (Hz; 0 while off) and its spin.
    pub erm_commanded_hz: f64,
    /// The ERM's duty cycle in force this frame (1: continuous).
    pub erm_duty_cycle: f64,
    pub spin: Spin,
    /// The rotor speed the finger reports (Hz, signed: + ccw).
    pub erm_measured_hz: f64,
    /// The ids seen in the pose's frame and the fit's quality, where the pose source tracks
    /// markers.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub markers: Option<crate::FrameMarkers>,
    /// The link's counters, where the finger has a link.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub link: Option<LinkCounters>,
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
    /// The same from ground truth, where known (deg).
    pub true_orientation_change_deg: Option<f64>,
    /// The object's orientation φ in frame O at the end, at rest: as measured and, where known,
    /// from ground truth (deg).
    pub final_yaw_deg: Option<f64>,
    pub final_true_yaw_deg: Option<f64>,
    pub time_s: f64,
    /// Frames whose work ran past the next frame's time (wall-clock rigs; 0 on simulated time).
    pub late_frames: u64,
    /// f_b, the grip preload the world delivered at the start (N), where the rig computes it.
    pub grip_n: Option<f64>,
    pub frames: Vec<FrameRecord>,
}

/// The mean pose over `frames` camera frames with the ERM off (circular mean of the yaw), or None
/// if none was tracked. The first is the latest frame at `t0_s`; each next one is a frame period
/// later, on the grid from `t0_s` (a wall clock may be past a tick: it waits for nothing then).
/// Returns the time of the last.
fn read_at_rest(
    rig: &mut dyn Rig,
    frames: usize,
    t0_s: f64,
    period_s: f64,
) -> Result<(Option<RestPose>, f64), RigError> {
    let (mut sx, mut sy, mut ss, mut sc, mut n) = (0.0, 0.0, 0.0, 0.0, 0usize);
    let mut t = t0_s;
    for i in 0..frames.max(1) {
        if i > 0 {
            t = (t0_s + i as f64 * period_s).max(rig.now_s());
            rig.wait_until(t)?;
        }
        if let Some((x, y, yaw)) = point_of(&rig.latest_pose()?) {
            sx += x;
            sy += y;
            ss += yaw.sin();
            sc += yaw.cos();
            n += 1;
        }
    }
    Ok((
        (n > 0).then(|| (sx / n as f64, sy / n as f64, ss.atan2(sc))),
        t,
    ))
}

/// A mean pose at rest: x, y (m) and yaw (rad).
type RestPose = (f64, f64, f64);

fn point_of(reading: &PoseReading) -> Option<(f64, f64, f64)> {
    reading
        .pose()
        .map(|pose| (pose.x_m, pose.y_m, pose.yaw_rad))
}

/// What a run starts with, for observers.
#[derive(Debug, Clone)]
pub struct RunStart {
    pub rig: &'static str,
    /// The rig's 3-D geometry, where it has one.
    pub scene: Option<SceneGeometry>,
}

/// Watches a run: called once at the start, at every control frame, and once at the end. It may ask
/// the rig for what it has beyond the record (its camera frame, its world), never for its backend.
pub trait RunObserver {
    fn on_start(&mut self, _start: &RunStart) {}
    fn on_frame(&mut self, _record: &FrameRecord, _rig: &dyn Rig) {}
    fn on_end(&mut self, _report: &RunReport) {}
}

/// Watches nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NullObserver;

impl RunObserver for NullObserver {}

/// Runs `controller` on `rig` until it finishes or times out, then stops the ERM and settles.
/// `final_goal_m` is what the final error is measured against.
pub fn run_controller(
    rig: &mut dyn Rig,
    controller: &mut dyn Controller,
    final_goal_m: [f64; 2],
    settings: &RunSettings,
    on_frame: impl FnMut(&FrameRecord),
) -> Result<RunReport, RigError> {
    run_controller_observed(
        rig,
        controller,
        final_goal_m,
        settings,
        &mut NullObserver,
        on_frame,
    )
}

/// [`run_controller`], showing every frame to `observer`.
pub fn run_controller_observed(
    rig: &mut dyn Rig,
    controller: &mut dyn Controller,
    final_goal_m: [f64; 2],
    settings: &RunSettings,
    observer: &mut dyn RunObserver,
    mut on_frame: impl FnMut(&FrameRecord),
) -> Result<RunReport, RigError> {
    observer.on_start(&RunStart {
        rig: rig.name(),
        scene: rig.scene(),
    });
    let mut frame_index = 0u64;
    let period_s = 1.0 / rig.frame_hz();
    crate::check_erm_duty_cycle(settings.erm_duty_cycle, settings.erm_pulse_period_s)?;
    rig.stop_erm()?;
    rig.set_erm_duty_cycle(settings.erm_duty_cycle, settings.erm_pulse_period_s)?;
    let mut duty_cycle = settings.erm_duty_cycle;
    // Every tick of this run lies on one grid from here: a simulated camera takes its frames there.
    rig.sync_frames()?;
    let synced_s = rig.now_s();
    let (start_rest, start_s) = read_at_rest(rig, settings.rest_frames, synced_s, period_s)?;
    let start_true_yaw = rig.true_pose().map(|p| p.yaw_rad);
    let grip_n = rig.world().and_then(|w| w.grip_force_n);
    let mut frames = Vec::new();
    let mut t = start_s;
    let mut late_frames = 0u64;
    let outcome = loop {
        if settings
            .interrupt
            .as_ref()
            .is_some_and(|flag| flag.load(Ordering::SeqCst))
        {
            break Err(RigError::Interrupted);
        }
        let reading = rig.latest_pose()?;
        let read_at_s = rig.now_s();
        let measured = point_of(&reading);
        let observation = Observation {
            time_s: reading.stamp_s(),
            point_m: measured.map(|(x, y, _)| [x, y]),
            yaw_rad: measured.map(|(_, _, yaw)| yaw),
        };
        let command = controller.step(&observation);
        rig.steer(command.steer_rad)?;
        let telemetry = rig.telemetry()?;
        let steering_settled = match settings.erm_steer_tolerance_deg {
            Some(tolerance_deg) if command.erm_on => {
                wrap_pi(telemetry.steer_rad - command.steer_rad)
                    .abs()
                    .to_degrees()
                    <= tolerance_deg
            }
            _ => true,
        };
        let erm_on = command.erm_on && steering_settled;
        // A controller may set the frequency within the finger's range; the run's otherwise.
        let erm_hz = command
            .erm_hz
            .map_or(settings.freq_hz, |f| f.clamp(MIN_ERM_HZ, MAX_ERM_HZ));
        // and the duty cycle likewise (sent when it changes)
        let asked_duty = command
            .erm_duty_cycle
            .map_or(settings.erm_duty_cycle, |d| d.clamp(0.05, 1.0));
        if asked_duty != duty_cycle {
            rig.set_erm_duty_cycle(asked_duty, settings.erm_pulse_period_s)?;
            duty_cycle = asked_duty;
        }
        if erm_on {
            rig.set_erm(erm_hz, settings.spin)?;
        } else {
            rig.stop_erm()?;
        }
        let truth = rig.true_pose();
        let record = FrameRecord {
            index: frame_index,
            t_s: t - start_s,
            measured_mm: measured.map(|(x, y, _)| [x * 1e3, y * 1e3]),
            measured_yaw_deg: measured.map(|(_, _, yaw)| yaw.to_degrees()),
            true_mm: truth.map(|p| [p.x_m * 1e3, p.y_m * 1e3]),
            true_yaw_deg: truth.map(|p| p.yaw_rad.to_degrees()),
            goal_mm: controller
                .current_goal_m()
                .map(|g| [g[0] * 1e3, g[1] * 1e3]),
            goal_yaw_deg: controller.current_goal_yaw_rad().map(f64::to_degrees),
            steer_deg: command.steer_rad.to_degrees(),
            erm_on,
            pose_stamp_s: reading.stamp_s() - start_s,
            pose_latency_ms: (read_at_s - reading.stamp_s()) * 1e3,
            not_tracked: reading.not_tracked().cloned(),
            steer_measured_deg: telemetry.steer_rad.to_degrees(),
            erm_commanded_hz: if erm_on { erm_hz } else { 0.0 },
            erm_duty_cycle: duty_cycle,
            spin: settings.spin,
            erm_measured_hz: telemetry.erm_hz,
            markers: rig.latest_markers(),
            link: rig.link_counters(),
        };
        observer.on_frame(&record, rig);
        frame_index += 1;
        on_frame(&record);
        frames.push(record);
        if controller.finished() {
            break Ok(true);
        }
        // The rig's clock, not a count of frames: on hardware a slow frame takes wall time.
        if rig.now_s() - start_s >= settings.timeout_s {
            break Ok(false);
        }
        t += period_s;
        let now = rig.now_s();
        if now > t {
            // This frame's work ran past the next frame's time (only a wall clock does that): count
            // it and start the schedule again from now rather than running frames back to back.
            late_frames += 1;
            t = now;
        }
        rig.wait_until(t)?;
    };
    // Every exit stops the ERM; an error while stopping must not hide the first one. The next run
    // starts continuous unless it says otherwise.
    let stopped = rig.stop_erm();
    if duty_cycle < 1.0 {
        let _ = rig.set_erm_duty_cycle(1.0, settings.erm_pulse_period_s);
    }
    let reached = outcome?;
    stopped?;
    // The settle rounded to whole frames, so the final frames stay on the run's grid.
    let settle_frames = (settings.settle_s / period_s - 1e-9).ceil().max(0.0);
    let settled_s = t + settle_frames * period_s;
    rig.wait_until(settled_s)?;
    let (final_rest, _) = read_at_rest(rig, settings.rest_frames, settled_s, period_s)?;
    let final_point = final_rest.or_else(|| {
        frames.iter().rev().find_map(|f| {
            f.measured_mm.map(|p| {
                (
                    p[0] * 1e-3,
                    p[1] * 1e-3,
                    f.measured_yaw_deg.unwrap_or(0.0).to_radians(),
                )
            })
        })
    });
    let final_error_mm = final_point
        .map(|(x, y, _)| distance_m([x, y], final_goal_m) * 1e3)
        .unwrap_or(f64::NAN);
    let final_true_error_mm = rig
        .true_pose()
        .map(|p| distance_m([p.x_m, p.y_m], final_goal_m) * 1e3);
    let measured: Vec<[f64; 2]> = frames.iter().filter_map(|f| f.measured_mm).collect();
    let path_length_mm = measured.windows(2).map(|w| distance_m(w[0], w[1])).sum();
    let start_yaw = start_rest.map(|(_, _, yaw)| yaw).or_else(|| {
        frames
            .iter()
            .find_map(|f| f.measured_yaw_deg.map(f64::to_radians))
    });
    let orientation_change_deg = match (start_yaw, final_point) {
        (Some(a), Some((_, _, b))) => wrap_pi(b - a).abs().to_degrees(),
        _ => 0.0,
    };
    let report = RunReport {
        rig: rig.name().to_string(),
        reached,
        final_error_mm,
        final_true_error_mm,
        path_length_mm,
        orientation_change_deg,
        true_orientation_change_deg: start_true_yaw
            .zip(rig.true_pose())
            .map(|(a, end)| wrap_pi(end.yaw_rad - a).abs().to_degrees()),
        final_yaw_deg: final_point.map(|(_, _, yaw)| yaw.to_degrees()),
        final_true_yaw_deg: rig.true_pose().map(|p| p.yaw_rad.to_degrees()),
        time_s: rig.now_s() - start_s,
        late_frames,
        grip_n,
        frames,
    };
    observer.on_end(&report);
    Ok(report)
}
