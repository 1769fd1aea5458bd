//! `vfm track-camera`: the camera pipeline alone, no finger: a webcam, a video file or an image
//! sequence through the rig file's intrinsics and marker layout, the object's pose per frame (or
//! why it was not tracked) to CSV and JSON, and to Rerun.

use std::path::PathBuf;
use std::sync::atomic::Ordering;

use clap::Args;
use serde::Serialize;

use vfm_core::{MarkerDetection, NotTracked, PlanarPose};
use vfm_log::{CameraView, Clock, EventLevel, Layout, Recorder, RerunFlags};
use vfm_vision::{ObjectTracker, Observation, VideoInput, VideoSource};

use super::rig_args::interrupt_flag;
use super::rig_file::RigFile;

#[derive(Debug, Args)]
pub struct TrackCameraArgs {
    /// The rig file (its camera, intrinsics, markers and object; the port is not used).
    #[arg(long)]
    pub rig: PathBuf,
    /// Track this camera instead of the rig file's: a device index, a video file, an image
    /// sequence (`frames/%04d.png`) or a stream URL.
    #[arg(long)]
    pub camera: Option<String>,
    /// Track this object instead of the rig file's.
    #[arg(long)]
    pub object: Option<String>,
    /// Stop after this many frames [default: the end of a file; Ctrl-C for a camera].
    #[arg(long)]
    pub frames: Option<u64>,
    /// Folder for `poses.csv` and `poses.json`.
    #[arg(long, default_value = "out/track-camera")]
    pub out: PathBuf,
    #[command(flatten)]
    pub rerun: RerunFlags,
}

/// One frame's outcome.
#[derive(Debug, Clone, Serialize)]
struct TrackedFrame {
    frame: u64,
    /// The camera's time stamp (s): the file's position for a video, wall time for a live camera.
    t_s: f64,
    tracked: bool,
    /// The object's centre of mass and yaw in frame O.
    x_mm: Option<f64>,
    y_mm: Option<f64>,
    yaw_deg: Option<f64>,
    markers_used: Option<u32>,
    residual_mm: Option<f64>,
    /// The position error the tracker predicts for the pose (1σ, mm).
    predicted_error_mm: Option<f64>,
    /// The object plane's tilt from the camera's axis (deg), from one pose fit to every corner of
    /// the board's markers (two or more seen): the gripper's inclination with the camera looking
    /// down.
    plane_tilt_deg: Option<f64>,
    /// Ids of every marker detected in the frame.
    marker_ids: Vec<i32>,
    not_tracked: Option<NotTracked>,
}

#[derive(Debug, Serialize)]
struct TrackCameraReport {
    rig_file: String,
    camera: String,
    object: String,
    frames: u64,
    tracked: u64,
    not_tracked_by_reason: std::collections::BTreeMap<String, u64>,
    per_frame: Vec<TrackedFrame>,
}

pub fn run(args: TrackCameraArgs) -> anyhow::Result<()> {
    let mut file = RigFile::load_with(&args.rig, false, args.camera.is_none())?;
    if let Some(camera) = &args.camera {
        file.camera = VideoInput::parse(camera);
        file.camera_text = camera.clone();
    }
    let object = args.object.clone().unwrap_or_else(|| file.object.clone());
    let mut tracker = ObjectTracker::new(
        file.intrinsics.clone(),
        &file.layout,
        &object,
        Default::default(),
    )?;
    let mut source = VideoSource::open(
        file.camera.clone(),
        Some(file.camera_size_px),
        Some(file.frame_hz),
    )?;
    let mut recorder = Recorder::from_flags(&args.rerun, Clock::Wall, Layout::CAMERA_ONLY)?;
    let stop = interrupt_flag();
    let pinhole = file.intrinsics.pinhole();
    let mut frames = Vec::new();
    let mut was_tracked = true;
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_message("frames tracked");
    loop {
        if stop.load(Ordering::SeqCst) || args.frames.is_some_and(|n| frames.len() as u64 >= n) {
            break;
        }
        let (frame, t_s) = match source.next_frame() {
            Ok(Some(next)) => next,
            Ok(None) => break,
            // one image of a sequence that does not decode: a frame not tracked, and on to the next
            Err(e @ vfm_vision::VisionError::CorruptImage { .. }) => {
                let index = frames.len() as u64;
                let reason = NotTracked::CorruptFrame {
                    detail: e.to_string(),
                };
                recorder.log_event(EventLevel::Warn, &format!("frame {index}: {reason}"));
                was_tracked = false;
                frames.push(tracked_frame(
                    index,
                    source.last_stamp_s(),
                    None,
                    Vec::new(),
                    Some(reason),
                ));
                bar.inc(1);
                continue;
            }
            Err(e) => return Err(e.into()),
        };
        let index = frames.len() as u64;
        let observation = tracker.observe(&frame, t_s)?;
        let detections: Vec<MarkerDetection> = tracker
            .last_detections()
            .iter()
            .map(MarkerDetection::from)
            .collect();
        recorder.set_time(t_s, index as i64);
        recorder.log_camera(&CameraView {
            width: frame.width,
            height: frame.height,
            rgb8: Some(&frame.rgb),
            fx: pinhole.fx,
            fy: pinhole.fy,
            cx: pinhole.cx,
            cy: pinhole.cy,
            detections: &detections,
            pose_world: None,
        });
        let marker_ids = detections.iter().map(|d| d.id).collect();
        let plane_tilt_deg = vfm_vision::checks::board_plane_normal(
            tracker.last_detections(),
            tracker.board(),
            tracker.intrinsics(),
        )?
        .map(|n| vfm_vision::checks::tilt_deg(&[n]));
        let record = match observation {
            Observation::Tracked(t) => {
                recorder.log_object_pose(None, Some(t.pose_o));
                if !was_tracked {
                    recorder.log_event(EventLevel::Info, &format!("frame {index}: tracked again"));
                }
                was_tracked = true;
                tracked_frame(index, t_s, Some(&t), marker_ids, None)
            }
            Observation::NotTracked { reason, .. } => {
                if was_tracked {
                    recorder.log_event(
                        EventLevel::Warn,
                        &format!("frame {index}: not tracked: {reason}"),
                    );
                }
                was_tracked = false;
                tracked_frame(index, t_s, None, marker_ids, Some(reason))
            }
        };
        frames.push(TrackedFrame {
            plane_tilt_deg,
            ..record
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    recorder.flush();
    // nothing to write: a source that opens but yields no frame (an unreadable file) is an error
    anyhow::ensure!(
        !frames.is_empty(),
        "{} gave no frame (an unreadable or corrupt file?): nothing written to {}",
        file.camera_text,
        args.out.display()
    );
    let tracked = frames.iter().filter(|f| f.tracked).count() as u64;
    let mut by_reason = std::collections::BTreeMap::new();
    for f in frames.iter().filter_map(|f| f.not_tracked.as_ref()) {
        *by_reason.entry(reason_name(f)).or_insert(0) += 1;
    }
    let report = TrackCameraReport {
        rig_file: args.rig.display().to_string(),
        camera: file.camera_text.clone(),
        object: object.clone(),
        frames: frames.len() as u64,
        tracked,
        not_tracked_by_reason: by_reason,
        per_frame: frames,
    };
    let mut csv = String::from(
        "frame,t_s,tracked,x_mm,y_mm,yaw_deg,markers_used,residual_mm,plane_tilt_deg,marker_ids,not_tracked\n",
    );
    let opt = |v: Option<f64>| v.map(|v| format!("{v:.4}")).unwrap_or_default();
    for f in &report.per_frame {
        csv.push_str(&format!(
            "{},{:.4},{},{},{},{},{},{},{},{},{}\n",
            f.frame,
            f.t_s,
            f.tracked,
            opt(f.x_mm),
            opt(f.y_mm),
            opt(f.yaw_deg),
            f.markers_used.map(|m| m.to_string()).unwrap_or_default(),
            opt(f.residual_mm),
            opt(f.plane_tilt_deg),
            f.marker_ids
                .iter()
                .map(i32::to_string)
                .collect::<Vec<_>>()
                .join(" "),
            f.not_tracked
                .as_ref()
                .map(|r| format!("\"{}\"", r.to_string().replace('"', "'")))
                .unwrap_or_default()
        ));
    }
    super::write_atomically(&args.out.join("poses.csv"), csv.as_bytes())?;
    super::write_json_atomically(&args.out.join("poses.json"), &report)?;
    println!(
        "track-camera {}: {} of {} frames tracked ({}), poses in {}/poses.csv and poses.json",
        report.camera,
        report.tracked,
        report.frames,
        if report.not_tracked_by_reason.is_empty() {
            "every frame".to_string()
        } else {
            format!("not tracked: {:?}", report.not_tracked_by_reason)
        },
        args.out.display()
    );
    Ok(())
}

fn tracked_frame(
    frame: u64,
    t_s: f64,
    tracked: Option<&vfm_vision::Tracked>,
    marker_ids: Vec<i32>,
    not_tracked: Option<NotTracked>,
) -> TrackedFrame {
    let pose: Option<PlanarPose> = tracked.map(|t| t.pose_o);
    TrackedFrame {
        frame,
        t_s,
        tracked: tracked.is_some(),
        x_mm: pose.map(|p| p.x_m * 1e3),
        y_mm: pose.map(|p| p.y_m * 1e3),
        yaw_deg: pose.map(|p| p.yaw_rad.to_degrees()),
        markers_used: tracked.map(|t| t.markers_used),
        residual_mm: tracked.map(|t| t.residual_mm),
        predicted_error_mm: tracked.map(|t| t.predicted_error_mm),
        plane_tilt_deg: None,
        marker_ids,
        not_tracked,
    }
}

/// The reason's kind, for the summary (`NoReferenceMarker`, `NoObjectMarker`, ...).
fn reason_name(reason: &NotTracked) -> String {
    let text = format!("{reason:?}");
    text.split([' ', '{', '('])
        .next()
        .unwrap_or(&text)
        .to_string()
}
