//! The pose source: one image in, the object's planar pose in frame O out, from every visible
//! marker of the object's board measured against the reference marker (so the camera's own pose is
//! never needed). Every failure is an explicit [`NotTracked`] result carrying the frame's
//! timestamp: never an old pose passed off as new.

use nalgebra::{Matrix3, Rotation2, Vector2, Vector3};
use serde::{Deserialize, Serialize};
use vfm_core::{wrap_pi, NotTracked, PlanarPose};

use super::detector::{marker_poses, DetectedMarker, DetectorSettings, MarkerDetector, MarkerPose};
use super::frame::Frame;
use super::intrinsics::CameraIntrinsics;
use super::layout::{MarkerLayout, ObjectBoard, ObjectMarker, ReferenceMarker};
use super::VisionError;

/// A fresh measurement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tracked {
    /// The object's origin (its centre of mass) in frame O.
    pub pose_o: PlanarPose,
    /// The centre and direction in frame O (from the fitted pose) of the first of the board's
    /// markers that was seen, `marker_id`.
    pub marker_o: PlanarPose,
    pub marker_id: i32,
    /// How many of the board's markers the pose was fitted to.
    pub markers_used: u32,
    /// Time stamp of the frame this came from (s).
    pub timestamp_s: f64,
    /// How well one plane and one planar pose explain all markers (mm): RMS of the used object
    /// markers' corners back-projected onto the plane against the board's corners at the fitted
    /// pose, combined with the reference's corners reprojected.
    pub residual_mm: f64,
    /// Angle between the reference marker's own normal and the plane's fitted normal (deg).
    pub normal_disagreement_deg: f64,
}

/// What one frame gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Observation {
    Tracked(Tracked),
    NotTracked {
        timestamp_s: f64,
        reason: NotTracked,
    },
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
    /// Further detection passes, in turn, for frames where the first finds no reference or no
    /// object marker (`None`s are skipped; all `None`: one pass).
    pub fallback_detectors: [Option<DetectorSettings>; 2],
    /// The two markers' normals may disagree by up to this (deg) before the frame is a pose flip.
    pub max_normal_disagreement_deg: f64,
    /// A pose solution is considered only if its reprojection error is within this factor of the
    /// marker's best solution (plus 0.5 px).
    pub solution_error_factor: f64,
    /// Frames whose best plane leaves a larger residual (mm), overall or on one marker's corners,
    /// are not tracked (after dropping the worst markers while more than one is left).
    pub max_residual_mm: f64,
}

impl Default for TrackerSettings {
    fn default() -> Self {
        // Residual 1 mm: clean frames give < 0.1 mm, webcam-like ones 0.1-0.4 mm.
        // 20 deg: the true normals are parallel, but a 20 mm marker seen square-on from 0.3 m has
        // its tilt only to ±5-7 deg (the perspective cue is tiny); a flipped solution of a marker
        // tilted by t from the line of sight lies 2t away.
        Self {
            detector: DetectorSettings::default(),
            fallback_detectors: {
                let f = DetectorSettings::fallbacks();
                [Some(f[0]), Some(f[1])]
            },
            max_normal_disagreement_deg: 20.0,
            solution_error_factor: 3.0,
            max_residual_mm: 1.0,
        }
    }
}

/// Tracks one object against the reference marker.
pub struct ObjectTracker {
    detector: MarkerDetector,
    fallbacks: Vec<MarkerDetector>,
    intrinsics: CameraIntrinsics,
    reference: ReferenceMarker,
    board: ObjectBoard,
    settings: TrackerSettings,
    last_detections: Vec<DetectedMarker>,
}

impl ObjectTracker {
    /// A tracker for the object called `object` in `layout`.
    pub fn new(
        intrinsics: CameraIntrinsics,
        layout: &MarkerLayout,
        object: &str,
        settings: TrackerSettings,
    ) -> Result<Self, VisionError> {
        intrinsics
            .validate()
            .map_err(|r| VisionError::InvalidSetting(format!("intrinsics: {r}")))?;
        layout
            .validate()
            .map_err(|r| VisionError::InvalidSetting(format!("marker layout: {r}")))?;
        let board = layout.object(object).cloned().ok_or_else(|| {
            VisionError::InvalidSetting(format!("the marker layout has no object `{object}`"))
        })?;
        let fallbacks = settings
            .fallback_detectors
            .iter()
            .flatten()
            .map(|s| MarkerDetector::new(*s))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            detector: MarkerDetector::new(settings.detector)?,
            fallbacks,
            intrinsics,
            reference: layout.reference.clone(),
            board,
            settings,
            last_detections: Vec::new(),
        })
    }

    pub fn intrinsics(&self) -> &CameraIntrinsics {
        &self.intrinsics
    }

    /// The first marker of the object's board.
    pub fn object_marker(&self) -> &ObjectMarker {
        &self.board.markers[0]
    }

    /// The object's marker board.
    pub fn board(&self) -> &ObjectBoard {
        &self.board
    }

    /// The markers found in the last frame (for drawing).
    pub fn last_detections(&self) -> &[DetectedMarker] {
        &self.last_detections
    }

    pub fn detector(&self) -> &MarkerDetector {
        &self.detector
    }

    /// Detects, estimates and returns this frame's observation. Errors are for unusable input (a
    /// frame of the wrong size); everything about markers is an [`Observation`].
    pub fn observe(&mut self, frame: &Frame, timestamp_s: f64) -> Result<Observation, VisionError> {
        let (w, h) = (self.intrinsics.width, self.intrinsics.height);
        if frame.width != w || frame.height != h {
            return Err(VisionError::ImageSize {
                got_w: frame.width,
                got_h: frame.height,
                want_w: w,
                want_h: h,
            });
        }
        let gray = frame.to_gray()?;
        self.last_detections = self.detector.detect_gray(&gray)?;
        let usable = |d: &[DetectedMarker]| {
            d.iter().any(|m| m.id == self.reference.id)
                && d.iter()
                    .any(|m| self.board.markers.iter().any(|b| b.id == m.id))
        };
        for fallback in &self.fallbacks {
            if usable(&self.last_detections) {
                break;
            }
            let again = fallback.detect_gray(&gray)?;
            if usable(&again) {
                self.last_detections = again;
            }
        }
        let detections = self.last_detections.clone();
        self.observe_detections(&detections, timestamp_s)
    }

    /// The observation from already detected markers.
    pub fn observe_detections(
        &self,
        detections: &[DetectedMarker],
        timestamp_s: f64,
    ) -> Result<Observation, VisionError> {
        let not = |reason| {
            Ok(Observation::NotTracked {
                timestamp_s,
                reason,
            })
        };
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
        let mut seen: Vec<(&ObjectMarker, &DetectedMarker)> = Vec::new();
        for m in &self.board.markers {
            match pick(m.id) {
                Err(id) => return not(NotTracked::DuplicateMarker { id }),
                Ok(None) => {}
                Ok(Some(d)) => seen.push((m, d)),
            }
        }
        if seen.is_empty() {
            return not(NotTracked::ObjectMarkerMissing {
                seen_ids: seen_ids(),
            });
        }
        let reference = match pick(self.reference.id) {
            Err(id) => return not(NotTracked::DuplicateMarker { id }),
            Ok(None) => {
                return not(NotTracked::ReferenceMissing {
                    seen_ids: seen_ids(),
                })
            }
            Ok(Some(m)) => m,
        };
        let ref_poses = self.candidates(reference, self.reference.size_mm)?;
        let Some(r) = ref_poses.first().cloned() else {
            return not(NotTracked::NoMarker);
        };
        // Candidate normals of O's plane: each marker's IPPE solutions and the means of the pairs
        // that agree with the reference's (all markers lie parallel to the plane). A marker's
        // normal is the poorly measured part of its pose, and one solution may be the flipped one.
        let mut normals: Vec<Vector3<f64>> = ref_poses.iter().map(|p| p.normal()).collect();
        let mut closest = f64::INFINITY;
        for (m, d) in &seen {
            for o in self.candidates(d, m.size_mm)? {
                normals.push(o.normal());
                for rp in &ref_poses {
                    let angle = rp.normal().angle(&o.normal()).to_degrees();
                    closest = closest.min(angle);
                    if angle <= self.settings.max_normal_disagreement_deg {
                        normals.push((rp.normal() + o.normal()).normalize());
                    }
                }
            }
        }
        if closest > self.settings.max_normal_disagreement_deg {
            return not(NotTracked::PoseFlip {
                normal_disagreement_deg: closest,
            });
        }
        // Fit with every seen marker; while the fit is bad, drop the marker that disagrees most.
        loop {
            let (fit, n) = self.best_plane(&r, reference, &seen, &normals);
            // every marker must fit on its own too: one bad marker among many barely moves the RMS
            let worst_mm = fit.per_marker_m.iter().fold(0.0f64, |a, b| a.max(*b)) * 1e3;
            if fit.residual_mm <= self.settings.max_residual_mm
                && worst_mm <= self.settings.max_residual_mm
            {
                let angle = r.normal().angle(&n).to_degrees();
                let (first, _) = seen[0];
                let p = fit.pose_o.point(first.offset_m);
                return Ok(Observation::Tracked(Tracked {
                    pose_o: fit.pose_o,
                    marker_o: PlanarPose {
                        yaw_rad: wrap_pi(p.yaw_rad + first.yaw_rad),
                        ..p
                    },
                    marker_id: first.id,
                    markers_used: seen.len() as u32,
                    timestamp_s,
                    residual_mm: fit.residual_mm,
                    normal_disagreement_deg: angle,
                }));
            }
            if seen.len() == 1 {
                return not(NotTracked::BadFit {
                    residual_mm: fit.residual_mm,
                });
            }
            let worst = fit
                .per_marker_m
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(i, _)| i)
                .expect("markers");
            seen.remove(worst);
        }
    }

    /// The plane normal (among `normals`, then refined locally) whose fit leaves the least
    /// residual.
    fn best_plane(
        &self,
        r: &MarkerPose,
        reference: &DetectedMarker,
        seen: &[(&ObjectMarker, &DetectedMarker)],
        normals: &[Vector3<f64>],
    ) -> (PlaneFit, Vector3<f64>) {
        let mut best = normals
            .iter()
            .map(|n| (self.plane_fit(r, reference, seen, n), *n))
            .min_by(|a, b| a.0.residual_mm.total_cmp(&b.0.residual_mm))
            .expect("at least one candidate");
        let mut step = 4f64.to_radians();
        while step > 0.2f64.to_radians() {
            let (u, v) = perpendiculars(&best.1);
            let centre = best.1;
            for i in -2..=2 {
                for j in -2..=2 {
                    if i == 0 && j == 0 {
                        continue;
                    }
                    let n = (centre
                        + u * (f64::from(i) * step).tan()
                        + v * (f64::from(j) * step).tan())
                    .normalize();
                    let fit = self.plane_fit(r, reference, seen, &n);
                    if fit.residual_mm < best.0.residual_mm {
                        best = (fit, n);
                    }
                }
            }
            step /= 2.0;
        }
        best
    }

    /// The object's pose in O's plane given the plane's normal `n` (camera frame, towards the
    /// camera): the plane passes `height_above_object` below the reference marker; the seen object
    /// markers' corners are back-projected onto it (so no marker's depth estimate is used beyond
    /// the reference's), and the object's planar pose is the least-squares rigid fit of the board's
    /// corners to them. The residual says how well that explains what was seen: the corners' RMS
    /// misfit, and the reference's corners reprojected with normal `n`.
    fn plane_fit(
        &self,
        reference: &MarkerPose,
        ref_marker: &DetectedMarker,
        seen: &[(&ObjectMarker, &DetectedMarker)],
        n: &Vector3<f64>,
    ) -> PlaneFit {
        let failed = || PlaneFit {
            residual_mm: f64::INFINITY,
            pose_o: PlanarPose {
                x_m: 0.0,
                y_m: 0.0,
                yaw_rad: 0.0,
            },
            per_marker_m: vec![0.0; seen.len()],
        };
        let x_ref = reference.rotation.column(0).into_owned();
        let x = (x_ref - n * n.dot(&x_ref)).normalize();
        let y = n.cross(&x);
        let plane = Matrix3::from_columns(&[x, y, *n]);
        let origin = reference.translation_m - n * self.reference.height_above_object_m;
        let rot = Rotation2::new(self.reference.yaw_o_rad);
        let base = Vector2::from(self.reference.position_o_m);
        // (board corner in the object's frame, seen corner in O)
        let mut pairs: Vec<(Vector2<f64>, Vector2<f64>)> = Vec::with_capacity(4 * seen.len());
        for (m, d) in seen {
            for (k, c) in d.corners_px.iter().enumerate() {
                let ray = self
                    .intrinsics
                    .unproject([f64::from(c[0]), f64::from(c[1])]);
                let ray = Vector3::new(ray[0], ray[1], 1.0);
                let denom = n.dot(&ray);
                if denom.abs() < 1e-9 {
                    return failed();
                }
                let p = ray * (n.dot(&origin) / denom);
                let local = plane.transpose() * (p - origin);
                pairs.push((
                    Vector2::from(m.corners_m()[k]),
                    base + rot * Vector2::new(local.x, local.y),
                ));
            }
        }
        let count = pairs.len() as f64;
        let s_mean = pairs.iter().map(|p| p.0).sum::<Vector2<f64>>() / count;
        let t_mean = pairs.iter().map(|p| p.1).sum::<Vector2<f64>>() / count;
        let (mut dot, mut cross) = (0.0, 0.0);
        for (s, t) in &pairs {
            let (a, b) = (s - s_mean, t - t_mean);
            dot += a.dot(&b);
            cross += a.x * b.y - a.y * b.x;
        }
        let yaw = cross.atan2(dot);
        let r = Rotation2::new(yaw);
        let origin_o = t_mean - r * s_mean;
        let mut per_marker_m = vec![0.0; seen.len()];
        let mut sq = 0.0;
        for (i, (s, t)) in pairs.iter().enumerate() {
            let e = (r * s + origin_o - t).norm_squared();
            sq += e;
            per_marker_m[i / 4] += e / 4.0;
        }
        for e in &mut per_marker_m {
            *e = e.sqrt();
        }
        let corners_rms_m = (sq / count).sqrt();
        let ref_rms_m = self.rms_with_normal(reference, ref_marker, self.reference.size_mm, n)
            * reference.translation_m.z
            / self.intrinsics.fx;
        PlaneFit {
            residual_mm: corners_rms_m.hypot(ref_rms_m) * 1e3,
            pose_o: PlanarPose {
                x_m: origin_o.x,
                y_m: origin_o.y,
                yaw_rad: wrap_pi(yaw),
            },
            per_marker_m,
        }
    }

    /// The IPPE solutions of one marker that fit its corners nearly as well as its best one.
    fn candidates(
        &self,
        marker: &DetectedMarker,
        size_mm: f64,
    ) -> Result<Vec<MarkerPose>, VisionError> {
        let poses = marker_poses(marker, size_mm * 1e-3, &self.intrinsics)?;
        let Some(best) = poses.first().map(|p| p.reprojection_px) else {
            return Ok(poses);
        };
        let limit = best * self.settings.solution_error_factor + 0.5;
        Ok(poses
            .into_iter()
            .filter(|p| p.reprojection_px <= limit)
            .collect())
    }

    /// RMS distance (px) between a marker's detected corners and its corners projected with its
    /// pose turned to have normal `n` (same translation, same in-plane direction).
    fn rms_with_normal(
        &self,
        pose: &MarkerPose,
        marker: &DetectedMarker,
        size_mm: f64,
        n: &Vector3<f64>,
    ) -> f64 {
        let x0 = pose.rotation.column(0).into_owned();
        let x = (x0 - n * n.dot(&x0)).normalize();
        let y = n.cross(&x);
        let h = size_mm * 1e-3 / 2.0;
        let mut sum = 0.0;
        for (k, (a, b)) in [(-h, h), (h, h), (h, -h), (-h, -h)].into_iter().enumerate() {
            let p = pose.translation_m + x * a + y * b;
            let [u, v] = self.intrinsics.project([p.x, p.y, p.z]);
            let c = marker.corners_px[k];
            sum += (u - f64::from(c[0])).powi(2) + (v - f64::from(c[1])).powi(2);
        }
        (sum / 4.0).sqrt()
    }
}

struct PlaneFit {
    residual_mm: f64,
    pose_o: PlanarPose,
    /// RMS corner misfit of each seen marker (m).
    per_marker_m: Vec<f64>,
}

/// Two unit vectors perpendicular to `n` and to each other.
fn perpendiculars(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = n.cross(&helper).normalize();
    (u, n.cross(&u))
}
