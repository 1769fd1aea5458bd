//! The shaft's response to a steering step, MuJoCo's finger scene beside the reduced model, ERM on:
//! θ (deg) every 5 ms for 0.25 s after a step of STEP_DEG. `-- FREQ_HZ STEP_DEG`
use vfm_core::{Rig, Spin};
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::{Grip, ModelSource, ObjectKind, SceneKind, Twin, TwinConfig};
use vfm_twin::{PoseMode, ReducedRig, TwinRig};

fn trace(rig: &mut dyn Rig, freq_hz: f64, step_deg: f64) -> anyhow::Result<Vec<(f64, f64)>> {
    rig.set_erm(freq_hz, Spin::Ccw)?;
    let t0 = rig.now_s() + 0.2;
    rig.wait_until(t0)?;
    rig.steer(step_deg.to_radians())?;
    let mut out = Vec::new();
    for i in 0..=50 {
        rig.wait_until(t0 + i as f64 * 0.005)?;
        let p = rig.true_pose().unwrap();
        out.push((
            rig.telemetry()?.steer_rad.to_degrees(),
            p.x_m.hypot(p.y_m) * 1e3,
        ));
    }
    Ok(out)
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let freq_hz: f64 = args
        .first()
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(150.0);
    let step_deg: f64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(90.0);
    let config = TwinConfig {
        scene: SceneKind::Finger,
        object: ObjectKind::Disk,
        grip: Grip::Force { newtons: 0.5 },
        ..TwinConfig::default()
    };
    let mut twin = TwinRig::new(Twin::new(config)?, PoseMode::Truth, 30.0, [0.0, 0.0]);
    let m = trace(&mut twin, freq_hz, step_deg)?;
    let params = ReducedParams::from_model(&ModelSource::Embedded, ObjectKind::Disk)?;
    let mut rig = ReducedRig::new(ReducedModel::new(params, 0.5, 0.0), 30.0, [0.0, 0.0]);
    let r = trace(&mut rig, freq_hz, step_deg)?;
    println!("t_ms,mujoco_theta_deg,reduced_theta_deg,mujoco_dist_mm,reduced_dist_mm");
    for (i, (a, b)) in m.iter().zip(&r).enumerate() {
        println!("{},{:.2},{:.2},{:.3},{:.3}", i * 5, a.0, b.0, a.1, b.1);
    }
    Ok(())
}
