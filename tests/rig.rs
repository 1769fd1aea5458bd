//! The real rig with one flag: rig files, `vfm rig init`, `vfm rig check`, `vfm virtual-finger`
//! and `vfm track-camera`, driven as a user drives them (the binary, files, a pty, a stream).

use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::{Duration, Instant};

use crate::util::rig_file;

fn vfm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vfm"))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vfm-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn set_field(rig: &Path, field: &str, value: &str) {
    let text = std::fs::read_to_string(rig).unwrap();
    let text: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with(&format!("{field} = ")) {
                format!("{field} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect();
    std::fs::write(rig, text.join("\n")).unwrap();
}

/// Three mistakes in one rig file come back in one message, each naming its field and a fix, and
/// nothing was opened: the port (a plain file here) would have failed as "not a serial port".
#[test]
fn a_rig_file_with_three_mistakes_reports_all_three_before_opening_anything() {
    let rig = rig_file("mistakes", "not-a-port", "rig.toml");
    let not_a_port = rig.parent().unwrap().join("not-a-port");
    std::fs::write(&not_a_port, "").unwrap();
    set_field(&rig, "port", &format!("{:?}", not_a_port.to_str().unwrap()));
    set_field(&rig, "grip_n", "\"half\"");
    set_field(&rig, "object", "\"spoon\"");
    let text = std::fs::read_to_string(&rig).unwrap();
    std::fs::write(
        &rig,
        text.replace("frame_hz = 30.0", "frame_hz = 30.0\ncamera_width = 640"),
    )
    .unwrap();
    let out = vfm()
        .args([
            "goto",
            "--x-mm",
            "5",
            "--y-mm",
            "0",
            "--rig",
            rig.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("3 problems"), "{stderr}");
    for needle in [
        "grip_n: is string, not a number",
        "object: \"spoon\" is not in",
        "camera_width: unknown field",
        "did you mean `camera_width_px`",
    ] {
        assert!(stderr.contains(needle), "missing {needle:?} in:\n{stderr}");
    }
    assert!(
        !stderr.contains("serial") && !stderr.contains("typewriter"),
        "the port was opened: {stderr}"
    );
    assert_eq!(stderr.matches("fix:").count(), 3, "{stderr}");
}

/// Stops the child process when dropped (a failed assertion must not leave it running).
struct Running(Child);

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// From nothing to a goal through the serial path: `rig init`, `virtual-finger` (firmware logic on
/// a pty, the twin as its world, its camera as an MJPEG stream), `rig check` passing every step,
/// then `goto --rig rig.toml` reaching the goal.
#[test]
fn rig_init_virtual_finger_rig_check_and_goto_through_the_serial_path() {
    // (not "rig-path": `rig_file("path", ..)` makes and first removes `vfm-rig-path-<pid>`, which
    // took the virtual finger's info and logs away while it ran)
    let dir = temp_dir("serial-path");
    let info = dir.join("virtual-finger.json");
    // what the virtual finger says, for the failure messages below (why it stopped, if it did)
    let finger_log = dir.join("virtual-finger.log");
    let child = vfm()
        .args([
            "virtual-finger",
            "--camera-addr",
            "127.0.0.1:0",
            "--duration-s",
            "300",
            "--info",
            info.to_str().unwrap(),
        ])
        .stdout(std::fs::File::create(dir.join("virtual-finger.out")).unwrap())
        .stderr(std::fs::File::create(&finger_log).unwrap())
        .spawn()
        .unwrap();
    let finger = std::cell::RefCell::new(Running(child));
    let finger_said = || {
        let status = match finger.borrow_mut().0.try_wait() {
            Ok(Some(status)) => format!("exited ({status})"),
            Ok(None) => "running".to_string(),
            Err(e) => format!("status unknown ({e})"),
        };
        format!(
            "[{status}] {}\n(its stdout) {}",
            std::fs::read_to_string(&finger_log).unwrap_or_default(),
            std::fs::read_to_string(dir.join("virtual-finger.out")).unwrap_or_default()
        )
    };
    let start = Instant::now();
    while !info.exists() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "virtual-finger printed nothing"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&info).unwrap()).unwrap();
    let port = info["port"].as_str().unwrap();
    let camera = info["camera"].as_str().unwrap();
    assert!(port.starts_with("/dev/pts/"), "{port}");
    let rig = rig_file("path", port, camera);
    // The twin behind the stream runs slower than real time on a loaded machine: a rate it keeps.
    set_field(&rig, "frame_hz", "5.0");
    let report = dir.join("check.json");
    let out = vfm()
        .args(["rig", "check", "--rig", rig.to_str().unwrap(), "--json"])
        .arg(&report)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}\nvirtual finger: {}",
        String::from_utf8_lossy(&out.stderr),
        finger_said()
    );
    let steps: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let names: Vec<&str> = steps
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    for step in [
        "port found and free",
        "ping",
        "protocol and firmware",
        "homing",
        "steering",
        "ERM pulse each way",
        "camera opens",
        "intrinsics",
        "reference marker",
        "object markers",
        "inclination",
    ] {
        assert!(names.contains(&step), "no step {step}: {stdout}");
    }
    assert!(
        steps
            .as_array()
            .unwrap()
            .iter()
            .all(|s| s["passed"] == true),
        "{stdout}"
    );

    let json = dir.join("goto.json");
    let out = vfm()
        .args([
            "goto",
            "--x-mm",
            "8",
            "--y-mm",
            "-6",
            // At 5 frames a second the thesis' controller, which stops the ERM on the first frame
            // inside 2 mm, sees the disk move 3.6 mm a frame at 200 Hz, and it coasts on through
            // the camera's delay: final errors of 2.5-2.8 mm in 2 of 8 runs. At 175 Hz (about
            // 9 mm/s) a frame is 1.8 mm, as a user slows the drive for a slow camera.
            "--freq-hz",
            "175",
            "--timeout-s",
            "60",
            "--rig",
        ])
        .arg(&rig)
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}\nvirtual finger: {}",
        String::from_utf8_lossy(&out.stderr),
        finger_said()
    );
    let goto: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(goto["run"]["rig"], "hardware");
    assert_eq!(goto["reached"], true, "{goto}");
    let error = goto["final_error_mm"].as_f64().unwrap();
    eprintln!("through the serial path: final error {error:.3} mm");
    assert!(
        error < 2.0,
        "final error {error} mm; virtual finger: {}",
        finger_said()
    );
    // Every frame carries the finger's telemetry and the link's counters (the same record as the
    // twin's).
    let frame = &goto["run"]["frames"][0];
    assert!(
        frame["link"].is_object() && frame["steer_measured_deg"].is_number(),
        "{frame}"
    );
}

/// `vfm rig check` with the port busy names the process that holds it.
#[test]
fn rig_check_names_the_process_holding_a_busy_port() {
    let mut device = vfm_link::virtual_finger::spawn(Default::default()).unwrap();
    let path = device.path().to_string();
    let _held = vfm_link::Link::open(&path, Default::default()).unwrap();
    drop(device.take_port());
    let rig = rig_file("busy", &path, "rig.toml");
    let out = vfm()
        .args([
            "rig",
            "check",
            "--skip-camera",
            "--rig",
            rig.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("[FAIL] port found and free"), "{stdout}");
    assert!(
        stdout.contains("busy") && stdout.contains(&format!("PID {}", std::process::id())),
        "{stdout}"
    );
    assert!(!stdout.contains("[pass] ping"), "{stdout}");
}

fn read_csv(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

/// `track-camera` on a video the twin rendered (written by OpenCV's own writer, with MuJoCo's
/// pose of every frame) reports every frame, within 0.5 mm mean of the truth.
#[test]
fn track_camera_on_a_rendered_video_of_known_poses_is_within_half_a_millimetre() {
    let dir = temp_dir("track-camera");
    let raw = dir.join("raw");
    let out = vfm()
        .args([
            "camera-check",
            "--frames",
            "40",
            "--seed",
            "21",
            "--save-raw",
        ])
        .arg(&raw)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rig = rig_file("track-camera", "/dev/ttyVFM-not-needed", "0");
    let poses = dir.join("poses");
    let out = vfm()
        .args(["track-camera", "--rig", rig.to_str().unwrap(), "--camera"])
        .arg(raw.join("frames.avi"))
        .arg("--out")
        .arg(&poses)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let truth = read_csv(&raw.join("truth.csv"));
    let measured = read_csv(&poses.join("poses.csv"));
    assert_eq!(measured.len(), truth.len(), "one row per frame");
    let mut errors = Vec::new();
    for (m, t) in measured.iter().zip(&truth) {
        assert_eq!(m["frame"], t["frame"]);
        if m["tracked"] == "true" {
            let f = |r: &std::collections::HashMap<String, String>, k: &str| -> f64 {
                r[k].parse().unwrap()
            };
            errors.push((f(m, "x_mm") - f(t, "x_mm")).hypot(f(m, "y_mm") - f(t, "y_mm")));
        } else {
            assert!(
                !m["not_tracked"].is_empty(),
                "a frame not tracked says why: {m:?}"
            );
        }
    }
    assert!(errors.len() >= 36, "{} of 40 tracked", errors.len());
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    assert!(mean < 0.5, "mean position error {mean:.3} mm");
    // The plane's tilt per frame is the gripper's inclination (0–30° here) within the camera's
    // resolution: the rig check's inclination step rests on it.
    let tilt_errors: Vec<f64> = measured
        .iter()
        .zip(&truth)
        .filter(|(m, _)| !m["plane_tilt_deg"].is_empty())
        .map(|(m, t)| {
            m["plane_tilt_deg"].parse::<f64>().unwrap()
                - t["inclination_deg"].parse::<f64>().unwrap()
        })
        .collect();
    assert!(tilt_errors.len() >= 36);
    let mean_abs = tilt_errors.iter().map(|e| e.abs()).sum::<f64>() / tilt_errors.len() as f64;
    assert!(
        mean_abs < 1.5,
        "plane tilt off the inclination by {mean_abs:.2}° on average"
    );
}

/// `track-camera` on a file OpenCV opens but cannot decode (a corrupt JPEG) stops with an error
/// naming it and writes no pose file.
#[test]
fn track_camera_on_a_corrupt_file_says_so_and_writes_nothing() {
    let dir = temp_dir("track-camera-corrupt");
    let corrupt = dir.join("frame.jpg");
    std::fs::write(&corrupt, b"\xff\xd8 not a JPEG").unwrap();
    let rig = rig_file("track-camera-corrupt", "/dev/ttyVFM-not-needed", "0");
    let poses = dir.join("poses");
    let out = vfm()
        .args(["track-camera", "--rig", rig.to_str().unwrap(), "--camera"])
        .arg(&corrupt)
        .arg("--out")
        .arg(&poses)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("frame.jpg") && stderr.contains("nothing written"),
        "{stderr}"
    );
    assert!(!poses.join("poses.csv").exists() && !poses.join("poses.json").exists());
}

/// The printed sheet is at true scale: its resolution is in the file, ArUco finds the reference
/// and the object's markers in it, and a 12 mm marker spans 12 mm at that resolution.
#[test]
fn rig_init_writes_a_marker_sheet_at_true_scale() {
    let rig = rig_file("sheet", "/dev/ttyACM0", "0");
    let dir = rig.parent().unwrap();
    for name in ["markers.json", "intrinsics.json"] {
        assert!(dir.join(name).exists(), "{name}");
    }
    let sheet = dir.join("markers-disk-300dpi.png");
    let png = std::fs::read(&sheet).unwrap();
    let phys = png
        .windows(4)
        .position(|w| w == b"pHYs")
        .expect("a pHYs chunk");
    let ppm = u32::from_be_bytes(png[phys + 4..phys + 8].try_into().unwrap());
    assert_eq!(ppm, (300.0f64 / 0.0254).round() as u32);
    let frame = vfm_vision::Frame::load(&sheet).unwrap();
    let detector = vfm_vision::MarkerDetector::new(Default::default()).unwrap();
    let found = detector.detect(&frame).unwrap();
    let mut ids: Vec<i32> = found.iter().map(|m| m.id).collect();
    ids.sort();
    assert_eq!(ids, [0, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]);
    let m = found.iter().find(|m| m.id == 10).unwrap();
    let c = m.corners_px;
    let side_px = f64::from((c[1][0] - c[0][0]).hypot(c[1][1] - c[0][1]));
    let side_mm = side_px / ppm as f64 * 1e3;
    assert!(
        (side_mm - 12.0).abs() < 0.15,
        "12 mm marker printed {side_mm:.2} mm"
    );
    // A second init does not overwrite an edited rig file.
    let out = vfm()
        .args(["rig", "init", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--force"));
}
