//! `vfm demo`: the twin with its camera in the loop drives the disk to a goal and then around a
//! circle, in one Rerun recording (`out/demo.rrd` unless a Rerun flag says otherwise).

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use vfm_core::control::{GoalController, Path, GOAL_TOLERANCE_M};
use vfm_core::run_controller_observed;
use vfm_experiments::paths::track_path;
use vfm_log::{Clock, Layout, Recorder, RerunFlags, RunLogger};

use super::rig_args::{interrupt_flag, AnyRig, RigArgs};

/// Where the demo's recording goes without a Rerun flag.
pub const DEFAULT_RECORDING: &str = "out/demo.rrd";

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// The goal of the first run, in frame O (mm).
    #[arg(long, num_args = 2, value_names = ["X", "Y"], default_values_t = [12.0, -8.0], allow_negative_numbers = true)]
    pub goal_mm: Vec<f64>,
    /// The path of the second run: `rect`, `circle` or a CSV of x_mm,y_mm rows.
    #[arg(long, default_value = "circle")]
    pub path: String,
    /// Summary of both runs (JSON).
    #[arg(long, default_value = "out/demo.json")]
    pub json: PathBuf,
    /// [default: --save out/demo.rrd]
    #[command(flatten)]
    pub rerun: RerunFlags,
}

#[derive(Debug, Serialize)]
struct DemoOutput {
    recording: Option<String>,
    goal_mm: [f64; 2],
    goal_reached: bool,
    goal_error_mm: f64,
    goal_time_s: f64,
    path: String,
    path_completed: bool,
    path_rmse_mm: f64,
    path_time_s: f64,
}

pub fn run(args: DemoArgs) -> anyhow::Result<()> {
    let flags = if args.rerun.requested() {
        args.rerun.clone()
    } else {
        RerunFlags::parse_from(["--save", DEFAULT_RECORDING])?
    };
    let path = Path::parse(&args.path)?;
    let goal = [args.goal_mm[0] * 1e-3, args.goal_mm[1] * 1e-3];
    let rig_args = RigArgs::default();
    let settings = rig_args.settings(Some(interrupt_flag()))?;
    let mut recorder = Recorder::from_flags(&flags, Clock::Sim, Layout::run_loop(true, false))?;
    println!("demo: the twin (MuJoCo, camera in the loop through ArUco) drives the disk");
    let mut rig = AnyRig::build(&rig_args)?;
    // One logger for both runs: it puts the second after the first on the recording's timeline.
    let mut logger = RunLogger::new(&mut recorder);
    let goto = run_controller_observed(
        rig.as_rig(),
        &mut GoalController::direct(goal, GOAL_TOLERANCE_M),
        goal,
        &settings,
        &mut logger,
        |_| {},
    )?;
    println!(
        "  1. to ({:.0}, {:.0}) mm: reached {}, final error {:.2} mm, {:.2} s",
        args.goal_mm[0], args.goal_mm[1], goto.reached, goto.final_error_mm, goto.time_s
    );
    logger.set_path(&path.points_m);
    let track = track_path(rig.as_rig(), &path, &settings, &mut logger)?;
    drop(logger);
    println!(
        "  2. {} path: completed {}, tracking RMSE {:.2} mm, {:.2} s",
        path.name, track.completed, track.rmse_mm, track.report.time_s
    );
    vfm_log::log_run_end(
        &mut recorder,
        goto.reached && track.completed,
        &rig.safety_events(),
    );
    let output = DemoOutput {
        recording: flags.save_path().map(|p| p.display().to_string()),
        goal_mm: [args.goal_mm[0], args.goal_mm[1]],
        goal_reached: goto.reached,
        goal_error_mm: goto.final_error_mm,
        goal_time_s: goto.time_s,
        path: path.name.clone(),
        path_completed: track.completed,
        path_rmse_mm: track.rmse_mm,
        path_time_s: track.report.time_s,
    };
    super::write_json_atomically(&args.json, &output)?;
    if let Some(saved) = flags.save_path() {
        println!(
            "recording: {} (open it: rerun {})",
            saved.display(),
            saved.display()
        );
    }
    Ok(())
}
