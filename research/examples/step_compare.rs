//! The random steps one by one, MuJoCo's finger scene beside the reduced model (disk, 0.5 N, 150
//! Hz, the same seed): each step's θ, the shaft's turn into it, where it started and how far the
//! disk moved in it. `cargo run --release -p vfm-research --example step_compare`
#![allow(clippy::type_complexity)] // a probe: its tuples are read once, where they are made
use vfm_core::control::RandomStepController;
use vfm_core::{run_controller, Rig, RunSettings, SafeRig};
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::{Grip, ModelSource, ObjectKind, SceneKind, Twin, TwinConfig};
use vfm_twin::{PoseMode, ReducedRig, TwinRig};

/// per step: (commanded θ deg, start position, per-frame speeds along θ in the step's frames 3..5)
fn steps(
    rig: &mut dyn Rig,
    freq_hz: f64,
    n: usize,
) -> anyhow::Result<Vec<(f64, [f64; 2], [f64; 2], f64)>> {
    let mut controller = RandomStepController::new(n, 0.2, 0.012, 1);
    let settings = RunSettings {
        freq_hz,
        timeout_s: n as f64 * 0.4 + 1.0,
        erm_steer_tolerance_deg: None,
        ..RunSettings::default()
    };
    let report = run_controller(rig, &mut controller, [0.0, 0.0], &settings, |_| {})?;
    let f = &report.frames;
    let mut out = Vec::new();
    let mut k = 1;
    while k < f.len() {
        let mut e = k;
        while e + 1 < f.len() && f[e + 1].steer_deg == f[k].steer_deg {
            e += 1;
        }
        if f[k].erm_on {
            let (a, b) = (f[k].measured_mm.unwrap(), f[e].measured_mm.unwrap());
            let prev = f[k - 1].steer_deg;
            out.push((
                f[k].steer_deg,
                a,
                [b[0] - a[0], b[1] - a[1]],
                (f[k].steer_deg - prev + 540.0) % 360.0 - 180.0,
            ));
        }
        k = e + 1;
    }
    Ok(out)
}

fn main() -> anyhow::Result<()> {
    let config = TwinConfig {
        scene: SceneKind::Finger,
        object: ObjectKind::Disk,
        grip: Grip::Force { newtons: 0.5 },
        ..TwinConfig::default()
    };
    let mut twin = SafeRig::new(TwinRig::new(
        Twin::new(config)?,
        PoseMode::Truth,
        30.0,
        [0.0, 0.0],
    ));
    let m = steps(&mut twin, 150.0, 40)?;
    let params = ReducedParams::from_model(&ModelSource::Embedded, ObjectKind::Disk)?;
    let mut rig = SafeRig::new(ReducedRig::new(
        ReducedModel::new(params, 0.5, 0.0),
        30.0,
        [0.0, 0.0],
    ));
    let r = steps(&mut rig, 150.0, 40)?;
    println!("theta_deg,turn_deg,start_mujoco_mm,start_reduced_mm,net_mujoco_mm,net_reduced_mm");
    for (a, b) in m.iter().zip(&r) {
        println!(
            "{:.0},{:.0},({:.1} {:.1}),({:.1} {:.1}),{:.3},{:.3}",
            a.0,
            a.3,
            a.1[0],
            a.1[1],
            b.1[0],
            b.1[1],
            a.2[0].hypot(a.2[1]),
            b.2[0].hypot(b.2[1])
        );
    }
    Ok(())
}
