//! `vfm sim`: one open-loop drift run of the twin.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use vfm_core::Spin;
use vfm_experiments::drift::{run_drift_observed, DriftRun};
use vfm_experiments::{TwinLogRates, TwinLogger};
use vfm_log::{Clock, Layout, Recorder, RerunFlags};
use vfm_twin::{Grip, ObjectKind, PadContact, SceneKind, TwinConfig};

#[derive(Debug, Args)]
pub struct SimArgs {
    /// ERM frequency (Hz); 0 leaves the ERM off.
    #[arg(long, default_value_t = 200.0, allow_negative_numbers = true)]
    pub freq_hz: f64,
    /// ERM spin direction (ccw drives along +θ).
    #[arg(long, value_enum, default_value_t = Spin::Ccw)]
    pub spin: Spin,
    /// Steering angle θ in frame O (deg).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub steer_deg: f64,
    /// Grip preload f_b set directly (N) [default: the parameter file's mechanism.grip_preload_n,
    /// 0.5 N shipped].
    #[arg(
        long,
        conflicts_with = "gripper_command",
        allow_negative_numbers = true
    )]
    pub grip_n: Option<f64>,
    /// Grip by the 2F-85 position command instead (0 open .. 255 closed; the disk is touched near
    /// 199).
    #[arg(long)]
    pub gripper_command: Option<u8>,
    /// Tilt of the object plane from level (deg), commanded through the arm.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub inclination_deg: f64,
    /// Object: disk, utility_knife, ruler, id_card, paper_sheet, paperboard, cardboard.
    #[arg(long, default_value = "disk")]
    pub object: String,
    /// Simulated duration (s): at 200 Hz the disk drifts ~18 mm/s, and it leaves the grasp ~30 mm
    /// from O.
    #[arg(long, default_value_t = 1.0)]
    pub duration_s: f64,
    /// Scene: the full rig, or the finger alone (faster).
    #[arg(long, value_enum, default_value_t = SceneKind::Full)]
    pub scene: SceneKind,
    /// Initial COM position in frame O (mm).
    #[arg(long, num_args = 2, value_names = ["X", "Y"], default_values_t = [0.0, 0.0], allow_negative_numbers = true)]
    pub start_mm: Vec<f64>,
    /// The pad contact: `mujoco` = MuJoCo's soft friction cone, as the MJCF ships it (the pad
    /// lifts off on part of its sliding steps, an artefact); `exact` = MuJoCo's contact for the
    /// normal force and the same friction applied exactly, one Coulomb impulse per step (the pad
    /// stays on, as thesis eq. 4.3 says). The summary's `pad_open_fraction` shows which.
    #[arg(long, value_enum, default_value_t = PadContact::Mujoco)]
    pub pad_contact: PadContact,
    /// Read the models from this directory instead of the embedded copy.
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// Twin parameter file to use instead of the models' vfm/params.json (the calibrated set), e.g.
    /// `vfm calibrate`'s, or `uncalibrated` for the set before calibration.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Trajectory sampling rate (Hz).
    #[arg(long, default_value_t = 1000.0)]
    pub sample_hz: f64,
    /// Write the summary and trajectory here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Log the overhead camera too (with a Rerun flag): frames rendered at 30 Hz, the detected
    /// markers and the pose the ArUco tracker measures next to the truth.
    #[arg(long)]
    pub camera: bool,
    /// Rerun logging (none of these flags: no logging).
    #[command(flatten)]
    pub rerun: RerunFlags,
}

pub fn run(args: SimArgs) -> anyhow::Result<()> {
    let object: ObjectKind = args.object.parse()?;
    super::rig_args::check_erm_hz("--freq-hz", args.freq_hz, true)?;
    super::rig_args::check_steer_deg("--steer-deg", args.steer_deg)?;
    let models = super::rig_args::model_source(args.models.as_deref(), args.params.as_deref())?;
    let grip = match args.gripper_command {
        Some(command) => Grip::GripperCommand { command },
        None => Grip::Force {
            newtons: super::rig_args::grip_or_default_n(args.grip_n, &models)?,
        },
    };
    let config = TwinConfig {
        scene: args.scene,
        object,
        inclination_deg: args.inclination_deg,
        grip,
        object_start_m: [args.start_mm[0] * 1e-3, args.start_mm[1] * 1e-3],
        models,
        pad_contact: args.pad_contact,
        ..TwinConfig::default()
    };
    let run = DriftRun {
        freq_hz: args.freq_hz,
        spin: args.spin,
        steer_rad: args.steer_deg.to_radians(),
        duration_s: args.duration_s,
        sample_hz: args.sample_hz,
    };
    if args.camera && !args.rerun.requested() {
        anyhow::bail!(
            "--camera logs the camera to Rerun: add --save FILE.rrd, --spawn or --connect"
        );
    }
    if args.camera && args.scene != SceneKind::Full {
        anyhow::bail!("--camera needs --scene full (the finger-only scene has no overhead camera)");
    }
    let layout = Layout {
        camera: args.camera,
        ..Layout::OPEN_LOOP_TWIN
    };
    let mut recorder = Recorder::from_flags(&args.rerun, Clock::Sim, layout)?;
    let mut logger = TwinLogger::new(&mut recorder, TwinLogRates::default())?;
    if args.camera {
        logger = logger.with_camera();
    }
    let bar = super::progress_bar(1000, "simulating");
    let summary = run_drift_observed(
        config,
        run,
        |fraction| bar.set_position((fraction * 1000.0) as u64),
        &mut logger,
    )
    .context("twin run failed")?;
    bar.finish_and_clear();
    recorder.flush();
    // With `--stdout` the recording owns stdout: the summary goes to stderr.
    let to_stderr = args.rerun.to_stdout();
    macro_rules! say {
        ($($arg:tt)*) => {
            if to_stderr { eprintln!($($arg)*) } else { println!($($arg)*) }
        };
    }
    say!(
        "object            {} ({} scene)",
        summary.object,
        summary.scene
    );
    say!(
        "ERM               {:.0} Hz {:?}, θ = {:.1}°",
        summary.freq_hz,
        summary.spin,
        summary.steer_deg
    );
    say!("grip f_b          {:.3} N (at rest)", summary.grip_n);
    say!(
        "inclination       {:.2}° (measured)",
        summary.inclination_deg
    );
    say!(
        "mean velocity     [{:.3}, {:.3}] mm/s in frame O (fit over {:.2}-{:.2} s)",
        summary.mean_velocity_mm_s[0],
        summary.mean_velocity_mm_s[1],
        summary.fit_window_s[0],
        summary.fit_window_s[1]
    );
    say!(
        "speed             {:.3} mm/s towards {:.1}°",
        summary.speed_mm_s,
        summary.drift_direction_deg
    );
    say!("rotation          {:.3}°", summary.rotation_deg);
    say!(
        "pad contact       {}: normal force {:.3} N mean, zero on {:.1} % of steps",
        summary.pad_contact,
        summary.mean_pad_normal_n,
        summary.pad_open_fraction * 100.0
    );
    say!(
        "time              {:.2} s simulated in {:.2} s wall ({:.2}x real time)",
        summary.sim_time_s,
        summary.wall_time_s,
        summary.sim_time_s / summary.wall_time_s
    );
    if let Some(path) = &args.json {
        super::write_json_atomically(path, &summary)?;
        say!("wrote             {}", path.display());
    }
    if recorder.failures() > 0 {
        eprintln!("warning: {} Rerun log calls failed", recorder.failures());
    }
    Ok(())
}
