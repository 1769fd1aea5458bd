//! Rerun recordings decoded without a viewer: the entity paths and row counts a short twin run and
//! a run-loop frame sequence produce, the same paths for both rigs where the data is the same, and
//! "no flag = no logging".

use std::process::Command;

use vfm_core::PlanarPose;
use vfm_core::Spin;
use vfm_experiments::drift::{run_drift_observed, DriftRun};
use vfm_experiments::{TwinLogRates, TwinLogger};
use vfm_log::{
    geom_entity_paths, moving_body_paths, paths, rows_per_entity, CameraView, Clock, ControlView,
    EventLevel, Layout, LinkCounters, MarkerDetection, Pose3, Recorder, RerunFlags, RowCounts,
    RunLogger, Signals,
};
use vfm_twin::scene::{load_scene, ModelSource, SceneKind};
use vfm_twin::{body_poses, scene_geometry};
use vfm_twin::{ObjectKind, Twin, TwinConfig};

fn decode(recorder: &mut Recorder, storage: &rerun::sink::MemorySinkStorage) -> RowCounts {
    recorder.flush();
    let bytes = storage.drain_as_bytes().expect("memory sink drains");
    rows_per_entity(&bytes).expect("recording decodes")
}

#[test]
fn twin_drift_records_scene_bodies_poses_control_and_decimated_signals() {
    let (mut recorder, storage) = Recorder::memory(Clock::Sim, Layout::OPEN_LOOP_TWIN).unwrap();
    let run = DriftRun {
        freq_hz: 200.0,
        spin: Spin::Ccw,
        steer_rad: 0.3,
        duration_s: 0.1,
        sample_hz: 1000.0,
    };
    let mut logger = TwinLogger::new(&mut recorder, TwinLogRates::default()).unwrap();
    let summary = run_drift_observed(TwinConfig::default(), run, |_| {}, &mut logger).unwrap();
    let rows = decode(&mut recorder, &storage);
    assert_eq!(recorder.failures(), 0);
    assert_eq!(summary.trajectory.len(), 101);

    // 101 samples 1 ms apart, from the first: 100 Hz -> 11 rows, 200 Hz -> 21, 30 Hz -> 4 (0, 34,
    // 67, 100 ms). Bodies at 30 Hz, poses at 100 Hz, signals at 200 Hz, control at 30 Hz
    // (`TwinLogRates::default()`).
    let model = load_scene(&ModelSource::Embedded, SceneKind::Full, ObjectKind::Disk)
        .unwrap()
        .model;
    let moving = moving_body_paths(&scene_geometry(&model));
    assert!(
        moving.iter().any(|p| p.ends_with("/shoulder_link")),
        "{moving:?}"
    );
    assert!(moving.iter().any(
        |p| p.starts_with("world/arm_mount/base_link/shoulder_link/") && p.ends_with("/object")
    ));
    for path in &moving {
        assert_eq!(rows.temporal(path), 4, "{path}");
    }
    let geoms = geom_entity_paths(&scene_geometry(&model));
    assert!(geoms.len() > 20, "{geoms:?}");
    for path in &geoms {
        assert_eq!(rows.static_(path), 1, "{path}");
    }
    assert_eq!(rows.static_(paths::WORLD), 1);
    assert_eq!(rows.temporal(paths::FRAME_O), 11);
    assert_eq!(rows.temporal(paths::OBJECT_TRUTH), 11);
    assert_eq!(rows.temporal(paths::OBJECT_ESTIMATE), 0);
    assert_eq!(rows.temporal(paths::THETA), 4);
    assert_eq!(rows.temporal(paths::TRAIL), 4);
    for absent in [
        paths::GOAL,
        paths::VIA,
        paths::CARROT,
        paths::PATH,
        paths::CAMERA_IMAGE,
        paths::MARKERS,
        paths::POSITION_ERROR_MM,
    ] {
        assert_eq!(rows.temporal(absent), 0, "{absent}");
    }
    assert_eq!(
        rows.temporal(paths::CAMERA),
        0,
        "vfm sim renders no camera frames"
    );
    for path in [
        paths::THETA_COMMANDED_DEG,
        paths::THETA_MEASURED_DEG,
        paths::ERM_COMMANDED_HZ,
        paths::ERM_MEASURED_HZ,
        paths::ERM_SPIN,
        paths::GRIP_FORCE_N, // f_b at rest: known from the start
    ] {
        assert_eq!(rows.temporal(path), 21, "{path}");
        assert_eq!(rows.static_(path), 1, "{path} series name");
    }
    // Filtered and differenced signals have no value before the first step.
    for path in [
        paths::BALL_NORMAL_N,
        paths::PAD_NORMAL_N,
        paths::SLEEVE_N,
        paths::VELOCITY_X_MM_S,
        paths::VELOCITY_Y_MM_S,
        paths::SPEED_MM_S,
    ] {
        assert_eq!(rows.temporal(path), 20, "{path}");
    }
    assert_eq!(rows.temporal(paths::EVENTS), 2);
    assert!(
        rows.blueprint_rows > 0,
        "the default blueprint travels with the recording"
    );
    assert!(
        rows.paths().iter().all(|p| p == "world"
            || p.starts_with("world/")
            || p.starts_with("plots/")
            || p == "events"
            || p.starts_with("__")),
        "{:?}",
        rows.paths()
    );
}

/// One rig's frames as the run loop logs them (module docs of `vfm_log`): the twin has ground truth
/// and body state; the hardware has neither but has the serial link.
#[derive(Clone, Copy, PartialEq)]
enum Rig {
    Twin,
    Hardware,
}

const FRAMES: i64 = 12;

fn run_loop_recording(rig: Rig) -> RowCounts {
    let clock = if rig == Rig::Twin {
        Clock::Sim
    } else {
        Clock::Wall
    };
    let (mut recorder, storage) = Recorder::memory(clock, Layout::run_loop(true, true)).unwrap();
    let mut twin = Twin::new(TwinConfig {
        scene: SceneKind::Full,
        ..TwinConfig::default()
    })
    .unwrap();
    recorder.log_scene_static(&scene_geometry(twin.model()));
    recorder.log_event(EventLevel::Info, "homing done");
    if rig == Rig::Hardware {
        // The hardware shows the rig at its configured pose, once.
        recorder.set_time(0.0, 0);
        recorder.log_body_poses(&body_poses(twin.data()));
        recorder.log_frame_o(twin.frame_o_pose());
    }
    let path = [[0.0, 0.0], [0.005, 0.002], [0.01, 0.0]];
    let (w, h) = (64u32, 48u32);
    let image = vec![128u8; (w * h * 3) as usize];
    for frame in 0..FRAMES {
        let t = frame as f64 / 30.0;
        recorder.set_time(t, frame);
        let truth = twin.object_pose_o();
        if rig == Rig::Twin {
            recorder.log_body_poses(&body_poses(twin.data()));
            recorder.log_frame_o(twin.frame_o_pose());
        }
        // The camera loses the marker in frames 5 and 6.
        let tracked = !(5..=6).contains(&frame);
        let estimate = tracked.then_some(PlanarPose {
            x_m: truth.x_m + 1e-4,
            ..truth
        });
        recorder.log_object_pose((rig == Rig::Twin).then_some(truth), estimate);
        let detections = [MarkerDetection {
            id: 3,
            corners_px: [[10.0, 10.0], [20.0, 10.0], [20.0, 20.0], [10.0, 20.0]],
        }];
        recorder.log_camera(&CameraView {
            width: w,
            height: h,
            rgb8: Some(&image),
            fx: 50.0,
            fy: 50.0,
            cx: 32.0,
            cy: 24.0,
            detections: if tracked { &detections } else { &[] },
            pose_world: Some(Pose3::IDENTITY),
        });
        let controlled = estimate.map(|p| [p.x_m + frame as f64 * 2e-4, p.y_m]);
        recorder.log_control(&ControlView {
            goal_m: Some([0.01, 0.0]),
            via_m: Some([0.005, 0.002]),
            carrot_m: Some([0.004, 0.001]),
            path_m: &path,
            controlled_point_m: controlled,
            steer_rad: 0.2,
            erm_on: tracked,
        });
        recorder.log_signals(&Signals {
            position_error_mm: Some(10.0 - frame as f64 * 0.2),
            steer_commanded_rad: Some(0.2),
            steer_measured_rad: Some(twin.steer_rad()),
            erm_commanded_hz: Some(200.0),
            erm_measured_hz: Some(190.0),
            erm_spin: Some(1),
            grip_force_n: Some(0.5),
            ball_normal_force_n: (rig == Rig::Twin).then_some(0.55),
            pad_normal_force_n: (rig == Rig::Twin).then_some(0.6),
            sleeve_force_n: (rig == Rig::Twin).then_some(0.65),
            object_velocity_mm_s: Some([5.0, 0.0]),
            ..Signals::default()
        });
        if rig == Rig::Hardware {
            recorder.log_link_stats(&LinkCounters {
                round_trip_ms: 1.7,
                crc_errors: 0,
                retries: frame as u64 / 4,
                naks: 0,
            });
        }
        if frame == 5 {
            recorder.log_event(EventLevel::Warn, "tracking lost");
        }
        if rig == Rig::Twin {
            twin.step_n(50).unwrap();
        }
    }
    recorder.log_event(EventLevel::Info, "goal reached");
    decode(&mut recorder, &storage)
}

#[test]
fn twin_and_hardware_run_loops_log_the_same_paths_for_the_same_data() {
    let twin = run_loop_recording(Rig::Twin);
    let hardware = run_loop_recording(Rig::Hardware);
    let n = FRAMES as usize;
    let shared = [
        (paths::OBJECT_ESTIMATE, n - 2 + 1), // tracked frames plus one clear when the track is lost
        (paths::CAMERA, n),
        (paths::CAMERA_IMAGE, n),
        (paths::MARKERS, n),
        (paths::GOAL, n),
        (paths::VIA, n),
        (paths::CARROT, n),
        (paths::PATH, n),
        (paths::THETA, n),
        (paths::TRAIL, n - 2),
        (paths::POSITION_ERROR_MM, n),
        (paths::THETA_COMMANDED_DEG, n),
        (paths::THETA_MEASURED_DEG, n),
        (paths::ERM_COMMANDED_HZ, n),
        (paths::ERM_MEASURED_HZ, n),
        (paths::ERM_SPIN, n),
        (paths::GRIP_FORCE_N, n),
        (paths::VELOCITY_X_MM_S, n),
        (paths::SPEED_MM_S, n),
        (paths::EVENTS, 3), // homing (before any time is set), tracking lost, goal reached
    ];
    for (path, expected) in shared {
        assert_eq!(twin.temporal(path), expected, "twin {path}");
        assert_eq!(hardware.temporal(path), expected, "hardware {path}");
    }
    assert_eq!(
        twin.static_(paths::EVENTS) + hardware.static_(paths::EVENTS),
        0
    );
    assert_eq!(
        (
            twin.temporal(paths::OBJECT_TRUTH),
            hardware.temporal(paths::OBJECT_TRUTH)
        ),
        (n, 0)
    );
    assert_eq!(
        (
            twin.temporal(paths::PAD_NORMAL_N),
            hardware.temporal(paths::PAD_NORMAL_N)
        ),
        (n, 0)
    );
    for link in [
        paths::ROUND_TRIP_MS,
        paths::CRC_ERRORS,
        paths::RETRIES,
        paths::FAULTS,
    ] {
        assert_eq!(
            (twin.temporal(link), hardware.temporal(link)),
            (0, n),
            "{link}"
        );
    }
    assert_eq!(
        (
            twin.temporal(paths::FRAME_O),
            hardware.temporal(paths::FRAME_O)
        ),
        (n, 1)
    );
    // The same scene and body tree on both rigs.
    let model = load_scene(&ModelSource::Embedded, SceneKind::Full, ObjectKind::Disk)
        .unwrap()
        .model;
    for path in moving_body_paths(&scene_geometry(&model)) {
        assert_eq!(
            (twin.temporal(&path), hardware.temporal(&path)),
            (n, 1),
            "{path}"
        );
    }
    assert_eq!(twin.static_rows, hardware.static_rows);
}

#[test]
fn no_rerun_flag_means_no_recording() {
    let none = RerunFlags::parse_from(Vec::<String>::new()).unwrap();
    assert!(!none.requested());
    assert!(
        !Recorder::from_flags(&none, Clock::Sim, Layout::run_loop(true, true))
            .unwrap()
            .is_enabled()
    );
    for args in [
        &["--save", "x.rrd"][..],
        &["--spawn"],
        &["--connect"],
        &["--connect", "rerun+http://127.0.0.1:9876/proxy"],
        &["--stdout"],
    ] {
        assert!(
            RerunFlags::parse_from(args.iter().copied())
                .unwrap()
                .requested(),
            "{args:?}"
        );
    }
    assert!(
        !RerunFlags::parse_from(["--bind", "127.0.0.1"])
            .unwrap()
            .requested(),
        "--bind alone starts nothing"
    );
    assert!(RerunFlags::parse_from(["--stdout"]).unwrap().to_stdout());
    assert!(!RerunFlags::parse_from(["--save", "x.rrd"])
        .unwrap()
        .to_stdout());

    // A disabled recorder accepts every call and does nothing.
    let mut recorder = Recorder::disabled();
    recorder.set_time(0.0, 0);
    recorder.log_object_pose(None, None);
    recorder.log_control(&ControlView::default());
    recorder.log_signals(&Signals::default());
    recorder.log_link_stats(&LinkCounters::default());
    recorder.log_event(EventLevel::Error, "nothing");
    assert!(!recorder.is_enabled());
    assert_eq!(recorder.failures(), 0);
}

#[test]
fn vfm_sim_save_writes_a_recording_the_tests_can_read() {
    let path = std::env::temp_dir().join(format!("vfm-sim-{}.rrd", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args(["sim", "--scene", "finger", "--duration-s", "0.05", "--save"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = rows_per_entity(&std::fs::read(&path).unwrap()).unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(
        rows.temporal(paths::OBJECT_TRUTH),
        6,
        "100 Hz over 50 ms, from the first sample"
    );
    assert_eq!(rows.temporal(paths::PAD_NORMAL_N), 10);
    assert!(
        rows.paths()
            .iter()
            .any(|p| p.starts_with("world/") && p.ends_with("/object")),
        "{:?}",
        rows.paths()
    );
    assert!(rows.blueprint_rows > 0);

    // `--stdout`: the recording is all of stdout (the summary moves to stderr), ready for `| rerun
    // -`.
    let out = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args([
            "sim",
            "--scene",
            "finger",
            "--duration-s",
            "0.02",
            "--stdout",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("mean velocity"));
    let rows = rows_per_entity(&out.stdout).expect("stdout is a recording");
    assert_eq!(
        rows.temporal(paths::OBJECT_TRUTH),
        3,
        "100 Hz over 20 ms, from the first sample"
    );
}

/// The real run loop, logged, on the twin and on the hardware rig's serial path (virtual finger):
/// the same entity paths carry one row per control frame on both.
#[test]
fn the_run_loop_logs_the_same_streams_on_the_twin_and_through_the_serial_finger() {
    use vfm_core::control::{GoalController, GOAL_TOLERANCE_M};
    use vfm_core::{run_controller_observed, RunSettings, SafeRig};
    use vfm_hw::VirtualFingerRig;
    use vfm_twin::{PoseMode, TwinRig};
    let goal = [6e-3, 3e-3];
    let settings = RunSettings {
        timeout_s: 5.0,
        ..RunSettings::default()
    };
    let world = || {
        TwinRig::new(
            Twin::new(TwinConfig::default()).unwrap(),
            PoseMode::Truth,
            30.0,
            [0.0, 0.0],
        )
    };
    let mut counts = Vec::new();
    for hardware in [false, true] {
        let (mut recorder, storage) = Recorder::memory(
            if hardware { Clock::Wall } else { Clock::Sim },
            Layout::run_loop(true, true),
        )
        .unwrap();
        let mut controller = GoalController::direct(goal, GOAL_TOLERANCE_M);
        let report = if hardware {
            let mut rig =
                SafeRig::new(VirtualFingerRig::spawn(world(), Default::default()).unwrap());
            run_controller_observed(
                &mut rig,
                &mut controller,
                goal,
                &settings,
                &mut RunLogger::new(&mut recorder),
                |_| {},
            )
            .unwrap()
        } else {
            let mut rig = SafeRig::new(world());
            run_controller_observed(
                &mut rig,
                &mut controller,
                goal,
                &settings,
                &mut RunLogger::new(&mut recorder),
                |_| {},
            )
            .unwrap()
        };
        assert!(report.reached);
        vfm_log::log_run_end(&mut recorder, report.reached, &[]);
        counts.push((report.frames.len(), decode(&mut recorder, &storage)));
    }
    for (frames, rows) in &counts {
        for path in [
            paths::OBJECT_ESTIMATE,
            paths::OBJECT_TRUTH,
            paths::THETA,
            paths::THETA_COMMANDED_DEG,
        ] {
            assert_eq!(
                rows.temporal(path),
                *frames,
                "{path}: one row per control frame"
            );
        }
        assert!(
            rows.temporal(paths::EVENTS) >= 2,
            "start and goal-reached events"
        );
        assert!(
            rows.paths().iter().any(|p| p.ends_with("/vfm_shaft")),
            "the 3-D scene's bodies are logged"
        );
    }
    // Only the serial path has a link to report on: one row of counters per frame.
    let (twin_frames, twin_rows) = &counts[0];
    let (hw_frames, hw_rows) = &counts[1];
    let link_paths: Vec<String> = hw_rows
        .paths()
        .into_iter()
        .filter(|p| p.starts_with("plots/link"))
        .collect();
    assert!(!link_paths.is_empty(), "hardware logs the link's counters");
    for path in &link_paths {
        assert_eq!(hw_rows.temporal(path), *hw_frames, "{path}");
        assert_eq!(twin_rows.temporal(path), 0, "the twin has no link: {path}");
    }
    let _ = twin_frames;
}

/// What a simulated world knows and no real rig measures: its bodies, ground truth, the grip (frame
/// O's axes are drawn on every rig; only a world moves them).
fn world_only(path: &str) -> bool {
    (path.starts_with("world/")
        && !path.starts_with(paths::FRAME_O)
        && !path.starts_with(paths::CAMERA))
        || path.starts_with(paths::OBJECT_TRUTH)
        || path == paths::YAW_TRUE_DEG
        // forces: a simulated world computes them
        || path.starts_with("plots/force/")
}

/// The paths that carry data: static geometry under `world`, and every path with a temporal row (a
/// plot's series style alone is not data).
fn logged_paths(rows: &RowCounts) -> std::collections::BTreeSet<String> {
    rows.paths()
        .into_iter()
        .filter(|p| !p.starts_with("__") && p != paths::WORLD)
        .filter(|p| rows.temporal(p) > 0 || (p.starts_with("world/") && rows.static_(p) > 0))
        .collect()
}

/// Issue 16: every rig feeds the observer the same per-frame record. The twin (camera in the loop),
/// the virtual finger (serial path, the twin as its world) and the hardware rig (serial finger + a
/// camera reading an image sequence rendered by the twin) log the same entity paths, apart from
/// what only a simulated world knows (bodies, truth) and what only a serial link has (its
/// counters).
#[test]
fn the_twin_the_virtual_finger_and_the_hardware_rig_log_the_same_record() {
    use vfm_core::control::{GoalController, GOAL_TOLERANCE_M};
    use vfm_core::{run_controller_observed, Rig, RunSettings, SafeRig};
    use vfm_hw::{HardwareRig, SerialFinger, VirtualFingerRig};
    use vfm_twin::camera::{marker_layout, TwinCamera};
    use vfm_twin::{PoseMode, TwinRig};
    use vfm_vision::{ObjectTracker, VideoInput, VideoSource, WebcamPoses};

    let goal = [4e-3, 2e-3];
    let settings = RunSettings {
        timeout_s: 0.4,
        rest_frames: 2,
        ..RunSettings::default()
    };
    let camera_world = || {
        let twin = Twin::new(TwinConfig::default()).unwrap();
        TwinRig::with_camera(
            twin,
            PoseMode::Camera,
            30.0,
            [0.0, 0.0],
            vfm_vision::Degradation::CLEAN,
            1,
        )
        .unwrap()
    };
    let record = |rig: &mut dyn Rig, clock: Clock| {
        let (mut recorder, storage) =
            Recorder::memory(clock, Layout::run_loop(true, true)).unwrap();
        let mut controller = GoalController::direct(goal, GOAL_TOLERANCE_M);
        let report = run_controller_observed(
            rig,
            &mut controller,
            goal,
            &settings,
            &mut RunLogger::new(&mut recorder),
            |_| {},
        )
        .unwrap();
        assert!(
            report.frames.iter().all(|f| f.not_tracked.is_none()),
            "every frame tracked on the {} rig",
            report.rig
        );
        assert_eq!(recorder.failures(), 0);
        (report, decode(&mut recorder, &storage))
    };

    let (twin_report, twin_rows) = record(&mut SafeRig::new(camera_world()), Clock::Sim);
    let mut virtual_rig =
        SafeRig::new(VirtualFingerRig::spawn(camera_world(), Default::default()).unwrap());
    let (virtual_report, virtual_rows) = record(&mut virtual_rig, Clock::Wall);

    // The hardware rig: a real serial finger (the firmware logic on a pty, no world behind it) and
    // a camera reading frames the twin rendered of the disk at rest, with the twin's intrinsics and
    // layout.
    let dir = std::env::temp_dir().join(format!("vfm-hw-frames-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let twin = Twin::new(TwinConfig::default()).unwrap();
    let mut camera = TwinCamera::new(&twin).unwrap();
    for i in 0..30 {
        std::fs::write(
            dir.join(format!("{i:04}.png")),
            camera.render(&twin).unwrap().to_png().unwrap(),
        )
        .unwrap();
    }
    let tracker = ObjectTracker::new(
        camera.intrinsics().clone(),
        &marker_layout(&twin).unwrap(),
        "disk",
        Default::default(),
    )
    .unwrap();
    let source = VideoSource::open(VideoInput::File(dir.join("%04d.png")), None, None).unwrap();
    let mut device = vfm_link::virtual_finger::spawn(Default::default()).unwrap();
    let finger = SerialFinger::start(device.connect(Default::default()).unwrap()).unwrap();
    let start = std::time::Instant::now();
    let mut hardware = SafeRig::new(HardwareRig::new(
        finger,
        WebcamPoses::new(source, tracker, start, 30.0, [0.0, 0.0]),
        start,
    ));
    let (hardware_report, hardware_rows) = record(&mut hardware, Clock::Wall);
    drop(hardware);
    device.shutdown();
    std::fs::remove_dir_all(&dir).ok();

    assert_eq!(
        (
            twin_report.rig.as_str(),
            virtual_report.rig.as_str(),
            hardware_report.rig.as_str()
        ),
        ("twin", "virtual-finger", "hardware")
    );
    let (twin, virtual_finger, hardware) = (
        logged_paths(&twin_rows),
        logged_paths(&virtual_rows),
        logged_paths(&hardware_rows),
    );
    let record_paths = [
        paths::OBJECT_ESTIMATE,
        paths::CAMERA,
        paths::CAMERA_IMAGE,
        paths::MARKERS,
        paths::GOAL,
        paths::THETA,
        paths::POSITION_ERROR_MM,
        paths::THETA_COMMANDED_DEG,
        paths::THETA_MEASURED_DEG,
        paths::ERM_COMMANDED_HZ,
        paths::ERM_MEASURED_HZ,
        paths::ERM_SPIN,
        paths::EVENTS,
    ];
    for (name, rows, logged) in [
        ("twin", &twin_rows, &twin),
        ("virtual finger", &virtual_rows, &virtual_finger),
        ("hardware", &hardware_rows, &hardware),
    ] {
        for path in record_paths {
            assert!(
                logged.contains(path),
                "the {name} rig logs {path}: {logged:?}"
            );
        }
        let frames = [&twin_report, &virtual_report, &hardware_report][[
            "twin",
            "virtual finger",
            "hardware",
        ]
        .iter()
        .position(|n| *n == name)
        .unwrap()]
        .frames
        .len();
        for path in [
            paths::THETA_MEASURED_DEG,
            paths::ERM_MEASURED_HZ,
            paths::CAMERA_IMAGE,
            paths::MARKERS,
        ] {
            assert_eq!(
                rows.temporal(path),
                frames,
                "{name}: one {path} row per control frame"
            );
        }
    }
    let link: std::collections::BTreeSet<String> = virtual_finger
        .iter()
        .filter(|p| p.starts_with("plots/link/"))
        .cloned()
        .collect();
    assert_eq!(
        link.len(),
        4,
        "the serial path logs its link counters: {link:?}"
    );
    let without_link: std::collections::BTreeSet<String> =
        virtual_finger.difference(&link).cloned().collect();
    assert_eq!(
        twin, without_link,
        "the twin and the virtual finger log the same record, the link aside"
    );
    let world: std::collections::BTreeSet<String> = virtual_finger
        .iter()
        .filter(|p| world_only(p))
        .cloned()
        .collect();
    assert!(
        world.iter().any(|p| p.ends_with("/vfm_shaft")),
        "the simulated world's bodies are logged: {world:?}"
    );
    let expected_hardware: std::collections::BTreeSet<String> =
        virtual_finger.difference(&world).cloned().collect();
    let differ: Vec<&String> = hardware.symmetric_difference(&expected_hardware).collect();
    assert_eq!(
        hardware, expected_hardware,
        "the hardware rig logs the record and the link, all but what only a simulation knows; differing: {differ:?}"
    );
}

/// `--save out/run.rrd` in a fresh checkout: the folder is made, as for every other output file.
#[test]
fn save_makes_the_recording_s_folder() {
    let dir = std::env::temp_dir().join(format!("vfm-save-dir-{}", std::process::id()));
    let path = dir.join("new").join("sim.rrd");
    let out = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args(["sim", "--scene", "finger", "--duration-s", "0.02", "--save"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = rows_per_entity(&std::fs::read(&path).unwrap()).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(
        rows.temporal(paths::OBJECT_TRUTH),
        3,
        "100 Hz over 20 ms, from the first sample"
    );
}

/// A `goto` recording, from the twin and through the virtual finger, as a user makes it: every view
/// of the rig's default blueprint has data; the grip series is the f_b the run reports; the first
/// control frame is at the JSON's first frame time.
#[test]
fn goto_recordings_fill_every_view_with_the_run_s_own_numbers() {
    let dir = std::env::temp_dir().join(format!("vfm-goto-views-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (rig, layout) in [
        ("twin", Layout::run_loop(true, false)),
        ("virtual-finger", Layout::run_loop(true, true)),
    ] {
        let rrd = dir.join(format!("{rig}.rrd"));
        let json = dir.join(format!("{rig}.json"));
        let out = Command::new(env!("CARGO_BIN_EXE_vfm"))
            .args([
                "goto",
                "--x-mm",
                "6",
                "--y-mm",
                "-4",
                "--timeout-s",
                "10",
                "--rig",
                rig,
            ])
            .arg("--save")
            .arg(&rrd)
            .arg("--json")
            .arg(&json)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{rig}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let rows = rows_per_entity(&std::fs::read(&rrd).unwrap()).unwrap();
        let paths_logged = rows.paths();
        for origin in layout.view_origins() {
            let has_data = paths_logged.iter().any(|p| {
                (p == origin || p.starts_with(&format!("{origin}/")))
                    && (rows.temporal(p) > 0 || rows.static_(p) > 0)
                    // the series' static names are not data
                    && !(p.starts_with("plots/") && rows.temporal(p) == 0)
            });
            assert!(has_data, "{rig}: the view at {origin} has no data");
        }
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let f_b = report["run"]["grip_n"]
            .as_f64()
            .expect("the run reports f_b");
        let grip = &rows.scalars[paths::GRIP_FORCE_N];
        assert!(!grip.is_empty());
        for g in grip {
            assert!(
                (g - f_b).abs() <= 0.02 * f_b,
                "{rig}: grip series {g} N, f_b {f_b} N"
            );
        }
        let first_json_s = report["run"]["frames"][0]["t_s"].as_f64().unwrap();
        let first_recorded_s = rows.first_sim_time_s[paths::THETA_COMMANDED_DEG];
        assert!(
            (first_recorded_s - first_json_s).abs() < 1e-6,
            "{rig}: the recording starts at {first_recorded_s} s, the JSON at {first_json_s} s"
        );
        // The forces are the run's own: the ball's mean normal force near f_b, the pad's positive.
        let ball = &rows.scalars[paths::BALL_NORMAL_N];
        let mean_ball = ball.iter().sum::<f64>() / ball.len() as f64;
        assert!(
            (mean_ball - f_b).abs() < 0.5 * f_b,
            "{rig}: ball normal force mean {mean_ball} N against f_b {f_b} N"
        );
    }
}

/// `--connect` to an address where no viewer listens fails fast with a message, not a hang.
#[test]
fn connect_to_no_viewer_fails_within_seconds() {
    let start = std::time::Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args([
            "goto",
            "--x-mm",
            "5",
            "--y-mm",
            "0",
            "--connect",
            "rerun+http://127.0.0.1:1/proxy",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(start.elapsed() < std::time::Duration::from_secs(10));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("no Rerun viewer at rerun+http://127.0.0.1:1/proxy"),
        "{stderr}"
    );
}

/// `vfm sim --camera` logs the overhead camera at its 30 Hz: the frame, the detected markers and
/// the tracker's pose, with the camera view in the blueprint.
#[test]
fn vfm_sim_camera_logs_frames_detections_and_the_tracked_pose() {
    let path = std::env::temp_dir().join(format!("vfm-sim-camera-{}.rrd", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args(["sim", "--duration-s", "0.1", "--camera", "--save"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = rows_per_entity(&std::fs::read(&path).unwrap()).unwrap();
    std::fs::remove_file(&path).ok();
    // frames at 0, 33, 67 and 100 ms
    assert_eq!(rows.temporal(paths::CAMERA_IMAGE), 4);
    assert_eq!(rows.temporal(paths::MARKERS), 4);
    assert!(
        rows.temporal(paths::OBJECT_ESTIMATE) >= 3,
        "{:?}",
        rows.temporal_rows
    );
    let refused = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args(["sim", "--camera"])
        .output()
        .unwrap();
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--save"));
}

/// An experiment's sweep takes the Rerun flags: a recording per point, each with its run's frames;
/// `--stdout` (one stream) is refused before anything runs.
#[test]
fn a_sweep_records_each_point_on_its_own() {
    let dir = std::env::temp_dir().join(format!("vfm-sweep-rrd-{}", std::process::id()));
    let rrd = dir.join("sweep.rrd");
    let out = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args([
            "experiment",
            "frequency",
            "--model",
            "reduced",
            "--freqs",
            "150,200",
        ])
        .args(["--steps", "4", "--out"])
        .arg(dir.join("out"))
        .arg("--save")
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for point in ["150hz", "200hz"] {
        let file = dir.join(format!("sweep-{point}.rrd"));
        let rows = rows_per_entity(&std::fs::read(&file).unwrap()).unwrap();
        assert!(
            rows.temporal(paths::THETA_COMMANDED_DEG) > 10,
            "{point}: {:?}",
            rows.temporal_rows
        );
    }
    let refused = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args([
            "experiment",
            "frequency",
            "--model",
            "reduced",
            "--freqs",
            "150",
        ])
        .args(["--steps", "4", "--stdout", "--out"])
        .arg(dir.join("refused"))
        .output()
        .unwrap();
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--save FILE.rrd"));
}

/// A full-state goal's recording plots the object's orientation against the goal's (beyond the
/// thesis): φ measured and true each frame, the goal's φ as asked, and the true φ ending at it.
#[test]
fn a_full_state_goal_s_recording_plots_the_orientation_against_its_goal() {
    let rrd = std::env::temp_dir().join(format!("vfm-full-state-{}.rrd", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args([
            "goto",
            "--x-mm",
            "4",
            "--y-mm",
            "3",
            "--phi-deg",
            "20",
            "--pose",
            "truth",
            "--save",
        ])
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = rows_per_entity(&std::fs::read(&rrd).unwrap()).unwrap();
    let goal = &rows.scalars[paths::YAW_GOAL_DEG];
    assert!(
        !goal.is_empty() && goal.iter().all(|g| (g - 20.0).abs() < 1e-9),
        "{goal:?}"
    );
    let truth = &rows.scalars[paths::YAW_TRUE_DEG];
    assert_eq!(truth.len(), rows.scalars[paths::YAW_MEASURED_DEG].len());
    let last = *truth.last().unwrap();
    assert!((last - 20.0).abs() < 3.0, "φ ends at {last:.2}°");
    assert!(
        rows.scalars[paths::ERM_DUTY_CYCLE]
            .iter()
            .all(|d| *d == 1.0),
        "the run was continuous"
    );
    std::fs::remove_file(rrd).ok();
}
