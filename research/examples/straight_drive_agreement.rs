//! Straight drives (θ fixed, level) on MuJoCo's finger scene against the reduced model, per
//! frequency: where along the frequency axis the two part. `cargo run --release -p vfm-research
//! --example straight_drive_agreement -- OBJECT GRIP_N STEER_DEG FREQS...`
use vfm_core::Spin;
use vfm_experiments::drift::{run_drift, run_drift_reduced, DriftRun, DriftSummary};
use vfm_experiments::velocity::backward_difference_velocities;
use vfm_twin::{Grip, ObjectKind, SceneKind, TwinConfig};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let object: ObjectKind = args.next().unwrap_or_else(|| "disk".into()).parse()?;
    let grip_n: f64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(0.5);
    let steer_deg: f64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(0.0);
    let freqs: Vec<f64> = args.map(|s| s.parse()).collect::<Result<_, _>>()?;
    let start_mm: Vec<f64> = std::env::var("VFM_START_MM")
        .unwrap_or_else(|_| "0,0".into())
        .split(',')
        .map(|v| v.trim().parse())
        .collect::<Result<_, _>>()?;
    let scene = match std::env::var("VFM_SCENE").as_deref() {
        Ok("full") => SceneKind::Full,
        _ => SceneKind::Finger,
    };
    println!("{object}, {grip_n} N, θ {steer_deg}°, {scene:?} scene");
    println!("freq_hz,mujoco_mm_s,reduced_mm_s,difference_percent,mujoco_per_frame_mm_s,reduced_per_frame_mm_s,per_frame_difference_percent");
    for freq_hz in freqs {
        let config = TwinConfig {
            scene,
            object,
            grip: Grip::Force { newtons: grip_n },
            object_start_m: [start_mm[0] * 1e-3, start_mm[1] * 1e-3],
            ..TwinConfig::default()
        };
        let run = DriftRun {
            freq_hz,
            spin: Spin::Ccw,
            steer_rad: steer_deg.to_radians(),
            duration_s: std::env::var("VFM_DURATION_S")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(0.6),
            sample_hz: std::env::var("VFM_SAMPLE_HZ")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(30.0),
        };
        let m = run_drift(config.clone(), run, |_| {})?;
        let r = run_drift_reduced(config, run)?;
        let (mf, rf) = (per_frame_speed(&m), per_frame_speed(&r));
        let (m, r) = (m.speed_mm_s, r.speed_mm_s);
        println!(
            "{freq_hz},{m:.2},{r:.2},{:+.1},{mf:.2},{rf:.2},{:+.1}",
            (r / m - 1.0) * 100.0,
            (rf / mf - 1.0) * 100.0
        );
    }
    Ok(())
}

/// The thesis' estimator on 30 Hz samples: mean per-frame speed past the spin-up (0.3 s).
fn per_frame_speed(run: &DriftSummary) -> f64 {
    let samples: Vec<(f64, Option<[f64; 2]>)> = run
        .trajectory
        .iter()
        .map(|s| (s.t_s, Some([s.x_mm, s.y_mm])))
        .collect();
    let v: Vec<f64> = backward_difference_velocities(&samples)
        .into_iter()
        .filter(|(t, _)| *t > 0.3)
        .map(|(_, v)| v[0].hypot(v[1]))
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}
