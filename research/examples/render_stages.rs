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
    Ok(())
}
