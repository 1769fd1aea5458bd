//! The camera pipeline: rendered frames of the twin through the ArUco tracker against MuJoCo's
//! ground truth, explicit not-tracked results, the intrinsics file, bad input, calibration, the 30
//! Hz clock, the realism knobs and the video-file input.

use rand::{Rng, SeedableRng};

use vfm_core::wrap_pi;
use vfm_twin::camera::{
    intrinsics_of, marker_layout, markers_visible, pose_kinematically, visible_object_markers,
    TwinCamera, CAMERA_RATE_HZ,
};
use vfm_twin::names::OVERHEAD_CAMERA;
use vfm_twin::{ModelSource, ObjectKind, SceneKind, Twin, TwinConfig};
use vfm_vision::calibrate::{synthetic_view, Calibrator, Chessboard};
use vfm_vision::detector::DetectedMarker;
use vfm_vision::markers::{
    label_file_name, label_image, GENERATED_IDS, OBJECT_MARKER_IDS, REFERENCE_MARKER_ID,
};
use vfm_vision::tracker::TrackerSettings;
use vfm_vision::{
    CameraIntrinsics, Degradation, Frame, MarkerLayout, NotTracked, ObjectMarker, ObjectTracker,
    Observation, VideoInput, VideoSource, VisionError,
};

struct Rig {
    twin: Twin,
    camera: TwinCamera,
    tracker: ObjectTracker,
}

fn rig() -> Rig {
    let twin = Twin::new(TwinConfig::default()).expect("twin");
    let camera = TwinCamera::new(&twin).expect("renderer (EGL)");
    let layout = marker_layout(&twin).unwrap();
    let tracker = ObjectTracker::new(
        camera.intrinsics().clone(),
        &layout,
        "disk",
        TrackerSettings::default(),
    )
    .unwrap();
    Rig {
        twin,
        camera,
        tracker,
    }
}

fn temp_path(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("vfm-vision-{}-{name}", std::process::id()))
}

/// Poses (x, y, yaw) with the reference and at least one object marker in clear view at
/// `inclination_deg`, drawn from a fixed seed.
fn visible_poses(rig: &mut Rig, inclination_deg: f64, n: usize, seed: u64) -> Vec<(f64, f64, f64)> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut poses = Vec::new();
    while poses.len() < n {
        let pose = (
            rng.gen_range(-0.02..0.02),
            rng.gen_range(-0.02..0.02),
            rng.gen_range(-3.1..3.1),
        );
        pose_kinematically(&mut rig.twin, inclination_deg, pose.0, pose.1, pose.2).unwrap();
        if markers_visible(&mut rig.twin, &rig.camera).unwrap() {
            poses.push(pose);
        }
    }
    poses
}

#[test]
fn detected_pose_matches_ground_truth_level_and_inclined() {
    let mut rig = rig();
    for inclination_deg in [0.0, 30.0] {
        let mut position_mm = Vec::new();
        for (i, (x, y, yaw)) in visible_poses(&mut rig, inclination_deg, 4, 7)
            .into_iter()
            .enumerate()
        {
            pose_kinematically(&mut rig.twin, inclination_deg, x, y, yaw).unwrap();
            let frame = rig.camera.render(&rig.twin).unwrap();
            let observation = rig.tracker.observe(&frame, i as f64).unwrap();
            let Observation::Tracked(t) = observation else {
                panic!("pose {i} at {inclination_deg}°: {observation:?}")
            };
            let truth = rig.twin.object_pose_o();
            let error_mm = (t.pose_o.x_m - truth.x_m).hypot(t.pose_o.y_m - truth.y_m) * 1e3;
            let error_deg = wrap_pi(t.pose_o.yaw_rad - truth.yaw_rad).abs().to_degrees();
            assert!(
                error_mm < 1.0 && error_deg < 1.0,
                "{inclination_deg}° pose {i}: {error_mm:.3} mm, {error_deg:.3}°"
            );
            // the point the thesis drove (its single marker's centre) is tracked as well
            let marker = rig.twin.marker_pose_o();
            let thesis_point = t.pose_o.point(
                vfm_twin::scene::marker_offset_m(&ModelSource::Embedded, ObjectKind::Disk).unwrap(),
            );
            let marker_mm =
                (thesis_point.x_m - marker.x_m).hypot(thesis_point.y_m - marker.y_m) * 1e3;
            assert!(
                marker_mm < 1.0,
                "{inclination_deg}° pose {i}: marker point off by {marker_mm:.3} mm"
            );
            // any point of the object follows from its pose: the first seen marker's centre, from
            // the object's origin
            let first = rig
                .tracker
                .board()
                .markers
                .iter()
                .find(|m| m.id == t.marker_id)
                .expect("a board marker");
            let via_pose = t.pose_o.point(first.offset_m);
            assert!((via_pose.x_m - t.marker_o.x_m).hypot(via_pose.y_m - t.marker_o.y_m) < 1e-9);
            assert!(t.markers_used >= 1);
            assert_eq!(t.timestamp_s, i as f64);
            position_mm.push(error_mm);
        }
        let mean = position_mm.iter().sum::<f64>() / position_mm.len() as f64;
        assert!(
            mean < 0.5,
            "{inclination_deg}°: mean position error {mean:.3} mm"
        );
    }
}

#[test]
fn the_fingers_hide_some_board_markers_and_the_others_track() {
    let mut rig = rig();
    // The disk's id-10 marker (33 mm from its centre) sits right under the passive fingertip, and
    // the old single marker's place (24 mm) too: the rest of the board still gives the pose.
    for (x, y, yaw) in [
        (0.0, 0.0, std::f64::consts::PI),
        (0.0, -0.024, std::f64::consts::FRAC_PI_2),
        (0.012, 0.016, 0.3),
    ] {
        pose_kinematically(&mut rig.twin, 0.0, x, y, yaw).unwrap();
        let visible = visible_object_markers(&mut rig.twin, &rig.camera).unwrap();
        assert!(
            (1..10).contains(&visible),
            "{visible} markers in view at ({x}, {y}, {yaw})"
        );
        let frame = rig.camera.render(&rig.twin).unwrap();
        let Observation::Tracked(t) = rig.tracker.observe(&frame, 1.5).unwrap() else {
            panic!("({x}, {y}): not tracked")
        };
        let truth = rig.twin.object_pose_o();
        let error_mm = (t.pose_o.x_m - truth.x_m).hypot(t.pose_o.y_m - truth.y_m) * 1e3;
        assert!(
            error_mm < 1.0 && (t.markers_used as usize) < 10,
            "({x}, {y}): {error_mm:.3} mm from {} markers",
            t.markers_used
        );
    }
}

#[test]
fn hidden_or_absent_markers_report_not_tracked() {
    let mut rig = rig();
    pose_kinematically(&mut rig.twin, 0.0, 0.01, 0.0, 0.0).unwrap();
    let frame = rig.camera.render(&rig.twin).unwrap();
    // Every object marker hidden (only the reference left): no pose.
    let only_reference: Vec<DetectedMarker> = rig
        .tracker
        .detector()
        .detect(&frame)
        .unwrap()
        .into_iter()
        .filter(|d| d.id == REFERENCE_MARKER_ID)
        .collect();
    match rig
        .tracker
        .observe_detections(&only_reference, 1.5)
        .unwrap()
    {
        Observation::NotTracked {
            timestamp_s,
            reason: NotTracked::ObjectMarkerMissing { seen_ids },
        } => {
            assert_eq!(timestamp_s, 1.5);
            assert_eq!(seen_ids, vec![REFERENCE_MARKER_ID]);
        }
        other => panic!("hidden markers gave {other:?}"),
    }
    // The reference hidden: no pose either.
    let no_reference: Vec<DetectedMarker> = rig
        .tracker
        .detector()
        .detect(&frame)
        .unwrap()
        .into_iter()
        .filter(|d| d.id != REFERENCE_MARKER_ID)
        .collect();
    assert!(matches!(
        rig.tracker.observe_detections(&no_reference, 1.5).unwrap(),
        Observation::NotTracked {
            reason: NotTracked::ReferenceMissing { .. },
            ..
        }
    ));
    // Nothing in view at all (a grey frame, as from a covered lens).
    let grey = Frame::new(640, 480, vec![128; 640 * 480 * 3]).unwrap();
    assert_eq!(
        rig.tracker.observe(&grey, 2.0).unwrap(),
        Observation::NotTracked {
            timestamp_s: 2.0,
            reason: NotTracked::NoMarker
        }
    );
    // A frame of the wrong size is an error, not an observation.
    let small = Frame::new(320, 240, vec![0; 320 * 240 * 3]).unwrap();
    assert!(matches!(
        rig.tracker.observe(&small, 0.0),
        Err(VisionError::ImageSize { .. })
    ));
}

#[test]
fn a_marker_with_another_id_is_ignored() {
    let mut rig = rig();
    let (x, y, yaw) = visible_poses(&mut rig, 0.0, 1, 3)[0];
    pose_kinematically(&mut rig.twin, 0.0, x, y, yaw).unwrap();
    let frame = rig.camera.render(&rig.twin).unwrap();
    // A tracker told the object carries only id 9: the disk's markers must not be taken for it.
    let mut layout = marker_layout(&rig.twin).unwrap();
    let first = layout.objects[0].markers[0].clone();
    layout.objects[0].markers = vec![ObjectMarker { id: 9, ..first }];
    let mut tracker = ObjectTracker::new(
        rig.camera.intrinsics().clone(),
        &layout,
        "disk",
        TrackerSettings::default(),
    )
    .unwrap();
    let detections = rig.tracker.detector().detect(&frame).unwrap();
    let mut ids: Vec<i32> = detections.iter().map(|d| d.id).collect();
    ids.sort_unstable();
    match tracker.observe(&frame, 0.0).unwrap() {
        Observation::NotTracked {
            reason: NotTracked::ObjectMarkerMissing { seen_ids },
            ..
        } => assert_eq!(seen_ids, ids),
        other => panic!("{other:?}"),
    }
    // A marker of an unknown id in view is ignored: the pose is the same with it.
    let base = rig.tracker.observe_detections(&detections, 0.0).unwrap();
    let mut stranger = detections.clone();
    stranger.push(DetectedMarker {
        id: 9,
        ..detections.iter().find(|d| d.id != 0).unwrap().clone()
    });
    assert_eq!(
        rig.tracker.observe_detections(&stranger, 0.0).unwrap(),
        base
    );
    // Two markers with one of the object's ids: ambiguous, not a pose.
    let id = detections.iter().find(|d| d.id != 0).unwrap().id;
    let mut doubled: Vec<DetectedMarker> =
        detections.iter().filter(|d| d.id == id).cloned().collect();
    doubled.extend(detections.iter().cloned());
    let observation = rig.tracker.observe_detections(&doubled, 0.0).unwrap();
    assert_eq!(
        observation,
        Observation::NotTracked {
            timestamp_s: 0.0,
            reason: NotTracked::DuplicateMarker { id }
        }
    );
}

#[test]
fn marker_ids_and_sizes_come_from_the_model() {
    let rig = rig();
    let layout = marker_layout(&rig.twin).unwrap();
    assert_eq!(layout.dictionary, "DICT_4X4_50");
    assert_eq!(layout.reference.id, REFERENCE_MARKER_ID);
    assert_eq!(layout.reference.size_mm, 20.0);
    let disk_ids: Vec<i32> = layout.objects[0].markers.iter().map(|m| m.id).collect();
    assert_eq!(
        disk_ids,
        OBJECT_MARKER_IDS
            .iter()
            .find(|(o, _)| *o == "disk")
            .unwrap()
            .1
            .clone()
            .collect::<Vec<_>>()
    );
    assert!(layout.objects[0]
        .markers
        .iter()
        .all(|m| m.size_mm == 12.0 && (m.offset_m[0].hypot(m.offset_m[1]) - 0.033).abs() < 1e-6));
    // the flag sits beside the fingertip, flush with the roller-ball housing, 3.6 mm over the
    // disk's top
    assert!(
        (layout.reference.position_o_m[1] + 0.030).abs() < 1e-3,
        "{:?}",
        layout.reference
    );
    assert!(
        (layout.reference.height_above_object_m - 0.0036).abs() < 3e-4,
        "{:?}",
        layout.reference
    );
    let intrinsics = intrinsics_of(rig.twin.model(), OVERHEAD_CAMERA, 640, 480).unwrap();
    let f = 0.5 * 480.0 / (21.5f64.to_radians()).tan();
    assert!((intrinsics.fx - f).abs() < 1e-9 && (intrinsics.cx - 319.5).abs() < 1e-12);
}

#[test]
fn every_object_carries_its_board_and_layout_files_round_trip() {
    let mut all_ids = vec![REFERENCE_MARKER_ID];
    for object in ObjectKind::ALL {
        let twin = Twin::new(TwinConfig {
            object,
            scene: SceneKind::Finger,
            ..TwinConfig::default()
        })
        .unwrap();
        let layout = marker_layout(&twin).unwrap();
        let ids: Vec<i32> = layout.objects[0].markers.iter().map(|m| m.id).collect();
        let expected = OBJECT_MARKER_IDS
            .iter()
            .find(|(o, _)| *o == object.file_stem())
            .unwrap()
            .1
            .clone()
            .collect::<Vec<_>>();
        assert_eq!(ids, expected, "{object:?}");
        assert!(ids.iter().all(|id| GENERATED_IDS.contains(id)));
        all_ids.extend(ids);
    }
    let n = all_ids.len();
    all_ids.sort_unstable();
    all_ids.dedup();
    assert_eq!(all_ids.len(), n, "an id is used twice");
    // version 2 round trip; a version-1 file (one marker per object) still reads, as a one-marker
    // board
    let twin = Twin::new(TwinConfig {
        scene: SceneKind::Finger,
        ..TwinConfig::default()
    })
    .unwrap();
    let layout = marker_layout(&twin).unwrap();
    let path = temp_path("layout.json");
    std::fs::write(&path, serde_json::to_string(&layout).unwrap()).unwrap();
    let read = MarkerLayout::load(&path).unwrap();
    assert_eq!(read.reference.id, layout.reference.id);
    for (a, b) in read.objects[0]
        .markers
        .iter()
        .zip(&layout.objects[0].markers)
    {
        assert!(
            a.id == b.id
                && a.size_mm == b.size_mm
                && (a.offset_m[0] - b.offset_m[0]).abs() < 1e-12
                && (a.yaw_rad - b.yaw_rad).abs() < 1e-12
        );
    }
    assert_eq!(
        read.objects[0].markers.len(),
        layout.objects[0].markers.len()
    );
    let mut v1 = serde_json::to_value(&layout).unwrap();
    v1["version"] = serde_json::json!(1);
    v1["objects"] = serde_json::json!([{ "object": "disk", "id": 1, "size_mm": 20.0, "offset_m": [0.0, 0.024], "yaw_rad": 0.0 }]);
    std::fs::write(&path, v1.to_string()).unwrap();
    let old = MarkerLayout::load(&path).unwrap();
    assert_eq!(
        old.objects[0].markers,
        vec![ObjectMarker {
            id: 1,
            size_mm: 20.0,
            offset_m: [0.0, 0.024],
            yaw_rad: 0.0
        }]
    );
    v1["objects"][0]["markers"] = serde_json::json!([]);
    std::fs::write(&path, v1.to_string()).unwrap();
    assert!(
        MarkerLayout::load(&path).is_err(),
        "unknown fields must be refused"
    );
    std::fs::remove_file(&path).ok();
}

#[test]
fn the_textures_in_the_model_are_what_the_generator_draws() {
    for id in GENERATED_IDS {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("models/assets")
            .join(label_file_name(id));
        let stored = Frame::load(&path).unwrap();
        let drawn = label_image(id, vfm_vision::markers::MODULE_PX).unwrap();
        let drawn = Frame::from_bgr_mat(&drawn).unwrap();
        assert_eq!(
            stored,
            drawn,
            "{} differs from `vfm make-markers`",
            path.display()
        );
    }
}

#[test]
fn the_camera_renders_at_30_hz_of_simulated_time() {
    let mut rig = rig();
    let mut stamps = Vec::new();
    let start = rig.twin.sim_time_s();
    let steps = rig.twin.steps_for(0.002);
    while rig.twin.sim_time_s() < start + 0.1 - 1e-9 {
        if let Some((frame, t)) = rig.camera.render_if_due(&mut rig.twin).unwrap() {
            assert_eq!((frame.width, frame.height), (640, 480));
            stamps.push(t);
        }
        rig.twin.step_n(steps).unwrap();
    }
    assert_eq!(stamps.len(), 3, "{stamps:?}");
    for w in stamps.windows(2) {
        // frames come at the first step on or after each tick: within one 2 ms step chunk
        assert!(
            (w[1] - w[0] - 1.0 / CAMERA_RATE_HZ).abs() < 0.0021,
            "{stamps:?}"
        );
    }
}

#[test]
fn intrinsics_file_round_trips_and_bad_files_fail_clearly() {
    let path = temp_path("intrinsics.json");
    let mut intrinsics = CameraIntrinsics::from_fovy(640, 480, 43.0, "test");
    intrinsics.distortion = [-0.12, 0.05, 0.001, -0.002, 0.0];
    intrinsics.rms_reprojection_px = Some(0.2);
    intrinsics.save(&path).unwrap();
    assert_eq!(CameraIntrinsics::load(&path).unwrap(), intrinsics);
    // undistortion inverts the distortion model
    let p = [0.05, -0.03, 0.3];
    let uv = intrinsics.project(p);
    let xy = intrinsics.unproject(uv);
    assert!((xy[0] - p[0] / p[2]).abs() < 1e-9 && (xy[1] - p[1] / p[2]).abs() < 1e-9);

    std::fs::write(&path, "{ \"version\": 1, \"width\": 640 }").unwrap();
    let message = CameraIntrinsics::load(&path).unwrap_err().to_string();
    assert!(
        message.contains(&path.display().to_string()) && message.contains("missing field"),
        "{message}"
    );
    let mut text = serde_json::to_value(&intrinsics).unwrap();
    text["fx"] = serde_json::json!(-1.0);
    std::fs::write(&path, text.to_string()).unwrap();
    assert!(CameraIntrinsics::load(&path)
        .unwrap_err()
        .to_string()
        .contains("focal lengths must be positive"));
    std::fs::remove_file(&path).ok();
    let missing = CameraIntrinsics::load(&path).unwrap_err().to_string();
    assert!(
        missing.contains("cannot read") && missing.contains(&path.display().to_string()),
        "{missing}"
    );
}

#[test]
fn corrupt_images_and_missing_files_give_clear_errors() {
    let path = temp_path("corrupt.png");
    std::fs::write(&path, b"\x89PNG\r\n\x1a\nthis is not an image").unwrap();
    let err = Frame::load(&path).unwrap_err();
    assert!(matches!(err, VisionError::CorruptImage { .. }), "{err}");
    assert!(err.to_string().contains(&path.display().to_string()));
    std::fs::remove_file(&path).ok();
    let err = Frame::load(&path).unwrap_err();
    assert!(
        matches!(err, VisionError::Read { .. }) && err.to_string().contains("No such file"),
        "{err}"
    );
    let err = VideoSource::open(VideoInput::File(temp_path("missing.avi")), None, None)
        .err()
        .expect("missing video opened");
    assert!(
        err.to_string().contains("missing.avi") && err.to_string().contains("no such file"),
        "{err}"
    );
    assert!(Frame::new(640, 480, vec![0; 10]).is_err());
}

/// PNGs of `count` frames rendered at random poses with the markers in view (seeded), at 10°.
fn rendered_pngs(rig: &mut Rig, count: usize, seed: u64) -> Vec<Vec<u8>> {
    visible_poses(rig, 10.0, count, seed)
        .into_iter()
        .map(|(x, y, yaw)| {
            pose_kinematically(&mut rig.twin, 10.0, x, y, yaw).unwrap();
            rig.camera.render(&rig.twin).unwrap().to_png().unwrap()
        })
        .collect()
}

#[test]
fn a_recorded_image_sequence_is_tracked_through_the_same_module() {
    let mut rig = rig();
    let dir = temp_path("sequence");
    std::fs::create_dir_all(&dir).unwrap();
    for (i, png) in rendered_pngs(&mut rig, 3, 11).iter().enumerate() {
        std::fs::write(dir.join(format!("frame_{i:03}.png")), png).unwrap();
    }
    let pattern = dir.join("frame_%03d.png");
    let mut source =
        VideoSource::open(VideoInput::parse(pattern.to_str().unwrap()), None, None).unwrap();
    let mut tracked = 0;
    while let Some((frame, t)) = source.next_frame().unwrap() {
        if let Observation::Tracked(_) = rig.tracker.observe(&frame, t).unwrap() {
            tracked += 1;
        }
    }
    assert_eq!((source.frames_read(), tracked), (3, 3));
    std::fs::remove_dir_all(&dir).ok();
}

/// An image of a sequence that does not decode is one corrupt frame, named, and the sequence goes
/// on: OpenCV's own reader would end it there and drop the rest unsaid.
#[test]
fn a_corrupt_image_in_a_sequence_is_one_corrupt_frame_and_the_rest_is_read() {
    let mut rig = rig();
    let dir = temp_path("corrupt-sequence");
    std::fs::create_dir_all(&dir).unwrap();
    for (i, png) in rendered_pngs(&mut rig, 4, 12).iter().enumerate() {
        // the second image cut short, as a full disk or a dropped transfer leaves it
        let bytes = if i == 1 {
            &png[..png.len() / 3]
        } else {
            &png[..]
        };
        std::fs::write(dir.join(format!("{i:04}.png")), bytes).unwrap();
    }
    let mut source =
        VideoSource::open(VideoInput::File(dir.join("%04d.png")), None, Some(30.0)).unwrap();
    let mut outcomes = Vec::new();
    loop {
        match source.next_frame() {
            Ok(Some((frame, t))) => {
                let tracked = matches!(
                    rig.tracker.observe(&frame, t).unwrap(),
                    Observation::Tracked(_)
                );
                outcomes.push(format!("{t:.4} tracked {tracked}"));
            }
            Ok(None) => break,
            Err(e) => {
                assert!(e.to_string().contains("0001.png"), "{e}");
                outcomes.push(format!("{:.4} corrupt", source.last_stamp_s()));
            }
        }
    }
    assert_eq!(
        outcomes,
        [
            "0.0000 tracked true",
            "0.0333 corrupt",
            "0.0667 tracked true",
            "0.1000 tracked true"
        ]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn realism_knobs_are_reproducible_and_validated() {
    let frame = Frame::new(64, 48, (0..64 * 48 * 3).map(|i| (i % 251) as u8).collect()).unwrap();
    let webcam = Degradation::WEBCAM;
    let a = webcam.apply(&frame, 5).unwrap();
    assert_eq!(a, webcam.apply(&frame, 5).unwrap());
    assert_ne!(a, webcam.apply(&frame, 6).unwrap());
    assert_ne!(a, frame);
    assert_eq!(Degradation::CLEAN.apply(&frame, 5).unwrap(), frame);
    let dark = Degradation {
        exposure_gain: 0.5,
        ..Degradation::CLEAN
    }
    .apply(&frame, 0)
    .unwrap();
    // a degraded frame is the luma the tracker reads (Y = 0.299 R + 0.587 G + 0.114 B), scaled
    let luma =
        |p: &[u8]| 0.299 * f64::from(p[0]) + 0.587 * f64::from(p[1]) + 0.114 * f64::from(p[2]);
    assert!(dark
        .rgb
        .chunks_exact(3)
        .zip(frame.rgb.chunks_exact(3))
        .all(|(d, f)| d[0] == d[1]
            && d[1] == d[2]
            && (f64::from(d[0]) - luma(f) * 0.5).abs() <= 1.0));
    for bad in [
        Degradation {
            exposure_gain: 0.0,
            ..Degradation::CLEAN
        },
        Degradation {
            noise_sigma: -1.0,
            ..Degradation::CLEAN
        },
        Degradation {
            blur_sigma_px: f64::NAN,
            ..Degradation::CLEAN
        },
        Degradation {
            jpeg_quality: 101,
            ..Degradation::CLEAN
        },
    ] {
        assert!(bad.apply(&frame, 0).is_err(), "{bad:?} accepted");
    }
}

#[test]
fn chessboard_calibration_recovers_the_intrinsics() {
    let truth = CameraIntrinsics::from_fovy(640, 480, 43.0, "truth");
    let board = Chessboard {
        inner_cols: 9,
        inner_rows: 6,
        square_mm: 25.0,
    };
    let mut calibrator = Calibrator::new(board).unwrap();
    for i in 0..8 {
        let a = f64::from(i) * 0.8;
        let r = nalgebra::Rotation3::from_euler_angles(0.3 * a.cos(), 0.3 * a.sin(), 0.1 * a)
            .into_inner();
        let t = nalgebra::Vector3::new(-0.1, -0.0625, 0.4)
            + nalgebra::Vector3::new(0.02 * a.sin(), 0.02 * a.cos(), 0.02 * f64::from(i % 3));
        let view = synthetic_view(&board, &truth, &r, &t).unwrap();
        assert!(
            calibrator.add_frame(&view).unwrap(),
            "board not found in view {i}"
        );
    }
    let found = calibrator.calibrate("synthetic").unwrap();
    assert!(
        (found.fx / truth.fx - 1.0).abs() < 0.005 && (found.fy / truth.fy - 1.0).abs() < 0.005,
        "{found:?}"
    );
    assert!(
        (found.cx - truth.cx).abs() < 3.0 && (found.cy - truth.cy).abs() < 3.0,
        "{found:?}"
    );
    assert!(found.rms_reprojection_px.unwrap() < 0.5);
    let blank = Frame::new(640, 480, vec![200; 640 * 480 * 3]).unwrap();
    let mut empty = Calibrator::new(board).unwrap();
    assert!(!empty.add_frame(&blank).unwrap());
    assert!(empty
        .calibrate("x")
        .unwrap_err()
        .to_string()
        .contains("not found in any frame"));
}

#[test]
fn camera_check_writes_the_report_fields() {
    let path = temp_path("camera-check.json");
    let frames_dir = temp_path("frames");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args([
            "camera-check",
            "--frames",
            "4",
            "--realism",
            "webcam",
            "--json",
        ])
        .arg(&path)
        .arg("--save-frames")
        .arg(&frames_dir)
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
        "detection_rate",
        "render_ms",
        "detect_ms",
        "opencv_detect_ms",
        "detect_overhead_ratio",
        "frames",
    ] {
        assert!(
            json.get(field).is_some_and(|v| v.is_number()),
            "missing `{field}` in {json}"
        );
    }
    for field in ["position_error_mm", "orientation_error_deg"] {
        for stat in ["mean", "p95", "max"] {
            assert!(json[field][stat].is_number(), "missing {field}.{stat}");
        }
    }
    assert_eq!(json["frames"], 4);
    assert_eq!(std::fs::read_dir(&frames_dir).unwrap().count(), 4);
    std::fs::remove_file(&path).ok();
    std::fs::remove_dir_all(&frames_dir).ok();
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args(["camera-check", "--frames", "0"])
        .output()
        .unwrap();
    assert!(
        !bad.status.success()
            && String::from_utf8_lossy(&bad.stderr).contains("--frames must be at least 1")
    );
}

/// On the rig: `VFM_CAMERA=0 VFM_INTRINSICS=intrinsics.json VFM_MARKERS=markers.json
/// [VFM_OBJECT=disk] cargo test --release -- --ignored real_camera` tracks 30 frames of the real
/// webcam.
#[test]
#[ignore = "needs a webcam: set VFM_CAMERA, VFM_INTRINSICS and VFM_MARKERS"]
fn real_camera_frames_are_tracked() {
    let var = |name: &str| std::env::var(name).unwrap_or_else(|_| panic!("set {name}"));
    let intrinsics = CameraIntrinsics::load(std::path::Path::new(&var("VFM_INTRINSICS"))).unwrap();
    let layout = vfm_vision::MarkerLayout::load(std::path::Path::new(&var("VFM_MARKERS"))).unwrap();
    let object = std::env::var("VFM_OBJECT").unwrap_or_else(|_| "disk".into());
    let size = (intrinsics.width, intrinsics.height);
    let mut tracker =
        ObjectTracker::new(intrinsics, &layout, &object, TrackerSettings::default()).unwrap();
    let mut source = VideoSource::open(
        VideoInput::parse(&var("VFM_CAMERA")),
        Some(size),
        Some(30.0),
    )
    .unwrap();
    let mut tracked = 0;
    for _ in 0..30 {
        let (frame, t) = source.next_frame().unwrap().expect("a frame");
        let observation = tracker.observe(&frame, t).unwrap();
        println!("{observation:?}");
        tracked += usize::from(observation.tracked().is_some());
    }
    assert!(tracked >= 27, "tracked {tracked} of 30 frames");
}

#[test]
fn a_pose_flip_and_a_misdetected_corner_are_reported() {
    let mut rig = rig();
    let (x, y, yaw) = visible_poses(&mut rig, 0.0, 1, 5)[0];
    pose_kinematically(&mut rig.twin, 0.0, x, y, yaw).unwrap();
    let frame = rig.camera.render(&rig.twin).unwrap();
    let detections = rig.tracker.detector().detect(&frame).unwrap();
    assert!(rig
        .tracker
        .observe_detections(&detections, 0.0)
        .unwrap()
        .tracked()
        .is_some());
    // The reference and one object marker only (with several, the others outvote a bad one).
    let object_id = detections
        .iter()
        .find(|d| d.id != REFERENCE_MARKER_ID)
        .unwrap()
        .id;
    let all = detections.clone();
    let detections: Vec<DetectedMarker> = all
        .iter()
        .filter(|d| d.id == REFERENCE_MARKER_ID || d.id == object_id)
        .cloned()
        .collect();
    let object = detections.iter().position(|d| d.id == object_id).unwrap();
    let intrinsics = rig.camera.intrinsics().clone();
    // The object marker's corners as a 12 mm square tilted 50° from the camera (the reference is
    // seen square-on): no solution of the one agrees with the other's plane.
    let c = detections[object].centre_px();
    let centre = [
        (f64::from(c[0]) - intrinsics.cx) / intrinsics.fx * 0.27,
        (f64::from(c[1]) - intrinsics.cy) / intrinsics.fy * 0.27,
        0.27,
    ];
    let (s, t) = (
        0.006 * 50f64.to_radians().cos(),
        0.006 * 50f64.to_radians().sin(),
    );
    let mut tilted = detections.clone();
    for (k, (a, b)) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .into_iter()
        .enumerate()
    {
        let p = [centre[0] + a * 0.006, centre[1] + b * s, centre[2] + b * t];
        let uv = intrinsics.project(p);
        tilted[object].corners_px[k] = [uv[0] as f32, uv[1] as f32];
    }
    match rig.tracker.observe_detections(&tilted, 0.5).unwrap() {
        Observation::NotTracked {
            timestamp_s: 0.5,
            reason: NotTracked::PoseFlip {
                normal_disagreement_deg,
            },
        } => {
            assert!(normal_disagreement_deg > 20.0, "{normal_disagreement_deg}")
        }
        other => panic!("tilted object marker gave {other:?}"),
    }
    // One corner 6 px off (~2.5 mm on a 12 mm marker): no plane explains both markers (or the bent
    // marker's own pose no longer lies in the reference's plane).
    let mut bent = detections.clone();
    bent[object].corners_px[2][0] += 6.0;
    match rig.tracker.observe_detections(&bent, 0.0).unwrap() {
        Observation::NotTracked {
            reason: NotTracked::BadFit { residual_mm },
            ..
        } => assert!(residual_mm > 1.0),
        Observation::NotTracked {
            reason: NotTracked::PoseFlip {
                normal_disagreement_deg,
            },
            ..
        } => assert!(normal_disagreement_deg > 20.0),
        other => panic!("misdetected corner gave {other:?}"),
    }
    // The marker seen 30 % larger than printed: its plane still agrees, its square does not fit.
    let mut bent = detections.clone();
    let c = bent[object].centre_px();
    for p in &mut bent[object].corners_px {
        *p = [c[0] + 1.3 * (p[0] - c[0]), c[1] + 1.3 * (p[1] - c[1])];
    }
    match rig.tracker.observe_detections(&bent, 0.0).unwrap() {
        Observation::NotTracked {
            reason: NotTracked::BadFit { residual_mm },
            ..
        } => assert!(residual_mm > 1.0),
        other => panic!("misdetected corners gave {other:?}"),
    }
    // With the rest of the board in view, the bent marker is dropped and the others give the pose.
    let mut bent_all = all.clone();
    let k = bent_all.iter().position(|d| d.id == object_id).unwrap();
    bent_all[k].corners_px[2][0] += 6.0;
    let seen = all.iter().filter(|d| d.id != REFERENCE_MARKER_ID).count() as u32;
    match rig.tracker.observe_detections(&bent_all, 0.0).unwrap() {
        Observation::Tracked(t) if seen > 1 => {
            assert!(
                t.markers_used >= 1 && t.markers_used < seen,
                "{} of {seen}",
                t.markers_used
            );
            let truth = rig.twin.object_pose_o();
            assert!((t.pose_o.x_m - truth.x_m).hypot(t.pose_o.y_m - truth.y_m) < 1e-3);
        }
        other if seen > 1 => panic!("bent marker among {seen} gave {other:?}"),
        _ => {}
    }
}

#[test]
fn calibrate_camera_writes_an_intrinsics_file_the_tracker_reads() {
    let path = temp_path("calibrated.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args(["calibrate-camera", "--synthetic", "--views", "12", "--out"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let found = CameraIntrinsics::load(&path).unwrap();
    let truth = CameraIntrinsics::from_fovy(640, 480, 43.0, "truth");
    assert!((found.fx / truth.fx - 1.0).abs() < 0.005, "{found:?}");
    std::fs::remove_file(&path).ok();
    let missing = std::process::Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args([
            "calibrate-camera",
            "--input",
            "/nonexistent/board.avi",
            "--out",
        ])
        .arg(&path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&missing.stderr);
    assert!(
        !missing.status.success()
            && stderr.contains("/nonexistent/board.avi")
            && stderr.contains("no such file"),
        "{stderr}"
    );
    assert!(!path.exists());
}

#[test]
fn the_twin_tracks_its_object_while_the_erm_drives_it() {
    // A start pose with both markers in view, found on a kinematic copy.
    let mut probe = rig();
    let (x, y, yaw) = visible_poses(&mut probe, 0.0, 1, 21)[0];
    let config = TwinConfig {
        object_start_m: [x, y],
        object_start_yaw_rad: yaw,
        ..TwinConfig::default()
    };
    let mut twin = Twin::new(config).unwrap();
    let mut tracking = vfm_twin::camera::TwinTracking::new(&twin, Degradation::CLEAN, 1).unwrap();
    twin.set_erm(200.0, vfm_core::Spin::Ccw);
    let chunk = twin.steps_for(0.001);
    let (mut frames, mut tracked) = (0, 0);
    let start = twin.object_pose_o();
    for _ in 0..250 {
        twin.step_n(chunk).unwrap();
        if let Some(observation) = tracking.poll(&mut twin).unwrap() {
            frames += 1;
            if let Observation::Tracked(t) = observation {
                tracked += 1;
                let truth = twin.object_pose_o();
                let error_mm = (t.pose_o.x_m - truth.x_m).hypot(t.pose_o.y_m - truth.y_m) * 1e3;
                assert!(
                    error_mm < 1.0,
                    "at {:.3} s: {error_mm:.3} mm",
                    t.timestamp_s
                );
                assert!((t.timestamp_s - twin.sim_time_s()).abs() < 1e-9);
            }
        }
    }
    let end = twin.object_pose_o();
    let moved_mm = (end.x_m - start.x_m).hypot(end.y_m - start.y_m) * 1e3;
    assert!(moved_mm > 1.0, "the disk moved only {moved_mm:.2} mm");
    assert_eq!(frames, 8, "0.25 s at 30 Hz");
    assert!(tracked >= 6, "tracked {tracked} of {frames}");
}

#[test]
fn a_closed_loop_through_the_camera_reaches_a_goal_the_fingers_used_to_hide() {
    // (10, -5) mm: on the way, the single marker the disk used to carry slid under the passive
    // fingertip and tracking was lost; the board keeps it tracked on webcam-like frames.
    use vfm_core::control::{GoalController, GOAL_TOLERANCE_M};
    use vfm_core::{run_controller, RunSettings, SafeRig};
    use vfm_twin::{PoseMode, TwinRig};
    let twin = Twin::new(TwinConfig::default()).unwrap();
    let mut rig = SafeRig::new(
        TwinRig::with_camera(
            twin,
            PoseMode::Camera,
            30.0,
            [0.0, 0.0],
            Degradation::WEBCAM,
            1,
        )
        .unwrap(),
    );
    let goal = [10e-3, -5e-3];
    let settings = RunSettings {
        timeout_s: 4.0,
        ..RunSettings::default()
    };
    let report = run_controller(
        &mut rig,
        &mut GoalController::direct(goal, GOAL_TOLERANCE_M),
        goal,
        &settings,
        |_| {},
    )
    .unwrap();
    assert!(report.reached, "{:?}", rig.events());
    assert!(
        report.final_true_error_mm.unwrap() < 3.0,
        "final error {:?} mm",
        report.final_true_error_mm
    );
    assert!(rig.events().is_empty(), "safety events: {:?}", rig.events());
}

/// `camera-check --save-raw` leaves everything needed to evaluate it again offline: the raw frames,
/// the truth, the intrinsics and the layout. The project's own tracker, run on those files alone,
/// gives every frame's pose and the report's mean error again.
#[test]
fn a_camera_check_can_be_re_evaluated_offline_from_its_saved_files() {
    let dir = temp_path("offline-check");
    let _ = std::fs::remove_dir_all(&dir);
    let json = dir.join("report.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args([
            "camera-check",
            "--frames",
            "20",
            "--seed",
            "3",
            "--realism",
            "webcam",
        ])
        .arg("--save-raw")
        .arg(&dir)
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let intrinsics = vfm_vision::CameraIntrinsics::load(&dir.join("intrinsics.json")).unwrap();
    let layout = vfm_vision::MarkerLayout::load(&dir.join("markers.json")).unwrap();
    let mut tracker =
        vfm_vision::ObjectTracker::new(intrinsics, &layout, "disk", TrackerSettings::default())
            .unwrap();
    let floats = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let mut errors = Vec::new();
    for (i, saved) in report["per_frame"].as_array().unwrap().iter().enumerate() {
        let frame = vfm_vision::Frame::load(&dir.join(format!("{i:04}.png"))).unwrap();
        let observation = tracker.observe(&frame, i as f64 / 30.0).unwrap();
        let ids: Vec<i64> = tracker
            .last_detections()
            .iter()
            .map(|d| i64::from(d.id))
            .collect();
        let saved_ids: Vec<i64> = saved["marker_ids"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_i64().unwrap())
            .collect();
        assert_eq!(ids, saved_ids, "frame {i}: detected ids");
        match (observation.tracked(), saved["measured_mm_deg"].is_array()) {
            (Some(t), true) => {
                let m = floats(&saved["measured_mm_deg"]);
                assert!((t.pose_o.x_m * 1e3 - m[0]).abs() < 1e-9, "frame {i}");
                assert!((t.pose_o.y_m * 1e3 - m[1]).abs() < 1e-9, "frame {i}");
                let truth = floats(&saved["truth_mm_deg"]);
                errors.push((t.pose_o.x_m * 1e3 - truth[0]).hypot(t.pose_o.y_m * 1e3 - truth[1]));
            }
            (None, false) => {}
            (offline, _) => panic!(
                "frame {i}: tracked offline {}, in the report not",
                offline.is_some()
            ),
        }
    }
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let saved_mean = report["position_error_mm"]["mean"].as_f64().unwrap();
    assert!(
        (mean - saved_mean).abs() < 1e-9,
        "offline {mean} against {saved_mean}"
    );
}

/// The camera in the loop has no hidden frame of lag: in a closed-loop run on the twin, the pose the
/// loop reads at each record is the truth of that same record (the frame is taken at the control
/// tick), not of the one before. (A 33.3 ms frame is 1,666.67 physics steps: a frame due between two
/// steps must still be taken at the tick.)
#[test]
fn the_pose_at_each_record_is_that_record_s_truth_not_the_previous_one_s() {
    use vfm_core::control::{GoalController, GOAL_TOLERANCE_M};
    let twin = Twin::new(TwinConfig::default()).unwrap();
    let mut rig = vfm_twin::TwinRig::with_camera(
        twin,
        vfm_twin::PoseMode::Camera,
        30.0,
        [0.0, 0.0],
        Degradation::CLEAN,
        1,
    )
    .unwrap();
    let goal = [12e-3, -8e-3];
    let report = vfm_core::run_controller(
        &mut rig,
        &mut GoalController::direct(goal, GOAL_TOLERANCE_M),
        goal,
        &vfm_core::RunSettings::default(),
        |_| {},
    )
    .unwrap();
    let (mut moving, mut same_better) = (0, 0);
    let mut same_errors = Vec::new();
    for pair in report.frames.windows(2) {
        let (prev, now) = (&pair[0], &pair[1]);
        let (Some(m), Some(t), Some(t_prev)) = (now.measured_mm, now.true_mm, prev.true_mm) else {
            continue;
        };
        // the record's pose is stamped at its own tick, and its latency says so
        assert!(
            (now.pose_stamp_s - now.t_s).abs() < 1e-4,
            "{} vs {}",
            now.pose_stamp_s,
            now.t_s
        );
        assert!(
            now.pose_latency_ms.abs() < 0.02,
            "latency {} ms",
            now.pose_latency_ms
        );
        let step = (t[0] - t_prev[0]).hypot(t[1] - t_prev[1]);
        if step < 0.3 {
            continue;
        }
        moving += 1;
        let same = (m[0] - t[0]).hypot(m[1] - t[1]);
        let previous = (m[0] - t_prev[0]).hypot(m[1] - t_prev[1]);
        same_errors.push(same);
        if same < previous {
            same_better += 1;
        }
    }
    assert!(moving >= 10, "only {moving} frames moved");
    assert!(
        same_better as f64 >= 0.9 * moving as f64,
        "the same record's truth is closer in {same_better} of {moving} moving frames"
    );
    let mean = same_errors.iter().sum::<f64>() / same_errors.len() as f64;
    assert!(
        mean < 0.3,
        "mean error against the same record's truth {mean:.3} mm"
    );
}

/// The scale does not hang on the reference marker's depth: a flag whose printed size is declared
/// 1 % wrong (a printer's scaling) moves the tracked position by ≤ 0.1 mm on average, level and
/// inclined, since the plane's distance is fitted from every marker's known geometry (the board's
/// spacing the most). Anchored at the flag's own depth, 1 % moved it ~0.5 mm at 30-60 mm from it.
#[test]
fn a_flag_declared_one_percent_wrong_moves_the_tracked_position_by_at_most_0_1_mm() {
    let mut rig = rig();
    let layout = marker_layout(&rig.twin).unwrap();
    let mut misdeclared = layout.clone();
    misdeclared.reference.size_mm *= 1.01;
    let mut wrong = ObjectTracker::new(
        rig.camera.intrinsics().clone(),
        &misdeclared,
        "disk",
        TrackerSettings::default(),
    )
    .unwrap();
    let mut shifts_mm = Vec::new();
    for inclination_deg in [0.0, 25.0] {
        for (i, (x, y, yaw)) in visible_poses(&mut rig, inclination_deg, 8, 3)
            .into_iter()
            .enumerate()
        {
            pose_kinematically(&mut rig.twin, inclination_deg, x, y, yaw).unwrap();
            let frame = rig.camera.render(&rig.twin).unwrap();
            let (Observation::Tracked(a), Observation::Tracked(b)) = (
                rig.tracker.observe(&frame, i as f64).unwrap(),
                wrong.observe(&frame, i as f64).unwrap(),
            ) else {
                continue;
            };
            shifts_mm.push((a.pose_o.x_m - b.pose_o.x_m).hypot(a.pose_o.y_m - b.pose_o.y_m) * 1e3);
        }
    }
    assert!(shifts_mm.len() >= 12, "{} poses tracked", shifts_mm.len());
    let mean = shifts_mm.iter().sum::<f64>() / shifts_mm.len() as f64;
    eprintln!(
        "1 % flag size error: mean shift {mean:.3} mm over {} poses",
        shifts_mm.len()
    );
    assert!(mean <= 0.1, "mean shift {mean:.3} mm: {shifts_mm:.3?}");
}

/// A pose the markers seen fix only loosely is refused, not passed on: with webcam-like frames the
/// ID card (12 mm markers at its corners, 37 mm from its centre, often one in view past the
/// fingers) gave single-marker poses 2-5 mm off with a residual well under the 1 mm gate (a yaw
/// and plane-normal error times the lever arm). The tracker predicts each pose's error from the
/// fit's geometry and reports `uncertain` where it is too large; no pose it keeps is 2 mm off.
#[test]
fn loosely_fixed_few_marker_poses_are_refused_and_no_kept_pose_is_2_mm_off() {
    use vfm_experiments::camera_check::{run_camera_check, CameraCheckConfig};
    let mut uncertain = 0;
    let mut kept = Vec::new();
    for seed in [1, 2] {
        let config = CameraCheckConfig {
            twin: TwinConfig {
                object: ObjectKind::IdCard,
                ..TwinConfig::default()
            },
            frames: 60,
            degradation: Degradation::WEBCAM,
            seed,
            ..CameraCheckConfig::default()
        };
        let report = run_camera_check(&config, |_, _, _| {}).unwrap();
        for f in &report.per_frame {
            match (&f.not_tracked, f.position_error_mm) {
                (Some(NotTracked::Uncertain { .. }), _) => uncertain += 1,
                (None, Some(e)) => kept.push((e, f.predicted_error_mm.unwrap(), f.index)),
                _ => {}
            }
        }
    }
    let worst = kept.iter().map(|k| k.0).fold(0.0, f64::max);
    assert!(uncertain > 0, "no pose was refused");
    assert!(kept.len() >= 25, "only {} poses kept", kept.len());
    assert!(worst < 2.0, "a kept pose is {worst:.2} mm off: {kept:.2?}");
}

/// Adaptive drive (beyond the thesis): easing the ERM off near the goal, checking at rest and
/// nudging, the camera-in-the-loop twin (webcam frames, a frame of delay) ends well inside the
/// thesis' 2 mm: a mean final error under 0.5 mm over a chain of goals, each starting where the
/// last ended, where the thesis' drive stops ~1.5 mm short.
#[test]
fn adaptive_drive_ends_within_half_a_millimetre_through_the_webcam() {
    use vfm_core::control::{AdaptiveDrive, GoalController, GOAL_TOLERANCE_M};
    use vfm_core::{run_controller, RunSettings, SafeRig};
    use vfm_twin::{PoseMode, TwinRig};
    let twin = Twin::new(TwinConfig::default()).unwrap();
    let mut rig = SafeRig::new(
        TwinRig::with_camera(
            twin,
            PoseMode::Camera,
            30.0,
            [0.0, 0.0],
            Degradation::WEBCAM,
            1,
        )
        .unwrap()
        .with_camera_latency_frames(1),
    );
    let settings = RunSettings {
        timeout_s: 6.0,
        ..RunSettings::default()
    };
    let goals = [[6e-3, -4e-3], [-8e-3, 5e-3], [3e-3, 12e-3], [10e-3, 2e-3]];
    let (mut measured, mut truth) = (Vec::new(), Vec::new());
    for goal in goals {
        let report = run_controller(
            &mut rig,
            &mut GoalController::direct(goal, GOAL_TOLERANCE_M)
                .with_adaptive_drive(AdaptiveDrive::DEFAULT),
            goal,
            &settings,
            |_| {},
        )
        .unwrap();
        assert!(report.reached, "goal {goal:?}: {:?}", rig.events());
        // the drive eased off: the last frames it drove ran below the full 200 Hz
        let last_drive = report.frames.iter().rev().find(|f| f.erm_on).unwrap();
        assert!(
            last_drive.erm_commanded_hz < 190.0,
            "{}",
            last_drive.erm_commanded_hz
        );
        measured.push(report.final_error_mm);
        truth.push(report.final_true_error_mm.unwrap());
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(
        mean(&measured) < 0.5,
        "measured final errors {measured:.3?} mm"
    );
    assert!(mean(&truth) < 0.5, "true final errors {truth:.3?} mm");
}

/// A camera that delivers a frame late can work on a second thread while the physics steps on: the
/// threaded camera delivers exactly the readings the camera on the stepping thread does (the same
/// frames, seeds and tracker), record for record.
#[test]
fn the_camera_on_its_own_thread_delivers_the_same_records() {
    use vfm_core::control::{GoalController, GOAL_TOLERANCE_M};
    use vfm_core::{run_controller, RunSettings};
    use vfm_twin::{PoseMode, TwinRig};
    let run = |threaded: bool| {
        let twin = Twin::new(TwinConfig::default()).unwrap();
        let rig = TwinRig::with_camera(
            twin,
            PoseMode::Camera,
            30.0,
            [0.0, 0.0],
            Degradation::WEBCAM,
            3,
        )
        .unwrap()
        .with_camera_latency_frames(1);
        let mut rig = if threaded {
            rig.with_camera_thread().unwrap()
        } else {
            rig
        };
        let goal = [8e-3, 6e-3];
        run_controller(
            &mut rig,
            &mut GoalController::direct(goal, GOAL_TOLERANCE_M),
            goal,
            &RunSettings::default(),
            |_| {},
        )
        .unwrap()
    };
    let (on_one, on_two) = (run(false), run(true));
    assert!(
        on_one.reached && on_two.reached,
        "{} {} {:?}",
        on_one.reached,
        on_two.reached,
        on_two
            .frames
            .iter()
            .take(12)
            .map(|f| (f.measured_mm, f.not_tracked.clone(), f.erm_on))
            .collect::<Vec<_>>()
    );
    assert_eq!(on_one.frames.len(), on_two.frames.len());
    // (equal to rounding: the threads sum in another order, which the fit's search can
    // amplify to micrometres)
    let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() < 1e-6,
        (a, b) => a.is_none() && b.is_none(),
    };
    for (a, b) in on_one.frames.iter().zip(&on_two.frames) {
        let i = a.index;
        assert_eq!(
            a.measured_mm.is_some(),
            b.measured_mm.is_some(),
            "frame {i}"
        );
        if let (Some(p), Some(q)) = (a.measured_mm, b.measured_mm) {
            assert!(
                (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-6,
                "frame {i}: {p:?} {q:?}"
            );
        }
        assert_eq!(a.pose_stamp_s, b.pose_stamp_s);
        assert_eq!(
            a.not_tracked.is_some(),
            b.not_tracked.is_some(),
            "frame {i}"
        );
        let (m, n) = (a.markers.as_ref().unwrap(), b.markers.as_ref().unwrap());
        assert_eq!(m.ids, n.ids, "frame {i}");
        assert!(close(m.residual_mm, n.residual_mm), "frame {i}");
        assert!(
            close(m.predicted_error_mm, n.predicted_error_mm),
            "frame {i}"
        );
        assert!((b.pose_latency_ms - 1e3 / 30.0).abs() < 0.05 || b.index == 0);
    }
    assert!(
        (on_one.final_error_mm - on_two.final_error_mm).abs() < 0.01,
        "{} {}",
        on_one.final_error_mm,
        on_two.final_error_mm
    );
}

/// The corners refined from the markers' whole border edges (`vision::edges`) fix a pose far more
/// tightly than ArUco's sub-pixel corners on webcam-like frames: the same view under 24 draws of
/// the webcam's noise and JPEG scatters less than half as much, and lands no further from the
/// truth.
#[test]
fn corners_from_the_whole_border_halve_the_webcam_pose_scatter() {
    let mut rig = rig();
    let (x, y, yaw) = visible_poses(&mut rig, 20.0, 1, 11)[0];
    pose_kinematically(&mut rig.twin, 20.0, x, y, yaw).unwrap();
    let truth = rig.twin.object_pose_o();
    let clean = rig.camera.render(&rig.twin).unwrap();
    let layout = marker_layout(&rig.twin).unwrap();
    let tracker = |refine_edges| {
        ObjectTracker::new(
            rig.camera.intrinsics().clone(),
            &layout,
            "disk",
            TrackerSettings {
                refine_edges,
                // the scatter itself is measured here, not the gate's choice of frames
                max_predicted_error_mm: f64::INFINITY,
                ..TrackerSettings::default()
            },
        )
        .unwrap()
    };
    let (mut refined, mut subpixel) = (tracker(true), tracker(false));
    let (mut with, mut without) = (Vec::new(), Vec::new());
    for seed in 0..24 {
        let frame = Degradation::WEBCAM.apply(&clean, seed).unwrap();
        for (tracker, poses) in [(&mut refined, &mut with), (&mut subpixel, &mut without)] {
            if let Observation::Tracked(t) = tracker.observe(&frame, seed as f64).unwrap() {
                poses.push((t.pose_o.x_m * 1e3, t.pose_o.y_m * 1e3));
            }
        }
    }
    let spread = |poses: &[(f64, f64)]| {
        let n = poses.len() as f64;
        let (mx, my) = poses
            .iter()
            .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
        let sd = (poses
            .iter()
            .map(|p| (p.0 - mx).powi(2) + (p.1 - my).powi(2))
            .sum::<f64>()
            / n)
            .sqrt();
        let bias = (mx - truth.x_m * 1e3).hypot(my - truth.y_m * 1e3);
        (sd, bias)
    };
    assert!(
        with.len() >= 20 && without.len() >= 12,
        "{} / {}",
        with.len(),
        without.len()
    );
    let ((sd_with, bias_with), (sd_without, bias_without)) = (spread(&with), spread(&without));
    assert!(
        sd_with < 0.5 * sd_without,
        "scatter {sd_with:.3} mm refined against {sd_without:.3} mm sub-pixel"
    );
    assert!(
        bias_with < bias_without.max(0.15),
        "mean off by {bias_with:.3} mm refined against {bias_without:.3} mm"
    );
}
