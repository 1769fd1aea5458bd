//! `vfm calibrate`: fit each object's pad friction to target speeds on the reduced model, confirm the
//! fit in MuJoCo, write a new parameter file and a report of the residuals.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use rayon::prelude::*;
use serde::Serialize;

use vfm::experiment::calibrate::{
    calibrated_params, fit_friction, protocol_within_grasp, read_targets_csv, reduced_speed, thesis_targets, FrictionFit, OperatingPoint,
};
use vfm::experiment::mechanism::{random_step_velocity, StepProtocol};

use super::rig_args::{AnyRig, PhysicsModel, RigArgs};

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// CSV of `object,velocity_mm_s` measured on the real rig (default: the thesis' Table 5.3).
    #[arg(long)]
    pub targets: Option<PathBuf>,
    /// ERM frequency (Hz) and grip (N) the targets were measured at.
    #[arg(long, default_value_t = 200.0)]
    pub freq_hz: f64,
    /// Grip f_b (N) the targets were measured at [default: the embedded parameter file's mechanism.grip_preload_n, 0.5 N].
    #[arg(long)]
    pub grip_n: Option<f64>,
    /// Random steps per evaluation on the reduced model, and for the MuJoCo confirmation.
    #[arg(long, default_value_t = 60)]
    pub steps: usize,
    #[arg(long, default_value_t = 30)]
    pub confirm_steps: usize,
    /// Skip the MuJoCo confirmation.
    #[arg(long)]
    pub no_confirm: bool,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Directory for params.json (the calibrated file), residuals.json/csv and report.md.
    #[arg(long, default_value = "out/calibration")]
    pub out: PathBuf,
}

#[derive(Debug, Serialize)]
struct Residuals<'a> {
    fits: &'a [FrictionFit],
    operating_point: OperatingPoint,
    targets: String,
}

pub fn run(args: CalibrateArgs) -> anyhow::Result<()> {
    let (targets, what) = match &args.targets {
        Some(path) => (read_targets_csv(path)?, format!("the speeds in {}", path.display())),
        None => (thesis_targets(), "the thesis' Table 5.3".to_string()),
    };
    let source = vfm::twin::ModelSource::Embedded;
    let grip_n = match args.grip_n {
        Some(newtons) => newtons,
        None => vfm::twin::default_grip_n(&source)?,
    };
    let op = OperatingPoint {
        freq_hz: args.freq_hz,
        grip_n,
        protocol: StepProtocol { steps: args.steps, seed: args.seed, ..StepProtocol::default() },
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
    let base = source.read("vfm/params.json")?;
    let params = calibrated_params(&base, &fits, &what)?;
    let params_path = args.out.join("params.json");
    super::write_atomically(&params_path, params.as_bytes())?;

    if !args.no_confirm {
        let bar = super::progress_bar(fits.len() as u64, "confirming");
        let confirm = StepProtocol { steps: args.confirm_steps, seed: args.seed, ..StepProtocol::default() };
        let speeds: Vec<anyhow::Result<f64>> = fits
            .par_iter()
            .map(|fit| {
                let rig_args = RigArgs::for_object(fit.object, PhysicsModel::Mujoco, args.freq_hz, grip_n, Some(params_path.clone()));
                let settings = rig_args.settings(None)?;
                let mut rig = AnyRig::build(&rig_args)?;
                let protocol = protocol_within_grasp(&rig_args.model_source()?, fit.object, &confirm)?;
                let v = random_step_velocity(rig.as_rig(), &protocol, &settings, None)?;
                bar.inc(1);
                Ok(v.velocity_mm_s.mean)
            })
            .collect();
        bar.finish_and_clear();
        for (fit, speed) in fits.iter_mut().zip(speeds) {
            fit.mujoco_mm_s = Some(speed?);
        }
    }

    let mut csv = String::from("object,friction,target_mm_s,reduced_mm_s,relative_residual,mujoco_mm_s\n");
    let mut table = String::new();
    for f in &fits {
        let mujoco = f.mujoco_mm_s.map(|v| format!("{v:.2}")).unwrap_or_default();
        let _ = writeln!(csv, "{},{:.3},{:.3},{:.3},{:.4},{}", f.object, f.friction, f.target_mm_s, f.predicted_mm_s, f.relative_residual, mujoco);
        let mujoco_residual = f.mujoco_mm_s.map(|v| format!("{:+.0} %", (v / f.target_mm_s - 1.0) * 100.0)).unwrap_or_else(|| "—".into());
        let _ = writeln!(
            table,
            "| {} | {:.3} | {:.2} | {:.2} ({:+.0} %) | {} ({}) |",
            f.object,
            f.friction,
            f.target_mm_s,
            f.predicted_mm_s,
            f.relative_residual * 100.0,
            if mujoco.is_empty() { "—".into() } else { mujoco },
            mujoco_residual
        );
    }
    let report = format!(
        "# Calibration of the pad friction\n\nTargets: {what}; {} Hz, f_b = {} N, {} random steps (reduced model), {} (MuJoCo).\n\n\
         | object | fitted μ | target (mm/s) | reduced model | MuJoCo twin |\n|---|---|---|---|---|\n{table}\n\
         Not fitted: the fig. 5.5 thresholds and the cardboard (it dents under the clamp and turns about the contact in the thesis; \
         the twin's objects are rigid plates). The written file: `{}` (use it with `--params`).\n",
        args.freq_hz, grip_n, args.steps, if args.no_confirm { "not confirmed".to_string() } else { format!("{} random steps", args.confirm_steps) },
        params_path.display()
    );
    super::write_atomically(&args.out.join("residuals.csv"), csv.as_bytes())?;
    super::write_json_atomically(&args.out.join("residuals.json"), &Residuals { fits: &fits, operating_point: op, targets: what })?;
    super::write_atomically(&args.out.join("report.md"), report.as_bytes())?;
    print!("{report}");
    Ok(())
}
