//! Time of one overhead-camera frame on this machine (ms per frame): the whole frame and the
//! tracking window (`TwinCamera::render` and `render_tracking`), back to back and after a pose
//! change. `cargo run --release -p vfm-research --example render_stages -- [frames]`.
use std::time::Instant;
use vfm_twin::camera::{pose_kinematically, TwinCamera};
use vfm_twin::{Twin, TwinConfig};

fn main() -> anyhow::Result<()> {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(60);
    let mut twin = Twin::new(TwinConfig::default())?;
    let mut camera = TwinCamera::new(&twin)?;
    pose_kinematically(&mut twin, 0.0, 0.0, 0.0, 0.0)?;
    for tracking in [false, true] {
        let render = |camera: &mut TwinCamera, twin: &Twin| {
            if tracking {
                camera.render_tracking(twin)
            } else {
                camera.render(twin)
            }
        };
        let frame = render(&mut camera, &twin)?;
        let t = Instant::now();
        for _ in 0..n {
            render(&mut camera, &twin)?;
        }
        let back_to_back = t.elapsed().as_secs_f64() * 1e3 / n as f64;
        let mut total = 0.0;
        for k in 0..n {
            pose_kinematically(&mut twin, 0.0, 1e-3 * (k % 10) as f64, 0.0, 0.01 * k as f64)?;
            let t = Instant::now();
            render(&mut camera, &twin)?;
            total += t.elapsed().as_secs_f64();
        }
        println!(
            "{} ({}x{}): {back_to_back:.2} ms back to back, {:.2} ms after a pose change",
            if tracking {
                "tracking window"
            } else {
                "whole frame"
            },
            frame.width,
            frame.height,
            total * 1e3 / n as f64
        );
    }
    // the camera check's random poses (inclination 0-30°, within 20 mm of O): the slowest
    // frames are the window renderer's re-makes
    let mut times = Vec::new();
    let mut state = 12345u64;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..n {
        let (inc, r, a, yaw) = (
            30.0 * uniform(),
            0.02 * uniform().sqrt(),
            std::f64::consts::TAU * uniform(),
            std::f64::consts::TAU * uniform(),
        );
        pose_kinematically(&mut twin, inc, r * a.cos(), r * a.sin(), yaw)?;
        let t = Instant::now();
        let frame = camera.render_tracking(&twin)?;
        times.push((t.elapsed().as_secs_f64() * 1e3, frame.width, frame.height));
    }
    let mean = times.iter().map(|t| t.0).sum::<f64>() / n as f64;
    let mut sorted: Vec<f64> = times.iter().map(|t| t.0).collect();
    sorted.sort_by(f64::total_cmp);
    println!(
        "random poses: mean {mean:.2} ms, median {:.2}, slowest {:?}, last size {}x{}",
        sorted[n / 2],
        &sorted[n.saturating_sub(4)..],
        times[n - 1].1,
        times[n - 1].2
    );
    Ok(())
}
