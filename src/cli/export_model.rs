//! `vfm export-model`: the twin's model for MuJoCo's own tools (`simulate`, the Python bindings).

use std::path::PathBuf;

use clap::Args;
use vfm_core::Spin;
use vfm_twin::export::{export_model, DriftStart, DRIFT_START_KEY};
use vfm_twin::{ArmMode, Grip, ObjectKind, SceneKind, TwinConfig};

#[derive(Debug, Args)]
pub struct ExportModelArgs {
    /// The grasped object.
    #[arg(long, default_value = "disk")]
    pub object: String,
    /// Which scene: the full rig or the finger on fixtures.
    #[arg(long, value_enum, default_value_t = SceneKind::Full)]
    pub scene: SceneKind,
    /// Twin parameter file whose values are written in (default: the shipped, calibrated set;
    /// `uncalibrated` for the set before calibration).
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Read the models from this directory instead of the embedded copy.
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// Grip preload f_b (N) in the keyframe (default: the parameter file's).
    #[arg(long, allow_negative_numbers = true)]
    pub grip_n: Option<f64>,
    /// ERM frequency (Hz) and spin the keyframe commands.
    #[arg(long, default_value_t = 200.0, allow_negative_numbers = true)]
    pub freq_hz: f64,
    #[arg(long, value_enum, default_value_t = Spin::Ccw)]
    pub spin: Spin,
    /// Steering angle θ (deg) in the keyframe.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub steer_deg: f64,
    /// Inclination (deg): the finger scene's gravity is tilted by it; the full scene's servoed
    /// arm exports level (tilt it in MuJoCo), a welded one at the inclination.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub inclination_deg: f64,
    /// The full scene's arm: `servoed` (default, as `vfm sim` runs it) = the Gen3 on its joint
    /// servos; `fixed` = welded at the inclined pose with its jointless bodies fused, as `vfm goto`
    /// and `vfm experiment` run it by default.
    #[arg(long, value_enum)]
    pub arm: Option<ArmMode>,
    /// Output folder: <scene>.xml, <scene>.mjb, assets/.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: ExportModelArgs) -> anyhow::Result<()> {
    let object: ObjectKind = args.object.parse()?;
    if args.scene == SceneKind::Finger && args.arm.is_some() {
        anyhow::bail!("--arm sets the full scene's Gen3, and the finger scene has no arm");
    }
    super::rig_args::check_erm_hz("--freq-hz", args.freq_hz, true)?;
    super::rig_args::check_steer_deg("--steer-deg", args.steer_deg)?;
    let models = super::rig_args::model_source(args.models.as_deref(), args.params.as_deref())?;
    let newtons = super::rig_args::grip_or_default_n(args.grip_n, &models)?;
    let config = TwinConfig {
        scene: args.scene,
        object,
        inclination_deg: args.inclination_deg,
        grip: Grip::Force { newtons },
        steer_start_rad: args.steer_deg.to_radians(),
        models,
        arm: args.arm.unwrap_or(ArmMode::Servoed),
        ..TwinConfig::default()
    };
    let start = DriftStart {
        freq_hz: args.freq_hz,
        spin: args.spin,
    };
    let exported = export_model(&config, start, &args.out)?;
    println!("model     {}", exported.xml.display());
    println!("compiled  {}", exported.mjb.display());
    println!(
        "assets    {} textures in {}",
        exported.assets.len(),
        args.out.join("assets").display()
    );
    println!(
        "keyframe  `{DRIFT_START_KEY}`: {object} gripped at {newtons} N, ERM {} Hz {}",
        args.freq_hz,
        format!("{:?}", args.spin).to_lowercase()
    );
    println!(
        "open it:  python3 -c \"import mujoco; m = mujoco.MjModel.from_xml_path('{}'); d = \
         mujoco.MjData(m); mujoco.mj_resetDataKeyframe(m, d, m.key('{DRIFT_START_KEY}').id)\"",
        exported.xml.display()
    );
    Ok(())
}
