//! Design aid: which ArUco detector parameters find every marker on hard webcam-like frames.
// 6.283 (not TAU) keeps the probe's recorded sample of poses.
#![allow(clippy::approx_constant, clippy::useless_vec)]
use opencv::aruco;
use opencv::core::{Point2f, Vector};
use opencv::prelude::*;
use vfm_twin::camera::{pose_kinematically, TwinCamera};
use vfm_twin::{Twin, TwinConfig};
use vfm_vision::{markers, Degradation};

fn main() -> anyhow::Result<()> {
    let mut twin = Twin::new(TwinConfig::default())?;
    let mut camera = TwinCamera::new(&twin)?;
    let dict = markers::dictionary()?;
    let mut totals = vec![(0usize, 0usize); 6];
    let mut rng = 1u64;
    for trial in 0..400u64 {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = |s: u64, k: u32| ((s >> k) & 0xffff) as f64 / 65535.0;
        let (r, a, yaw, inc) = (
            0.02 * u(rng, 0).sqrt(),
            (u(rng, 16) - 0.5) * 6.283,
            (u(rng, 32) - 0.5) * 6.283,
            30.0 * u(rng, 48),
        );
        let seed = if trial == 0 {
            pose_kinematically(
                &mut twin,
                9.040818675929893,
                -1.371049770724553e-3,
                -2.275551059237157e-3,
                24.298089993477436f64.to_radians(),
            )?;
            1_000_003 + 81
        } else {
            pose_kinematically(&mut twin, inc, r * a.cos(), r * a.sin(), yaw)?;
            77 + trial
        };
        let frame = camera.render(&twin)?;
        let frame = Degradation::WEBCAM.apply(&frame, seed)?;
        let gray = frame.to_gray()?;
        let mut found = [false; 6];
        for v in 0..6 {
            let mut p = aruco::DetectorParameters::create()?;
            p.set_corner_refinement_method(aruco::CORNER_REFINE_SUBPIX);
            p.set_corner_refinement_win_size(3);
            match v {
                1 => p.set_adaptive_thresh_constant(4.0),
                2 => {
                    p.set_adaptive_thresh_win_size_max(33);
                    p.set_adaptive_thresh_win_size_step(5);
                }
                3 => p.set_perspective_remove_ignored_margin_per_cell(0.2),
                4 => {
                    p.set_adaptive_thresh_constant(4.0);
                    p.set_adaptive_thresh_win_size_step(5);
                    p.set_adaptive_thresh_win_size_max(33);
                }
                5 => {
                    p.set_adaptive_thresh_constant(4.0);
                    p.set_adaptive_thresh_win_size_step(4);
                    p.set_error_correction_rate(0.8);
                }
                _ => {}
            }
            let mut corners = Vector::<Vector<Point2f>>::new();
            let mut ids = Vector::<i32>::new();
            let mut rej = Vector::<Vector<Point2f>>::new();
            aruco::detect_markers(&gray, &dict, &mut corners, &mut ids, &p, &mut rej)?;
            let has_ref = ids.iter().any(|i| i == 0);
            if trial == 0 {
                println!("frame 81 variant {v}: ids {:?}", ids.to_vec());
            }
            totals[v].0 += usize::from(!has_ref);
            found[v] = has_ref;
            totals[v].1 += ids.len();
        }
        if !found[0] {
            println!(
                "trial {trial}: v0 missed the reference; v1 {} v2 {} v4 {} v5 {}",
                found[1], found[2], found[4], found[5]
            );
        }
        if !found[1] {
            println!("trial {trial}: v1 missed");
        }
    }
    for (v, t) in totals.iter().enumerate() {
        println!(
            "variant {v}: reference missed {} / 150, markers found {}",
            t.0, t.1
        );
    }
    Ok(())
}
