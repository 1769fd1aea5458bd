//! The reduced model against MuJoCo's finger scene on fig. 5.4's random-step protocol: mean speed
//! and
//! |yaw rate| per frequency, for one object.
//! `cargo run --release -p vfm-research --example random_step_agreement -- [OBJECT] [STEPS]
//! [FREQS...]` (`VFM_PARAMS=FILE` runs both on another parameter file, `VFM_GRIP_N=1.0` at another
//! grip, `VFM_CAMERA_HZ=29` at another frame rate, `VFM_MODELS=DIR` on a models/ copy, e.g. another
//! timestep)
use vfm_core::{RunSettings, SafeRig};
use vfm_experiments::mechanism::{random_step_velocity, StepProtocol};
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::{Grip, ModelSource, ObjectKind, SceneKind, Twin, TwinConfig};
use vfm_twin::{PoseMode, ReducedRig, TwinRig};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let object: ObjectKind = args.next().unwrap_or_else(|| "disk".into()).parse()?;
    let steps: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(60);
    let freqs: Vec<f64> = args.map(|s| s.parse()).collect::<Result<_, _>>()?;
    let freqs = if freqs.is_empty() {
        vec![150.0, 200.0, 250.0]
    } else {
        freqs
    };
    let models = std::env::var_os("VFM_MODELS")
        .map(|d| ModelSource::Dir(d.into()))
        .unwrap_or_default();
    let source = match std::env::var_os("VFM_PARAMS") {
        Some(path) => models.with_params_file(path.as_ref())?,
        None => models,
    };
    let camera_hz: f64 = std::env::var("VFM_CAMERA_HZ")
        .ok()
        .map(|g| g.parse())
        .transpose()?
        .unwrap_or(30.0);
    let grip_n: f64 = std::env::var("VFM_GRIP_N")
        .ok()
        .map(|g| g.parse())
        .transpose()?
        .unwrap_or(0.5);
    let protocol = vfm_experiments::calibrate::protocol_within_grasp(
        &source,
        object,
        &StepProtocol {
            steps,
            ..StepProtocol::default()
        },
    )?;
    println!("{object}, {steps} random steps, finger scene, {grip_n} N");
    println!("freq_hz,mujoco_mm_s,reduced_mm_s,difference_percent,mujoco_net_mm_s,reduced_net_mm_s,mujoco_yaw_deg_s,reduced_yaw_deg_s");
    for freq_hz in freqs {
        let settings = RunSettings {
            freq_hz,
            ..RunSettings::default()
        };
        let config = TwinConfig {
            scene: SceneKind::Finger,
            object,
            grip: Grip::Force { newtons: grip_n },
            models: source.clone(),
            ..TwinConfig::default()
        };
        let mut twin = SafeRig::new(TwinRig::new(
            Twin::new(config)?,
            PoseMode::Truth,
            camera_hz,
            [0.0, 0.0],
        ));
        let mujoco = random_step_velocity(&mut twin, &protocol, &settings, None)?;
        let params = ReducedParams::from_model(&source, object)?;
        let mut rig = SafeRig::new(ReducedRig::new(
            ReducedModel::new(params, grip_n, 0.0),
            camera_hz,
            [0.0, 0.0],
        ));
        let reduced = random_step_velocity(&mut rig, &protocol, &settings, None)?;
        let (m, r) = (mujoco.velocity_mm_s.mean, reduced.velocity_mm_s.mean);
        println!(
            "{freq_hz},{m:.2},{r:.2},{:+.1},{:.2},{:.2},{:.2},{:.2}",
            (r / m - 1.0) * 100.0,
            mujoco.net_velocity_mm_s.mean,
            reduced.net_velocity_mm_s.mean,
            mujoco.rotation_deg_s.mean,
            reduced.rotation_deg_s.mean
        );
    }
    Ok(())
}
