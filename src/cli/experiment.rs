//! `vfm experiment goals|paths`: the thesis' Tables 5.1 and 5.2 on the chosen rig; CSV + JSON +
//! a Markdown table beside the thesis' numbers.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, Subcommand};
use rayon::prelude::*;

use vfm_core::control::{FullStateSettings, Path};
use vfm_experiments::full_state;
use vfm_experiments::goals::{
    random_goals, run_goal_trials, trials_csv, GoalTrial, GoalsResults, Strategy,
    DEFAULT_GOAL_RADIUS_M,
};
use vfm_experiments::paths::{runs_csv, track_path, PathRun, PathsResults};

use super::rig_args::{interrupt_flag, AnyRig, RigArgs};

#[derive(Debug, Subcommand)]
pub enum ExperimentCommand {
    /// Table 5.1: random goals, directly and via the origin.
    Goals(GoalsArgs),
    /// Table 5.2: tracking the rectangle and the circle.
    Paths(PathsArgs),
    /// Beyond the thesis: random goals of position and orientation (x, y within 15 mm, φ within
    /// ±45°); success rate, final errors and time.
    FullState(FullStateArgs),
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
    /// Ease the drive off near each goal and stop within 0.5 mm (`vfm goto --adaptive`).
    #[arg(long)]
    pub adaptive: bool,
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
pub struct FullStateArgs {
    #[arg(long, default_value_t = 50)]
    pub trials: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Positions are uniform within this radius of O (mm).
    #[arg(long, default_value_t = full_state::DEFAULT_GOAL_RADIUS_M * 1e3)]
    pub goal_radius_mm: f64,
    /// Orientations are uniform within ± this (deg).
    #[arg(long, default_value_t = full_state::DEFAULT_MAX_PHI_RAD.to_degrees())]
    pub max_phi_deg: f64,
    /// The circle the COM is driven round about O to turn the object (mm).
    #[arg(long, default_value_t = FullStateSettings::DEFAULT.orbit_radius_m * 1e3)]
    pub orbit_radius_mm: f64,
    /// Ease the drive off near each position goal and stop within 0.5 mm.
    #[arg(long)]
    pub adaptive: bool,
    /// Independent chains of trials run side by side, one rig each (each from the rig's start).
    #[arg(long, default_value_t = 2)]
    pub chains: usize,
    /// Directory for trials.csv, results.json and report.md.
    #[arg(long, default_value = "out/experiment-full-state")]
    pub out: PathBuf,
    /// Also write the results JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub rig: RigArgs,
    /// A Rerun recording per chain (`--save X.rrd` writes `X-<chain>.rrd`).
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
    // Before any trial runs: results computed for an unwritable folder would be lost.
    super::check_output_dir(match &command {
        ExperimentCommand::Goals(args) => &args.out,
        ExperimentCommand::Paths(args) => &args.out,
        ExperimentCommand::FullState(args) => &args.out,
        ExperimentCommand::Frequency(args) => &args.out,
        ExperimentCommand::Inclination(args) => &args.out,
        ExperimentCommand::Objects(args) => &args.out,
    })?;
    match command {
        ExperimentCommand::Goals(args) => goals(args),
        ExperimentCommand::Paths(args) => paths(args),
        ExperimentCommand::FullState(args) => full_state_goals(args),
        ExperimentCommand::Frequency(args) => super::mechanism::frequency(args),
        ExperimentCommand::Inclination(args) => super::mechanism::inclination(args),
        ExperimentCommand::Objects(args) => super::mechanism::objects(args),
    }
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
    // Each trial's row as it finishes, so a run that stops part-way (Ctrl-C, a lost object)
    // keeps what it measured; replaced by trials.csv at the end.
    let so_far = RowsSoFar::create(&args.out.join("trials-so-far.csv"))?;
    let started = std::time::Instant::now();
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
                args.adaptive
                    .then(|| super::control::adaptive_drive(settings.freq_hz)),
                &goals,
                &settings,
                &mut vfm_log::RunLogger::new(&mut recorder),
                |trial| {
                    so_far.add(&trials_csv(std::iter::once(trial)));
                    bar.inc(1)
                },
            )?;
            recorder.flush();
            Ok(trials)
        })
        .collect();
    bar.finish_and_clear();
    let mut chains = chains.into_iter();
    let direct = chains.next().unwrap().context("direct chain")?;
    let via = chains.next().unwrap().context("via-origin chain")?;
    let mut results = GoalsResults::of(
        &direct,
        &via,
        args.seed,
        args.goal_radius_mm,
        &format!("{:?}", args.rig.rig).to_lowercase(),
        &format!("{:?}", args.rig.pose).to_lowercase(),
    );
    results.adaptive_drive = args
        .adaptive
        .then(|| super::control::adaptive_drive(settings.freq_hz).into());
    results.pose_noise_mm_deg = (args.rig.pose_noise_mm != 0.0 || args.rig.pose_noise_deg != 0.0)
        .then_some([args.rig.pose_noise_mm, args.rig.pose_noise_deg]);
    results.wall_time_s = Some(started.elapsed().as_secs_f64());
    results.cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    results.arm = args
        .rig
        .mujoco_full_scene()
        .then(|| format!("{:?}", args.rig.arm_mode()).to_lowercase());
    results.pad_contact = args.rig.mujoco_pad_contact();
    let csv = trials_csv(direct.iter().chain(&via));
    let report = results.report(settings.rest_frames);
    super::write_report_set(
        &args.out,
        "trials.csv",
        &csv,
        &results,
        &report,
        args.json.as_ref(),
    )?;
    so_far.finished();
    print!("{report}");
    println!(
        "\nwrote {}/{{trials.csv,results.json,report.md}}",
        args.out.display()
    );
    Ok(())
}

fn full_state_goals(args: FullStateArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.trials > 0, "--trials must be at least 1");
    anyhow::ensure!(
        (1..=args.trials).contains(&args.chains),
        "--chains must be 1..=--trials, got {}",
        args.chains
    );
    anyhow::ensure!(
        args.max_phi_deg.is_finite() && (0.0..=180.0).contains(&args.max_phi_deg),
        "--max-phi-deg must be within 0..180, got {}",
        args.max_phi_deg
    );
    let settings = args.rig.settings(Some(interrupt_flag()))?;
    let object = args.rig.twin_config()?.object;
    let reach_mm = vfm_twin::scene::grasp_reach_m(&args.rig.model_source()?, object)? * 1e3;
    for (name, value) in [
        ("--goal-radius-mm", args.goal_radius_mm),
        ("--orbit-radius-mm", args.orbit_radius_mm),
    ] {
        anyhow::ensure!(
            value.is_finite() && value > 0.0 && value <= reach_mm,
            "{name} {value} is outside 0..{reach_mm:.1} mm: further out the pad would leave the {object}'s contact face"
        );
    }
    let goals = full_state::random_full_state_goals(
        args.trials,
        args.seed,
        args.goal_radius_mm * 1e-3,
        args.max_phi_deg.to_radians(),
    );
    let controller_settings = FullStateSettings {
        orbit_radius_m: args.orbit_radius_mm * 1e-3,
        ..FullStateSettings::DEFAULT
    };
    let adaptive = args
        .adaptive
        .then(|| super::control::adaptive_drive(settings.freq_hz));
    // consecutive runs of the goal list, one chain each
    let per_chain = args.trials.div_ceil(args.chains);
    let indexed: Vec<(usize, full_state::FullStateGoal)> = goals.into_iter().enumerate().collect();
    let chunks: Vec<&[(usize, full_state::FullStateGoal)]> = indexed.chunks(per_chain).collect();
    let bar = super::progress_bar(args.trials as u64, "full-state goals");
    let so_far = RowsSoFar::create(&args.out.join("trials-so-far.csv"))?;
    let chains: Vec<anyhow::Result<Vec<full_state::FullStateTrial>>> = chunks
        .par_iter()
        .enumerate()
        .map(|(chain, goals)| {
            let rig_args = args.rig.recorded(&args.rerun, &format!("chain{chain}"))?;
            let mut recorder = rig_args.recorder()?;
            let mut rig = AnyRig::build(&rig_args)?;
            let trials = full_state::run_full_state_trials(
                rig.as_rig(),
                goals,
                controller_settings,
                adaptive,
                &settings,
                &mut vfm_log::RunLogger::new(&mut recorder),
                |trial| {
                    so_far.add(&full_state::full_state_csv(std::iter::once(trial)));
                    bar.inc(1)
                },
            )?;
            recorder.flush();
            Ok(trials)
        })
        .collect();
    bar.finish_and_clear();
    let mut trials = Vec::with_capacity(args.trials);
    for (chain, result) in chains.into_iter().enumerate() {
        trials.extend(result.with_context(|| format!("chain {chain}"))?);
    }
    let mut results = full_state::FullStateResults::of(
        &trials,
        args.seed,
        args.goal_radius_mm,
        args.max_phi_deg,
        args.orbit_radius_mm,
        chunks.len(),
        &format!("{:?}", args.rig.rig).to_lowercase(),
        &format!("{:?}", args.rig.pose).to_lowercase(),
    );
    results.pad_contact = args.rig.mujoco_pad_contact();
    let report = results.report();
    super::write_report_set(
        &args.out,
        "trials.csv",
        &full_state::full_state_csv(&trials),
        &results,
        &report,
        args.json.as_ref(),
    )?;
    so_far.finished();
    print!("{report}");
    println!(
        "\nwrote {}/{{trials.csv,results.json,report.md}}",
        args.out.display()
    );
    Ok(())
}

/// A CSV whose rows are appended as they are produced (from any thread), removed once the
/// complete table is written.
pub(super) struct RowsSoFar {
    path: std::path::PathBuf,
    file: std::sync::Mutex<(std::fs::File, bool)>,
}

impl RowsSoFar {
    pub(super) fn create(path: &std::path::Path) -> anyhow::Result<Self> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
        }
        let file = std::fs::File::create(path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Self {
            path: path.to_path_buf(),
            file: std::sync::Mutex::new((file, false)),
        })
    }

    /// Appends `csv`'s rows (its header only the first time).
    pub(super) fn add(&self, csv: &str) {
        use std::io::Write;
        let Ok(mut guard) = self.file.lock() else {
            return;
        };
        let (file, header_written) = &mut *guard;
        let mut lines = csv.lines();
        if let Some(header) = lines.next() {
            if !*header_written {
                let _ = writeln!(file, "{header}");
                *header_written = true;
            }
        }
        for line in lines {
            let _ = writeln!(file, "{line}");
        }
        let _ = file.flush();
    }

    pub(super) fn finished(self) {
        std::fs::remove_file(&self.path).ok();
    }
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
    let names: Vec<&str> = shapes.iter().map(|p| p.name.as_str()).collect();
    // each run's row as it finishes; replaced by runs.csv at the end
    let so_far = RowsSoFar::create(&args.out.join("runs-so-far.csv"))?;
    let results: Vec<anyhow::Result<PathRun>> = jobs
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
            let run = PathRun {
                shape,
                rmse_mm: result.rmse_mm,
                orientation_change_deg: result.orientation_change_deg,
                completed: result.completed,
            };
            so_far.add(&runs_csv(std::slice::from_ref(&run), &names));
            Ok(run)
        })
        .collect();
    bar.finish_and_clear();
    let runs: Vec<PathRun> = results.into_iter().collect::<anyhow::Result<_>>()?;
    let out = PathsResults::of(
        &runs,
        &format!("{:?}", args.rig.rig).to_lowercase(),
        &format!("{:?}", args.rig.pose).to_lowercase(),
    );
    let csv = runs_csv(&runs, &names);
    let report = out.report(args.runs);
    super::write_report_set(
        &args.out,
        "runs.csv",
        &csv,
        &out,
        &report,
        args.json.as_ref(),
    )?;
    so_far.finished();
    print!("{report}");
    Ok(())
}
