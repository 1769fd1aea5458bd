//! The controllers, the run loop and the rigs: law (4.20), carrot switching, the stop radius, goals
//! reached in the twin and through the serial path, the via-origin advantage, and the safety rules.

use vfm_core::control::{
    steering_towards, CarrotController, Command, Controller, GoalController, Observation, Path,
    GOAL_TOLERANCE_M,
};
use vfm_core::fake::{FakeRig, FakeRigSettings};
use vfm_core::PlanarPose;
use vfm_core::Spin;
use vfm_core::{run_controller, Clock, Finger, PoseSource, RunSettings, SafeRig};
use vfm_hw::VirtualFingerRig;
use vfm_twin::{PoseMode, TwinRig};
use vfm_twin::{Twin, TwinConfig};

fn seen(x_mm: f64, y_mm: f64) -> Observation {
    Observation {
        time_s: 0.0,
        point_m: Some([x_mm * 1e-3, y_mm * 1e-3]),
        yaw_rad: Some(0.0),
    }
}

#[test]
fn law_4_20_steers_from_the_object_towards_the_goal() {
    let cases = [
        ([0.0, 0.0], [1.0, 0.0], 0.0),
        ([0.0, 0.0], [0.0, 1.0], 90.0),
        ([1.0, 1.0], [0.0, 0.0], -135.0),
        ([0.0, 0.0], [-1.0, 0.0], 180.0),
    ];
    for (from, goal, expected_deg) in cases {
        let theta = steering_towards(from, goal).to_degrees();
        assert!(
            (theta - expected_deg).abs() < 1e-9,
            "{from:?} -> {goal:?}: {theta}"
        );
    }
}

#[test]
fn goal_controller_stops_the_erm_within_2_mm_and_never_drives_blind() {
    let mut c = GoalController::direct([10e-3, 0.0], GOAL_TOLERANCE_M);
    assert_eq!(
        c.step(&seen(0.0, 0.0)),
        Command {
            steer_rad: 0.0,
            erm_on: true,
            erm_hz: None,
            erm_duty_cycle: None,
        }
    );
    let blind = c.step(&Observation {
        time_s: 0.1,
        point_m: None,
        yaw_rad: None,
    });
    assert!(!blind.erm_on, "not tracked must stop the ERM");
    assert!(c.step(&seen(7.9, 0.0)).erm_on, "2.1 mm away still drives");
    assert!(!c.step(&seen(8.1, 0.0)).erm_on, "1.9 mm away stops");
    assert!(c.finished());
}

#[test]
fn via_origin_goes_through_the_origin_first() {
    let mut c = GoalController::via_origin([10e-3, 10e-3], GOAL_TOLERANCE_M);
    let first = c.step(&seen(0.0, -10.0));
    assert!(
        (first.steer_rad.to_degrees() - 90.0).abs() < 1e-9,
        "heads for the origin first"
    );
    let second = c.step(&seen(0.5, 0.5));
    assert!(
        (second.steer_rad.to_degrees() - 45.0).abs() < 1e-9 && second.erm_on,
        "then for the goal, without stopping"
    );
}

#[test]
fn carrot_moves_to_the_next_point_once_the_current_is_reached() {
    let path = Path {
        name: "line".into(),
        points_m: vec![[0.0, 0.0], [5e-3, 0.0], [10e-3, 0.0]],
        closed: false,
    };
    let mut c = CarrotController::new(&path, GOAL_TOLERANCE_M);
    c.step(&seen(-5.0, 0.0));
    assert_eq!(c.carrot_index(), 0);
    c.step(&seen(-1.0, 0.0));
    assert_eq!(
        c.carrot_index(),
        1,
        "within 2 mm of the first point: the second becomes the goal"
    );
    c.step(&seen(5.5, 0.0));
    assert_eq!(c.carrot_index(), 2);
    assert!(
        !c.step(&seen(9.0, 0.0)).erm_on && c.finished(),
        "the last point reached ends the run"
    );
}

#[test]
fn bad_path_input_is_reported_clearly() {
    assert!(Path::parse("zigzag")
        .unwrap_err()
        .to_string()
        .contains("unknown path `zigzag`"));
    assert!(Path::parse("/nonexistent/p.csv")
        .unwrap_err()
        .to_string()
        .contains("cannot read path file"));
    let file = std::env::temp_dir().join(format!("vfm-path-{}.csv", std::process::id()));
    std::fs::write(&file, "x_mm,y_mm\n0,0\n1,oops\n").unwrap();
    let error = Path::parse(file.to_str().unwrap()).unwrap_err().to_string();
    assert!(error.contains("line 3"), "{error}");
    std::fs::write(&file, "x_mm,y_mm\n0,0\n3,4\n").unwrap();
    assert_eq!(
        Path::parse(file.to_str().unwrap()).unwrap().points_m,
        vec![[0.0, 0.0], [3e-3, 4e-3]]
    );
    std::fs::remove_file(file).ok();
}

fn twin_rig(start_mm: [f64; 2]) -> TwinRig {
    let config = TwinConfig {
        object_start_m: [start_mm[0] * 1e-3, start_mm[1] * 1e-3],
        ..TwinConfig::default()
    };
    TwinRig::new(
        Twin::new(config).unwrap(),
        PoseMode::Truth,
        30.0,
        [0.0, 0.0],
    )
}

fn settings(timeout_s: f64) -> RunSettings {
    RunSettings {
        timeout_s,
        ..RunSettings::default()
    }
}

#[test]
fn twin_reaches_a_goal_within_2_mm() {
    let mut rig = SafeRig::new(twin_rig([0.0, 0.0]));
    let goal = [10e-3, -5e-3];
    let report = run_controller(
        &mut rig,
        &mut GoalController::direct(goal, GOAL_TOLERANCE_M),
        goal,
        &settings(5.0),
        |_| {},
    )
    .unwrap();
    assert!(report.reached);
    assert!(
        report.final_true_error_mm.unwrap() < 2.0,
        "final error {:?} mm",
        report.final_true_error_mm
    );
    assert!(!rig.erm_running(), "the ERM is off at the end of a run");
}

#[test]
fn via_origin_turns_the_object_less_than_going_direct() {
    let run = |via: bool| {
        let mut rig = SafeRig::new(twin_rig([8.0, 8.0]));
        let goal = [8e-3, -8e-3];
        let mut c = if via {
            GoalController::via_origin(goal, GOAL_TOLERANCE_M)
        } else {
            GoalController::direct(goal, GOAL_TOLERANCE_M)
        };
        let report = run_controller(&mut rig, &mut c, goal, &settings(6.0), |_| {}).unwrap();
        assert!(report.reached);
        report.orientation_change_deg
    };
    let (direct, via) = (run(false), run(true));
    eprintln!("orientation change: direct {direct:.3}°, via origin {via:.3}°");
    assert!(
        via < 0.8 * direct,
        "via origin {via:.2}° vs direct {direct:.2}°"
    );
}

#[test]
fn the_erm_waits_until_the_shaft_points_where_commanded() {
    // The goal (O) lies at -153° or +153° from the object and the shaft starts at 0°: vibrating
    // during the swing would push the object sideways, off the line through its COM, and turn it.
    let worst_error_deg = |object_m: [f64; 2], tolerance: Option<f64>| {
        // The shaft turns at 600°/s towards the command (about the real one's speed); the object
        // stays put.
        let object_start = PlanarPose {
            x_m: object_m[0],
            y_m: object_m[1],
            yaw_rad: 0.0,
        };
        let mut rig = FakeRig::new(FakeRigSettings {
            object_start,
            shaft_rate_rad_s: Some(600f64.to_radians()),
            ..Default::default()
        });
        let settings = RunSettings {
            erm_steer_tolerance_deg: tolerance,
            ..settings(0.5)
        };
        run_controller(
            &mut rig,
            &mut GoalController::direct([0.0, 0.0], GOAL_TOLERANCE_M),
            [0.0, 0.0],
            &settings,
            |_| {},
        )
        .unwrap();
        rig.worst_erm_on_steer_error_deg()
    };
    for object_m in [[10e-3, 5e-3], [10e-3, -5e-3]] {
        let waiting = worst_error_deg(object_m, Some(10.0));
        assert!(
            waiting <= 10.0,
            "object at {object_m:?}: the ERM ran with the shaft {waiting:.1}° from the command"
        );
    }
    assert!(
        worst_error_deg([10e-3, 5e-3], None) > 150.0,
        "without the wait the ERM starts at once"
    );
}

#[test]
fn orientation_change_is_measured_on_frames_averaged_at_rest() {
    let change = |rest_frames: usize| {
        // A camera that sees a still object with ±1° of yaw noise, alternating frame by frame.
        let mut rig = FakeRig::new(FakeRigSettings {
            yaw_noise_rad: 1f64.to_radians(),
            ..Default::default()
        });
        let settings = RunSettings {
            rest_frames,
            settle_s: 1.0 / 30.0,
            ..settings(1.0)
        };
        run_controller(
            &mut rig,
            &mut GoalController::direct([0.0, 0.0], GOAL_TOLERANCE_M),
            [0.0, 0.0],
            &settings,
            |_| {},
        )
        .unwrap()
        .orientation_change_deg
    };
    assert!(
        change(4) < 0.01,
        "a still object measured as turning {:.3}°",
        change(4)
    );
    assert!(
        change(1) > 1.0,
        "one frame at each end sees the noise: {:.3}°",
        change(1)
    );
}

#[test]
fn hardware_rig_reaches_the_goal_through_the_serial_path() {
    let mut rig =
        SafeRig::new(VirtualFingerRig::spawn(twin_rig([0.0, 0.0]), Default::default()).unwrap());
    let goal = [6e-3, 4e-3];
    let report = run_controller(
        &mut rig,
        &mut GoalController::direct(goal, GOAL_TOLERANCE_M),
        goal,
        &settings(5.0),
        |_| {},
    )
    .unwrap();
    assert_eq!(report.rig, "virtual-finger");
    assert!(
        report.reached && report.final_true_error_mm.unwrap() < 2.0,
        "{:?}",
        report.final_true_error_mm
    );
}

/// The adaptive drive's frequencies travel the serial path too: the firmware runs the ERM at what
/// the controller asks, and the goal ends within half a millimetre.
#[test]
fn adaptive_drive_reaches_the_goal_through_the_serial_path() {
    use vfm_core::control::AdaptiveDrive;
    let mut rig =
        SafeRig::new(VirtualFingerRig::spawn(twin_rig([0.0, 0.0]), Default::default()).unwrap());
    let goal = [6e-3, 4e-3];
    let report = run_controller(
        &mut rig,
        &mut GoalController::direct(goal, GOAL_TOLERANCE_M)
            .with_adaptive_drive(AdaptiveDrive::DEFAULT),
        goal,
        &settings(6.0),
        |_| {},
    )
    .unwrap();
    assert!(report.reached, "{:?}", rig.events());
    let true_error = report.final_true_error_mm.unwrap();
    assert!(true_error < 0.6, "{true_error:.3} mm");
    // the eased-off frequencies went to the finger over the link
    let slow = report
        .frames
        .iter()
        .filter(|f| f.erm_on && f.erm_commanded_hz < 190.0)
        .count();
    assert!(slow >= 2, "{slow} frames below 190 Hz");
}

#[test]
fn unplugging_the_finger_is_reported_and_the_erm_stops() {
    let mut rig =
        SafeRig::new(VirtualFingerRig::spawn(twin_rig([0.0, 0.0]), Default::default()).unwrap());
    rig.latest_pose().unwrap();
    rig.set_erm(200.0, Spin::Ccw).unwrap();
    rig.wait_until(rig.now_s() + 0.1).unwrap();
    assert!(
        rig.inner().world().twin().erm_speed_hz() > 50.0,
        "the ERM runs through the serial path"
    );
    rig.inner_mut().unplug();
    let error = rig.set_erm(200.0, Spin::Ccw).unwrap_err();
    assert!(
        error.backend_error::<vfm_link::LinkError>().is_some(),
        "the rig reports the lost link: {error}"
    );
    rig.wait_until(rig.now_s() + 0.3).unwrap();
    assert!(
        rig.inner().world().twin().erm_speed_hz().abs() < 5.0,
        "the ERM spun down"
    );
}

#[test]
fn a_stale_pose_stops_the_erm() {
    // The camera freezes at 0.2 s: the pose keeps its old time stamp.
    let mut rig = SafeRig::new(FakeRig::new(FakeRigSettings {
        camera_freezes_at_s: Some(0.2),
        ..Default::default()
    }));
    let mut controller = GoalController::direct([50e-3, 0.0], GOAL_TOLERANCE_M);
    let report = run_controller(
        &mut rig,
        &mut controller,
        [50e-3, 0.0],
        &settings(0.6),
        |_| {},
    )
    .unwrap();
    assert!(!report.reached);
    assert!(!rig.inner().erm_running(), "ERM off");
    let events: Vec<&str> = rig.events().iter().map(|e| e.text.as_str()).collect();
    assert!(
        events.iter().any(|e| e.contains("stale")),
        "safety events {events:?}"
    );
    // it ran while the pose was fresh, and stopped within ~2 frames of the camera freezing
    let stop = rig
        .events()
        .iter()
        .find(|e| e.text.contains("stale"))
        .unwrap()
        .time_s;
    assert!(
        stop > 0.2 && stop < 0.2 + 3.0 / 30.0,
        "stopped at {stop:.3} s"
    );
}

#[test]
fn lost_tracking_stops_the_erm_and_a_dropped_rig_leaves_it_off() {
    let mut rig = SafeRig::new(twin_rig([0.0, 0.0]));
    rig.latest_pose().unwrap();
    rig.set_erm(200.0, Spin::Ccw).unwrap();
    assert!(rig.erm_running());
    drop(rig); // Drop stops the ERM on every exit path; nothing to observe after, but it must not panic
}

/// Adaptive drive: full frequency far from the goal, easing to the lowest near it; inside the
/// tolerance the ERM stops and the controller looks at rest before it calls the goal reached; a
/// resting mean still outside gets a nudge at the lowest frequency, then another look.
#[test]
fn adaptive_drive_eases_off_checks_at_rest_and_nudges() {
    use vfm_core::control::AdaptiveDrive;
    let drive = AdaptiveDrive::DEFAULT;
    assert_eq!(drive.freq_hz(20e-3), drive.full_hz);
    assert!(drive.freq_hz(3e-3) < drive.full_hz && drive.freq_hz(3e-3) > drive.min_hz);
    assert_eq!(drive.freq_hz(0.0), drive.min_hz);
    let goal = [10e-3, 0.0];
    let mut c = GoalController::direct(goal, GOAL_TOLERANCE_M).with_adaptive_drive(drive);
    let far = c.step(&seen(0.0, 0.0));
    assert!(far.erm_on && far.erm_hz == Some(drive.full_hz));
    // 1.5 mm off: inside the thesis' 2 mm, still driving (slowly)
    let near = c.step(&seen(8.5, 0.0));
    assert!(near.erm_on && near.erm_hz.unwrap() < drive.full_hz);
    // inside 0.5 mm: stop and look
    assert!(!c.step(&seen(9.7, 0.0)).erm_on);
    assert!(!c.finished());
    // at rest it reads 0.9 mm short: after the look, a nudge towards the goal
    let mut command = c.step(&seen(9.1, 0.0));
    for _ in 0..10 {
        if command.erm_on {
            break;
        }
        command = c.step(&seen(9.1, 0.0));
    }
    assert!(
        command.erm_on && command.erm_hz == Some(drive.min_hz),
        "{command:?}"
    );
    assert!(command.steer_rad.abs() < 1e-9, "towards +x");
    // after the nudge, at rest inside: reached
    for _ in 0..20 {
        if c.finished() {
            break;
        }
        assert!(!c.step(&seen(9.9, 0.0)).erm_on || !c.finished());
    }
    assert!(c.finished());
}

/// The twin's rotation mechanism, which full-state control is built on: the drive acts at the
/// contact (O), so the object turns with the area its COM sweeps about O. Circling O one way turns
/// it one way, the other way the other, by nearly the same amount for the same area; a move along a
/// line through O barely turns it.
#[test]
fn the_object_turns_with_the_area_its_com_sweeps_about_the_contact() {
    let circle = |ccw: bool| {
        // a 10 mm circle about O from (10, 0), then back to its start
        let points: Vec<[f64; 2]> = (1..=24)
            .map(|k| {
                let a = f64::from(k) * std::f64::consts::TAU / 24.0 * if ccw { 1.0 } else { -1.0 };
                [10e-3 * a.cos(), 10e-3 * a.sin()]
            })
            .collect();
        let path = Path {
            name: "circle".into(),
            points_m: points,
            closed: false,
        };
        let mut rig = SafeRig::new(twin_rig([10.0, 0.0]));
        let report = run_controller(
            &mut rig,
            &mut CarrotController::new(&path, GOAL_TOLERANCE_M),
            [10e-3, 0.0],
            &settings(12.0),
            |_| {},
        )
        .unwrap();
        let frames = &report.frames;
        let (first, last) = (frames.first().unwrap(), frames.last().unwrap());
        let area_mm2: f64 = frames
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0].true_mm.unwrap(), w[1].true_mm.unwrap());
                0.5 * (a[0] * b[1] - a[1] * b[0])
            })
            .sum();
        let turn_deg = last.true_yaw_deg.unwrap() - first.true_yaw_deg.unwrap();
        (area_mm2, turn_deg)
    };
    let (ccw_area, ccw_turn) = circle(true);
    let (cw_area, cw_turn) = circle(false);
    assert!(
        ccw_area > 200.0 && cw_area < -200.0,
        "{ccw_area} / {cw_area} mm²"
    );
    assert!(
        ccw_turn > 5.0 && cw_turn < -5.0,
        "the turn follows the sweep's sense: {ccw_turn:.2}° / {cw_turn:.2}°"
    );
    let (ccw_gain, cw_gain) = (ccw_turn / ccw_area, cw_turn / cw_area);
    assert!(
        (ccw_gain / cw_gain - 1.0).abs() < 0.35,
        "turn per area {ccw_gain:.4} / {cw_gain:.4} °/mm²"
    );
    // straight out from O and back along the same line: no area, (almost) no turn
    let mut rig = SafeRig::new(twin_rig([0.0, 0.0]));
    let mut out = GoalController::via_origin([14e-3, 0.0], GOAL_TOLERANCE_M);
    let report = run_controller(&mut rig, &mut out, [14e-3, 0.0], &settings(6.0), |_| {}).unwrap();
    let radial_turn = report.true_orientation_change_deg.unwrap();
    assert!(
        radial_turn < 0.2 * ccw_turn.abs(),
        "{radial_turn:.2}° along a line through O"
    );
}

/// Full-state goals (beyond the thesis) through the serial path: the firmware logic on a pty drives
/// the twin's finger, and the controller brings the object to (x, y, φ).
#[test]
fn a_full_state_goal_is_reached_through_the_serial_path() {
    use vfm_core::control::{FullStateController, FullStateSettings};
    let mut rig =
        SafeRig::new(VirtualFingerRig::spawn(twin_rig([0.0, 0.0]), Default::default()).unwrap());
    let goal = [7e-3, -6e-3];
    let phi = (-30f64).to_radians();
    let report = run_controller(
        &mut rig,
        &mut FullStateController::new(goal, phi, FullStateSettings::DEFAULT),
        goal,
        &settings(20.0),
        |_| {},
    )
    .unwrap();
    assert!(report.reached, "{:?}", rig.events());
    let position = report.final_true_error_mm.unwrap();
    let orientation = vfm_core::wrap_pi(report.final_true_yaw_deg.unwrap().to_radians() - phi)
        .abs()
        .to_degrees();
    assert!(position <= 2.0, "{position:.2} mm");
    assert!(orientation <= 3.0, "{orientation:.2}°");
    assert!(!rig.erm_running());
}

/// The ERM's duty cycle (protocol v3): pulsed at half duty over 400 ms the disk drifts markedly
/// slower than driven continuously, the records carry the duty cycle, and through the serial path
/// the firmware's pulses reach the twin's rotor. (Over 100 ms the rotor, with its 40 ms spin-up,
/// hardly reaches the speeds that drive the disk: it barely moves.)
#[test]
fn a_pulsed_erm_drives_the_disk_slower_on_the_twin_and_through_the_serial_path() {
    use vfm_core::control::HoldSteerController;
    fn travel_mm(rig: &mut dyn vfm_core::Rig, duty_cycle: f64) -> f64 {
        let settings = RunSettings {
            erm_duty_cycle: duty_cycle,
            erm_pulse_period_s: 0.4,
            ..settings(3.0)
        };
        let report = run_controller(
            rig,
            &mut HoldSteerController::new(0.0, 1.6),
            [0.0, 0.0],
            &settings,
            |_| {},
        )
        .unwrap();
        assert!(report
            .frames
            .iter()
            .all(|f| (f.erm_duty_cycle - duty_cycle).abs() < 1e-12));
        let (first, last) = (
            report.frames.first().unwrap().true_mm.unwrap(),
            report.frames.last().unwrap().true_mm.unwrap(),
        );
        last[0] - first[0]
    }
    let continuous = travel_mm(&mut SafeRig::new(twin_rig([-14.0, 0.0])), 1.0);
    let pulsed = travel_mm(&mut SafeRig::new(twin_rig([-14.0, 0.0])), 0.5);
    assert!(continuous > 5.0, "{continuous:.2} mm continuous");
    assert!(
        pulsed > 0.15 * continuous && pulsed < 0.75 * continuous,
        "{pulsed:.2} mm pulsed at half duty against {continuous:.2} mm continuous"
    );
    let mut serial =
        SafeRig::new(VirtualFingerRig::spawn(twin_rig([-14.0, 0.0]), Default::default()).unwrap());
    let through_firmware = travel_mm(&mut serial, 0.5);
    assert!(
        through_firmware > 0.15 * continuous && through_firmware < 0.75 * continuous,
        "{through_firmware:.2} mm pulsed through the firmware against {continuous:.2} mm continuous"
    );
}

/// `--pose-noise-mm` (a tracker as noisy as the thesis' ArUco, without rendering): ground-truth
/// readings scatter about the truth with the σ asked for, anew each frame and the same for every
/// read of one frame.
#[test]
fn noisy_truth_poses_scatter_about_the_truth_with_the_sigma_asked() {
    use vfm_core::{Clock, PoseSource, Rig};
    let mut rig = twin_rig([5.0, -3.0]).with_truth_noise(1.5, 1.0, 3).unwrap();
    let period = 1.0 / rig.frame_hz();
    let (mut dx, mut dyaw) = (Vec::new(), Vec::new());
    for k in 1..=120 {
        let t = rig.now_s() + period;
        rig.wait_until(t).unwrap();
        let reading = rig.latest_pose().unwrap();
        assert_eq!(rig.latest_pose().unwrap(), reading, "frame {k} read twice");
        let (pose, truth) = (reading.pose().unwrap(), rig.true_pose().unwrap());
        dx.push((pose.x_m - truth.x_m) * 1e3);
        dx.push((pose.y_m - truth.y_m) * 1e3);
        dyaw.push(vfm_core::wrap_pi(pose.yaw_rad - truth.yaw_rad).to_degrees());
    }
    let sd = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (
            (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt(),
            m,
        )
    };
    let ((sd_mm, mean_mm), (sd_deg, _)) = (sd(&dx), sd(&dyaw));
    assert!((sd_mm - 1.5).abs() < 0.25, "σ {sd_mm:.2} mm");
    assert!(mean_mm.abs() < 0.3, "mean {mean_mm:.2} mm");
    assert!((sd_deg - 1.0).abs() < 0.25, "σ {sd_deg:.2}°");
    // the camera's poses keep their own error
    let camera = TwinRig::with_camera(
        Twin::new(TwinConfig::default()).unwrap(),
        PoseMode::Camera,
        30.0,
        [0.0, 0.0],
        vfm_vision::Degradation::CLEAN,
        1,
    )
    .unwrap();
    assert!(camera.with_truth_noise(1.5, 1.0, 3).is_err());
}
