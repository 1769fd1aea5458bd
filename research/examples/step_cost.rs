//! Cost of one physics step per scene, with what MuJoCo solves at it (degrees of freedom,
//! constraint rows, solver iterations): `cargo run --release -p vfm-research --example step_cost --
//! [steps]`.
use std::time::Instant;
use vfm_core::Spin;
use vfm_twin::{ArmMode, SceneKind, Twin, TwinConfig};

fn main() -> anyhow::Result<()> {
    let steps: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(20000);
    for (scene, arm) in [
        (SceneKind::Finger, ArmMode::Servoed),
        (SceneKind::Full, ArmMode::Servoed),
        (SceneKind::Full, ArmMode::Fixed),
    ] {
        let mut twin = Twin::new(TwinConfig {
            scene,
            arm,
            ..TwinConfig::default()
        })?;
        twin.set_erm(200.0, Spin::Ccw);
        twin.step_n(twin.steps_for(0.05))?;
        let data = twin.data_mut();
        let (mut nefc, mut iters) = (0usize, 0usize);
        let t = Instant::now();
        for _ in 0..steps {
            data.step();
            nefc += data.ffi().nefc as usize;
            iters += data.ffi().solver_niter[0] as usize;
        }
        let us = t.elapsed().as_secs_f64() * 1e6 / steps as f64;
        println!(
            "{scene:?} {arm:?}: {us:.2} us/step, nv {}, nefc {:.1}, solver iterations {:.2}",
            twin.model().ffi().nv,
            nefc as f64 / steps as f64,
            iters as f64 / steps as f64,
        );
    }
    Ok(())
}
