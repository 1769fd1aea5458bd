//! Does tracking noise turn the object on the via-origin legs? Table 5.1 on the MuJoCo twin with its
//! ground-truth poses plus Gaussian noise of σ per axis (and σ_yaw), for several σ: the true
//! orientation change direct and via the origin, and the via-origin cut. The thesis' ArUco was
//! ~1.5 mm / 1° (its Table 5.1 cut 62 %); the twin's webcam pipeline is ~0.15 mm.
//! `-- TRIALS SIGMA_MM...` (default 30 trials, σ 0 0.5 1.0 1.5).
use rayon::prelude::*;

use vfm_core::RunSettings;
use vfm_experiments::goals::{random_goals, run_goal_trials, Strategy};
use vfm_twin::{PoseMode, Twin, TwinConfig, TwinRig};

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
                // the twin's own pose noise (`--pose truth --pose-noise-mm`); the thesis' 1.5 mm
                // went with 1°
                let mut rig = TwinRig::new(
                    Twin::new(TwinConfig::default()).expect("twin"),
                    PoseMode::Truth,
                    30.0,
                    [0.0, 0.0],
                )
                .with_truth_noise(sigma_mm, sigma_mm / 1.5, 7)
                .expect("truth poses take noise");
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
