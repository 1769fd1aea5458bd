//! The run loop's logging: one call per control frame, the same for every rig. What only the twin
//! knows (its bodies, ground truth) comes through `Rig::twin`, so no rig logs anything itself.

use crate::rig::{FrameRecord, Rig};
use crate::twin::sim::PlanarPose;

use super::{CameraView, ControlView, EventLevel, LinkStats, MarkerDetection, Recorder, Signals};

/// Logs the static scene once at the start of a run (the twin's model; the hardware rig has none yet).
pub fn log_run_start(recorder: &mut Recorder, rig: &dyn Rig) {
    if !recorder.is_enabled() {
        return;
    }
    if let Some(twin) = rig.twin() {
        recorder.log_twin_scene_static(twin.model());
    }
    recorder.log_event(EventLevel::Info, &format!("run started on the {} rig", rig.name()));
}

/// Logs one control frame: bodies (twin), object poses, control, time series.
pub fn log_run_frame(recorder: &mut Recorder, frame: i64, record: &FrameRecord, rig: &dyn Rig, path_m: &[[f64; 2]], freq_hz: f64) {
    if !recorder.is_enabled() {
        return;
    }
    recorder.set_time(record.t_s, frame);
    if let Some(twin) = rig.twin() {
        recorder.log_twin_bodies(twin.data());
        recorder.log_frame_o(twin.frame_o_world().into());
    }
    let pose = |p: Option<[f64; 2]>, yaw: Option<f64>| p.map(|p| PlanarPose { x_m: p[0] * 1e-3, y_m: p[1] * 1e-3, yaw_rad: yaw.unwrap_or(0.0).to_radians() });
    let estimate = pose(record.measured_mm, record.measured_yaw_deg);
    let truth = pose(record.true_mm, record.true_yaw_deg);
    recorder.log_object_pose(truth, estimate);
    if let Some(view) = rig.camera_view() {
        // Detected again here, only when logging: the tracker keeps no corners.
        let detections: Vec<MarkerDetection> = crate::vision::MarkerDetector::new(Default::default())
            .and_then(|d| d.detect(view.frame))
            .map(|found| found.into_iter().map(|m| MarkerDetection { id: m.id, corners_px: m.corners_px }).collect())
            .unwrap_or_default();
        let k = view.intrinsics;
        recorder.log_camera(&CameraView {
            width: view.frame.width,
            height: view.frame.height,
            rgb8: Some(&view.frame.rgb),
            fx: k.fx,
            fy: k.fy,
            cx: k.cx,
            cy: k.cy,
            detections: &detections,
            pose_world: view.pose_world.into(),
        });
    }
    let goal_m = record.goal_mm.map(|g| [g[0] * 1e-3, g[1] * 1e-3]);
    recorder.log_control(&ControlView {
        goal_m,
        via_m: None,
        carrot_m: if path_m.is_empty() { None } else { goal_m },
        path_m,
        controlled_point_m: estimate.map(|p| [p.x_m, p.y_m]),
        steer_rad: record.steer_deg.to_radians(),
        erm_on: record.erm_on,
    });
    let error_mm = match (record.measured_mm, record.goal_mm) {
        (Some(p), Some(g)) => Some((p[0] - g[0]).hypot(p[1] - g[1])),
        _ => None,
    };
    recorder.log_signals(&Signals {
        position_error_mm: error_mm,
        steer_commanded_rad: Some(record.steer_deg.to_radians()),
        steer_measured_rad: rig.twin().map(|t| t.steer_rad()),
        erm_commanded_hz: Some(if record.erm_on { freq_hz } else { 0.0 }),
        erm_measured_hz: rig.twin().map(|t| t.erm_speed_hz()),
        erm_spin: Some(i8::from(record.erm_on)),
        grip_force_n: rig.twin().map(|t| t.static_grip_n()),
        pad_normal_force_n: None,
        object_velocity_mm_s: None,
    });
    if let Some(link) = rig.link_stats() {
        recorder.log_link_stats(&LinkStats {
            round_trip_ms: link.last_round_trip_ms,
            crc_errors: link.crc_errors,
            retries: link.retries,
            faults: link.naks,
        });
    }
}

/// Logs the end of a run and what the safety wrapper did.
pub fn log_run_end(recorder: &mut Recorder, reached: bool, safety_events: &[String]) {
    if !recorder.is_enabled() {
        return;
    }
    for event in safety_events {
        recorder.log_event(EventLevel::Warn, event);
    }
    recorder.log_event(if reached { EventLevel::Info } else { EventLevel::Warn }, if reached { "goal reached" } else { "goal not reached" });
    recorder.flush();
}
