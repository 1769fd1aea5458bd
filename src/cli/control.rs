//! `vfm goto` and `vfm track`: the thesis' controllers on the chosen rig.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use vfm_core::control::{
    Controller, FullStateController, FullStateSettings, GoalController, Path, GOAL_TOLERANCE_M,
};
use vfm_core::{run_controller_observed, RunReport};
use vfm_experiments::paths::track_path;
use vfm_log::RunLogger;
use vfm_log::{Clock, Layout, Recorder, RerunFlags};

use super::rig_args::{interrupt_flag, AnyRig, RigArgs};

#[derive(Debug, Args)]
pub struct GotoArgs {
    /// Goal in frame O (mm).
    #[arg(long, allow_negative_numbers = true)]
    pub x_mm: f64,
    #[arg(long, allow_negative_numbers = true)]
    pub y_mm: f64,
    /// Go through the origin first (the force stays through the COM: less rotation).
    #[arg(long, conflicts_with = "phi_deg")]
    pub via_origin: bool,
    /// Also turn the object to this orientation φ in frame O (deg; beyond the thesis): the COM is
    /// circled about the contact until φ is within 1°, then brought to the goal through O; reached
    /// within 2 mm and 2°.
    #[arg(long, allow_negative_numbers = true)]
    pub phi_deg: Option<f64>,
    /// Ease the drive off near the goal (the ERM from --freq-hz down to 175 Hz within 6 mm) and
    /// stop within 0.5 mm instead of the thesis' 2 mm.
    #[arg(long)]
    pub adaptive: bool,
    /// Watch the run live in MuJoCo's viewer, paced to real time (the MuJoCo twin; closing the
    /// window stops the run).
    #[arg(long)]
    pub view: bool,
    #[command(flatten)]
    pub rig: RigArgs,
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub rerun: RerunFlags,
}

#[derive(Debug, Args)]
pub struct TrackArgs {
    /// `rect` (15 x 15 mm), `circle` (9 mm radius) or a CSV file of x_mm,y_mm rows.
    #[arg(long)]
    pub path: String,
    /// Watch the run live in MuJoCo's viewer, paced to real time (the MuJoCo twin; closing the
    /// window stops the run).
    #[arg(long)]
    pub view: bool,
    #[command(flatten)]
    pub rig: RigArgs,
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub rerun: RerunFlags,
}

#[derive(Debug, Serialize)]
struct GotoOutput<'a> {
    goal_mm: [f64; 2],
    via_origin: bool,
    /// The goal orientation, with `--phi-deg` (deg).
    #[serde(skip_serializing_if = "Option::is_none")]
    goal_phi_deg: Option<f64>,
    reached: bool,
    final_error_mm: f64,
    final_true_error_mm: Option<f64>,
    /// With `--phi-deg`: |φ at rest − goal|, as measured and from ground truth (deg).
    #[serde(skip_serializing_if = "Option::is_none")]
    final_orientation_error_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    final_true_orientation_error_deg: Option<f64>,
    path_length_mm: f64,
    orientation_change_deg: f64,
    time_s: f64,
    safety_events: Vec<String>,
    run: &'a RunReport,
}

/// Refuses, before any rig starts, a point (frame O, m) that is not finite or lies further from O
/// than the grasped object reaches: driving there would push the pad off its contact face.
fn check_within_reach(rig: &RigArgs, what: &str, points_m: &[[f64; 2]]) -> anyhow::Result<()> {
    let object = rig.twin_config()?.object;
    let reach_m = vfm_twin::scene::grasp_reach_m(&rig.model_source()?, object)?;
    for (i, &[x, y]) in points_m.iter().enumerate() {
        let at = if points_m.len() > 1 {
            format!(" (point {})", i + 1)
        } else {
            String::new()
        };
        anyhow::ensure!(
            x.is_finite() && y.is_finite(),
            "{what}{at} ({}, {}) mm is not a finite point",
            x * 1e3,
            y * 1e3
        );
        anyhow::ensure!(
            x.hypot(y) <= reach_m,
            "{what}{at} ({:.1}, {:.1}) mm is {:.1} mm from O, beyond the {object}'s reach of \
             {:.1} mm: further out the pad would leave its contact face",
            x * 1e3,
            y * 1e3,
            x.hypot(y) * 1e3,
            reach_m * 1e3
        );
    }
    Ok(())
}

pub fn goto(mut args: GotoArgs) -> anyhow::Result<()> {
    let goal = [args.x_mm * 1e-3, args.y_mm * 1e-3];
    check_within_reach(&args.rig, "the goal", &[goal])?;
    let settings = args.rig.settings(Some(interrupt_flag()))?;
    // The recorder first: `--connect` to no viewer fails before the rig starts.
    let mut recorder = recorder_for(&args.rerun, &args.rig)?;
    // MuJoCo's viewer can tilt the grasp live: the arm on its servos
    anyhow::ensure!(
        !(args.view && args.rig.arm == Some(vfm_twin::ArmMode::Fixed)),
        "--view tilts the arm live, which --arm fixed welds: drop one"
    );
    if args.view {
        args.rig.arm = Some(vfm_twin::ArmMode::Servoed);
    }
    let mut rig = AnyRig::build(&args.rig)?;
    if args.view {
        rig.attach_view()?;
    }
    if let Some(phi) = args.phi_deg {
        anyhow::ensure!(
            phi.is_finite(),
            "--phi-deg must be a finite angle, got {phi}"
        );
    }
    let drive = args.adaptive.then(|| adaptive_drive(settings.freq_hz));
    let mut controller: Box<dyn Controller> = match args.phi_deg {
        Some(phi) => {
            let mut c =
                FullStateController::new(goal, phi.to_radians(), FullStateSettings::DEFAULT);
            if let Some(drive) = drive {
                c = c.with_adaptive_drive(drive);
            }
            Box::new(c)
        }
        None => {
            let mut c = if args.via_origin {
                GoalController::via_origin(goal, GOAL_TOLERANCE_M)
            } else {
                GoalController::direct(goal, GOAL_TOLERANCE_M)
            };
            if let Some(drive) = drive {
                c = c.with_adaptive_drive(drive);
            }
            Box::new(c)
        }
    };
    let report = run_controller_observed(
        rig.as_rig(),
        controller.as_mut(),
        goal,
        &settings,
        &mut RunLogger::new(&mut recorder),
        |_| {},
    )
    .map_err(|e| args.rig.explain(e))?;
    vfm_log::log_run_end(&mut recorder, report.reached, &rig.safety_events());
    let orientation_error = |yaw: Option<f64>| {
        args.phi_deg.zip(yaw).map(|(goal, yaw)| {
            vfm_core::wrap_pi((yaw - goal).to_radians())
                .abs()
                .to_degrees()
        })
    };
    let output = GotoOutput {
        goal_mm: [args.x_mm, args.y_mm],
        via_origin: args.via_origin,
        goal_phi_deg: args.phi_deg,
        reached: report.reached,
        final_error_mm: report.final_error_mm,
        final_true_error_mm: report.final_true_error_mm,
        final_orientation_error_deg: orientation_error(report.final_yaw_deg),
        final_true_orientation_error_deg: orientation_error(report.final_true_yaw_deg),
        path_length_mm: report.path_length_mm,
        orientation_change_deg: report.orientation_change_deg,
        time_s: report.time_s,
        safety_events: rig.safety_events(),
        run: &report,
    };
    println!("rig               {}", report.rig);
    println!(
        "goal              ({:.1}, {:.1}) mm{}",
        args.x_mm,
        args.y_mm,
        if args.via_origin {
            " via the origin"
        } else {
            ""
        }
    );
    println!("reached           {}", report.reached);
    println!(
        "final error       {:.2} mm{}",
        report.final_error_mm,
        truth_note(report.final_true_error_mm)
    );
    if let (Some(phi), Some(error)) = (args.phi_deg, output.final_orientation_error_deg) {
        println!(
            "orientation error {error:.2}° from φ = {phi:.1}°{}",
            output
                .final_true_orientation_error_deg
                .map(|t| format!(" (ground truth {t:.2}°)"))
                .unwrap_or_default()
        );
    }
    println!("path length       {:.1} mm", report.path_length_mm);
    println!(
        "orientation       {:.2}° change",
        report.orientation_change_deg
    );
    println!("time              {:.2} s", report.time_s);
    if report.late_frames > 0 {
        println!(
            "late frames       {} of {} (their work ran past the next frame's time)",
            report.late_frames,
            report.frames.len()
        );
    }
    if let Some(path) = &args.json {
        super::write_json_atomically(path, &output)?;
    }
    if !report.reached {
        return Err(super::NotReached(format!(
            "the goal ({:.1}, {:.1}) mm was not reached in {:.1} s (final error {:.2} mm)",
            args.x_mm, args.y_mm, report.time_s, report.final_error_mm
        ))
        .into());
    }
    Ok(())
}

#[derive(Debug, Serialize)]
struct TrackOutput<'a> {
    path: String,
    reached: bool,
    rmse_mm: f64,
    final_error_mm: f64,
    path_length_mm: f64,
    orientation_change_deg: f64,
    time_s: f64,
    safety_events: Vec<String>,
    run: &'a RunReport,
}

pub fn track(mut args: TrackArgs) -> anyhow::Result<()> {
    let path = Path::parse(&args.path)?;
    check_within_reach(&args.rig, &format!("path `{}`", path.name), &path.points_m)?;
    let settings = args.rig.settings(Some(interrupt_flag()))?;
    let mut recorder = recorder_for(&args.rerun, &args.rig)?;
    // MuJoCo's viewer can tilt the grasp live: the arm on its servos
    anyhow::ensure!(
        !(args.view && args.rig.arm == Some(vfm_twin::ArmMode::Fixed)),
        "--view tilts the arm live, which --arm fixed welds: drop one"
    );
    if args.view {
        args.rig.arm = Some(vfm_twin::ArmMode::Servoed);
    }
    let mut rig = AnyRig::build(&args.rig)?;
    if args.view {
        rig.attach_view()?;
    }
    let result = track_path(
        rig.as_rig(),
        &path,
        &settings,
        &mut RunLogger::new(&mut recorder).with_path(&path.points_m),
    )
    .map_err(|e| args.rig.explain(e))?;
    vfm_log::log_run_end(&mut recorder, result.completed, &rig.safety_events());
    let (report, rmse_mm) = (&result.report, result.rmse_mm);
    println!("rig               {}", report.rig);
    println!(
        "path              {} ({} points)",
        path.name,
        path.points_m.len()
    );
    println!("completed         {}", report.reached);
    println!("tracking RMSE     {rmse_mm:.2} mm");
    println!(
        "orientation       {:.2}° change",
        report.orientation_change_deg
    );
    println!("time              {:.2} s", report.time_s);
    if let Some(json) = &args.json {
        let output = TrackOutput {
            path: path.name.clone(),
            reached: report.reached,
            rmse_mm,
            final_error_mm: report.final_error_mm,
            path_length_mm: report.path_length_mm,
            orientation_change_deg: report.orientation_change_deg,
            time_s: report.time_s,
            safety_events: rig.safety_events(),
            run: report,
        };
        super::write_json_atomically(json, &output)?;
    }
    if !report.reached {
        return Err(super::NotReached(format!(
            "the path `{}` was not completed in {:.1} s",
            path.name, report.time_s
        ))
        .into());
    }
    Ok(())
}

/// The Rerun recorder the flags ask for: simulated time on the twin, wall time on hardware.
fn recorder_for(flags: &RerunFlags, rig: &RigArgs) -> anyhow::Result<Recorder> {
    let clock = if rig.rig == super::rig_args::RigKind::Hardware {
        Clock::Wall
    } else {
        Clock::Sim
    };
    use super::rig_args::RigKind;
    // The views this rig fills: a simulated world has a scene and forces; a serial finger a link.
    let simulated_world = rig.rig != RigKind::Hardware;
    let link = rig.rig != RigKind::Twin;
    Ok(Recorder::from_flags(
        flags,
        clock,
        Layout::run_loop(simulated_world, link),
    )?)
}

fn truth_note(truth: Option<f64>) -> String {
    truth
        .map(|t| format!(" (ground truth {t:.2} mm)"))
        .unwrap_or_default()
}

/// The adaptive drive for a run at `freq_hz`: from it down to 175 Hz (or it, if lower) near the
/// goal.
pub fn adaptive_drive(freq_hz: f64) -> vfm_core::control::AdaptiveDrive {
    let default = vfm_core::control::AdaptiveDrive::DEFAULT;
    vfm_core::control::AdaptiveDrive {
        full_hz: freq_hz,
        min_hz: default.min_hz.min(freq_hz),
        ..default
    }
}
