//! The tracking window: the twin renders, degrades and tracks only the window of the sensor its
//! markers occupy. It must be the whole frame there: the same pixels, the same webcam noise, the
//! same pose.

use vfm_twin::camera::{marker_layout, pose_kinematically, TwinCamera};
use vfm_twin::{ObjectKind, Twin, TwinConfig};
use vfm_vision::tracker::TrackerSettings;
use vfm_vision::{Degradation, Frame, ObjectTracker, Observation};

fn twin_and_camera(object: ObjectKind) -> (Twin, TwinCamera) {
    let twin = Twin::new(TwinConfig {
        object,
        ..TwinConfig::default()
    })
    .expect("twin");
    let camera = TwinCamera::new(&twin).expect("renderer (EGL)");
    (twin, camera)
}

fn tracker(twin: &Twin, camera: &TwinCamera) -> ObjectTracker {
    ObjectTracker::new(
        camera.intrinsics().clone(),
        &marker_layout(twin).unwrap(),
        twin.config().object.file_stem(),
        TrackerSettings::default(),
    )
    .unwrap()
}

/// Grey levels of `frame` (RGB) at (x, y) of its own pixels.
fn px(frame: &Frame, x: u32, y: u32) -> [u8; 3] {
    let i = ((y * frame.width + x) * 3) as usize;
    [frame.rgb[i], frame.rgb[i + 1], frame.rgb[i + 2]]
}

#[test]
fn the_tracking_window_shows_the_whole_frames_pixels_and_every_marker() {
    let (mut twin, mut camera) = twin_and_camera(ObjectKind::Disk);
    for (inclination_deg, x, y, yaw) in [(0.0, 0.0, 0.0, 0.0), (20.0, 0.008, -0.012, 1.3)] {
        pose_kinematically(&mut twin, inclination_deg, x, y, yaw).unwrap();
        let whole = camera.render(&twin).unwrap();
        let window = camera.render_tracking(&twin).unwrap();
        let w = window
            .window
            .expect("the disk's markers fill a window, not the frame");
        assert!(
            window.width * window.height < whole.width * whole.height / 2,
            "a {}x{} window is most of the frame",
            window.width,
            window.height
        );
        let (mut differing, mut worst) = (0u32, 0u8);
        for y in 0..window.height {
            for x in 0..window.width {
                let (a, b) = (px(&window, x, y), px(&whole, w.x + x, w.y + y));
                let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap();
                differing += u32::from(d > 0);
                worst = worst.max(d);
            }
        }
        let n = window.width * window.height;
        // the rasteriser decides a few pixels on an edge the other way
        assert!(
            differing * 2000 < n,
            "{differing} of {n} pixels differ (by up to {worst} levels)"
        );
        // every marker the tracker finds in the whole frame lies inside the window, with room
        // for the detector's reach
        let mut full_tracker = tracker(&twin, &camera);
        full_tracker.observe(&whole, 0.0).unwrap();
        assert!(full_tracker.last_detections().len() >= 2);
        for marker in full_tracker.last_detections() {
            for c in marker.corners_px {
                assert!(
                    c[0] >= (w.x + 16) as f32
                        && c[0] <= (w.x + window.width - 16) as f32
                        && c[1] >= (w.y + 16) as f32
                        && c[1] <= (w.y + window.height - 16) as f32,
                    "marker {} corner {c:?} near or outside the window {w:?} ({}x{})",
                    marker.id,
                    window.width,
                    window.height
                );
            }
        }
    }
}

#[test]
fn a_window_gets_the_whole_frames_webcam_noise_and_blocks() {
    let (mut twin, mut camera) = twin_and_camera(ObjectKind::Disk);
    pose_kinematically(&mut twin, 0.0, 0.004, 0.006, 0.7).unwrap();
    let whole = camera.render(&twin).unwrap();
    // a window on the 16-px grid, cut from the whole frame
    let (x0, y0, w, h) = (160u32, 96u32, 256u32, 224u32);
    let mut rgb = Vec::with_capacity((w * h * 3) as usize);
    for y in y0..y0 + h {
        let start = ((y * whole.width + x0) * 3) as usize;
        rgb.extend_from_slice(&whole.rgb[start..start + (w * 3) as usize]);
    }
    let cut = Frame::new(w, h, rgb)
        .unwrap()
        .in_window(x0, y0, whole.width, whole.height)
        .unwrap();
    let seed = 99;
    let whole_degraded = Degradation::WEBCAM.apply(&whole, seed).unwrap();
    let cut_degraded = Degradation::WEBCAM.apply(&cut, seed).unwrap();
    assert_eq!(cut_degraded.window, cut.window, "the window is kept");
    // away from the window's edge (the blur's reach and a JPEG block) the pixels are the whole
    // frame's, noise included
    let (mut compared, mut differing) = (0u32, 0u32);
    for y in 16..h - 16 {
        for x in 16..w - 16 {
            compared += 1;
            differing += u32::from(px(&cut_degraded, x, y) != px(&whole_degraded, x0 + x, y0 + y));
        }
    }
    assert_eq!(
        differing, 0,
        "{differing} of {compared} inner pixels differ"
    );
    // and another seed gives other noise
    let other = Degradation::WEBCAM.apply(&cut, seed + 1).unwrap();
    assert_ne!(other.rgb, cut_degraded.rgb);
}

#[test]
fn webcam_noise_on_the_luma_is_the_colour_noises_share() {
    // a flat mid-grey frame: only the noise varies (no blur, no JPEG, no exposure change)
    let frame = Frame::new(320, 240, vec![128; 320 * 240 * 3]).unwrap();
    let noise_only = Degradation {
        exposure_gain: 1.0,
        blur_sigma_px: 0.0,
        noise_sigma: 8.0,
        jpeg_quality: 0,
    };
    let noisy = noise_only.apply(&frame, 5).unwrap();
    let luma: Vec<f64> = noisy.rgb.chunks_exact(3).map(|p| f64::from(p[0])).collect();
    assert!(
        noisy
            .rgb
            .chunks_exact(3)
            .all(|p| p[0] == p[1] && p[1] == p[2]),
        "grey"
    );
    let n = luma.len() as f64;
    let mean = luma.iter().sum::<f64>() / n;
    let sd = (luma.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    // σ 8 per channel is σ 8·√(0.299² + 0.587² + 0.114²) = 5.35 in Y = 0.299 R + 0.587 G + 0.114 B
    // (rounding to whole levels adds 1/12 level²)
    let want = (5.3485f64.powi(2) + 1.0 / 12.0).sqrt();
    assert!((mean - 128.0).abs() < 0.05, "mean {mean}");
    assert!((sd / want - 1.0).abs() < 0.02, "sd {sd}, want {want}");
    // neighbouring pixels are independent
    let lag1: f64 = luma
        .windows(2)
        .map(|w| (w[0] - mean) * (w[1] - mean))
        .sum::<f64>()
        / (n - 1.0)
        / sd.powi(2);
    assert!(lag1.abs() < 0.02, "neighbour correlation {lag1}");
}

#[test]
fn the_tracker_finds_the_same_pose_in_the_window_as_in_the_whole_frame() {
    let (mut twin, mut camera) = twin_and_camera(ObjectKind::UtilityKnife);
    let mut compared = 0;
    for (k, (x, y, yaw)) in [(0.0, 0.0, 0.0), (0.006, -0.004, 0.4), (-0.005, 0.007, -0.9)]
        .into_iter()
        .enumerate()
    {
        pose_kinematically(&mut twin, 5.0, x, y, yaw).unwrap();
        let seed = 7 + k as u64;
        for degradation in [Degradation::CLEAN, Degradation::WEBCAM] {
            let whole = degradation
                .apply(&camera.render(&twin).unwrap(), seed)
                .unwrap();
            let window = degradation
                .apply(&camera.render_tracking(&twin).unwrap(), seed)
                .unwrap();
            let (mut a, mut b) = (tracker(&twin, &camera), tracker(&twin, &camera));
            match (
                a.observe(&whole, 0.0).unwrap(),
                b.observe(&window, 0.0).unwrap(),
            ) {
                (Observation::Tracked(p), Observation::Tracked(q)) => {
                    let d_mm =
                        (p.pose_o.x_m - q.pose_o.x_m).hypot(p.pose_o.y_m - q.pose_o.y_m) * 1e3;
                    let d_deg = (p.pose_o.yaw_rad - q.pose_o.yaw_rad).to_degrees().abs();
                    assert!(
                        d_mm < 0.01 && d_deg < 0.01,
                        "pose {k} ({degradation:?}): window and whole frame {d_mm:.4} mm, \
                         {d_deg:.4} deg apart"
                    );
                    assert_eq!(p.markers_used, q.markers_used);
                    compared += 1;
                }
                (p, q) => panic!("pose {k}: whole frame {p:?}, window {q:?}"),
            }
        }
    }
    assert_eq!(compared, 6);
}
