//! The thesis' mechanism analysis (§5.3.1, §5.3.3): mean object velocity over random steering
//! steps, estimated from the tracked position by second-order backward differences, against ERM
//! frequency (fig. 5.4), gripper inclination (fig. 5.5) and object (Table 5.3); and goal accuracy
//! per object.

use serde::Serialize;

use vfm_core::control::{
    GoalController, HoldSteerController, RandomStepController, GOAL_TOLERANCE_M,
};
use vfm_core::{run_controller, FrameRecord, Rig, RigError, RunSettings};

use crate::velocity::backward_difference_velocities;
use crate::MeanStd;

/// The random-step protocol. The thesis used 200 steps; it does not give their length.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct StepProtocol {
    pub steps: usize,
    /// How long each random θ is held (s).
    pub step_s: f64,
    pub seed: u64,
    /// Beyond this distance from O the next θ is biased back towards O (m).
    pub recentre_m: f64,
}

impl Default for StepProtocol {
    fn default() -> Self {
        Self {
            steps: 200,
            step_s: 0.2,
            seed: 1,
            recentre_m: 0.012,
        }
    }
}

/// Velocity over a random-step run.
#[derive(Debug, Clone, Serialize)]
pub struct VelocityResult {
    /// Speed of the object per camera frame while driven (mm/s), past each step's steering
    /// transient.
    pub velocity_mm_s: MeanStd,
    /// Mean velocity along the in-plane gravity (mm/s, + = downhill), when a direction is given.
    pub downhill_mm_s: Option<f64>,
    /// |yaw rate| of the object over the same frames (deg/s), from the measured yaw by the same
    /// backward differences.
    pub rotation_deg_s: MeanStd,
    /// Net speed of the tracked point per step (mm/s): |displacement| between the first and last
    /// frame of each vibrating step over its duration. A point stuck to the vibrating pad shows a
    /// per-frame speed of ~2 mm/s (the pad's 200 Hz oscillation aliased by the 30 Hz frames) but no
    /// net displacement, so the motion is classified on this and [`Self::net_rotation_deg_s`].
    pub net_velocity_mm_s: MeanStd,
    /// |net yaw change| per step over its duration (deg/s).
    pub net_rotation_deg_s: MeanStd,
    pub frames: usize,
}

/// Below this speed of the tracked point (mm/s) it does not translate: a tenth of the slowest
/// object the thesis drove (ruler 1.95, paper sheet 1.41 mm/s) is ~0.15; the random steps' swings
/// of the shaft move a point held by the pad by ~0.1-0.3 mm/s net, so 0.5.
pub const TRANSLATES_ABOVE_MM_S: f64 = 0.5;
// (Both thresholds apply to the per-step net rates, see `VelocityResult::net_velocity_mm_s`.)
/// Above this |yaw rate| (deg/s) a point that does not translate counts as rotating about it: at
/// 2 deg/s a marker 30 mm out moves 1 mm/s, visible in the thesis' camera over a 200-step run.
pub const ROTATES_ABOVE_DEG_S: f64 = 2.0;

/// What the object does under the random steps, from the tracked (grasped) point's speed and the
/// yaw rate: `translates` when the point moves faster than [`TRANSLATES_ABOVE_MM_S`] (whatever
/// the yaw does), else `rotates` when the yaw rate exceeds [`ROTATES_ABOVE_DEG_S`], else `holds`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    Translates,
    Rotates,
    Holds,
}

impl Motion {
    pub fn classify(speed_mm_s: f64, yaw_rate_deg_s: f64) -> Self {
        if speed_mm_s > TRANSLATES_ABOVE_MM_S {
            Motion::Translates
        } else if yaw_rate_deg_s > ROTATES_ABOVE_DEG_S {
            Motion::Rotates
        } else {
            Motion::Holds
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Motion::Translates => "translates",
            Motion::Rotates => "rotates",
            Motion::Holds => "holds",
        }
    }
}

impl VelocityResult {
    pub fn motion(&self) -> Motion {
        Motion::classify(self.net_velocity_mm_s.mean, self.net_rotation_deg_s.mean)
    }
}

/// Runs the random steps on `rig` and estimates the velocity as the thesis did.
/// Uphill speed above which the object counts as driven against gravity (mm/s): "continuous
/// motion" (fig. 5.5).
pub const CONTINUOUS_MOTION_MM_S: f64 = 1.0;

/// How long the straight uphill drive of the fig. 5.5 check runs (s): 15 camera frames, several mm at
/// the twin's speeds.
pub const UPHILL_DRIVE_S: f64 = 0.5;

pub fn random_step_velocity(
    rig: &mut dyn Rig,
    protocol: &StepProtocol,
    settings: &RunSettings,
    downhill_dir: Option<[f64; 2]>,
) -> Result<VelocityResult, RigError> {
    random_step_velocity_observed(
        rig,
        protocol,
        settings,
        downhill_dir,
        &mut vfm_core::NullObserver,
    )
}

/// [`random_step_velocity`], showing every frame to `observer` (a Rerun logger).
pub fn random_step_velocity_observed(
    rig: &mut dyn Rig,
    protocol: &StepProtocol,
    settings: &RunSettings,
    downhill_dir: Option<[f64; 2]>,
    observer: &mut dyn vfm_core::RunObserver,
) -> Result<VelocityResult, RigError> {
    let mut controller = RandomStepController::new(
        protocol.steps,
        protocol.step_s,
        protocol.recentre_m,
        protocol.seed,
    );
    // The thesis vibrated through its random steps without pausing for the shaft; a 0.2 s step
    // would be mostly spent waiting for a large swing, so the ERM does not wait here.
    let settings = RunSettings {
        timeout_s: protocol.steps as f64 * protocol.step_s * 2.0 + 1.0,
        erm_steer_tolerance_deg: None,
        ..settings.clone()
    };
    let report = vfm_core::run_controller_observed(
        rig,
        &mut controller,
        [0.0, 0.0],
        &settings,
        observer,
        |_| {},
    )?;
    let samples: Vec<(f64, Option<[f64; 2]>)> = report
        .frames
        .iter()
        .map(|f| (f.t_s, f.measured_mm))
        .collect();
    let velocities = backward_difference_velocities(&samples);
    // Yaw, unwrapped, through the same estimator.
    let mut yaw: Vec<(f64, Option<[f64; 2]>)> = Vec::with_capacity(report.frames.len());
    let mut last: Option<f64> = None;
    for f in &report.frames {
        let y = f.measured_yaw_deg.map(|y| match last {
            Some(l) => l + (y - l + 180.0).rem_euclid(360.0) - 180.0,
            None => y,
        });
        if y.is_some() {
            last = y;
        }
        yaw.push((f.t_s, y.map(|y| [y, 0.0])));
    }
    let yaw_rates: std::collections::HashMap<u64, f64> = backward_difference_velocities(&yaw)
        .into_iter()
        .map(|(t, v)| (t.to_bits(), v[0]))
        .collect();
    let mut rotation = Vec::new();
    // Keep frames whose θ and ERM state have been steady for the estimator's whole window.
    let mut speeds = Vec::new();
    let mut downhill = Vec::new();
    for (t, v) in velocities {
        let k = report
            .frames
            .iter()
            .position(|f| (f.t_s - t).abs() < 1e-9)
            .expect("velocity at a frame time");
        if k < 3 {
            continue;
        }
        let window = &report.frames[k - 3..=k];
        let steady = window
            .iter()
            .all(|f| f.erm_on && (f.steer_deg - window[0].steer_deg).abs() < 1e-9);
        if steady {
            speeds.push(v[0].hypot(v[1]));
            if let Some(w) = yaw_rates.get(&t.to_bits()) {
                rotation.push(w.abs());
            }
            if let Some(d) = downhill_dir {
                downhill.push(v[0] * d[0] + v[1] * d[1]);
            }
        }
    }
    // Net motion per step: runs of frames with the ERM on at one θ.
    let mut net_speeds = Vec::new();
    let mut net_rates = Vec::new();
    let mut k = 0;
    while k < report.frames.len() {
        let mut e = k;
        while e + 1 < report.frames.len()
            && report.frames[e + 1].erm_on == report.frames[k].erm_on
            && (report.frames[e + 1].steer_deg - report.frames[k].steer_deg).abs() < 1e-9
        {
            e += 1;
        }
        let (a, b) = (&report.frames[k], &report.frames[e]);
        if a.erm_on && e > k {
            let dt = b.t_s - a.t_s;
            if let (Some(p), Some(q)) = (a.measured_mm, b.measured_mm) {
                net_speeds.push((q[0] - p[0]).hypot(q[1] - p[1]) / dt);
            }
            if let (Some(Some(y0)), Some(y1)) = (
                yaw.get(k).map(|s| s.1.map(|v| v[0])),
                yaw.get(e).and_then(|s| s.1.map(|v| v[0])),
            ) {
                net_rates.push((y1 - y0).abs() / dt);
            }
        }
        k = e + 1;
    }
    Ok(VelocityResult {
        net_velocity_mm_s: MeanStd::of(&net_speeds),
        net_rotation_deg_s: MeanStd::of(&net_rates),
        velocity_mm_s: MeanStd::of(&speeds),
        downhill_mm_s: downhill_dir.map(|_| MeanStd::of(&downhill).mean),
        rotation_deg_s: MeanStd::of(&rotation),
        frames: speeds.len(),
    })
}

/// Driving straight uphill at an inclination (fig. 5.5's "continuous motion"), through the run
/// loop: θ up the slope, the ERM on (once the shaft points there) until `drive_s` after its
/// spin-up. Returns the mean velocity along the uphill direction (mm/s, + = up; negative: gravity
/// carries the object down despite the ERM) from the first frame 0.1 s after the ERM started to the
/// last one it ran in. `downhill_dir` is the unit in-plane direction of gravity's pull (frame O).
/// None if the object was not tracked at both ends.
pub fn uphill_velocity_mm_s(
    rig: &mut dyn Rig,
    downhill_dir: [f64; 2],
    drive_s: f64,
    settings: &RunSettings,
) -> Result<Option<f64>, RigError> {
    const SPIN_UP_S: f64 = 0.1;
    const SHAFT_SWING_S: f64 = 0.3; // at most half a turn
    let up = [-downhill_dir[0], -downhill_dir[1]];
    let mut controller =
        HoldSteerController::new(up[1].atan2(up[0]), SHAFT_SWING_S + SPIN_UP_S + drive_s);
    let report = run_controller(rig, &mut controller, [0.0, 0.0], settings, |_| {})?;
    let driven: Vec<&FrameRecord> = report.frames.iter().filter(|f| f.erm_on).collect();
    let Some(first_on) = driven.first().map(|f| f.t_s) else {
        return Ok(None);
    };
    let start = driven.iter().find(|f| f.t_s >= first_on + SPIN_UP_S - 1e-9);
    Ok(
        match (
            start.and_then(|f| f.measured_mm.map(|p| (f.t_s, p))),
            driven
                .last()
                .and_then(|f| f.measured_mm.map(|p| (f.t_s, p))),
        ) {
            (Some((ta, a)), Some((tb, b))) if tb > ta => {
                Some(((b[0] - a[0]) * up[0] + (b[1] - a[1]) * up[1]) / (tb - ta))
            }
            _ => None,
        },
    )
}

/// Accuracy of goal control of a point on the object (Table 5.3): `goals` in a row from where the
/// last ended; the final distance of each.
pub fn goal_accuracy(
    rig: &mut dyn Rig,
    goals: &[[f64; 2]],
    settings: &RunSettings,
) -> Result<(MeanStd, usize), RigError> {
    let mut errors = Vec::new();
    let mut reached = 0;
    for &goal in goals {
        let report = run_controller(
            rig,
            &mut GoalController::direct(goal, GOAL_TOLERANCE_M),
            goal,
            settings,
            |_| {},
        )?;
        reached += usize::from(report.reached);
        errors.push(report.final_error_mm);
    }
    Ok((MeanStd::of(&errors), reached))
}
