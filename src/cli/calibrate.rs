//! `vfm calibrate`: fit each object's pad friction to target speeds on the reduced model, confirm
//! the fit in MuJoCo, write a new parameter file and a report of the residuals.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use rayon::prelude::*;
use serde::Serialize;

use vfm_experiments::calibrate::FrequencyTarget;
use vfm_experiments::calibrate::{
    calibrated_mechanism_params, calibrated_params, fit_friction, fit_mechanism,
    fit_threshold_grip, params_with_friction, protocol_within_grasp, read_frequency_targets_csv,
    read_targets_csv, reduced_frequency_speeds, reduced_speed, refine_friction_in_mujoco,
    thesis_targets, with_inclination_grips, FrictionFit, InclinationFit, InclinationThresholds,
    Mechanism, MechanismFit, OperatingPoint,
};
use vfm_experiments::calibrate::{frequency_csv, grips_csv, inclination_report, mechanism_report};
use vfm_experiments::mechanism::StepProtocol;
use vfm_twin::ObjectKind;

use super::rig_args::{AnyRig, PhysicsModel, RigArgs};

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// CSV of `object,velocity_mm_s` measured on the real rig (default: the thesis' Table 5.3).
    #[arg(long)]
    pub targets: Option<PathBuf>,
    /// CSV of fig. 5.4 curves measured on the real rig: columns `freq_hz`, `velocity_mm_s` (or the
    /// `velocity_mean_mm_s` of `vfm experiment frequency`'s points.csv) and optionally `object`
    /// (else the disk). Fits the ERM's eccentric mass and the bending plate's stiffness first (the
    /// thesis gives fig. 5.4 only as a figure: without this they keep the file's values). Repeat it
    /// for curves of several objects (two of different mass separate the ERM from the plate best).
    #[arg(long)]
    pub frequency_targets: Vec<PathBuf>,
    /// ERM frequency (Hz) the --targets speeds were measured at (the frequency curves carry their
    /// own).
    #[arg(long, default_value_t = 200.0)]
    pub freq_hz: f64,
    /// Grip f_b (N) the targets were measured at, the frequency curves' too (their files do not
    /// record it) [default: the parameter file's mechanism.grip_preload_n, 0.5 N shipped].
    #[arg(long)]
    pub grip_n: Option<f64>,
    /// Random steps per evaluation on the reduced model (friction and frequency curves alike).
    #[arg(long, default_value_t = 60)]
    pub steps: usize,
    /// Random steps per evaluation in MuJoCo (the friction's search, the frequency curves' check).
    #[arg(long, default_value_t = 30)]
    pub confirm_steps: usize,
    /// MuJoCo evaluations per object when searching the friction from the reduced model's fit (1:
    /// confirm only), and per edge of each grip's window in the fig. 5.5 search.
    #[arg(long, default_value_t = 7)]
    pub mujoco_evaluations: usize,
    /// Stop the MuJoCo search within this fraction of the target.
    #[arg(long, default_value_t = 0.05)]
    pub tolerance: f64,
    /// Skip MuJoCo: the reduced model's fit only.
    #[arg(long)]
    pub no_confirm: bool,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Fig. 5.5's thresholds the two grips are fitted to (deg): the low grip lets the disk slide
    /// above the first, the higher grip loses continuous motion above the second.
    #[arg(long, default_value_t = InclinationThresholds::THESIS.slide_above_deg)]
    pub slide_above_deg: f64,
    #[arg(long, default_value_t = InclinationThresholds::THESIS.stop_above_deg)]
    pub stop_above_deg: f64,
    /// "Above" a threshold is tested this far above it (deg).
    #[arg(long, default_value_t = InclinationThresholds::THESIS.margin_deg)]
    pub threshold_margin_deg: f64,
    /// Uphill drives per edge of each grip's window on the reduced model (two edges per grip, plus
    /// two checks; MuJoCo's search gets `--mujoco-evaluations`). At least 2.
    #[arg(long, default_value_t = 14)]
    pub grip_evaluations: usize,
    /// Skip the fig. 5.5 grip fit (friction only).
    #[arg(long)]
    pub no_inclination: bool,
    /// Parameter file to start from (its mechanism is kept, the values fitted replaced: the
    /// frictions, the fig. 5.5 grips, and with --frequency-targets the ERM's mass and the plate's
    /// stiffness) instead of the embedded models/vfm/params.json (`uncalibrated`: the set before
    /// calibration).
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Directory for params.json (the calibrated file), residuals.json/csv, grips.csv,
    /// frequency.csv (with --frequency-targets) and report.md.
    #[arg(long, default_value = "out/calibration")]
    pub out: PathBuf,
    /// A Rerun recording of each MuJoCo check run (`--save X.rrd` writes `X-<run>.rrd`).
    #[command(flatten)]
    pub rerun: vfm_log::RerunFlags,
}

#[derive(Debug, Serialize)]
struct Residuals<'a> {
    mechanism: Option<&'a MechanismFit>,
    fits: &'a [FrictionFit],
    operating_point: OperatingPoint,
    targets: String,
    inclination: Option<&'a InclinationFit>,
}

/// Straight uphill drive of the disk (fig. 5.5's object): does it climb?
fn disk_climbs(
    model: PhysicsModel,
    params_json: &str,
    freq_hz: f64,
    grip_n: f64,
    angle_deg: f64,
) -> anyhow::Result<bool> {
    let mut rig_args = RigArgs::for_object(ObjectKind::Disk, model, freq_hz, grip_n, None)?
        .with_params_json(params_json.to_string());
    rig_args.inclination_deg = angle_deg;
    match super::mechanism::measure_uphill(&rig_args)? {
        super::mechanism::Uphill::Speed(None) => {
            anyhow::bail!("uphill drive of the disk at {angle_deg}° and {grip_n} N: the object was not tracked at both ends (or the slope has no downhill)")
        }
        outcome => Ok(outcome.climbs()),
    }
}

/// The protocol's settings: each must describe a run that can measure a speed.
fn check_settings(args: &CalibrateArgs) -> anyhow::Result<()> {
    super::rig_args::check_erm_hz("--freq-hz", args.freq_hz, false)?;
    if let Some(grip) = args.grip_n {
        anyhow::ensure!(
            grip.is_finite() && grip > 0.0 && grip <= 20.0,
            "--grip-n must be in 0..20 N (got {grip})"
        );
    }
    anyhow::ensure!(
        args.steps >= 1,
        "--steps must be at least 1 (got {})",
        args.steps
    );
    if !args.no_confirm {
        anyhow::ensure!(
            args.confirm_steps >= 1,
            "--confirm-steps must be at least 1 (got {})",
            args.confirm_steps
        );
        anyhow::ensure!(
            args.mujoco_evaluations >= 1,
            "--mujoco-evaluations must be at least 1 (got {})",
            args.mujoco_evaluations
        );
    }
    anyhow::ensure!(
        args.tolerance > 0.0 && args.tolerance < 1.0,
        "--tolerance is a fraction of the target, in 0..1 (got {})",
        args.tolerance
    );
    Ok(())
}

/// The fig. 5.5 thresholds asked for, checked before any fitting starts.
fn inclination_thresholds(args: &CalibrateArgs) -> anyhow::Result<InclinationThresholds> {
    let t = InclinationThresholds {
        slide_above_deg: args.slide_above_deg,
        stop_above_deg: args.stop_above_deg,
        margin_deg: args.threshold_margin_deg,
    };
    // Below ~3° the twin's in-plane gravity is too small to name a downhill direction.
    anyhow::ensure!(
        t.margin_deg > 0.0 && t.slide_above_deg >= 3.0 && t.slide_above_deg + t.margin_deg <= t.stop_above_deg && t.stop_above_deg + t.margin_deg < 90.0,
        "fig. 5.5 thresholds need --slide-above-deg >= 3, --slide-above-deg + margin <= --stop-above-deg, --stop-above-deg + margin < 90 and --threshold-margin-deg > 0 (got {}, {}, {})",
        t.slide_above_deg, t.stop_above_deg, t.margin_deg
    );
    anyhow::ensure!(
        args.grip_evaluations >= 2,
        "--grip-evaluations must be at least 2 (got {})",
        args.grip_evaluations
    );
    Ok(t)
}

fn fit_inclination(
    args: &CalibrateArgs,
    t: InclinationThresholds,
    params_json: &str,
) -> anyhow::Result<InclinationFit> {
    let mujoco_drives = if args.no_confirm {
        0
    } else {
        2 * (2 * args.mujoco_evaluations.max(1) + 2) + 1
    };
    // (the bar's length leaves out the scan above inverted edges, up to 2 × SCAN_GRIPS drives,
    // rarely run)
    let bar = super::progress_bar(
        (2 * (2 * args.grip_evaluations + 2) + mujoco_drives) as u64,
        "fitting the fig. 5.5 grips",
    );
    let search = |model: PhysicsModel, threshold: f64, start: Option<f64>, evaluations: usize| {
        fit_threshold_grip(
            threshold,
            threshold + t.margin_deg,
            start,
            0.03,
            evaluations,
            |grip, angle| {
                let up = disk_climbs(model, params_json, args.freq_hz, grip, angle);
                bar.inc(1);
                up
            },
        )
    };
    let (reduced_low, reduced_high) = rayon::join(
        || {
            search(
                PhysicsModel::Reduced,
                t.slide_above_deg,
                None,
                args.grip_evaluations,
            )
        },
        || {
            search(
                PhysicsModel::Reduced,
                t.stop_above_deg,
                None,
                args.grip_evaluations,
            )
        },
    );
    let (reduced_low, reduced_high) = (reduced_low?, reduced_high?);
    let (mut low, mut high, mut doubled) = (None, None, None);
    if !args.no_confirm {
        let n = args.mujoco_evaluations.max(1);
        let (l, h) = rayon::join(
            || {
                search(
                    PhysicsModel::Mujoco,
                    t.slide_above_deg,
                    reduced_low.grip_n,
                    n,
                )
            },
            || {
                search(
                    PhysicsModel::Mujoco,
                    t.stop_above_deg,
                    reduced_high.grip_n,
                    n,
                )
            },
        );
        let (l, h) = (l?, h?);
        if let Some(g) = h.grip_n {
            doubled = Some(disk_climbs(
                PhysicsModel::Mujoco,
                params_json,
                args.freq_hz,
                2.0 * g,
                t.stop_above_deg + t.margin_deg,
            )?);
        }
        (low, high) = (Some(l), Some(h));
    }
    bar.finish_and_clear();
    Ok(InclinationFit {
        thresholds: t,
        object: "disk",
        reduced_low,
        reduced_high,
        low,
        high,
        doubled_high_grip_climbs: doubled,
    })
}

/// The fig. 5.5 grip fit as a table: one row per grip and model.
/// One random-step run of `object` in MuJoCo (full scene, ground truth) with the parameter file
/// `params_json`: the MuJoCo check of every fit here. The outer error is the set-up's, the inner
/// the run's (an object that leaves the grasp may be a result, not a failure). `label` names its
/// recording where the command's Rerun flags ask for one.
fn mujoco_random_steps(
    object: ObjectKind,
    freq_hz: f64,
    grip_n: f64,
    params_json: String,
    protocol: &StepProtocol,
    rerun: (&vfm_log::RerunFlags, &str),
) -> anyhow::Result<Result<vfm_experiments::mechanism::VelocityResult, vfm_core::RigError>> {
    let rig_args = RigArgs::for_object(object, PhysicsModel::Mujoco, freq_hz, grip_n, None)?
        .with_params_json(params_json)
        .recorded(rerun.0, rerun.1)?;
    let settings = rig_args.settings(None)?;
    let mut recorder = rig_args.recorder()?;
    let mut rig = AnyRig::build(&rig_args)?;
    let protocol = protocol_within_grasp(&rig_args.model_source()?, object, protocol)?;
    let result = vfm_experiments::mechanism::random_step_velocity_observed(
        rig.as_rig(),
        &protocol,
        &settings,
        None,
        &mut vfm_log::RunLogger::new(&mut recorder),
    );
    recorder.flush();
    Ok(result)
}

/// The ERM's mass and the plate's stiffness fitted to measured frequency curves on the reduced
/// model, then MuJoCo's speeds at the values found (full scene, as `vfm experiment frequency`
/// runs).
fn fit_mechanism_to_curve(
    args: &CalibrateArgs,
    base: &str,
    curve: &[FrequencyTarget],
    grip_n: f64,
) -> anyhow::Result<MechanismFit> {
    let protocol = StepProtocol {
        steps: args.steps,
        seed: args.seed,
        ..StepProtocol::default()
    };
    let bar = super::progress_bar(
        vfm_experiments::calibrate::MECHANISM_FIT_MAX_EVALUATIONS as u64,
        "fitting the ERM and the plate (at most)",
    );
    let (mut fit, _) = fit_mechanism(curve, Mechanism::of_params(base)?, |m| {
        let speeds = reduced_frequency_speeds(base, m, grip_n, curve, &protocol);
        bar.inc(1);
        speeds
    })?;
    bar.finish_and_clear();
    if !args.no_confirm {
        let params = vfm_experiments::calibrate::params_with_mechanism(base, fit.fitted)?;
        let confirm = StepProtocol {
            steps: args.confirm_steps,
            seed: args.seed,
            ..StepProtocol::default()
        };
        let bar = super::progress_bar(
            curve.len() as u64,
            "confirming the ERM and the plate in MuJoCo",
        );
        let speeds: Vec<anyhow::Result<Option<f64>>> = curve
            .par_iter()
            .map(|target| {
                let v = match mujoco_random_steps(
                    target.object,
                    target.freq_hz,
                    grip_n,
                    params.clone(),
                    &confirm,
                    (
                        &args.rerun,
                        &format!("mechanism-{}-{}hz", target.object, target.freq_hz),
                    ),
                )? {
                    Ok(v) => Some(v.velocity_mm_s.mean),
                    // too fast for the random walk to stay in the grasp: recorded, not fatal
                    Err(vfm_core::RigError::ObjectLost { .. }) => None,
                    Err(e) => return Err(e.into()),
                };
                bar.inc(1);
                Ok(v)
            })
            .collect();
        bar.finish_and_clear();
        fit.mujoco_mm_s = Some(speeds.into_iter().collect::<anyhow::Result<_>>()?);
    }
    Ok(fit)
}

pub fn run(args: CalibrateArgs) -> anyhow::Result<()> {
    let (targets, what) = match &args.targets {
        Some(path) => (
            read_targets_csv(path)?,
            format!("the speeds in {}", path.display()),
        ),
        None => (thesis_targets(), "the thesis' Table 5.3".to_string()),
    };
    let source = super::rig_args::model_source(None, args.params.as_deref())?;
    let frequency_targets = if args.frequency_targets.is_empty() {
        None
    } else {
        let mut curve: Vec<(FrequencyTarget, &PathBuf)> = Vec::new();
        for path in &args.frequency_targets {
            for target in read_frequency_targets_csv(path)? {
                if let Some((_, earlier)) = curve
                    .iter()
                    .find(|(t, _)| t.object == target.object && t.freq_hz == target.freq_hz)
                {
                    anyhow::bail!(
                        "{}: {} at {} Hz already has a speed in {}",
                        path.display(),
                        target.object,
                        target.freq_hz,
                        earlier.display()
                    );
                }
                curve.push((target, path));
            }
        }
        // two values are fitted: a single point leaves a ridge of equally good pairs
        anyhow::ensure!(
            curve.len() >= 2,
            "--frequency-targets: {} frequency point in all: the ERM and the plate need at least 2",
            curve.len()
        );
        let curve: Vec<FrequencyTarget> = curve.into_iter().map(|(t, _)| t).collect();
        let files: Vec<String> = args
            .frequency_targets
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        Some((
            curve,
            format!("the frequency curves in {}", files.join(", ")),
        ))
    };
    // Settings and thresholds that make no sense are refused before any fitting starts (and before
    // anything is written), as a parameter file that does not parse was above.
    check_settings(&args)?;
    super::check_output_dir(&args.out)?;
    let thresholds = if args.no_inclination {
        None
    } else {
        Some(inclination_thresholds(&args)?)
    };
    let grip_n = match args.grip_n {
        Some(newtons) => newtons,
        None => vfm_twin::default_grip_n(&source)?,
    };
    let op = OperatingPoint {
        freq_hz: args.freq_hz,
        grip_n,
        protocol: StepProtocol {
            steps: args.steps,
            seed: args.seed,
            ..StepProtocol::default()
        },
    };
    // The ERM and the plate first: every friction and grip below depends on them.
    let mut base = source.read("vfm/params.json")?;
    let mechanism = match &frequency_targets {
        Some((curve, what)) => {
            let fit = fit_mechanism_to_curve(&args, &base, curve, grip_n)?;
            base = calibrated_mechanism_params(&base, &fit, what)?;
            Some(fit)
        }
        None => None,
    };
    let source = vfm_twin::ModelSource::WithParams {
        base: Box::new(vfm_twin::ModelSource::Embedded),
        params_json: base.clone(),
        path: args.params.clone(),
    };
    let bar = super::progress_bar(targets.len() as u64, "fitting");
    let fits: Vec<anyhow::Result<FrictionFit>> = targets
        .par_iter()
        .map(|&target| {
            let fit = fit_friction(target, |mu| reduced_speed(&source, target.object, mu, &op))?;
            bar.inc(1);
            Ok(fit)
        })
        .collect();
    bar.finish_and_clear();
    let mut fits: Vec<FrictionFit> = fits.into_iter().collect::<anyhow::Result<_>>()?;

    if !args.no_confirm {
        let bar = super::progress_bar(
            (fits.len() * args.mujoco_evaluations.max(1)) as u64,
            "searching in MuJoCo",
        );
        let confirm = StepProtocol {
            steps: args.confirm_steps,
            seed: args.seed,
            ..StepProtocol::default()
        };
        let searches: Vec<anyhow::Result<_>> = fits
            .par_iter()
            .map(|fit| {
                // (μ, net speed per step) of every probe: whether the object translates at the
                // friction chosen
                let mut net_speeds: Vec<(f64, f64)> = Vec::new();
                let speed_at = |mu: f64| -> anyhow::Result<f64> {
                    let v = mujoco_random_steps(
                        fit.object,
                        args.freq_hz,
                        grip_n,
                        params_with_friction(&base, fit.object, mu)?,
                        &confirm,
                        (&args.rerun, &format!("friction-{}-mu{mu:.4}", fit.object)),
                    )??;
                    net_speeds.push((mu, v.net_velocity_mm_s.mean));
                    bar.inc(1);
                    Ok(v.velocity_mm_s.mean)
                };
                let (best, probes) = refine_friction_in_mujoco(
                    fit.target_mm_s,
                    fit.friction,
                    args.tolerance,
                    args.mujoco_evaluations.max(1),
                    speed_at,
                )?;
                let net = net_speeds
                    .iter()
                    .find(|(mu, _)| *mu == best.friction)
                    .map(|(_, net)| *net);
                Ok((best, probes, net))
            })
            .collect();
        bar.finish_and_clear();
        for (fit, search) in fits.iter_mut().zip(searches) {
            let (best, probes, net) = search?;
            fit.mujoco_friction = Some(best.friction);
            fit.mujoco_mm_s = Some(best.speed_mm_s);
            fit.mujoco_probes = probes;
            fit.mujoco_net_mm_s = net;
        }
    }
    let mut params = calibrated_params(&base, &fits, &what)?;
    // On the file with the frictions just fitted (a --targets file may name the disk).
    let inclination = match thresholds {
        Some(t) => Some(fit_inclination(&args, t, &params)?),
        None => None,
    };
    if let Some(fit) = &inclination {
        let (low, high) = fit.written();
        let t = fit.thresholds;
        let what = if t == InclinationThresholds::THESIS {
            "the thesis' fig. 5.5 thresholds".to_string()
        } else {
            format!(
                "fig. 5.5 thresholds of {}° and {}°",
                t.slide_above_deg, t.stop_above_deg
            )
        };
        params = with_inclination_grips(&params, low, high, &what)?;
    }
    // (before anything is written: a report that cannot be made leaves no half of its outputs)
    let missing = vfm_experiments::calibrate::missing_physics(&fits, &source, args.freq_hz)?;
    let params_path = args.out.join("params.json");
    super::write_atomically(&params_path, params.as_bytes())?;

    let mut csv = String::from("object,reduced_friction,target_mm_s,reduced_mm_s,relative_residual,mujoco_friction,mujoco_mm_s,mujoco_net_mm_s\n");
    let holds: Vec<String> = fits
        .iter()
        .filter(|f| f.holds_in_mujoco())
        .map(|f| {
            format!(
                "{} (net {:.2} mm/s)",
                f.object,
                f.mujoco_net_mm_s.unwrap_or_default()
            )
        })
        .collect();
    let mut table = String::new();
    let mut out_of_reach = Vec::new();
    for f in &fits {
        let mujoco = f.mujoco_mm_s.map(|v| format!("{v:.2}")).unwrap_or_default();
        let mujoco_mu = f
            .mujoco_friction
            .map(|v| format!("{v:.3}"))
            .unwrap_or_default();
        let net = f
            .mujoco_net_mm_s
            .map(|v| format!("{v:.2}"))
            .unwrap_or_default();
        let _ = writeln!(
            csv,
            "{},{:.3},{:.3},{:.3},{:.4},{mujoco_mu},{mujoco},{net}",
            f.object, f.friction, f.target_mm_s, f.predicted_mm_s, f.relative_residual
        );
        let mujoco_residual = f.mujoco_mm_s.map(|v| v / f.target_mm_s - 1.0);
        if let Some(reach) = f.out_of_reach() {
            out_of_reach.push(format!("{} ({reach})", f.object));
        }
        let _ = writeln!(
            table,
            "| {} | {:.2} | {:.3} | {:.2} ({:+.0} %) | {} | {} ({}) | {} |",
            f.object,
            f.target_mm_s,
            f.friction,
            f.predicted_mm_s,
            f.relative_residual * 100.0,
            if mujoco_mu.is_empty() {
                "—".into()
            } else {
                mujoco_mu
            },
            if mujoco.is_empty() {
                "—".into()
            } else {
                mujoco
            },
            mujoco_residual
                .map(|r| format!("{:+.0} %", r * 100.0))
                .unwrap_or_else(|| "—".into()),
            f.mujoco_net_mm_s
                .map(|v| format!(
                    "{v:.2}{}",
                    if f.holds_in_mujoco() { " (holds)" } else { "" }
                ))
                .unwrap_or_else(|| "—".into())
        );
    }
    let mut reach_note = if out_of_reach.is_empty() {
        String::new()
    } else {
        format!("\nOut of reach of the friction (beyond ±25 % at every value searched; the file keeps their starting friction): {}.\n", out_of_reach.join("; "))
    };
    if !holds.is_empty() {
        let _ = write!(
            reach_note,
            "\nMatched without motion (the object does not translate in MuJoCo at the friction written: net speed per step below {1} mm/s): {0}. \
             The speed matched is the per-frame estimator's floor (a point stuck to the pad reads ~1.6 mm/s of aliased 200 Hz shaking), not a drive.\n",
            holds.join(", "),
            vfm_experiments::mechanism::TRANSLATES_ABOVE_MM_S
        );
    }
    if !missing.is_empty() {
        let _ = write!(
            reach_note,
            "\nWhat the twin lacks for the targets it does not meet:\n\n"
        );
        for note in &missing {
            let _ = writeln!(reach_note, "- {note}");
        }
    }
    let report = format!(
        "# Calibration of the twin's unstated parameters\n\n{}## Table 5.3: the pad friction\n\nTargets: {what}; {} Hz, f_b = {} N, {} random steps (reduced model), {} (MuJoCo). \
         The friction is fitted on the reduced model, then searched again in MuJoCo from there (the reference; the file gets MuJoCo's value).\n\n\
         | object | target (mm/s) | reduced-model μ | reduced model (mm/s) | MuJoCo μ | MuJoCo twin (mm/s) | MuJoCo net per step (mm/s) |\n|---|---|---|---|---|---|---|\n{table}{reach_note}\n\
         Not fitted: the cardboard's turning about the dent (its parameters model the dent's lock on translation; see `vfm experiment objects`). The written file: `{}` (use it with `--params`).\n{}",
        mechanism_report(mechanism.as_ref()),
        args.freq_hz, grip_n, args.steps, if args.no_confirm { "not searched".to_string() } else { format!("up to {} evaluations of {} random steps", args.mujoco_evaluations, args.confirm_steps) },
        params_path.display(),
        inclination.as_ref().map(inclination_report).unwrap_or_default()
    );
    super::write_atomically(&args.out.join("residuals.csv"), csv.as_bytes())?;
    if let Some(fit) = &inclination {
        super::write_atomically(&args.out.join("grips.csv"), grips_csv(fit).as_bytes())?;
    }
    // a table this run did not produce is not left behind from an earlier one in the same directory
    let stale = |name: &str| {
        let path = args.out.join(name);
        if path.exists() {
            std::fs::remove_file(&path)
        } else {
            Ok(())
        }
    };
    match &mechanism {
        Some(fit) => super::write_atomically(
            &args.out.join("frequency.csv"),
            frequency_csv(fit).as_bytes(),
        )?,
        None => stale("frequency.csv")?,
    }
    if inclination.is_none() {
        stale("grips.csv")?;
    }
    super::write_json_atomically(
        &args.out.join("residuals.json"),
        &Residuals {
            fits: &fits,
            operating_point: op,
            targets: what,
            inclination: inclination.as_ref(),
            mechanism: mechanism.as_ref(),
        },
    )?;
    super::write_atomically(&args.out.join("report.md"), report.as_bytes())?;
    print!("{report}");
    Ok(())
}
