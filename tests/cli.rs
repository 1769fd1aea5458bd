//! The `vfm` binary as a user runs it: summaries, JSON fields, clear errors and exit codes.

use std::process::Command;

fn vfm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vfm"))
}

/// `vfm sim ARGS --json FILE`, which must succeed: the JSON it wrote.
fn sim_json(name: &str, args: &[&str]) -> serde_json::Value {
    let path = std::env::temp_dir().join(format!("vfm-{name}-{}.json", std::process::id()));
    let out = vfm()
        .arg("sim")
        .args(args)
        .arg("--json")
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    std::fs::remove_file(path).ok();
    json
}

#[test]
fn sim_writes_the_json_summary_users_script_against() {
    let json = sim_json(
        "sim",
        &[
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
            "--object",
            "disk",
            "--duration-s",
            "0.3",
        ],
    );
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
    assert_eq!(json["pad_contact"], "mujoco");
}

#[test]
fn sim_with_the_exact_pad_contact_records_it_and_the_pad_never_leaves_the_disk() {
    let json = sim_json(
        "sim-exact",
        &[
            "--pad-contact",
            "exact",
            "--duration-s",
            "0.3",
            "--scene",
            "finger",
        ],
    );
    assert_eq!(json["pad_contact"], "exact");
    assert_eq!(json["pad_open_fraction"].as_f64(), Some(0.0));
    assert!(json["speed_mm_s"].as_f64().unwrap() > 10.0, "{json}");
}

#[test]
fn bad_input_fails_with_a_clear_message_and_no_output_file() {
    let path = std::env::temp_dir().join(format!("vfm-bad-{}.json", std::process::id()));
    let cases: [(&[&str], &str); 3] = [
        (&["sim", "--object", "spoon"], "unknown object `spoon`"),
        (
            &["sim", "--freq-hz", "-5"],
            "--freq-hz must be 0 (off) or 50..300 Hz",
        ),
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
    // The webcam-like camera delivers each frame one frame after taking it, and every record
    // says so.
    let frames = json["run"]["frames"].as_array().expect("frames");
    for f in frames.iter().skip(1) {
        let latency = f["pose_latency_ms"].as_f64().unwrap();
        assert!((latency - 1e3 / 30.0).abs() < 0.05, "latency {latency} ms");
        // what the tracker saw in that frame: the ids, and the fit where it gave a pose
        let markers = &f["markers"];
        assert!(
            markers["ids"].as_array().is_some_and(|ids| !ids.is_empty()),
            "{f}"
        );
        assert_eq!(
            markers["residual_mm"].is_number(),
            f["measured_mm"].is_array(),
            "{f}"
        );
    }
    std::fs::remove_file(path).ok();
}

/// `vfm goto --phi-deg` (beyond the thesis): the object is turned as well, and the JSON says by how
/// much it ended off the orientation asked for.
#[test]
fn goto_with_an_orientation_reports_its_final_orientation_error() {
    let path = std::env::temp_dir().join(format!("vfm-goto-phi-{}.json", std::process::id()));
    let out = vfm()
        .args([
            "goto",
            "--x-mm",
            "-6",
            "--y-mm",
            "5",
            "--phi-deg",
            "-25",
            "--pose",
            "truth",
            "--json",
        ])
        .arg(&path)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("orientation error"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(json["goal_phi_deg"], -25.0);
    assert_eq!(json["reached"], true);
    let orientation = json["final_orientation_error_deg"].as_f64().unwrap();
    let position = json["final_error_mm"].as_f64().unwrap();
    assert!(
        orientation <= 3.0 && position <= 2.0,
        "{orientation}° {position} mm"
    );
    assert!(json["final_true_orientation_error_deg"].is_number());
    // the object was turned, not left as it started
    let last_yaw = json["run"]["final_true_yaw_deg"].as_f64().unwrap();
    assert!((last_yaw + 25.0).abs() <= 3.0, "{last_yaw}");
    std::fs::remove_file(path).ok();
}

#[test]
fn rig_commands_fail_clearly_on_bad_input() {
    let far_path = std::env::temp_dir().join(format!("vfm-far-path-{}.csv", std::process::id()));
    std::fs::write(&far_path, "x_mm,y_mm\n0,0\n100,0\n").unwrap();
    let far_path = far_path.to_str().unwrap();
    let cases: [(&[&str], &str); 14] = [
        (&["track", "--path", "zigzag"], "unknown path `zigzag`"),
        (
            &[
                "goto",
                "--x-mm",
                "1",
                "--y-mm",
                "1",
                "--model",
                "reduced",
                "--pad-contact",
                "exact",
            ],
            "--pad-contact set the MuJoCo twin's camera and scene",
        ),
        (
            &["goto", "--x-mm", "nan", "--y-mm", "0"],
            "the goal (NaN, 0) mm is not a finite point",
        ),
        (
            &["goto", "--x-mm", "40", "--y-mm", "0"],
            "beyond the disk's reach",
        ),
        (
            &["track", "--path", far_path],
            "(point 2) (100.0, 0.0) mm is 100.0 mm from O, beyond the disk's reach",
        ),
        (
            &[
                "export-model",
                "--scene",
                "finger",
                "--arm",
                "fixed",
                "--out",
                "/tmp/vfm-never-written",
            ],
            "the finger scene has no arm",
        ),
        (
            &[
                "goto", "--x-mm", "1", "--y-mm", "1", "--view", "--arm", "fixed",
            ],
            "--view tilts the arm live",
        ),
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

/// What the finger would refuse, or a flag would silently ignore, is refused before anything runs
/// (exit 1 or 2 with the reason, no output file): frequencies outside the ERM's range, negative
/// numbers answered as values, the twin's flags on a real rig, the camera's on the reduced model.
#[test]
fn nonsense_is_refused_before_anything_runs() {
    let json = std::env::temp_dir().join(format!("vfm-nonsense-{}.json", std::process::id()));
    let rig = crate::util::rig_file("nonsense", "/dev/null", "rig.toml");
    let rig = rig.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["sim", "--freq-hz", "1e9"],
            "50..300 Hz, the finger's ERM range (got 1000000000)",
        ),
        (
            vec!["sim", "--freq-hz", "20"],
            "the finger's ERM range (got 20)",
        ),
        (
            vec!["goto", "--x-mm", "5", "--y-mm", "0", "--freq-hz", "400"],
            "got 400",
        ),
        (
            vec!["experiment", "frequency", "--freqs", "100,1000"],
            "got 1000",
        ),
        (vec!["sim", "--duration-s", "-1"], "must be > 0"),
        (
            vec!["sim", "--steer-deg", "400"],
            "the finger's steering range (got 400)",
        ),
        (
            vec!["view", "--duration-s", "-1"],
            "--duration-s must be > 0 (got -1)",
        ),
        (
            vec![
                "goto", "--x-mm", "5", "--y-mm", "0", "--rig", rig, "--scene", "finger",
            ],
            "--scene set the twin, which the real rig does not run",
        ),
        (
            vec![
                "goto", "--x-mm", "5", "--y-mm", "0", "--rig", rig, "--pose", "truth",
            ],
            "--pose set the twin",
        ),
        (
            vec![
                "goto",
                "--x-mm",
                "5",
                "--y-mm",
                "0",
                "--model",
                "reduced",
                "--realism",
                "clean",
            ],
            "--realism set the MuJoCo twin's camera",
        ),
        (
            vec![
                "goto", "--x-mm", "5", "--y-mm", "0", "--model", "reduced", "--view",
            ],
            "--view shows the MuJoCo twin",
        ),
        (
            vec!["goto", "--x-mm", "5", "--y-mm", "0", "--duty-cycle", "0"],
            "ERM duty cycle 0 is outside (0, 1]",
        ),
        (
            vec![
                "goto",
                "--x-mm",
                "5",
                "--y-mm",
                "0",
                "--duty-cycle",
                "0.5",
                "--pulse-period-ms",
                "5000",
            ],
            "pulse period 5000 ms is outside 10..1000 ms",
        ),
        (
            vec![
                "goto",
                "--x-mm",
                "5",
                "--y-mm",
                "0",
                "--duty-cycle",
                "0.5",
                "--model",
                "reduced",
            ],
            "the reduced model's ERM cannot pulse",
        ),
        (
            vec![
                "goto",
                "--x-mm",
                "5",
                "--y-mm",
                "0",
                "--phi-deg",
                "30",
                "--via-origin",
            ],
            "cannot be used with",
        ),
        (
            vec!["experiment", "full-state", "--orbit-radius-mm", "40"],
            "--orbit-radius-mm 40 is outside 0..27.3 mm",
        ),
        (
            vec![
                "goto",
                "--x-mm",
                "5",
                "--y-mm",
                "0",
                "--pose-noise-mm",
                "1.5",
            ],
            "add noise to --pose truth",
        ),
        (
            vec![
                "goto",
                "--x-mm",
                "5",
                "--y-mm",
                "0",
                "--pose",
                "truth",
                "--pose-noise-mm",
                "-1",
            ],
            "pose noise must be finite and >= 0",
        ),
    ];
    for (args, message) in cases {
        let mut command = vfm();
        command.args(&args);
        if args[0] != "view" {
            command.arg("--json").arg(&json);
        }
        let out = command.output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            matches!(out.status.code(), Some(1) | Some(2)),
            "{args:?}: exit {:?}, {stderr}",
            out.status.code()
        );
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!json.exists(), "{args:?} left an output file");
    }
}

/// A goal not reached (or a path not completed) is not a success: exit code 3, with the JSON
/// written and saying so.
#[test]
fn goto_that_does_not_reach_its_goal_exits_3_with_its_json() {
    let json = std::env::temp_dir().join(format!("vfm-unreached-{}.json", std::process::id()));
    let out = vfm()
        .args(["goto", "--x-mm", "15", "--y-mm", "0", "--pose", "truth"])
        .args(["--model", "reduced", "--timeout-s", "0.2", "--json"])
        .arg(&json)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("was not reached"), "{stderr}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["reached"], false);
    std::fs::remove_file(&json).ok();
}

/// Outputs go where the user pointed: a FIFO stays a FIFO (its reader gets the JSON), a symlink
/// stays a link (its target gets the JSON), a directory is refused naming it, and no temporary file
/// is left behind in any case.
#[test]
fn json_outputs_respect_fifos_symlinks_and_directories() {
    let dir = std::env::temp_dir().join(format!("vfm-outputs-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    let sim = |json: &std::path::Path| {
        vfm()
            .args(["sim", "--scene", "finger", "--duration-s", "0.05", "--json"])
            .arg(json)
            .output()
            .unwrap()
    };
    // FIFO: read it while vfm writes
    let fifo = dir.join("fifo.json");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = sim(&fifo);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = reader.join().unwrap();
    assert!(text.contains("speed_mm_s"), "the FIFO's reader got: {text}");
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    // symlink
    let target = dir.join("target.json");
    std::fs::write(&target, "old").unwrap();
    let link = dir.join("link.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    assert!(sim(&link).status.success());
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read_to_string(&target)
        .unwrap()
        .contains("speed_mm_s"));
    // directory
    let folder = dir.join("folder");
    std::fs::create_dir_all(&folder).unwrap();
    let out = sim(&folder);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("is a directory"),
        "{stderr}"
    );
    assert!(stderr.contains(folder.to_str().unwrap()), "{stderr}");
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        names.iter().all(|n| !n.contains("partial")),
        "temporary files left: {names:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A run at one inclination welds the arm at its pose unless told otherwise, and Table 5.1 says
/// which arm it ran on.
#[test]
fn table_5_1_runs_on_the_welded_arm_by_default_and_says_so() {
    let out = std::env::temp_dir().join(format!("vfm-arm-{}", std::process::id()));
    for (flags, arm) in [(&[][..], "fixed"), (&["--arm", "servoed"][..], "servoed")] {
        std::fs::remove_dir_all(&out).ok();
        let run = vfm()
            .args(["experiment", "goals", "--trials", "1", "--pose", "truth"])
            .args(flags)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let results: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap())
                .unwrap();
        assert_eq!(results["arm"], arm);
        let report = std::fs::read_to_string(out.join("report.md")).unwrap();
        assert!(report.contains(&format!("arm `{arm}`")), "{report}");
    }
    std::fs::remove_dir_all(&out).ok();
}

/// An experiment whose output folder cannot be written fails at once, not after its trials.
#[test]
fn experiment_with_an_unwritable_out_fails_before_it_runs() {
    let file = std::env::temp_dir().join(format!("vfm-not-a-dir-{}", std::process::id()));
    std::fs::write(&file, "").unwrap();
    let out = vfm()
        .args(["experiment", "goals", "--trials", "100", "--out"])
        .arg(file.join("results"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    // the folder check's own message: it failed before the first trial, not when writing
    assert!(
        stderr.contains("cannot create the output folder"),
        "{stderr}"
    );
    std::fs::remove_file(&file).ok();
}

/// A long experiment keeps what it measured when it is stopped part-way: each trial's row is in
/// `trials-so-far.csv` as it finishes (Ctrl-C here), and a complete run replaces it by trials.csv.
#[test]
fn an_experiment_stopped_part_way_keeps_its_rows() {
    let out = std::env::temp_dir().join(format!("vfm-so-far-{}", std::process::id()));
    std::fs::remove_dir_all(&out).ok();
    let child = vfm()
        .args([
            "experiment",
            "goals",
            "--trials",
            "100",
            "--pose",
            "truth",
            "--out",
        ])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let so_far = out.join("trials-so-far.csv");
    let rows = || {
        std::fs::read_to_string(&so_far)
            .map(|t| t.lines().count().saturating_sub(1))
            .unwrap_or(0)
    };
    let mut waited = 0;
    while rows() < 2 && waited < 600 {
        std::thread::sleep(std::time::Duration::from_millis(100));
        waited += 1;
    }
    assert!(rows() >= 2, "no rows after {} s", waited / 10);
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let ended = child.wait_with_output().unwrap();
    assert!(!ended.status.success(), "a stopped run is not a success");
    let kept = rows();
    assert!(kept >= 2, "{kept} rows kept");
    assert!(
        !out.join("trials.csv").exists(),
        "no complete table from a stopped run"
    );
    std::fs::remove_dir_all(&out).ok();
}

/// `vfm bench --json` says where and from what it ran (figures of different machines or builds do
/// not compare), and `--camera` breaks one camera frame into its stages, which add up.
#[test]
fn bench_records_its_machine_and_commit_and_the_camera_frames_stages() {
    let json = std::env::temp_dir().join(format!("vfm-bench-{}.json", std::process::id()));
    let out = vfm()
        .args([
            "bench",
            "--duration-s",
            "0.05",
            "--repeats",
            "1",
            "--camera",
            "--json",
        ])
        .arg(&json)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bench: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let machine = &bench["machine"];
    let commit = machine["commit"].as_str().unwrap();
    assert!(
        commit == "unknown" || commit.len() >= 12,
        "commit {commit:?}"
    );
    assert!(machine["cores"].as_u64().unwrap() >= 1, "{machine}");
    assert!(
        machine["date"].as_str().unwrap().starts_with("20"),
        "{machine}"
    );
    let camera = &bench["camera"];
    let stage = |name: &str| camera[name].as_f64().unwrap();
    let sum = stage("render_ms") + stage("degrade_ms") + stage("detect_ms") + stage("fit_ms");
    assert!(
        (sum - stage("total_ms")).abs() < 0.05 * stage("total_ms"),
        "stages {sum:.2} ms against a total of {:.2} ms: {camera}",
        stage("total_ms")
    );
    assert!(stage("position_error_mean_mm") < 0.5, "{camera}");
    // the closed loop three ways, each a cost per simulated second, and the camera's share of it
    let closed = &bench["closed_loop"];
    let per_s = |name: &str| closed[name].as_f64().unwrap();
    for name in [
        "truth_s_per_s",
        "camera_one_thread_s_per_s",
        "camera_two_threads_s_per_s",
    ] {
        assert!(per_s(name) > 0.0, "{closed}");
    }
    assert!(
        (per_s("camera_cost_one_thread")
            - (per_s("camera_one_thread_s_per_s") / per_s("truth_s_per_s") - 1.0))
            .abs()
            < 1e-9,
        "{closed}"
    );
    std::fs::remove_file(&json).ok();
}
