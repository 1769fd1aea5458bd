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

/// `vfm rig init` into a fresh folder `name` under the temp dir, with `port` and `camera` set:
/// the rig file's path.
pub fn rig_file(name: &str, port: &str, camera: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("vfm-rig-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args(["rig", "init", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "rig init: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let path = dir.join("rig.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text
        .lines()
        .map(|line| {
            if line.starts_with("port = ") {
                format!("port = {port:?}")
            } else if line.starts_with("camera = ") {
                format!("camera = {camera:?}")
            } else {
                line.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&path, text).unwrap();
    path
}
