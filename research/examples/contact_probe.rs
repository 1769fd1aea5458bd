//! The pad-object normal force through the ERM's cycle at a grip, MuJoCo's finger scene beside the
//! reduced model: how often the pad lifts off, and what it presses with. `-- FREQ_HZ GRIP_N...`
//! (env `VFM_DURATION_S`, `VFM_MODELS`, `VFM_SCENE=full`, `VFM_PAD_CONTACT=exact`)
use vfm_core::Spin;
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::{Grip, ModelSource, ObjectKind, SceneKind, Twin, TwinConfig};

fn stats(normal: &[f64], x: &[f64], dt: f64) -> String {
    let n = normal.len() as f64;
    let mean = normal.iter().sum::<f64>() / n;
    let off = normal.iter().filter(|&&f| f <= 1e-6).count() as f64 / n;
    let peak = normal.iter().cloned().fold(0.0, f64::max);
    let v = (x[x.len() - 1] - x[0]) / (dt * (x.len() - 1) as f64) * 1e3;
    format!(
        "mean {mean:.3} N, lifted {:.1} % of the time, peak {peak:.2} N, drift {v:.2} mm/s",
        off * 100.0
    )
}

fn main() -> anyhow::Result<()> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let freq_hz = args[0];
    // `VFM_MODELS=DIR` runs MuJoCo on a models/ copy (e.g. another timestep)
    let source = std::env::var_os("VFM_MODELS")
        .map(|d| ModelSource::Dir(d.into()))
        .unwrap_or_default();
    // `VFM_DURATION_S=S` measures over S seconds instead of 0.5
    let duration_s: f64 = std::env::var("VFM_DURATION_S")
        .ok()
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(0.5);
    let scene = match std::env::var("VFM_SCENE").as_deref() {
        Ok("full") => SceneKind::Full,
        _ => SceneKind::Finger,
    };
    let pad_contact = vfm_research::pad_contact_from_env();
    for &grip_n in &args[1..] {
        let config = TwinConfig {
            scene,
            pad_contact,
            grip: Grip::Force { newtons: grip_n },
            models: source.clone(),
            ..TwinConfig::default()
        };
        let mut twin = Twin::new(config)?;
        twin.set_erm(freq_hz, Spin::Ccw);
        twin.step_n(twin.steps_for(0.3))?;
        let (mut fm, mut xm) = (Vec::new(), Vec::new());
        for _ in 0..twin.steps_for(duration_s) {
            twin.step_n(1)?;
            fm.push(twin.pad_normal_force_n());
            xm.push(twin.object_pose_o().x_m);
        }
        let p = ReducedParams::from_model(&ModelSource::Embedded, ObjectKind::Disk)?;
        let mut r = ReducedModel::new(p, grip_n, 0.0);
        r.set_erm(freq_hz, Spin::Ccw);
        r.step_n(r.steps_for(0.3));
        let (mut fr, mut xr) = (Vec::new(), Vec::new());
        for _ in 0..r.steps_for(duration_s) {
            r.step_n(1);
            fr.push(r.pad_normal_n());
            xr.push(r.object_pose().x_m);
        }
        println!(
            "{freq_hz} Hz, {grip_n} N\n  MuJoCo:  {}\n  reduced: {}",
            stats(&fm, &xm, twin.timestep_s()),
            stats(&fr, &xr, r.timestep_s())
        );
    }
    Ok(())
}
