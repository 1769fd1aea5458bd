//! `vfm experiment frequency|inclination|objects`: fig. 5.4, fig. 5.5 and Table 5.3 on the twin
//! (`--model mujoco`, the reference) or the reduced-order model (`--model reduced`); CSV + JSON +
//! PNG plot + a Markdown report beside the thesis' numbers.

use std::path::{Path as FsPath, PathBuf};

use clap::Args;
use rayon::prelude::*;

use vfm_experiments::goals::random_goals;
use vfm_experiments::mechanism::{
    goal_accuracy, Motion, StepProtocol, VelocityResult, TRANSLATES_ABOVE_MM_S,
};
use vfm_experiments::plot::{plot_categories_with_error_bars, plot_with_error_bars, Series};
use vfm_experiments::MeanStd;
use vfm_twin::ObjectKind;

use super::rig_args::{AnyRig, RigArgs, RigKind};

#[derive(Debug, Clone, Args)]
pub struct ProtocolArgs {
    /// Random steering steps per measurement (the thesis: 200).
    #[arg(long, default_value_t = 200)]
    pub steps: usize,
    /// Duration of each step (s).
    #[arg(long, default_value_t = 0.2)]
    pub step_s: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl ProtocolArgs {
    fn protocol(&self) -> anyhow::Result<StepProtocol> {
        if self.steps == 0 || self.step_s.is_nan() || self.step_s <= 0.0 {
            anyhow::bail!("--steps must be >= 1 and --step-s > 0");
        }
        Ok(StepProtocol {
            steps: self.steps,
            step_s: self.step_s,
            seed: self.seed,
            ..StepProtocol::default()
        })
    }
}

#[derive(Debug, Args)]
pub struct FrequencyArgs {
    /// ERM frequencies to sweep (Hz).
    #[arg(long, value_delimiter = ',', default_values_t = [150.0, 175.0, 200.0, 225.0, 250.0])]
    pub freqs: Vec<f64>,
    #[command(flatten)]
    pub protocol: ProtocolArgs,
    #[arg(long, default_value = "out/experiment-frequency")]
    pub out: PathBuf,
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub rig: RigArgs,
    /// A Rerun recording per point of the sweep (`--save X.rrd` writes `X-<point>.rrd`).
    #[command(flatten)]
    pub rerun: vfm_log::RerunFlags,
}

#[derive(Debug, Args)]
pub struct InclinationArgs {
    /// Inclinations to sweep (deg).
    #[arg(long, value_delimiter = ',', default_values_t = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0])]
    pub angles: Vec<f64>,
    /// The thesis' low grip (0-25°) (N) [default: the parameter file's
    /// mechanism.inclination_low_grip_n].
    #[arg(long)]
    pub low_grip_n: Option<f64>,
    /// The higher grip the thesis used above the switch (N) [default:
    /// mechanism.inclination_high_grip_n].
    #[arg(long)]
    pub high_grip_n: Option<f64>,
    /// Where the protocol changes to the higher grip (deg; the thesis: 25°, `vfm calibrate
    /// --slide-above-deg`).
    #[arg(long, default_value_t = 25.0)]
    pub switch_deg: f64,
    #[command(flatten)]
    pub protocol: ProtocolArgs,
    #[arg(long, default_value = "out/experiment-inclination")]
    pub out: PathBuf,
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub rig: RigArgs,
    /// A Rerun recording per point of the sweep (`--save X.rrd` writes `X-<point>.rrd`).
    #[command(flatten)]
    pub rerun: vfm_log::RerunFlags,
}

#[derive(Debug, Args)]
pub struct ObjectsArgs {
    /// Objects (default: the thesis' Table 5.3 set).
    #[arg(long, value_delimiter = ',')]
    pub objects: Vec<String>,
    /// Goals per object for the accuracy column (the thesis: 10), driving the marker point.
    #[arg(long, default_value_t = 10)]
    pub goals: usize,
    #[command(flatten)]
    pub protocol: ProtocolArgs,
    #[arg(long, default_value = "out/experiment-objects")]
    pub out: PathBuf,
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub rig: RigArgs,
    /// A Rerun recording per point of the sweep (`--save X.rrd` writes `X-<point>.rrd`).
    #[command(flatten)]
    pub rerun: vfm_log::RerunFlags,
}

/// A straight uphill drive's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Uphill {
    /// Mean speed up the slope (mm/s; negative: carried down); None if not tracked at both ends or
    /// level.
    Speed(Option<f64>),
    /// Gravity carried the object out of the grasp (the twin stops the run there).
    SlidOut,
}

impl Uphill {
    /// Driven up the slope faster than [`CONTINUOUS_MOTION_MM_S`]: the thesis' continuous motion.
    pub(super) fn climbs(self) -> bool {
        matches!(self, Uphill::Speed(Some(v)) if v > CONTINUOUS_MOTION_MM_S)
    }

    pub(super) fn speed(self) -> Option<f64> {
        match self {
            Uphill::Speed(v) => v,
            Uphill::SlidOut => None,
        }
    }
}

/// Whether `error` is gravity carrying the object out of the grasp: lost on a slope (`downhill` is
/// gravity's in-plane direction, None when level) on its downhill side. At a low grip that is fig.
/// 5.5's sliding, an outcome to record; any other loss stays an error.
fn slid_out(error: &anyhow::Error, downhill: Option<[f64; 2]>) -> bool {
    use vfm_core::RigError;
    use vfm_twin::TwinError;
    let lost = match (
        error.downcast_ref::<RigError>(),
        error.downcast_ref::<TwinError>(),
    ) {
        (Some(RigError::ObjectLost { x_mm, y_mm, .. }), _)
        | (_, Some(TwinError::ObjectLost { x_mm, y_mm, .. })) => Some((*x_mm, *y_mm)),
        _ => None,
    };
    match (lost, downhill) {
        (Some((x, y)), Some(d)) => x * d[0] + y * d[1] > 0.0,
        _ => false,
    }
}

/// Straight uphill drive ([`vfm_experiments::mechanism::uphill_velocity_mm_s`], [`UPHILL_DRIVE_S`])
/// on a fresh rig built from `rig_args`.
pub(super) fn measure_uphill(rig_args: &RigArgs) -> anyhow::Result<Uphill> {
    let settings = rig_args.settings(None)?;
    let mut rig = AnyRig::build(rig_args)?;
    let downhill = rig.downhill_dir();
    let Some(down) = downhill else {
        return Ok(Uphill::Speed(None));
    };
    match vfm_experiments::mechanism::uphill_velocity_mm_s(
        rig.as_rig(),
        down,
        UPHILL_DRIVE_S,
        &settings,
    )
    .map_err(anyhow::Error::from)
    {
        Ok(speed) => Ok(Uphill::Speed(speed)),
        Err(e) if slid_out(&e, downhill) => Ok(Uphill::SlidOut),
        Err(e) => Err(e),
    }
}

use vfm_experiments::mechanism::CONTINUOUS_MOTION_MM_S;
use vfm_experiments::mechanism::UPHILL_DRIVE_S;
use vfm_experiments::sweeps::{
    FrequencyPoint, FrequencyResults, InclinationPoint, InclinationResults, ObjectResult,
    ObjectsResults, SlidOutIn,
};

/// Random steps on a fresh rig: gravity's in-plane direction (None when level) and the result. The
/// downhill direction (where the rig knows it) and the run's outcome, kept apart from set-up
/// errors.
type StepsOutcome = (Option<[f64; 2]>, Result<VelocityResult, vfm_core::RigError>);

fn run_steps(rig_args: &RigArgs, protocol: &StepProtocol) -> anyhow::Result<StepsOutcome> {
    let settings = rig_args.settings(None)?;
    let protocol = &vfm_experiments::calibrate::protocol_within_grasp(
        &rig_args.model_source()?,
        rig_args.object.parse()?,
        protocol,
    )?;
    let mut recorder = rig_args.recorder()?;
    let mut rig = AnyRig::build(rig_args)?;
    let downhill = rig.downhill_dir();
    let result = vfm_experiments::mechanism::random_step_velocity_observed(
        rig.as_rig(),
        protocol,
        &settings,
        downhill,
        &mut vfm_log::RunLogger::new(&mut recorder),
    );
    vfm_log::log_run_end(&mut recorder, result.is_ok(), &rig.safety_events());
    Ok((downhill, result))
}

fn measure(rig_args: &RigArgs, protocol: &StepProtocol) -> anyhow::Result<VelocityResult> {
    Ok(run_steps(rig_args, protocol)?.1?)
}

/// [`measure`] on a slope: None when gravity carried the object out of the grasp.
fn measure_on_slope(
    rig_args: &RigArgs,
    protocol: &StepProtocol,
) -> anyhow::Result<Option<VelocityResult>> {
    let (downhill, result) = run_steps(rig_args, protocol)?;
    match result.map_err(anyhow::Error::from) {
        Ok(v) => Ok(Some(v)),
        Err(e) if slid_out(&e, downhill) => Ok(None),
        Err(e) => Err(e),
    }
}

fn plot_or_warn(path: &FsPath, title: &str, x: &str, y: &str, series: &[Series]) {
    warn_unless_plotted(path, plot_with_error_bars(path, title, x, y, series));
}

/// A plot that could not be drawn (no font) is a warning: the tables and the report still stand.
fn warn_unless_plotted(path: &FsPath, plotted: Result<(), String>) {
    if let Err(e) = plotted {
        eprintln!("warning: no plot {}: {e}", path.display());
    }
}

/// A flag the sweep sets itself: refused when the user changed it, rather than silently overridden.
fn refuse_overridden(
    command: &str,
    flag: &str,
    changed: bool,
    instead: &str,
) -> anyhow::Result<()> {
    anyhow::ensure!(
        !changed,
        "`vfm experiment {command}` sets {flag} itself ({instead}): drop {flag}"
    );
    Ok(())
}

/// The sweep's points in parallel on the twin; one at a time on the real finger, which has one
/// serial port and one object.
fn sweep_pool(rig: &RigArgs) -> anyhow::Result<rayon::ThreadPool> {
    let threads = if rig.rig == RigKind::Hardware { 1 } else { 0 };
    Ok(rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?)
}

/// The inclination and the objects are changed by the arm and the scene in the twin (also behind
/// the virtual finger), by hand on the real rig.
fn not_on_hardware(command: &str, rig: &RigArgs, by_hand: &str) -> anyhow::Result<()> {
    anyhow::ensure!(
        rig.rig != RigKind::Hardware,
        "`vfm experiment {command}` sweeps what only the twin can change by itself: on the real rig {by_hand}, one run of `vfm experiment frequency` each"
    );
    Ok(())
}

pub fn frequency(mut args: FrequencyArgs) -> anyhow::Result<()> {
    args.rig = args.rig.clean_frames_unless_given();
    let protocol = args.protocol.protocol()?;
    refuse_overridden(
        "frequency",
        "--freq-hz",
        args.rig.freq_hz != RigArgs::DEFAULT_FREQ_HZ,
        "from --freqs",
    )?;
    // every point checked before the first runs
    for &hz in &args.freqs {
        super::rig_args::check_erm_hz("each of --freqs", hz, false)?;
    }
    args.rig.twin_config()?;
    let bar = super::progress_bar(args.freqs.len() as u64, "frequency");
    // each point's row as it is measured; replaced by points.csv at the end
    let so_far = super::experiment::RowsSoFar::create(&args.out.join("points-so-far.csv"))?;
    let points: Vec<anyhow::Result<FrequencyPoint>> = sweep_pool(&args.rig)?.install(|| {
        args.freqs
            .par_iter()
            .map(|&f| {
                let rig = RigArgs {
                    freq_hz: f,
                    ..args.rig.clone()
                }
                .recorded(&args.rerun, &format!("{f}hz"))?;
                let v = measure(&rig, &protocol)?;
                bar.inc(1);
                so_far.add(&format!(
                    "freq_hz,velocity_mean_mm_s,velocity_std_mm_s\n{f},{:.4},{:.4}\n",
                    v.velocity_mm_s.mean, v.velocity_mm_s.std
                ));
                Ok(FrequencyPoint {
                    freq_hz: f,
                    velocity_mm_s: v.velocity_mm_s,
                    frames: v.frames,
                })
            })
            .collect()
    });
    bar.finish_and_clear();
    let points: Vec<FrequencyPoint> = points.into_iter().collect::<anyhow::Result<_>>()?;
    let results = FrequencyResults {
        setup: super::rig_args::RunSetup {
            freq_hz: None,
            ..args.rig.setup()
        },
        points,
        model: format!("{:?}", args.rig.model).to_lowercase(),
        object: args.rig.object.clone(),
        grip_n: args.rig.grip_preload_n()?,
        protocol,
    };
    let object_name = args.rig.object.parse::<vfm_twin::ObjectKind>()?.to_string();
    let (csv, report) = results.csv_and_report(&object_name, args.rig.runs_reduced());
    let series = [Series {
        name: "twin",
        points: results
            .points
            .iter()
            .map(|p| (p.freq_hz, p.velocity_mm_s.mean, p.velocity_mm_s.std))
            .collect(),
    }];
    plot_or_warn(
        &args.out.join("velocity_vs_frequency.png"),
        "Velocity vs ERM frequency",
        "frequency (Hz)",
        "velocity (mm/s)",
        &series,
    );
    super::write_report_set(
        &args.out,
        "points.csv",
        &csv,
        &results,
        &report,
        args.json.as_ref(),
    )?;
    so_far.finished();
    print!("{report}");
    Ok(())
}

/// Downhill drift above this (mm/s, about a tenth of the drive speed) counts as sliding under
/// gravity; below it the random steps' own scatter (±1 mm/s over 60-200 steps) dominates.
const SLIDE_THRESHOLD_MM_S: f64 = 2.0;

pub fn inclination(mut args: InclinationArgs) -> anyhow::Result<()> {
    args.rig = args.rig.clean_frames_unless_given();
    let protocol = args.protocol.protocol()?;
    not_on_hardware(
        "inclination",
        &args.rig,
        "tilt the gripper by hand and pass --inclination-deg",
    )?;
    refuse_overridden(
        "inclination",
        "--inclination-deg",
        args.rig.inclination_deg != 0.0,
        "from --angles",
    )?;
    refuse_overridden(
        "inclination",
        "--grip-n",
        args.rig.grip_n.is_some(),
        "--low-grip-n up to --switch-deg, --high-grip-n above",
    )?;
    // every point checked before the first runs
    if let Some(bad) = args
        .angles
        .iter()
        .find(|a| !(a.is_finite() && a.abs() <= 90.0))
    {
        anyhow::bail!("--angles must all lie in -90..90 deg (got {bad})");
    }
    anyhow::ensure!(
        args.switch_deg.is_finite(),
        "--switch-deg must be a number of degrees (got {})",
        args.switch_deg
    );
    args.rig.twin_config()?;
    let (file_low, file_high) = vfm_twin::inclination_grips_n(&args.rig.model_source()?)?;
    let (low_grip_n, high_grip_n) = (
        args.low_grip_n.unwrap_or(file_low),
        args.high_grip_n.unwrap_or(file_high),
    );
    for (flag, grip) in [("--low-grip-n", low_grip_n), ("--high-grip-n", high_grip_n)] {
        anyhow::ensure!(
            grip.is_finite() && grip > 0.0,
            "{flag} must be > 0 N (got {grip})"
        );
    }
    let bar = super::progress_bar(4 * args.angles.len() as u64, "inclination");
    let points: Vec<anyhow::Result<InclinationPoint>> = args
        .angles
        .par_iter()
        .map(|&a| {
            let at = |grip_n: f64| {
                RigArgs {
                    inclination_deg: a,
                    grip_n: Some(grip_n),
                    ..args.rig.clone()
                }
                .recorded(&args.rerun, &format!("{a}deg-{grip_n}n"))
            };
            let low = measure_on_slope(&at(low_grip_n)?, &protocol)?;
            bar.inc(1);
            let grip_n = if a <= args.switch_deg {
                low_grip_n
            } else {
                high_grip_n
            };
            let at_grip = if grip_n == low_grip_n {
                low.clone()
            } else {
                measure_on_slope(&at(grip_n)?, &protocol)?
            };
            bar.inc(1);
            let uphill_low = measure_uphill(&at(low_grip_n)?)?;
            bar.inc(1);
            let uphill = if grip_n == low_grip_n {
                uphill_low
            } else {
                measure_uphill(&at(grip_n)?)?
            };
            bar.inc(1);
            let downhill = low.as_ref().map(|v| v.downhill_mm_s.unwrap_or(0.0));
            let level = a.abs() < 1e-9;
            let slid_out_at_low_grip = low.is_none() || uphill_low == Uphill::SlidOut;
            // Level, there is no uphill: the object moves continuously when it translates, its net
            // movement per step above the per-frame estimator's floor (as `vfm experiment objects`
            // asks).
            let continuous_motion = match &at_grip {
                Some(v) if level => v.net_velocity_mm_s.mean > TRANSLATES_ABOVE_MM_S,
                Some(_) => uphill.climbs(),
                None => false,
            };
            Ok(InclinationPoint {
                inclination_deg: a,
                grip_n,
                velocity_mm_s: at_grip.as_ref().map_or(
                    MeanStd {
                        mean: f64::NAN,
                        std: f64::NAN,
                    },
                    |v| v.velocity_mm_s,
                ),
                downhill_at_low_grip_mm_s: downhill,
                slides_at_low_grip: slid_out_at_low_grip
                    || downhill.is_some_and(|d| d > SLIDE_THRESHOLD_MM_S)
                    || (!level
                        && uphill_low
                            .speed()
                            .is_some_and(|v| v <= CONTINUOUS_MOTION_MM_S)),
                slid_out_at_low_grip,
                slid_out: at_grip.is_none() || uphill == Uphill::SlidOut,
                slid_out_in: SlidOutIn {
                    steps_low: low.is_none(),
                    steps_at_grip: at_grip.is_none(),
                    uphill_low: uphill_low == Uphill::SlidOut,
                    uphill_at_grip: uphill == Uphill::SlidOut,
                },
                uphill_at_low_grip_mm_s: uphill_low.speed(),
                uphill_mm_s: uphill.speed(),
                continuous_motion,
            })
        })
        .collect();
    bar.finish_and_clear();
    let points: Vec<InclinationPoint> = points.into_iter().collect::<anyhow::Result<_>>()?;
    let results = InclinationResults {
        setup: args.rig.setup(),
        points,
        model: format!("{:?}", args.rig.model).to_lowercase(),
        object: args.rig.object.clone(),
        low_grip_n,
        high_grip_n,
        switch_deg: args.switch_deg,
        protocol,
    };
    let (csv, report) = results.csv_and_report();
    // The uphill drive shows where continuous motion is lost (its speed turns negative; a point is
    // missing where the object slid out of the grasp).
    let series = [
        Series {
            name: "random steps",
            points: results
                .points
                .iter()
                .map(|p| (p.inclination_deg, p.velocity_mm_s.mean, p.velocity_mm_s.std))
                .collect(),
        },
        Series {
            name: "uphill drive",
            points: results
                .points
                .iter()
                .filter_map(|p| p.uphill_mm_s.map(|v| (p.inclination_deg, v, 0.0)))
                .collect(),
        },
    ];
    plot_or_warn(
        &args.out.join("velocity_vs_inclination.png"),
        "Velocity vs gripper inclination",
        "inclination (deg)",
        "velocity (mm/s)",
        &series,
    );
    super::write_report_set(
        &args.out,
        "points.csv",
        &csv,
        &results,
        &report,
        args.json.as_ref(),
    )?;
    print!("{report}");
    Ok(())
}

/// Per goal for an object whose grasped point does not translate (s): enough to show it does not
/// move (0.1 mm/s would cover 0.3 mm), not the 20-30 s a reachable goal may take.
const NOT_TRANSLATING_GOAL_TIMEOUT_S: f64 = 3.0;

/// Grasp at the marker only where it lies within this fraction of the grasp reach from the COM
/// (cardboard: 22 of 36 mm). Only the cardboard is: the ID card grasped at its marker slid out of
/// the grasp within 3 s of random steps, and the other objects' friction was calibrated grasped at
/// the COM.
const MARKER_GRASP_WITHIN: f64 = 0.65;

pub fn objects(mut args: ObjectsArgs) -> anyhow::Result<()> {
    args.rig = args.rig.clean_frames_unless_given();
    let protocol = args.protocol.protocol()?;
    not_on_hardware("objects", &args.rig, "change the object by hand")?;
    refuse_overridden(
        "objects",
        "--object",
        args.rig.object != RigArgs::DEFAULT_OBJECT,
        "from --objects",
    )?;
    let grasp_changed = args
        .rig
        .start_mm
        .iter()
        .chain(&args.rig.point_mm)
        .any(|&v| v != 0.0);
    refuse_overridden(
        "objects",
        "--start-mm/--point-mm",
        grasp_changed,
        "each object grasped at its COM, the cardboard at its marker",
    )?;
    anyhow::ensure!(
        args.goals >= 1,
        "--goals must be at least 1 (the accuracy column needs a goal)"
    );
    let objects: Vec<ObjectKind> = if args.objects.is_empty() {
        ObjectKind::ALL
            .into_iter()
            .filter(|o| *o != ObjectKind::Disk)
            .collect()
    } else {
        args.objects
            .iter()
            .map(|o| o.parse())
            .collect::<Result<_, _>>()?
    };
    let bar = super::progress_bar(objects.len() as u64, "objects");
    let results: Vec<anyhow::Result<ObjectResult>> = objects
        .par_iter()
        .map(|&object| {
            let rig_args = RigArgs {
                object: object.to_string(),
                ..args.rig.clone()
            }
            .recorded(&args.rerun, &object.to_string())?;
            let marker = vfm_twin::scene::marker_offset_m(&rig_args.model_source()?, object)?;
            // The thesis grasped the object and drove its marker (not the COM): grasp it at the
            // marker (the marker at O, the COM `marker` away: the lever gravity and the pad's push
            // act on) and track that point, so the speed is the contact point's and the yaw is
            // about it. Where the marker is too far out (a narrow object: the random steps would
            // carry the COM past the pad's edge), it is grasped at the COM as before.
            let reach = vfm_twin::scene::grasp_reach_m(&rig_args.model_source()?, object)?;
            let marker = if object == ObjectKind::Cardboard
                && marker[0].hypot(marker[1]) <= MARKER_GRASP_WITHIN * reach
            {
                marker
            } else {
                [0.0, 0.0]
            };
            let grasp = RigArgs {
                start_mm: vec![-marker[0] * 1e3, -marker[1] * 1e3],
                point_mm: vec![marker[0] * 1e3, marker[1] * 1e3],
                ..rig_args
            };
            let radius_m = (0.75 * reach).min(0.015);
            let goals: Vec<[f64; 2]> = random_goals(args.goals, protocol.seed, 1.0)
                .into_iter()
                .map(|g| [g[0] * radius_m, g[1] * radius_m])
                .collect();
            let v = measure(&grasp, &protocol)?;
            let motion = v.motion();
            // Accuracy: drive the marker point, as the thesis did, to the goals in a row. An object
            // whose grasped point does not translate cannot reach them: a short timeout instead of
            // the full one.
            let point_args = if motion == Motion::Translates {
                grasp
            } else {
                RigArgs {
                    timeout_s: args.rig.timeout_s.min(NOT_TRANSLATING_GOAL_TIMEOUT_S),
                    ..grasp
                }
            };
            let settings = point_args.settings(None)?;
            let mut rig = AnyRig::build(&point_args)?;
            let (accuracy, reached) = goal_accuracy(rig.as_rig(), &goals, &settings)?;
            bar.inc(1);
            let thesis = vfm_experiments::thesis::table_5_3(object)
                .map(|row| (row.velocity_mm_s, row.accuracy_mm));
            Ok(ObjectResult {
                name: object.to_string(),
                velocity_mm_s: v.velocity_mm_s,
                rotation_deg_s: v.rotation_deg_s,
                net_velocity_mm_s: v.net_velocity_mm_s,
                net_rotation_deg_s: v.net_rotation_deg_s,
                motion: motion.as_str().to_string(),
                accuracy_mm: accuracy,
                reached,
                goals: args.goals,
                goal_timeout_s: point_args.timeout_s,
                grasp_mm: [marker[0] * 1e3, marker[1] * 1e3],
                thesis_velocity_mm_s: thesis.map(|t| MeanStd::thesis(t.0)),
                thesis_accuracy_mm: thesis.map(|t| MeanStd::thesis(t.1)),
                thesis_motion: vfm_experiments::thesis::table_5_3_motion(object).to_string(),
            })
        })
        .collect();
    bar.finish_and_clear();
    let results = ObjectsResults {
        setup: args.rig.setup(),
        objects: results.into_iter().collect::<anyhow::Result<_>>()?,
        model: format!("{:?}", args.rig.model).to_lowercase(),
        grip_n: args.rig.grip_preload_n()?,
        protocol,
    };
    let (csv, report) = results.csv_and_report(MARKER_GRASP_WITHIN, args.goals);
    let series = [
        Series {
            name: "twin",
            points: results
                .objects
                .iter()
                .enumerate()
                .map(|(i, o)| (i as f64, o.velocity_mm_s.mean, o.velocity_mm_s.std))
                .collect(),
        },
        Series {
            name: "thesis",
            points: results
                .objects
                .iter()
                .enumerate()
                .filter_map(|(i, o)| o.thesis_velocity_mm_s.map(|t| (i as f64, t.mean, t.std)))
                .collect(),
        },
    ];
    let names: Vec<String> = results
        .objects
        .iter()
        .map(|o| o.name.replace('_', " "))
        .collect();
    let plot = args.out.join("velocity_by_object.png");
    warn_unless_plotted(
        &plot,
        plot_categories_with_error_bars(
            &plot,
            "Velocity by object",
            &names,
            "velocity (mm/s)",
            &series,
        ),
    );
    super::write_report_set(
        &args.out,
        "points.csv",
        &csv,
        &results,
        &report,
        args.json.as_ref(),
    )?;
    print!("{report}");
    Ok(())
}
