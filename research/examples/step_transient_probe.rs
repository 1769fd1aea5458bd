//! Per-frame speed against frames since each random step's θ command, MuJoCo's finger scene beside
//! the reduced model: where in a step the two estimators part. `-- FREQ_HZ STEPS`
use vfm_core::control::RandomStepController;
use vfm_core::{run_controller, Rig, RunSettings, SafeRig};
use vfm_experiments::velocity::backward_difference_velocities;
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::{Grip, ModelSource, ObjectKind, SceneKind, Twin, TwinConfig};
use vfm_twin::{PoseMode, ReducedRig, TwinRig};

fn profile(
    rig: &mut dyn Rig,
    freq_hz: f64,
    steps: usize,
    bins_n: usize,
) -> anyhow::Result<Vec<(f64, f64, f64, usize)>> {
    let mut controller = RandomStepController::new(steps, 0.2, 0.012, 1);
    let settings = RunSettings {
        freq_hz,
        timeout_s: steps as f64 * 0.4 + 1.0,
        erm_steer_tolerance_deg: None,
        ..RunSettings::default()
    };
    let report = run_controller(rig, &mut controller, [0.0, 0.0], &settings, |_| {})?;
    let samples: Vec<(f64, Option<[f64; 2]>)> = report
        .frames
        .iter()
        .map(|f| (f.t_s, f.measured_mm))
        .collect();
    let v = backward_difference_velocities(&samples);
    let mut bins = vec![(0.0, 0.0, 0.0, 0usize); bins_n];
    let mut since = 0usize;
    for k in 1..report.frames.len() {
        since = if (report.frames[k].steer_deg - report.frames[k - 1].steer_deg).abs() > 1e-9 {
            0
        } else {
            since + 1
        };
        if let Some((_, vk)) = v
            .iter()
            .find(|(t, _)| (t - report.frames[k].t_s).abs() < 1e-9)
        {
            if report.frames[k].erm_on && since < bins.len() {
                let th = report.frames[k].steer_deg.to_radians();
                bins[since].0 += vk[0].hypot(vk[1]);
                bins[since].1 += vk[0] * th.cos() + vk[1] * th.sin();
                bins[since].2 += (-vk[0] * th.sin() + vk[1] * th.cos()).abs();
                bins[since].3 += 1;
            }
        }
    }
    Ok(bins)
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let freq_hz: f64 = args
        .first()
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(150.0);
    let steps: usize = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(60);
    let camera_hz: f64 = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(30.0);
    let bins_n = (0.2 * camera_hz).round() as usize + 2;
    let config = TwinConfig {
        scene: SceneKind::Finger,
        object: ObjectKind::Disk,
        grip: Grip::Force { newtons: 0.5 },
        ..TwinConfig::default()
    };
    let mut twin = SafeRig::new(TwinRig::new(
        Twin::new(config)?,
        PoseMode::Truth,
        camera_hz,
        [0.0, 0.0],
    ));
    let m = profile(&mut twin, freq_hz, steps, bins_n)?;
    let params = ReducedParams::from_model(&ModelSource::Embedded, ObjectKind::Disk)?;
    let mut rig = SafeRig::new(ReducedRig::new(
        ReducedModel::new(params, 0.5, 0.0),
        camera_hz,
        [0.0, 0.0],
    ));
    let r = profile(&mut rig, freq_hz, steps, bins_n)?;
    println!("frames_since_step,mujoco_speed,reduced_speed,mujoco_along_theta,reduced_along_theta,mujoco_abs_across,reduced_abs_across,count");
    for (k, (a, b)) in m.iter().zip(&r).enumerate() {
        let (na, nb) = (a.3.max(1) as f64, b.3.max(1) as f64);
        println!(
            "{k},{:.2},{:.2},{:.2},{:.2},{:.2},{:.2},{}",
            a.0 / na,
            b.0 / nb,
            a.1 / na,
            b.1 / nb,
            a.2 / na,
            b.2 / nb,
            a.3
        );
    }
    Ok(())
}
