//! The camera pipeline checked against MuJoCo's ground truth: the object at random poses within the
//! gripper's reach and random inclinations, rendered, optionally degraded, tracked by
//! `crate::vision`, and compared with the twin's exact pose (`vfm camera-check`).

use std::time::Instant;

use crate::cpu_time::process_cpu_s;

use rand::{Rng, SeedableRng};
use serde::Serialize;

use vfm_core::wrap_pi;
use vfm_twin::camera::{
    marker_layout, marker_visible, pose_kinematically, visible_object_markers, CameraError,
    TwinCamera,
};
use vfm_twin::names::REFERENCE_MARKER_GEOM;
use vfm_twin::{Twin, TwinConfig};
use vfm_vision::detector::draw_detections;
use vfm_vision::tracker::TrackerSettings;
use vfm_vision::{Degradation, Frame, NotTracked, ObjectTracker, Observation};

/// What to check.
#[derive(Debug, Clone)]
pub struct CameraCheckConfig {
    pub twin: TwinConfig,
    pub frames: usize,
    /// The object's centre is drawn uniformly in a disc of this radius around O (m).
    pub max_offset_m: f64,
    /// Inclinations are drawn uniformly in 0..this (deg).
    pub max_inclination_deg: f64,
    pub degradation: Degradation,
    pub seed: u64,
    /// Render whole frames instead of the tracking loop's windows (the same poses, to 0.01 mm):
    /// for frames to keep as a camera input.
    pub whole_frames: bool,
}

impl Default for CameraCheckConfig {
    fn default() -> Self {
        Self {
            twin: TwinConfig::default(),
            frames: 200,
            max_offset_m: 0.02,
            max_inclination_deg: 30.0,
            degradation: Degradation::CLEAN,
            seed: 1,
            whole_frames: false,
        }
    }
}

/// One frame's ground truth and result.
#[derive(Debug, Clone, Serialize)]
pub struct CheckedFrame {
    pub index: usize,
    pub inclination_deg: f64,
    pub truth_mm_deg: [f64; 3],
    /// Object markers in full view by ground truth (ray casting), and whether the reference is.
    pub visible_object_markers: usize,
    pub reference_visible: bool,
    /// `None` when not tracked.
    pub measured_mm_deg: Option<[f64; 3]>,
    pub position_error_mm: Option<f64>,
    pub orientation_error_deg: Option<f64>,
    pub not_tracked: Option<NotTracked>,
    /// Ids of every marker detected in the frame.
    pub marker_ids: Vec<i32>,
    /// How many of the board's markers the pose was fitted to, and the fit's residual (mm).
    pub markers_used: Option<u32>,
    pub residual_mm: Option<f64>,
    /// The position error the tracker predicted for its pose (1σ, mm).
    pub predicted_error_mm: Option<f64>,
}

/// mean, 95th percentile and maximum.
#[derive(Debug, Clone, Copy, Serialize, Default)]
pub struct Stats {
    pub mean: f64,
    pub p95: f64,
    pub max: f64,
}

impl Stats {
    pub fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Self {
                mean: f64::NAN,
                p95: f64::NAN,
                max: f64::NAN,
            };
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let p95 = v[((v.len() as f64 * 0.95).ceil() as usize).clamp(1, v.len()) - 1];
        Self {
            mean: v.iter().sum::<f64>() / v.len() as f64,
            p95,
            max: *v.last().unwrap(),
        }
    }
}

/// The summary `vfm camera-check --json` writes.
#[derive(Debug, Clone, Serialize)]
pub struct CameraCheckReport {
    pub frames: usize,
    pub object: String,
    /// The camera and the markers the frames were tracked with: the files a rig reads, so that the
    /// saved raw frames can be tracked again offline (`vfm track-camera`, another detector).
    pub intrinsics: vfm_vision::CameraIntrinsics,
    pub layout: vfm_vision::MarkerLayout,
    /// Fraction of all frames that gave a pose (poses are not re-drawn: a frame where the fingers
    /// hide every object marker counts as a miss).
    pub detection_rate: f64,
    /// Object centre (x, y) error in frame O.
    pub position_error_mm: Stats,
    /// Object yaw φ error.
    pub orientation_error_deg: Stats,
    /// Mean per frame: rendering (sync + draw + read-back).
    pub render_ms: f64,
    /// Mean per frame: the whole tracker (grey conversion, detection, both markers' poses, the
    /// plane fit, frame O).
    pub detect_ms: f64,
    /// Mean per frame: our detector wrapper alone (`MarkerDetector::detect_gray`) on the grey
    /// frame.
    pub wrapper_detect_ms: f64,
    /// Mean per frame: OpenCV's bare `detectMarkers` on the same grey frames (the baseline).
    pub opencv_detect_ms: f64,
    /// wrapper_detect_ms / opencv_detect_ms: what our wrapper costs on top of OpenCV (≈ 1).
    pub detect_overhead_ratio: f64,
    pub render_fps: f64,
    pub detect_fps: f64,
    /// Mean per frame: the realism knobs (0 on clean frames).
    pub degrade_ms: f64,
    /// Mean per frame, CPU time on all the process's threads: the render (llvmpipe rasterises on
    /// several, so it exceeds `render_ms` on a machine with cores to spare), and the whole frame
    /// (render, realism, tracker).
    pub render_cpu_ms: f64,
    pub frame_cpu_ms: f64,
    pub degradation: Degradation,
    pub max_offset_mm: f64,
    pub max_inclination_deg: f64,
    pub seed: u64,
    /// Frames where, by ground truth, no object marker or the reference was in full view (kept and
    /// counted in `detection_rate`).
    pub occluded_draws: usize,
    /// Frames where, by ground truth, none of the object's markers was in full view.
    pub no_visible_marker_draws: usize,
    /// Frames where, by ground truth, the reference marker was not in full view.
    pub reference_hidden_draws: usize,
    /// Fraction of frames tracked among those where by ground truth the reference and an object
    /// marker were in full view.
    pub detection_rate_visible: f64,
    /// Mean number of object markers in full view per frame (ground truth), and used by the
    /// tracker.
    pub mean_visible_object_markers: f64,
    pub mean_markers_used: f64,
    /// Frames not tracked, with the reason.
    pub not_tracked: Vec<CheckedFrame>,
    /// Every frame: ground truth and measurement.
    pub per_frame: Vec<CheckedFrame>,
}

/// Runs the check; `on_frame` sees every frame (a window of the sensor, as the tracker saw it) with
/// its detections drawn on the whole frame (for `--save-frames` and a
/// progress bar).
pub fn run_camera_check(
    config: &CameraCheckConfig,
    mut on_frame: impl FnMut(usize, &Frame, &dyn Fn() -> Result<Vec<u8>, CameraError>),
) -> Result<CameraCheckReport, CameraError> {
    config.degradation.validate()?;
    let mut twin = Twin::new(config.twin.clone())?;
    let mut camera = TwinCamera::new(&twin)?;
    let layout = marker_layout(&twin)?;
    let object = config.twin.object.file_stem().to_string();
    let mut tracker = ObjectTracker::new(
        camera.intrinsics().clone(),
        &layout,
        &object,
        TrackerSettings::default(),
    )?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(config.seed);
    let (mut render_s, mut detect_s, mut raw_s, mut wrapper_s, mut degrade_s) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut render_cpu_s, mut frame_cpu_s) = (0.0, 0.0);
    let mut markers_used = 0u64;
    let mut results = Vec::with_capacity(config.frames);
    for index in 0..config.frames {
        // Uniform over the workspace; occluded draws are kept (ground truth by ray casting).
        let r = config.max_offset_m * rng.gen::<f64>().sqrt();
        let a = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
        let yaw = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
        let inclination_deg = rng.gen_range(0.0..=config.max_inclination_deg);
        pose_kinematically(&mut twin, inclination_deg, r * a.cos(), r * a.sin(), yaw)?;
        let visible = visible_object_markers(&mut twin, &camera)?;
        let reference_visible = marker_visible(&mut twin, &camera, REFERENCE_MARKER_GEOM)?;
        let cpu0 = process_cpu_s();
        let t0 = Instant::now();
        // the tracking loop's frame (the window of the sensor the markers occupy), or the whole
        let rendered = if config.whole_frames {
            camera.render(&twin)?
        } else {
            camera.render_tracking(&twin)?
        };
        render_s += t0.elapsed().as_secs_f64();
        render_cpu_s += process_cpu_s() - cpu0;
        let t1 = Instant::now();
        let frame = config.degradation.apply(
            &rendered,
            config
                .seed
                .wrapping_mul(1_000_003)
                .wrapping_add(index as u64),
        )?;
        degrade_s += t1.elapsed().as_secs_f64();
        let t2 = Instant::now();
        let observation =
            tracker.observe(&frame, index as f64 / vfm_twin::camera::CAMERA_RATE_HZ)?;
        detect_s += t2.elapsed().as_secs_f64();
        frame_cpu_s += process_cpu_s() - cpu0;
        // Our detector wrapper against OpenCV's bare detectMarkers on the same grey frame, in
        // alternating order so that cache warmth favours neither.
        let gray = frame.to_gray()?;
        for k in 0..2 {
            if (k + index) % 2 == 0 {
                let t = Instant::now();
                tracker.detector().detect_raw_count(&gray)?;
                raw_s += t.elapsed().as_secs_f64();
            } else {
                let t = Instant::now();
                tracker.detector().detect_gray(&gray)?;
                wrapper_s += t.elapsed().as_secs_f64();
            }
        }

        let truth = twin.object_pose_o();
        let truth_mm_deg = [truth.x_m * 1e3, truth.y_m * 1e3, truth.yaw_rad.to_degrees()];
        let marker_ids: Vec<i32> = tracker.last_detections().iter().map(|d| d.id).collect();
        let checked = match &observation {
            Observation::Tracked(t) => {
                let dx = t.pose_o.x_m - truth.x_m;
                let dy = t.pose_o.y_m - truth.y_m;
                markers_used += u64::from(t.markers_used);
                CheckedFrame {
                    index,
                    inclination_deg,
                    truth_mm_deg,
                    visible_object_markers: visible,
                    reference_visible,
                    measured_mm_deg: Some([
                        t.pose_o.x_m * 1e3,
                        t.pose_o.y_m * 1e3,
                        t.pose_o.yaw_rad.to_degrees(),
                    ]),
                    position_error_mm: Some(dx.hypot(dy) * 1e3),
                    orientation_error_deg: Some(
                        wrap_pi(t.pose_o.yaw_rad - truth.yaw_rad).abs().to_degrees(),
                    ),
                    not_tracked: None,
                    marker_ids,
                    markers_used: Some(t.markers_used),
                    residual_mm: Some(t.residual_mm),
                    predicted_error_mm: Some(t.predicted_error_mm),
                }
            }
            Observation::NotTracked { reason, .. } => CheckedFrame {
                index,
                inclination_deg,
                truth_mm_deg,
                visible_object_markers: visible,
                reference_visible,
                measured_mm_deg: None,
                position_error_mm: None,
                orientation_error_deg: None,
                not_tracked: Some(reason.clone()),
                marker_ids,
                markers_used: None,
                residual_mm: None,
                predicted_error_mm: None,
            },
        };
        let caption = match (&checked.position_error_mm, &checked.not_tracked) {
            (Some(e), _) => format!(
                "#{index} incl {inclination_deg:.1} deg: err {e:.2} mm {:.2} deg",
                checked.orientation_error_deg.unwrap_or(0.0)
            ),
            (None, r) => format!("#{index} incl {inclination_deg:.1} deg: NOT TRACKED {r:?}"),
        };
        let detections = tracker.last_detections().to_vec();
        let draw = || -> Result<Vec<u8>, CameraError> {
            Ok(vfm_vision::frame::encode_png(&draw_detections(
                &frame.on_sensor(),
                &detections,
                &caption,
            )?)?)
        };
        on_frame(index, &frame, &draw);
        results.push(checked);
    }
    let n = config.frames.max(1) as f64;
    let tracked: Vec<&CheckedFrame> = results
        .iter()
        .filter(|r| r.position_error_mm.is_some())
        .collect();
    let pos: Vec<f64> = tracked.iter().filter_map(|r| r.position_error_mm).collect();
    let ori: Vec<f64> = tracked
        .iter()
        .filter_map(|r| r.orientation_error_deg)
        .collect();
    let detect_ms = detect_s / n * 1e3;
    let opencv_detect_ms = raw_s / n * 1e3;
    Ok(CameraCheckReport {
        frames: config.frames,
        object,
        intrinsics: camera.intrinsics().clone(),
        layout: layout.clone(),
        detection_rate: tracked.len() as f64 / n,
        position_error_mm: Stats::of(&pos),
        orientation_error_deg: Stats::of(&ori),
        render_ms: render_s / n * 1e3,
        detect_ms,
        wrapper_detect_ms: wrapper_s / n * 1e3,
        opencv_detect_ms,
        detect_overhead_ratio: wrapper_s / raw_s,
        render_fps: n / render_s,
        detect_fps: n / detect_s,
        degrade_ms: degrade_s / n * 1e3,
        render_cpu_ms: render_cpu_s / n * 1e3,
        frame_cpu_ms: frame_cpu_s / n * 1e3,
        degradation: config.degradation,
        max_offset_mm: config.max_offset_m * 1e3,
        max_inclination_deg: config.max_inclination_deg,
        seed: config.seed,
        occluded_draws: results
            .iter()
            .filter(|r| r.visible_object_markers == 0 || !r.reference_visible)
            .count(),
        no_visible_marker_draws: results
            .iter()
            .filter(|r| r.visible_object_markers == 0)
            .count(),
        reference_hidden_draws: results.iter().filter(|r| !r.reference_visible).count(),
        detection_rate_visible: {
            let v: Vec<&CheckedFrame> = results
                .iter()
                .filter(|r| r.visible_object_markers > 0 && r.reference_visible)
                .collect();
            v.iter().filter(|r| r.position_error_mm.is_some()).count() as f64
                / v.len().max(1) as f64
        },
        mean_visible_object_markers: results
            .iter()
            .map(|r| r.visible_object_markers as f64)
            .sum::<f64>()
            / n,
        mean_markers_used: markers_used as f64 / tracked.len().max(1) as f64,
        not_tracked: results
            .iter()
            .filter(|r| r.not_tracked.is_some())
            .cloned()
            .collect(),
        per_frame: results,
    })
}
