//! The pose source: one image in, the object's planar pose in frame O out, from the object's marker
//! measured against the reference marker (so the camera's own pose is never needed). Every failure is
//! an explicit [`NotTracked`] result carrying the frame's timestamp: never an old pose passed off as new.

use nalgebra::{Matrix3, Rotation2, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::detector::{marker_poses, DetectedMarker, DetectorSettings, MarkerDetector, MarkerPose};
use super::frame::Frame;
use super::intrinsics::CameraIntrinsics;
use super::layout::{MarkerLayout, ObjectMarker, ReferenceMarker};
use super::VisionError;

/// A planar pose in frame O (m, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseO {
    pub x_m: f64,
    pub y_m: f64,
    pub yaw_rad: f64,
}

impl PoseO {
    /// Where a point fixed on the object (given in the object's frame, m) is, in frame O; the yaw is the object's.
    pub fn point(&self, local_m: [f64; 2]) -> PoseO {
        let p = Rotation2::new(self.yaw_rad) * Vector2::new(local_m[0], local_m[1]);
        PoseO { x_m: self.x_m + p.x, y_m: self.y_m + p.y, yaw_rad: self.yaw_rad }
    }
}

/// A fresh measurement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tracked {
    /// The object's origin (its centre of mass) in frame O.
    pub pose_o: PoseO,
    /// The object marker's centre in frame O.
    pub marker_o: PoseO,
    /// Time stamp of the frame this came from (s).
    pub timestamp_s: f64,
    /// Worst RMS corner reprojection error of the two markers (px).
    pub reprojection_px: f64,
    /// Angle between the two markers' normals (deg): both lie parallel to O's plane.
    pub normal_disagreement_deg: f64,
}

/// Why a frame gave no pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "reason")]
pub enum NotTracked {
    /// No marker of the dictionary in the image.
    NoMarker,
    /// The object's marker is not in view (occluded, out of frame); ids that were seen are listed
    /// (a marker with another id is ignored, never taken for the object).
    ObjectMarkerMissing { seen_ids: Vec<i32> },
    /// The reference marker (frame O) is not in view.
    ReferenceMissing { seen_ids: Vec<i32> },
    /// The same id was found more than once: which one is the object is ambiguous.
    DuplicateMarker { id: i32 },
    /// No pair of the two markers' pose solutions agrees on the plane: a pose flip.
    PoseFlip { normal_disagreement_deg: f64 },
}

/// What one frame gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Observation {
    Tracked(Tracked),
    NotTracked { timestamp_s: f64, reason: NotTracked },
}

impl Observation {
    pub fn tracked(&self) -> Option<&Tracked> {
        match self {
            Observation::Tracked(t) => Some(t),
            Observation::NotTracked { .. } => None,
        }
    }
}

/// Tuning of the flip check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerSettings {
    pub detector: DetectorSettings,
    /// The two markers' normals may disagree by up to this (deg) before the frame is a pose flip.
    pub max_normal_disagreement_deg: f64,
    /// A pose solution is considered only if its reprojection error is within this factor of the
    /// marker's best solution (plus 0.5 px).
    pub solution_error_factor: f64,
}

impl Default for TrackerSettings {
    fn default() -> Self {
        // 20 deg: the true normals are parallel, but a 20 mm marker seen square-on from 0.3 m has
        // its tilt only to ±5-7 deg (the perspective cue is tiny); a flipped solution of a marker
        // tilted by t from the line of sight lies 2t away.
        Self { detector: DetectorSettings::default(), max_normal_disagreement_deg: 20.0, solution_error_factor: 3.0 }
    }
}

/// Tracks one object against the reference marker.
pub struct ObjectTracker {
    detector: MarkerDetector,
    intrinsics: CameraIntrinsics,
    reference: ReferenceMarker,
    object: ObjectMarker,
    settings: TrackerSettings,
    last_detections: Vec<DetectedMarker>,
}

impl ObjectTracker {
    /// A tracker for the object called `object` in `layout`.
    pub fn new(intrinsics: CameraIntrinsics, layout: &MarkerLayout, object: &str, settings: TrackerSettings) -> Result<Self, VisionError> {
        intrinsics.validate().map_err(|r| VisionError::InvalidSetting(format!("intrinsics: {r}")))?;
        layout.validate().map_err(|r| VisionError::InvalidSetting(format!("marker layout: {r}")))?;
        let object = layout
            .object(object)
            .cloned()
            .ok_or_else(|| VisionError::InvalidSetting(format!("the marker layout has no object `{object}`")))?;
        Ok(Self { detector: MarkerDetector::new(settings.detector)?, intrinsics, reference: layout.reference.clone(), object, settings, last_detections: Vec::new() })
    }

    pub fn intrinsics(&self) -> &CameraIntrinsics {
        &self.intrinsics
    }

    pub fn object_marker(&self) -> &ObjectMarker {
        &self.object
    }

    /// The markers found in the last frame (for drawing).
    pub fn last_detections(&self) -> &[DetectedMarker] {
        &self.last_detections
    }

    pub fn detector(&self) -> &MarkerDetector {
        &self.detector
    }

    /// Detects, estimates and returns this frame's observation. Errors are for unusable input (a frame
    /// of the wrong size); everything about markers is an [`Observation`].
    pub fn observe(&mut self, frame: &Frame, timestamp_s: f64) -> Result<Observation, VisionError> {
        let (w, h) = (self.intrinsics.width, self.intrinsics.height);
        if frame.width != w || frame.height != h {
            return Err(VisionError::ImageSize { got_w: frame.width, got_h: frame.height, want_w: w, want_h: h });
        }
        self.last_detections = self.detector.detect(frame)?;
        let detections = self.last_detections.clone();
        Ok(self.observe_detections(&detections, timestamp_s)?)
    }

    /// The observation from already detected markers.
    pub fn observe_detections(&self, detections: &[DetectedMarker], timestamp_s: f64) -> Result<Observation, VisionError> {
        let not = |reason| Ok(Observation::NotTracked { timestamp_s, reason });
        if detections.is_empty() {
            return not(NotTracked::NoMarker);
        }
        let seen_ids = || {
            let mut ids: Vec<i32> = detections.iter().map(|d| d.id).collect();
            ids.sort_unstable();
            ids.dedup();
            ids
        };
        let pick = |id: i32| -> Result<Option<&DetectedMarker>, i32> {
            let mut found = detections.iter().filter(|d| d.id == id);
            match (found.next(), found.next()) {
                (Some(_), Some(_)) => Err(id),
                (one, _) => Ok(one),
            }
        };
        let object = match pick(self.object.id) {
            Err(id) => return not(NotTracked::DuplicateMarker { id }),
            Ok(None) => return not(NotTracked::ObjectMarkerMissing { seen_ids: seen_ids() }),
            Ok(Some(m)) => m,
        };
        let reference = match pick(self.reference.id) {
            Err(id) => return not(NotTracked::DuplicateMarker { id }),
            Ok(None) => return not(NotTracked::ReferenceMissing { seen_ids: seen_ids() }),
            Ok(Some(m)) => m,
        };
        let ref_poses = self.candidates(reference, self.reference.size_mm)?;
        let obj_poses = self.candidates(object, self.object.size_mm)?;
        // Both markers are parallel to O's plane: of the solution pairs whose normals agree, the one
        // that fits the corners best. No agreeing pair = a pose flip.
        let mut best: Option<(f64, f64, &MarkerPose, &MarkerPose)> = None;
        let mut closest = f64::INFINITY;
        for r in &ref_poses {
            for o in &obj_poses {
                let angle = r.normal().angle(&o.normal()).to_degrees();
                closest = closest.min(angle);
                let fit = r.reprojection_px + o.reprojection_px;
                if angle <= self.settings.max_normal_disagreement_deg && best.is_none_or(|(f, _, _, _)| fit < f) {
                    best = Some((fit, angle, r, o));
                }
            }
        }
        let Some((_, angle, r, o)) = best else {
            return not(NotTracked::PoseFlip { normal_disagreement_deg: closest });
        };
        let marker_o = self.marker_in_o(r, o);
        let yaw = marker_o.yaw_rad - self.object.yaw_rad;
        let origin = Vector2::new(marker_o.x_m, marker_o.y_m) - Rotation2::new(yaw) * Vector2::from(self.object.offset_m);
        Ok(Observation::Tracked(Tracked {
            pose_o: PoseO { x_m: origin.x, y_m: origin.y, yaw_rad: wrap_pi(yaw) },
            marker_o,
            timestamp_s,
            reprojection_px: r.reprojection_px.max(o.reprojection_px),
            normal_disagreement_deg: angle,
        }))
    }

    /// The IPPE solutions of one marker that fit its corners nearly as well as its best one.
    fn candidates(&self, marker: &DetectedMarker, size_mm: f64) -> Result<Vec<MarkerPose>, VisionError> {
        let poses = marker_poses(marker, size_mm * 1e-3, &self.intrinsics)?;
        let Some(best) = poses.first().map(|p| p.reprojection_px) else { return Ok(poses) };
        let limit = best * self.settings.solution_error_factor + 0.5;
        Ok(poses.into_iter().filter(|p| p.reprojection_px <= limit).collect())
    }

    /// The object marker's centre and yaw in frame O. The plane's normal is the mean of the two
    /// markers' normals (halves the tilt noise of a marker seen square-on); positions are projected
    /// onto that plane, so the reference marker's height over O does not matter.
    fn marker_in_o(&self, reference: &MarkerPose, object: &MarkerPose) -> PoseO {
        let n = (reference.normal() + object.normal()).normalize();
        let x_ref = reference.rotation.column(0).into_owned();
        let x = (x_ref - n * n.dot(&x_ref)).normalize();
        let y = n.cross(&x);
        let plane = Matrix3::from_columns(&[x, y, n]);
        let d: Vector3<f64> = plane.transpose() * (object.translation_m - reference.translation_m);
        let x_obj = plane.transpose() * object.rotation.column(0).into_owned();
        let yaw_in_ref = x_obj.y.atan2(x_obj.x);
        let rot = Rotation2::new(self.reference.yaw_o_rad);
        let p = Vector2::from(self.reference.position_o_m) + rot * Vector2::new(d.x, d.y);
        PoseO { x_m: p.x, y_m: p.y, yaw_rad: wrap_pi(self.reference.yaw_o_rad + yaw_in_ref) }
    }
}

/// An angle in (-π, π].
pub fn wrap_pi(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let w = a.rem_euclid(t);
    if w > std::f64::consts::PI { w - t } else { w }
}
