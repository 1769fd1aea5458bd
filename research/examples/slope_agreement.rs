//! The disk driven straight uphill for 0.4 s, MuJoCo's finger scene against the reduced model, over
//! a grid of inclinations and grips, with the share of physics steps in which the pad touches the
//! object in each (after a 0.1 s spin-up): where and why the two disagree at light grips. `cargo
//! run --release -p vfm-research --example slope_agreement -- [ANGLES_DEG,..] [GRIPS_N,..]
//! [PARAMS_JSON]` (env `VFM_PAD_CONTACT=exact`: the twin's exact pad contact)
use vfm_core::Spin;
use vfm_experiments::drift::{run_drift_observed, run_drift_reduced, DriftObserver, DriftRun};
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::{Grip, ModelSource, ObjectKind, SceneKind, Twin, TwinConfig};

const SPIN_UP_S: f64 = 0.1;

fn list(arg: Option<String>, default: &[f64]) -> Vec<f64> {
    arg.map(|a| a.split(',').map(|v| v.parse().expect("a number")).collect())
        .unwrap_or_else(|| default.to_vec())
}

/// Counts the physics steps after the spin-up in which the pad-object contact carries force.
#[derive(Default)]
struct PadContact {
    start_s: Option<f64>,
    steps: usize,
    touching: usize,
}

impl PadContact {
    fn share(&self) -> f64 {
        self.touching as f64 / self.steps.max(1) as f64
    }
}

impl DriftObserver for PadContact {
    fn wants_every_step(&self) -> bool {
        true
    }
    fn on_step(&mut self, twin: &Twin) {
        let start = *self.start_s.get_or_insert(twin.sim_time_s());
        if twin.sim_time_s() - start >= SPIN_UP_S {
            self.steps += 1;
            self.touching += usize::from(twin.pad_normal_force_n() > 0.0);
        }
    }
}

fn reduced_pad_contact_share(
    models: &ModelSource,
    grip_n: f64,
    inclination_deg: f64,
    run: &DriftRun,
) -> f64 {
    let params =
        ReducedParams::from_model(models, ObjectKind::Disk).expect("the disk's parameters");
    let mut model = ReducedModel::new(params, grip_n, inclination_deg);
    model.place([0.0, 0.0], run.steer_rad);
    model.set_erm(run.freq_hz, run.spin);
    model.step_n(model.steps_for(SPIN_UP_S));
    let steps = model.steps_for(run.duration_s - SPIN_UP_S);
    let touching = (0..steps).filter(|_| {
        model.step();
        model.pad_normal_n() > 0.0
    });
    touching.count() as f64 / steps.max(1) as f64
}

fn main() {
    let mut args = std::env::args().skip(1);
    let angles = list(args.next(), &[10.0, 25.0, 30.0, 40.0]);
    let grips = list(args.next(), &[0.03, 0.05, 0.1, 0.2, 0.5]);
    let models = match args.next() {
        Some(path) => ModelSource::Embedded
            .with_params_file(path.as_ref())
            .expect("a readable parameter file"),
        None => ModelSource::Embedded,
    };
    println!("inclination_deg,grip_n,mujoco_up_mm_s,reduced_up_mm_s,mujoco_pad_contact_share,reduced_pad_contact_share");
    for &angle in &angles {
        for &grip in &grips {
            let config = TwinConfig {
                scene: SceneKind::Finger,
                pad_contact: vfm_research::pad_contact_from_env(),
                grip: Grip::Force { newtons: grip },
                inclination_deg: angle,
                models: models.clone(),
                ..TwinConfig::default()
            };
            // downhill is +y in frame O: drive along -y
            let run = DriftRun {
                freq_hz: 200.0,
                spin: Spin::Ccw,
                steer_rad: -std::f64::consts::FRAC_PI_2,
                duration_s: 0.4,
                sample_hz: 1000.0,
            };
            let mut contact = PadContact::default();
            let mujoco = run_drift_observed(config.clone(), run, |_| {}, &mut contact);
            let reduced = run_drift_reduced(config, run).expect("the reduced model runs");
            let reduced_share = reduced_pad_contact_share(&models, grip, angle, &run);
            let mujoco_up = match mujoco {
                Ok(m) => format!("{:.2}", -m.mean_velocity_mm_s[1]),
                Err(e) => format!("\"{e}\""),
            };
            println!(
                "{angle},{grip},{mujoco_up},{:.2},{:.3},{reduced_share:.3}",
                -reduced.mean_velocity_mm_s[1],
                contact.share()
            );
        }
    }
}
