//! The pose source: one image in, the object's planar pose in frame O out, from every visible
//! marker of the object's board measured against the reference marker (so the camera's own pose is
//! never needed). Every failure is an explicit [`NotTracked`] result carrying the frame's
//! timestamp: never an old pose passed off as new.

use nalgebra::{Rotation2, Vector2, Vector3};
use serde::{Deserialize, Serialize};
use vfm_core::{wrap_pi, NotTracked, PlanarPose};

use super::detector::{marker_poses, DetectedMarker, DetectorSettings, MarkerDetector, MarkerPose};
use super::edges::{refine_corners, GrayView};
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
    /// The position error (1σ, mm) the fit's geometry predicts for the object's origin from the
    /// corners' scatter: the used corners' centroid, the yaw of the board's fit times its lever arm
    /// to the origin, and the reference's yaw times the distance to it. Few markers far from the
    /// origin predict a large one.
    #[serde(default)]
    pub predicted_error_mm: f64,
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

    /// For the run's records: the ids detected in the frame and this observation's fit.
    pub fn frame_markers(&self, detections: &[DetectedMarker]) -> vfm_core::FrameMarkers {
        let t = self.tracked();
        vfm_core::FrameMarkers {
            ids: detections.iter().map(|d| d.id).collect(),
            markers_used: t.map(|t| t.markers_used),
            residual_mm: t.map(|t| t.residual_mm),
            predicted_error_mm: t.map(|t| t.predicted_error_mm),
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
    /// Poses whose predicted position error (1σ, mm) is larger are not tracked.
    pub max_predicted_error_mm: f64,
    /// The corners' scatter is taken as at least this (px): the predicted error of a fit that
    /// happens to leave no residual is not zero.
    pub min_corner_noise_px: f64,
    /// Refine each detected marker's corners from its four border edges
    /// ([`crate::edges::refine_corners`]) before fitting.
    pub refine_edges: bool,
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
            max_predicted_error_mm: 0.6,
            min_corner_noise_px: 0.1,
            refine_edges: true,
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
    /// The corners' scatter learnt from the frames tracked so far: Σ squared misfit (m²) and Σ
    /// degrees of freedom, each scaled to the reference's distance (the scatter is the camera's
    /// and the image's, not the pose's).
    corner_noise: std::cell::Cell<(f64, f64)>,
}

/// How many degrees of freedom of the learnt corner scatter a frame's own estimate is pooled with:
/// a single marker's fit leaves only 7, and by chance a small misfit would predict a small error.
const POOLED_NOISE_DOF: f64 = 30.0;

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
            corner_noise: std::cell::Cell::new((0.0, 0.0)),
        })
    }

    pub fn intrinsics(&self) -> &CameraIntrinsics {
        &self.intrinsics
    }

    /// The corner scatter learnt so far (Σ squared misfit per depth², Σ degrees of freedom): to
    /// hand a tracker's memory to another one that carries on with the same camera.
    pub fn learnt_corner_noise(&self) -> (f64, f64) {
        self.corner_noise.get()
    }

    pub fn set_learnt_corner_noise(&mut self, learnt: (f64, f64)) {
        self.corner_noise.set(learnt);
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
        let [sensor_w, sensor_h] = frame.sensor_size();
        if sensor_w != w || sensor_h != h {
            return Err(VisionError::ImageSize {
                got_w: sensor_w,
                got_h: sensor_h,
                want_w: w,
                want_h: h,
            });
        }
        // a window of the sensor is detected in place: corners in sensor pixels
        let (origin, sensor) = (frame.origin_px(), [w, h]);
        let gray = frame.to_gray()?;
        self.last_detections = self.detector.detect_gray_window(&gray, origin, sensor)?;
        let usable = |d: &[DetectedMarker]| {
            d.iter().any(|m| m.id == self.reference.id)
                && d.iter()
                    .any(|m| self.board.markers.iter().any(|b| b.id == m.id))
        };
        for fallback in &self.fallbacks {
            if usable(&self.last_detections) {
                break;
            }
            let again = fallback.detect_gray_window(&gray, origin, sensor)?;
            if usable(&again) {
                self.last_detections = again;
            }
        }
        if self.settings.refine_edges {
            let view = GrayView::of_window(&gray, origin)?;
            for marker in &mut self.last_detections {
                if let Some(corners) = refine_corners(&view, marker, &self.intrinsics) {
                    marker.corners_px = corners;
                }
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
                let predicted_error_mm = self.predicted_error_mm(&r, reference, &seen, &n, &fit);
                if predicted_error_mm > self.settings.max_predicted_error_mm {
                    return not(NotTracked::Uncertain {
                        predicted_error_mm,
                        markers_used: seen.len() as u32,
                    });
                }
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
                    predicted_error_mm,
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
    /// camera). Every marker's corners are back-projected onto planes of normal `n`: the reference's
    /// at distance k from the camera, the object's `height_above_object` further. Back-projected
    /// points scale with k, so k is what sets the scale; it is fitted jointly with the reference's
    /// in-plane pose and the object's, from all the markers' known geometry (the reference's side,
    /// the board's corners and spacing): no one marker's depth estimate, and so no one marker's
    /// printed size, sets it. Closed form: for a given k each rigid fit is Procrustes', and the
    /// total misfit is a quadratic in k. The residual says how well that explains what was seen:
    /// the corners' RMS misfit, and the reference's corners reprojected with normal `n`.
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
            scale_spread_m2: [0.0, 0.0],
            board_centroid_m: Vector2::zeros(),
            total_squared_misfit_m2: f64::INFINITY,
            depth_m: 0.0,
        };
        let x_ref = reference.rotation.column(0).into_owned();
        let x = (x_ref - n * n.dot(&x_ref)).normalize();
        let y = n.cross(&x);
        // A corner's ray scaled to the plane n·p = -1 (the camera 1 m away along -n): its point on
        // a plane k away is k times this.
        let on_unit_plane = |c: &[f32; 2]| -> Option<Vector2<f64>> {
            let ray = self
                .intrinsics
                .unproject([f64::from(c[0]), f64::from(c[1])]);
            let ray = Vector3::new(ray[0], ray[1], 1.0);
            let denom = -n.dot(&ray);
            (denom > 1e-9).then(|| {
                let p = ray / denom;
                Vector2::new(x.dot(&p), y.dot(&p))
            })
        };
        let reference_o = ObjectMarker {
            id: self.reference.id,
            size_mm: self.reference.size_mm,
            offset_m: self.reference.position_o_m,
            yaw_rad: self.reference.yaw_o_rad,
        };
        // (known corner: in O for the reference, in the object's frame for the board; measured on
        // the unit plane)
        let mut ref_pairs = Vec::with_capacity(4);
        for (k, c) in ref_marker.corners_px.iter().enumerate() {
            let Some(u) = on_unit_plane(c) else {
                return failed();
            };
            ref_pairs.push((Vector2::from(reference_o.corners_m()[k]), u));
        }
        let mut obj_pairs = Vec::with_capacity(4 * seen.len());
        for (m, d) in seen {
            for (k, c) in d.corners_px.iter().enumerate() {
                let Some(u) = on_unit_plane(c) else {
                    return failed();
                };
                obj_pairs.push((Vector2::from(m.corners_m()[k]), u));
            }
        }
        let r = Procrustes::of(&ref_pairs);
        let o = Procrustes::of(&obj_pairs);
        let h = self.reference.height_above_object_m;
        // d/dk [k²·Su_r − 2k·M_r + (k+h)²·Su_o − 2(k+h)·M_o] = 0
        let k = (r.m + o.m - h * o.su) / (r.su + o.su);
        if !(k.is_finite() && k > 0.0) {
            return failed();
        }
        let a = r.transform(k);
        let b = o.transform(k + h);
        // the object's pose in O: A⁻¹∘B
        let yaw = b.0 - a.0;
        let origin_o = Rotation2::new(-a.0) * (b.1 - a.1);
        let misfit =
            |(rot, t): (f64, Vector2<f64>), scale: f64, (s, u): &(Vector2<f64>, Vector2<f64>)| {
                (Rotation2::new(rot) * s + t - u * scale).norm_squared()
            };
        let mut per_marker_m = vec![0.0; seen.len()];
        let mut sq = 0.0;
        for (i, pair) in obj_pairs.iter().enumerate() {
            let e = misfit(b, k + h, pair);
            sq += e;
            per_marker_m[i / 4] += e / 4.0;
        }
        for e in &mut per_marker_m {
            *e = e.sqrt();
        }
        for pair in &ref_pairs {
            sq += misfit(a, k, pair);
        }
        let corners_rms_m = (sq / (obj_pairs.len() + ref_pairs.len()) as f64).sqrt();
        let ref_rms_m = self.rms_with_normal(reference, ref_marker, self.reference.size_mm, n) * k
            / self.intrinsics.fx;
        PlaneFit {
            residual_mm: corners_rms_m.hypot(ref_rms_m) * 1e3,
            pose_o: PlanarPose {
                x_m: origin_o.x,
                y_m: origin_o.y,
                yaw_rad: wrap_pi(yaw),
            },
            per_marker_m,
            scale_spread_m2: [r.sv, o.sv],
            board_centroid_m: o.s_mean,
            total_squared_misfit_m2: sq + 4.0 * ref_rms_m.powi(2),
            depth_m: k,
        }
    }

    /// The 1σ position error (mm) of the object's origin that the corners' scatter predicts
    /// through the fit's geometry. σ per corner coordinate is the fit's own (its squared misfit over
    /// the degrees of freedom left: 2 per corner less the 9 fitted: scale, normal, two rigid
    /// poses), at least `min_corner_noise_px`. Then: the centroid of the N used corners is off by
    /// σ/√N; a rigid fit's yaw by σ/√S (S: the known corners' spread about their centroid, Σ|c −
    /// c̄|²), which moves the origin by that times its lever arm, the board's from its used corners'
    /// centroid and the reference's from its centre; and the plane's normal, which few small
    /// markers fix only loosely, by as far as the misfit allows (the normal tilted until the misfit
    /// grows by σ²), which moves the origin the more the further it is from the reference and the
    /// more obliquely the plane is seen.
    fn predicted_error_mm(
        &self,
        r: &MarkerPose,
        reference: &DetectedMarker,
        seen: &[(&ObjectMarker, &DetectedMarker)],
        n: &Vector3<f64>,
        fit: &PlaneFit,
    ) -> f64 {
        let corners = 4.0 * seen.len() as f64;
        let dof = (2.0 * (corners + 4.0) - 9.0).max(1.0);
        let floor_m = self.settings.min_corner_noise_px * fit.depth_m / self.intrinsics.fx;
        // The frame's own scatter pooled with what earlier frames showed (in units of the
        // reference's distance, so frames at other distances compare).
        let (learnt_sq, learnt_dof) = self.corner_noise.get();
        let depth2 = fit.depth_m.powi(2);
        let own = fit.total_squared_misfit_m2 / depth2;
        // A frame that misfits far more than the learnt scatter has a corner wrong (a speck, a
        // clipped border): its own estimate stands, pooling would hide it.
        let sigma2 = if learnt_dof > 0.0 {
            let prior = learnt_sq / learnt_dof;
            ((own + POOLED_NOISE_DOF * prior) / (dof + POOLED_NOISE_DOF)).max(own / dof)
        } else {
            own / dof
        }
        .max((floor_m.powi(2)) / depth2)
            * depth2;
        // learn from this frame (an exponential memory of about 2000 degrees of freedom)
        let decay = 1.0 - dof / 2000.0;
        self.corner_noise
            .set((learnt_sq * decay + own, learnt_dof * decay + dof));
        let origin = Vector2::new(fit.pose_o.x_m, fit.pose_o.y_m);
        let lever_board_m = fit.board_centroid_m.norm();
        let lever_reference_m = (origin - Vector2::from(self.reference.position_o_m)).norm();
        let [spread_ref, spread_board] = fit.scale_spread_m2;
        let mut variance = sigma2
            * (1.0 / corners
                + 1.0 / 4.0
                + lever_board_m.powi(2) / spread_board
                + lever_reference_m.powi(2) / spread_ref);
        // The normal, by symmetric differences about the fitted one: along each of two tilt axes
        // the misfit's curvature h and the origin's shift J per tilt give a variance J²·σ²/h.
        let tilt = 1f64.to_radians().tan();
        let (u, v) = perpendiculars(n);
        for axis in [u, v] {
            let plus = self.plane_fit(r, reference, seen, &(n + axis * tilt).normalize());
            let minus = self.plane_fit(r, reference, seen, &(n - axis * tilt).normalize());
            let curvature = (plus.total_squared_misfit_m2 + minus.total_squared_misfit_m2) / 2.0
                - fit.total_squared_misfit_m2;
            let shift = Vector2::new(
                plus.pose_o.x_m - minus.pose_o.x_m,
                plus.pose_o.y_m - minus.pose_o.y_m,
            ) / 2.0;
            // a misfit that does not grow within the tilt leaves the normal unknown beyond it
            variance += shift.norm_squared() * sigma2 / curvature.max(sigma2 * 1e-6);
        }
        variance.sqrt() * 1e3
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
    /// Σ|corner − centroid|² of the reference's known corners and of the used board corners (m²).
    scale_spread_m2: [f64; 2],
    /// The used board corners' centroid in the object's frame (m): its distance from the origin is
    /// the board fit's lever arm.
    board_centroid_m: Vector2<f64>,
    /// Σ of every corner's squared misfit and of the reference's reprojection misfit (m²), and the
    /// fitted distance of the reference's plane from the camera (m).
    total_squared_misfit_m2: f64,
    depth_m: f64,
}

/// The sums of a 2-D rigid fit of known points `s` to measured points `k·u` whose scale k is still
/// free: for a given k the best misfit is k²·su − 2k·m + sv.
struct Procrustes {
    su: f64,
    sv: f64,
    m: f64,
    /// The rotation from the known points to the measured ones.
    angle_rad: f64,
    s_mean: Vector2<f64>,
    u_mean: Vector2<f64>,
}

impl Procrustes {
    fn of(pairs: &[(Vector2<f64>, Vector2<f64>)]) -> Self {
        let count = pairs.len() as f64;
        let s_mean = pairs.iter().map(|p| p.0).sum::<Vector2<f64>>() / count;
        let u_mean = pairs.iter().map(|p| p.1).sum::<Vector2<f64>>() / count;
        let (mut su, mut sv, mut dot, mut cross) = (0.0, 0.0, 0.0, 0.0);
        for (s, u) in pairs {
            let (a, b) = (s - s_mean, u - u_mean);
            su += b.norm_squared();
            sv += a.norm_squared();
            dot += a.dot(&b);
            cross += a.x * b.y - a.y * b.x;
        }
        Self {
            su,
            sv,
            m: dot.hypot(cross),
            angle_rad: cross.atan2(dot),
            s_mean,
            u_mean,
        }
    }

    /// The rigid transform (rotation, translation) taking the known points onto the measured ones
    /// at scale k.
    fn transform(&self, k: f64) -> (f64, Vector2<f64>) {
        let t = self.u_mean * k - Rotation2::new(self.angle_rad) * self.s_mean;
        (self.angle_rad, t)
    }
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
