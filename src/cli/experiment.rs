//! `vfm experiment goals|paths`: the thesis' Tables 5.1 and 5.2 on the chosen rig; CSV + JSON +
//! a Markdown table beside the thesis' numbers.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, Subcommand};
use rayon::prelude::*;
use serde::Serialize;

use vfm_core::control::Path;
use vfm_experiments::goals::{
    random_goals, run_goal_trials, GoalTrial, Strategy, StrategySummary, DEFAULT_GOAL_RADIUS_M,
};
use vfm_experiments::paths::track_path;
use vfm_experiments::MeanStd;

use super::rig_args::{interrupt_flag, AnyRig, RigArgs};

#[derive(Debug, Subcommand)]
pub enum ExperimentCommand {
    /// Table 5.1: random goals, directly and via the origin.
    Goals(GoalsArgs),
    /// Table 5.2: tracking the rectangle and the circle.
    Paths(PathsArgs),
    /// Fig. 5.4: velocity over random steps against ERM frequency.
    Frequency(super::mechanism::FrequencyArgs),
    /// Fig. 5.5: velocity against gripper inclination (low grip up to 25°, higher above).
    Inclination(super::mechanism::InclinationArgs),
    /// Table 5.3: velocity and goal accuracy per object.
    Objects(super::mechanism::ObjectsArgs),
}

#[derive(Debug, Args)]
pub struct GoalsArgs {
    #[arg(long, default_value_t = 100)]
    pub trials: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Goals are uniform within this radius of O (mm); the thesis does not state its workspace.
    #[arg(long, default_value_t = DEFAULT_GOAL_RADIUS_M * 1e3)]
    pub goal_radius_mm: f64,
    /// Directory for trials.csv, results.json and report.md.
    #[arg(long, default_value = "out/experiment-goals")]
    pub out: PathBuf,
    /// Also write the results JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub rig: RigArgs,
    /// A Rerun recording per point of the sweep (`--save X.rrd` writes `X-<point>.rrd`).
    #[command(flatten)]
    pub rerun: vfm_log::RerunFlags,
}

#[derive(Debug, Args)]
pub struct PathsArgs {
    /// Runs per path.
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    #[arg(long, default_value = "out/experiment-paths")]
    pub out: PathBuf,
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub rig: RigArgs,
    /// A Rerun recording per point of the sweep (`--save X.rrd` writes `X-<point>.rrd`).
    #[command(flatten)]
    pub rerun: vfm_log::RerunFlags,
}

pub fn run(command: ExperimentCommand) -> anyhow::Result<()> {
    match command {
        ExperimentCommand::Goals(args) => goals(args),
        ExperimentCommand::Paths(args) => paths(args),
        ExperimentCommand::Frequency(args) => super::mechanism::frequency(args),
        ExperimentCommand::Inclination(args) => super::mechanism::inclination(args),
        ExperimentCommand::Objects(args) => super::mechanism::objects(args),
    }
}

/// The thesis' Table 5.1, as `../shared/data/thesis-results.json` has it.
/// Table 5.1's rows as the report's columns: error, orientation change, path length.
fn thesis_columns(row: vfm_experiments::thesis::GoalControlRow) -> [[f64; 2]; 3] {
    [row.error_mm, row.orientation_change_deg, row.path_length_mm]
}

#[derive(Debug, Serialize)]
struct GoalsResults {
    direct: StrategySummary,
    via_origin: StrategySummary,
    /// 1 - mean orientation change via origin / direct (the thesis: 0.62).
    orientation_reduction: f64,
    trials: usize,
    seed: u64,
    goal_radius_mm: f64,
    rig: String,
    pose: String,
}

fn goals(args: GoalsArgs) -> anyhow::Result<()> {
    if args.trials == 0 {
        anyhow::bail!("--trials must be at least 1");
    }
    let settings = args.rig.settings(Some(interrupt_flag()))?;
    let object = args.rig.twin_config()?.object; // fails on a bad object before any work
    let reach_mm = vfm_twin::scene::grasp_reach_m(&args.rig.model_source()?, object)? * 1e3;
    if !(args.goal_radius_mm.is_finite()
        && args.goal_radius_mm > 0.0
        && args.goal_radius_mm <= reach_mm)
    {
        anyhow::bail!(
            "--goal-radius-mm {} is outside 0..{reach_mm:.1} mm: further out the pad would leave the {object}'s contact face",
            args.goal_radius_mm
        );
    }
    let goals = random_goals(args.trials, args.seed, args.goal_radius_mm * 1e-3);
    let bar = super::progress_bar(2 * args.trials as u64, "goals");
    // The two strategies are independent chains: one rig each, in parallel.
    let chains: Vec<anyhow::Result<Vec<GoalTrial>>> = [Strategy::Direct, Strategy::ViaOrigin]
        .par_iter()
        .map(|&strategy| {
            let label = match strategy {
                Strategy::Direct => "direct",
                Strategy::ViaOrigin => "via-origin",
            };
            let rig_args = args.rig.recorded(&args.rerun, label)?;
            let mut recorder = rig_args.recorder()?;
            let mut rig = AnyRig::build(&rig_args)?;
            // One logger: the trials follow each other on the recording's timeline.
            let trials = run_goal_trials(
                rig.as_rig(),
                strategy,
                &goals,
                &settings,
                &mut vfm_log::RunLogger::new(&mut recorder),
                |_| bar.inc(1),
            )?;
            recorder.flush();
            Ok(trials)
        })
        .collect();
    bar.finish_and_clear();
    let mut chains = chains.into_iter();
    let direct = chains.next().unwrap().context("direct chain")?;
    let via = chains.next().unwrap().context("via-origin chain")?;
    let results = GoalsResults {
        direct: StrategySummary::of(&direct),
        via_origin: StrategySummary::of(&via),
        orientation_reduction: 0.0,
        trials: args.trials,
        seed: args.seed,
        goal_radius_mm: args.goal_radius_mm,
        rig: format!("{:?}", args.rig.rig).to_lowercase(),
        pose: format!("{:?}", args.rig.pose).to_lowercase(),
    };
    let results = GoalsResults {
        orientation_reduction: 1.0
            - results.via_origin.orientation_change_deg.mean
                / results.direct.orientation_change_deg.mean,
        ..results
    };

    let mut csv = String::from("trial,strategy,goal_x_mm,goal_y_mm,reached,error_mm,true_error_mm,orientation_change_deg,true_orientation_change_deg,path_length_mm,time_s\n");
    for t in direct.iter().chain(&via) {
        let _ = writeln!(
            csv,
            "{},{:?},{:.3},{:.3},{},{:.3},{},{:.3},{},{:.3},{:.3}",
            t.trial,
            t.strategy,
            t.goal_mm[0],
            t.goal_mm[1],
            t.reached,
            t.error_mm,
            t.true_error_mm
                .map(|e| format!("{e:.3}"))
                .unwrap_or_default(),
            t.orientation_change_deg,
            t.true_orientation_change_deg
                .map(|e| format!("{e:.3}"))
                .unwrap_or_default(),
            t.path_length_mm,
            t.time_s
        );
    }
    let row = |name: &str, ours: &StrategySummary, thesis: &[[f64; 2]; 3]| {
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
    let mut report = format!(
        "# Table 5.1 in the twin\n\n{} trials, seed {}, goals uniform within {:.0} mm of O, rig `{}`, pose `{}`.\n\n\
         | strategy | error (mm) | thesis | orientation change (deg) | thesis | path length (mm) | thesis | reached |\n\
         |---|---|---|---|---|---|---|---|\n",
        args.trials, args.seed, args.goal_radius_mm, results.rig, results.pose
    );
    report += &row(
        "direct",
        &results.direct,
        &thesis_columns(vfm_experiments::thesis::TABLE_5_1_DIRECT),
    );
    report += &row(
        "via origin",
        &results.via_origin,
        &thesis_columns(vfm_experiments::thesis::TABLE_5_1_VIA_ORIGIN),
    );
    let _ = writeln!(
        report,
        "\nVia the origin cuts the mean orientation change by {:.0} % (thesis: 62 %).",
        results.orientation_reduction * 100.0
    );
    if let (Some(d), Some(v)) = (
        &results.direct.true_orientation_change_deg,
        &results.via_origin.true_orientation_change_deg,
    ) {
        let _ = writeln!(
            report,
            "Ground truth: {d} direct, {v} via the origin, a {:.0} % cut. Start and end orientation are each the mean of {} frames at rest.",
            (1.0 - v.mean / d.mean) * 100.0,
            settings.rest_frames
        );
    }

    super::write_report_set(
        &args.out,
        "trials.csv",
        &csv,
        &results,
        &report,
        args.json.as_ref(),
    )?;
    print!("{report}");
    println!(
        "\nwrote {}/{{trials.csv,results.json,report.md}}",
        args.out.display()
    );
    Ok(())
}

#[derive(Debug, Serialize)]
struct PathSummary {
    rmse_mm: MeanStd,
    orientation_change_deg: MeanStd,
    completed: usize,
    runs: usize,
}

#[derive(Debug, Serialize)]
struct PathsResults {
    rectangle: PathSummary,
    circle: PathSummary,
    rig: String,
    pose: String,
}

fn paths(args: PathsArgs) -> anyhow::Result<()> {
    if args.runs == 0 {
        anyhow::bail!("--runs must be at least 1");
    }
    let settings = args.rig.settings(Some(interrupt_flag()))?;
    args.rig.twin_config()?;
    let shapes = [Path::parse("rect")?, Path::parse("circle")?];
    let jobs: Vec<(usize, usize)> = (0..shapes.len())
        .flat_map(|s| (0..args.runs).map(move |r| (s, r)))
        .collect();
    let bar = super::progress_bar(jobs.len() as u64, "paths");
    let results: Vec<anyhow::Result<(usize, f64, f64, bool)>> = jobs
        .par_iter()
        .map(|&(shape, run)| {
            // Each run sees its own camera noise, as repeated runs on the rig do.
            let rig_args = RigArgs {
                camera_seed: args.rig.camera_seed + run as u64,
                ..args.rig.clone()
            }
            .recorded(&args.rerun, &format!("{}-{run}", shapes[shape].name))?;
            let mut recorder = rig_args.recorder()?;
            let mut rig = AnyRig::build(&rig_args)?;
            let result = track_path(
                rig.as_rig(),
                &shapes[shape],
                &settings,
                &mut vfm_log::RunLogger::new(&mut recorder).with_path(&shapes[shape].points_m),
            )?;
            recorder.flush();
            bar.inc(1);
            Ok((
                shape,
                result.rmse_mm,
                result.orientation_change_deg,
                result.completed,
            ))
        })
        .collect();
    bar.finish_and_clear();
    let results: Vec<(usize, f64, f64, bool)> =
        results.into_iter().collect::<anyhow::Result<_>>()?;
    let summary = |shape: usize| {
        let mine: Vec<&(usize, f64, f64, bool)> = results.iter().filter(|r| r.0 == shape).collect();
        PathSummary {
            rmse_mm: MeanStd::of(&mine.iter().map(|r| r.1).collect::<Vec<_>>()),
            orientation_change_deg: MeanStd::of(&mine.iter().map(|r| r.2).collect::<Vec<_>>()),
            completed: mine.iter().filter(|r| r.3).count(),
            runs: mine.len(),
        }
    };
    let out = PathsResults {
        rectangle: summary(0),
        circle: summary(1),
        rig: format!("{:?}", args.rig.rig).to_lowercase(),
        pose: format!("{:?}", args.rig.pose).to_lowercase(),
    };
    let mut csv = String::from("path,rmse_mm,orientation_change_deg,completed\n");
    for r in &results {
        let _ = writeln!(csv, "{},{:.4},{:.3},{}", shapes[r.0].name, r.1, r.2, r.3);
    }
    let report = format!(
        "# Table 5.2 in the twin\n\n{} runs per path, rig `{}`, pose `{}`, 60 points per path.\n\n\
         | path | size (mm) | tracking RMSE (mm) | thesis | completed |\n|---|---|---|---|---|\n\
         | rectangle | 15 × 15 | {} | {:.2} ± {:.2} | {}/{} |\n| circle | 9 (radius) | {} | {:.2} ± {:.2} | {}/{} |\n",
        args.runs, out.rig, out.pose, out.rectangle.rmse_mm,
        vfm_experiments::thesis::TABLE_5_2_RECTANGLE_RMSE_MM[0],
        vfm_experiments::thesis::TABLE_5_2_RECTANGLE_RMSE_MM[1],
        out.rectangle.completed, out.rectangle.runs,
        out.circle.rmse_mm,
        vfm_experiments::thesis::TABLE_5_2_CIRCLE_RMSE_MM[0],
        vfm_experiments::thesis::TABLE_5_2_CIRCLE_RMSE_MM[1],
        out.circle.completed, out.circle.runs
    );
    super::write_report_set(
        &args.out,
        "runs.csv",
        &csv,
        &out,
        &report,
        args.json.as_ref(),
    )?;
    print!("{report}");
    Ok(())
}
