//! Does tracking noise turn the object on the via-origin legs? Table 5.1 on the MuJoCo twin with its
//! ground-truth poses plus Gaussian noise of σ per axis (and σ_yaw), for several σ: the true
//! orientation change direct and via the origin, and the via-origin cut. The thesis' ArUco was
//! ~1.5 mm / 1° (its Table 5.1 cut 62 %); the twin's webcam pipeline is ~0.15 mm.
//! `-- TRIALS SIGMA_MM...` (default 30 trials, σ 0 0.5 1.0 1.5).
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;

use vfm_core::{
    Clock, Finger, FingerTelemetry, PlanarPose, PoseReading, PoseSource, Rig, RigError,
    RunSettings, Spin,
};
use vfm_experiments::goals::{random_goals, run_goal_trials, Strategy};
use vfm_twin::{PoseMode, Twin, TwinConfig, TwinRig};

/// The twin with noise added to each frame's pose (the same noise for every read of one frame).
struct NoisyPoses {
    inner: TwinRig,
    sigma_m: f64,
    sigma_yaw_rad: f64,
    rng: rand::rngs::StdRng,
    last: Option<(f64, [f64; 3])>,
}

impl Finger for NoisyPoses {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError> {
        self.inner.steer(theta_rad)
    }
    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError> {
        self.inner.set_erm(freq_hz, spin)
    }
    fn stop_erm(&mut self) -> Result<(), RigError> {
        self.inner.stop_erm()
    }
    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError> {
        self.inner.telemetry()
    }
}

impl PoseSource for NoisyPoses {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError> {
        let reading = self.inner.latest_pose()?;
        let PoseReading::Tracked { pose, stamp_s } = reading else {
            return Ok(reading);
        };
        let noise = match self.last {
            Some((s, n)) if s == stamp_s => n,
            _ => {
                let unit = Normal::new(0.0, 1.0).unwrap();
                let n = [
                    unit.sample(&mut self.rng) * self.sigma_m,
                    unit.sample(&mut self.rng) * self.sigma_m,
                    unit.sample(&mut self.rng) * self.sigma_yaw_rad,
                ];
                self.last = Some((stamp_s, n));
                n
            }
        };
        Ok(PoseReading::Tracked {
            pose: PlanarPose {
                x_m: pose.x_m + noise[0],
                y_m: pose.y_m + noise[1],
                yaw_rad: pose.yaw_rad + noise[2],
            },
            stamp_s,
        })
    }
    fn frame_hz(&self) -> f64 {
        self.inner.frame_hz()
    }
    fn sync_frames(&mut self) -> Result<(), RigError> {
        self.inner.sync_frames()
    }
}

impl Clock for NoisyPoses {
    fn now_s(&self) -> f64 {
        self.inner.now_s()
    }
    fn wait_until(&mut self, t_s: f64) -> Result<(), RigError> {
        self.inner.wait_until(t_s)
    }
}

impl Rig for NoisyPoses {
    fn name(&self) -> &'static str {
        "twin-noisy"
    }
    fn true_pose(&self) -> Option<PlanarPose> {
        self.inner.true_pose()
    }
}

fn main() -> anyhow::Result<()> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let trials = args.first().map_or(30, |t| *t as usize);
    let sigmas = if args.len() > 1 {
        args[1..].to_vec()
    } else {
        vec![0.0, 0.5, 1.0, 1.5]
    };
    let goals = random_goals(trials, 1, 0.020);
    println!("sigma_mm,strategy,true_orientation_change_deg_mean,std,reached");
    for sigma_mm in sigmas {
        let rows: Vec<(Strategy, f64, f64, usize)> = [Strategy::Direct, Strategy::ViaOrigin]
            .par_iter()
            .map(|&strategy| {
                let mut rig = NoisyPoses {
                    inner: TwinRig::new(
                        Twin::new(TwinConfig::default()).expect("twin"),
                        PoseMode::Truth,
                        30.0,
                        [0.0, 0.0],
                    ),
                    sigma_m: sigma_mm * 1e-3,
                    // the thesis' 1.5 mm went with 1°
                    sigma_yaw_rad: (sigma_mm / 1.5).to_radians(),
                    rng: rand::rngs::StdRng::seed_from_u64(7),
                    last: None,
                };
                let settings = RunSettings {
                    timeout_s: 15.0,
                    ..RunSettings::default()
                };
                let done = run_goal_trials(
                    &mut rig,
                    strategy,
                    None,
                    &goals,
                    &settings,
                    &mut vfm_core::NullObserver,
                    |_| {},
                )
                .expect("trials");
                let turns: Vec<f64> = done
                    .iter()
                    .map(|t| t.true_orientation_change_deg.unwrap())
                    .collect();
                let n = turns.len() as f64;
                let mean = turns.iter().sum::<f64>() / n;
                let std = (turns.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / n).sqrt();
                (
                    strategy,
                    mean,
                    std,
                    done.iter().filter(|t| t.reached).count(),
                )
            })
            .collect();
        for (strategy, mean, std, reached) in &rows {
            println!("{sigma_mm},{strategy:?},{mean:.3},{std:.3},{reached}/{trials}");
        }
        println!(
            "# sigma {sigma_mm} mm: via the origin cuts the turn by {:.0} %",
            (1.0 - rows[1].1 / rows[0].1) * 100.0
        );
    }
    Ok(())
}
