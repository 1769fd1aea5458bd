//! The `vfm` binary as a user runs it: summaries, JSON fields, clear errors and exit codes.

use std::process::Command;

fn vfm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vfm"))
}

#[test]
fn sim_writes_the_json_summary_users_script_against() {
    let path = std::env::temp_dir().join(format!("vfm-sim-{}.json", std::process::id()));
    let out = vfm()
        .args([
            "sim",
            "--freq-hz",
            "200",
            "--spin",
            "ccw",
            "--steer-deg",
            "30",
            "--grip-n",
            "0.5",
            "--inclination-deg",
            "0",
        ])
        .args(["--object", "disk", "--duration-s", "0.3", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for field in [
        "mean_velocity_mm_s",
        "speed_mm_s",
        "drift_direction_deg",
        "rotation_deg",
        "grip_n",
        "inclination_deg",
        "sim_time_s",
        "wall_time_s",
        "trajectory",
    ] {
        assert!(json.get(field).is_some(), "missing `{field}` in {json}");
    }
    let direction = json["drift_direction_deg"].as_f64().unwrap();
    assert!(
        (direction - 30.0).abs() < 10.0,
        "drift towards {direction}° for θ = 30°"
    );
    assert!(json["trajectory"].as_array().unwrap().len() > 100);
    std::fs::remove_file(path).ok();
}

#[test]
fn bad_input_fails_with_a_clear_message_and_no_output_file() {
    let path = std::env::temp_dir().join(format!("vfm-bad-{}.json", std::process::id()));
    let cases: [(&[&str], &str); 3] = [
        (&["sim", "--object", "spoon"], "unknown object `spoon`"),
        (&["sim", "--freq-hz", "-5"], "--freq-hz must be >= 0"),
        (
            &["sim", "--models", "/nonexistent/models"],
            "cannot read model file",
        ),
    ];
    for (args, message) in cases {
        let out = vfm().args(args).arg("--json").arg(&path).output().unwrap();
        assert!(!out.status.success(), "{args:?} succeeded");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!path.exists(), "{args:?} left an output file");
    }
}

#[test]
fn goto_reports_the_fields_users_script_against() {
    let path = std::env::temp_dir().join(format!("vfm-goto-{}.json", std::process::id()));
    let out = vfm()
        .args(["goto", "--x-mm", "6", "--y-mm", "-4", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for field in [
        "reached",
        "final_error_mm",
        "path_length_mm",
        "orientation_change_deg",
        "time_s",
    ] {
        assert!(json.get(field).is_some(), "missing `{field}`");
    }
    assert_eq!(json["reached"], true);
    // The ERM stops 2 mm from the goal as measured; through the webcam-like camera the final
    // reading carries ~0.5 mm of noise on top (this run: 2.29 mm measured, 1.61 mm true).
    assert!(
        json["final_error_mm"].as_f64().unwrap() < 3.0,
        "{}",
        json["final_error_mm"]
    );
    // The object itself ends within the thesis' 2 mm.
    assert!(
        json["final_true_error_mm"].as_f64().unwrap() < 2.0,
        "{}",
        json["final_true_error_mm"]
    );
    assert_eq!(
        json["safety_events"],
        serde_json::json!([]),
        "tracking must not be lost on the way"
    );
    std::fs::remove_file(path).ok();
}

#[test]
fn rig_commands_fail_clearly_on_bad_input() {
    let cases: [(&[&str], &str); 8] = [
        (&["track", "--path", "zigzag"], "unknown path `zigzag`"),
        (
            &[
                "experiment",
                "goals",
                "--trials",
                "1",
                "--goal-radius-mm",
                "40",
                "--out",
                "/tmp/vfm-never-written",
            ],
            "leave the disk's contact face",
        ),
        (
            &[
                "goto",
                "--x-mm",
                "1",
                "--y-mm",
                "1",
                "--erm-steer-tolerance-deg",
                "0",
            ],
            "--erm-steer-tolerance-deg must be > 0",
        ),
        (
            &["track", "--path", "/nonexistent/path.csv"],
            "cannot read path file",
        ),
        (
            &["goto", "--x-mm", "1", "--y-mm", "1", "--rig", "hardware"],
            "vfm rig init",
        ),
        (
            &[
                "goto",
                "--x-mm",
                "1",
                "--y-mm",
                "1",
                "--rig",
                "/nonexistent/rig.toml",
            ],
            "cannot read it",
        ),
        (
            &["goto", "--x-mm", "1", "--y-mm", "1", "--rig", "twni"],
            "unknown rig `twni`",
        ),
        (
            &["goto", "--x-mm", "1", "--y-mm", "1", "--object", "spoon"],
            "unknown object",
        ),
    ];
    for (args, message) in cases {
        let out = vfm().args(args).output().unwrap();
        assert!(!out.status.success(), "{args:?} succeeded");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
}

/// Without `--grip-n` the grip is the parameter file's `mechanism.grip_preload_n`: the models
/// directory's for `vfm sim`, the `--params` file's for the rig commands.
#[test]
fn the_default_grip_comes_from_the_parameter_file() {
    let dir = std::env::temp_dir().join(format!("vfm-grip-{}", std::process::id()));
    crate::util::copy_models(&dir);
    let params_path = dir.join("vfm/params.json");
    let mut params: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&params_path).unwrap()).unwrap();
    params["mechanism"]["grip_preload_n"]["value"] = 0.8.into();
    std::fs::write(&params_path, params.to_string()).unwrap();
    let json_path = dir.join("sim.json");
    let out = vfm()
        .args([
            "sim",
            "--scene",
            "finger",
            "--freq-hz",
            "0",
            "--duration-s",
            "0.02",
            "--models",
        ])
        .arg(&dir)
        .arg("--json")
        .arg(&json_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    let grip = json["grip_n"].as_f64().unwrap();
    assert!(
        (grip - 0.8).abs() < 0.02,
        "grip {grip} N, the file says 0.8 N"
    );

    // A preload the twin refuses shows that `--params` is where the rig commands take it from.
    params["mechanism"]["grip_preload_n"]["value"] = 25.0.into();
    std::fs::write(&params_path, params.to_string()).unwrap();
    let out = vfm()
        .args([
            "goto", "--x-mm", "1", "--y-mm", "0", "--scene", "finger", "--params",
        ])
        .arg(&params_path)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("grip force 25 N"), "{stderr}");

    // A bad mechanism value in a `--params` file names the field.
    params["mechanism"]["erm_arm_m"]["value"] = "long".into();
    std::fs::write(&params_path, params.to_string()).unwrap();
    let out = vfm()
        .args(["goto", "--x-mm", "1", "--y-mm", "0", "--params"])
        .arg(&params_path)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("mechanism.erm_arm_m"), "{stderr}");
    std::fs::remove_dir_all(dir).ok();
}
