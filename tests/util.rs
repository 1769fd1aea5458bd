//! Shared helpers for the integration tests.

use vfm_core::Spin;
use vfm_experiments::drift::{run_drift, DriftRun, DriftSummary};
use vfm_twin::{Grip, SceneKind, TwinConfig};

/// A full-scene disk run at `grip_n`, `inclination_deg`, the ERM at `freq_hz`.
pub fn full_scene(grip_n: f64, inclination_deg: f64) -> TwinConfig {
    TwinConfig {
        scene: SceneKind::Full,
        grip: Grip::Force { newtons: grip_n },
        inclination_deg,
        ..TwinConfig::default()
    }
}

pub fn drift(
    config: TwinConfig,
    freq_hz: f64,
    spin: Spin,
    steer_deg: f64,
    duration_s: f64,
) -> DriftSummary {
    let run = DriftRun {
        freq_hz,
        spin,
        steer_rad: steer_deg.to_radians(),
        duration_s,
        sample_hz: 1000.0,
    };
    run_drift(config, run, |_| {}).expect("twin run")
}

/// Smallest signed difference between two angles (deg).
pub fn angle_diff_deg(a: f64, b: f64) -> f64 {
    (a - b + 540.0).rem_euclid(360.0) - 180.0
}

/// A copy of the repository's models/ in `dir` (to edit a parameter file or an MJCF in a test).
pub fn copy_models(dir: &std::path::Path) {
    copy_tree(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models"),
        dir,
    );
}

fn copy_tree(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}
