//! ArUco detection (OpenCV 4.6 contrib `aruco`, sub-pixel corner refinement) and marker poses by
//! `solvePnPGeneric` with IPPE_SQUARE, which returns both solutions of the planar ambiguity so a
//! pose flip can be caught rather than passed on.

use nalgebra::{Matrix3, Vector3};
use opencv::aruco;
use opencv::calib3d;
use opencv::core::{Mat, Point, Point2f, Point3f, Ptr, Scalar, Vector};
use opencv::imgproc;
use opencv::prelude::*;

use super::frame::Frame;
use super::intrinsics::CameraIntrinsics;
use super::markers;
use super::VisionError;

/// One marker found in an image: its id and its four corners (px) in ArUco's order: the marker's
/// top-left, top-right, bottom-right, bottom-left as printed.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectedMarker {
    pub id: i32,
    pub corners_px: [[f32; 2]; 4],
}

impl DetectedMarker {
    pub fn centre_px(&self) -> [f32; 2] {
        let s = self
            .corners_px
            .iter()
            .fold([0.0, 0.0], |a, c| [a[0] + c[0], a[1] + c[1]]);
        [s[0] / 4.0, s[1] / 4.0]
    }
}

/// A marker's pose in the camera frame (OpenCV: x right, y down, z forward). The marker frame has
/// its origin at the marker centre, x to the printed marker's right, y up, z out of the marker
/// towards the camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarkerPose {
    pub rotation: Matrix3<f64>,
    pub translation_m: Vector3<f64>,
    /// RMS reprojection error of the four corners (px).
    pub reprojection_px: f64,
}

impl MarkerPose {
    /// The marker's normal (its z axis) in the camera frame.
    pub fn normal(&self) -> Vector3<f64> {
        self.rotation.column(2).into_owned()
    }
}

/// Detection settings; the defaults are what the twin's targets were measured with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectorSettings {
    /// Half-size of the sub-pixel corner search window (px). A 20 mm marker 0.3 m from a 640×480
    /// webcam has ~7 px modules: a 3 px half-window stays inside the border module.
    pub subpix_window_px: i32,
    /// Stop refining a corner when it moves less than this (px).
    pub subpix_accuracy_px: f64,
    pub subpix_max_iterations: i32,
    /// Constant subtracted from the local mean in the adaptive threshold (OpenCV's default 7).
    pub adaptive_thresh_constant: f64,
    /// Adaptive-threshold window sizes tried, largest and step (px; OpenCV's defaults 23 and 10).
    pub adaptive_thresh_win_max_px: i32,
    pub adaptive_thresh_win_step_px: i32,
}

impl Default for DetectorSettings {
    fn default() -> Self {
        Self {
            subpix_window_px: 3,
            subpix_accuracy_px: 0.01,
            subpix_max_iterations: 50,
            adaptive_thresh_constant: 7.0,
            adaptive_thresh_win_max_px: 23,
            adaptive_thresh_win_step_px: 10,
        }
    }
}

impl DetectorSettings {
    /// The further passes the tracker runs when the first misses a marker it needs: a lower
    /// threshold constant segments low-contrast (dim, noisy, JPEG) borders that the default breaks
    /// up (on 400 webcam-like twin frames each of the two missed the reference once, never on the
    /// same frame), and more, larger threshold windows find 4 % more of the small board markers.
    pub fn fallbacks() -> Vec<Self> {
        vec![
            Self {
                adaptive_thresh_constant: 4.0,
                ..Self::default()
            },
            Self {
                adaptive_thresh_win_max_px: 33,
                adaptive_thresh_win_step_px: 5,
                ..Self::default()
            },
        ]
    }
}

/// The ArUco detector for the rig's dictionary.
pub struct MarkerDetector {
    dictionary: Ptr<aruco::Dictionary>,
    parameters: Ptr<aruco::DetectorParameters>,
}

impl MarkerDetector {
    pub fn new(settings: DetectorSettings) -> Result<Self, VisionError> {
        let mut parameters = aruco::DetectorParameters::create()?;
        // Sub-pixel refinement: on the twin's frames the marker side comes out 0.5 % short with it
        // and 2 % short without; CONTOUR and APRILTAG measured worse on the 20 mm markers.
        parameters.set_corner_refinement_method(aruco::CORNER_REFINE_SUBPIX);
        parameters.set_corner_refinement_win_size(settings.subpix_window_px);
        parameters.set_corner_refinement_min_accuracy(settings.subpix_accuracy_px);
        parameters.set_corner_refinement_max_iterations(settings.subpix_max_iterations);
        parameters.set_adaptive_thresh_constant(settings.adaptive_thresh_constant);
        parameters.set_adaptive_thresh_win_size_max(settings.adaptive_thresh_win_max_px);
        parameters.set_adaptive_thresh_win_size_step(settings.adaptive_thresh_win_step_px);
        Ok(Self {
            dictionary: markers::dictionary()?,
            parameters,
        })
    }

    /// Every marker of the dictionary in a grey 8-bit image.
    pub fn detect_gray(&self, gray: &Mat) -> Result<Vec<DetectedMarker>, VisionError> {
        self.detect_gray_window(gray, [0, 0], [gray.cols() as u32, gray.rows() as u32])
    }

    /// Every marker in a grey image that is a window of a sensor of `sensor_size` px whose
    /// top-left pixel is sensor pixel `origin`, in sensor pixels: what the detector finds in the
    /// whole frame there. ArUco takes its marker size limits as fractions of the image's larger
    /// side, so a window gets them rescaled to the sensor's.
    pub fn detect_gray_window(
        &self,
        gray: &Mat,
        origin: [u32; 2],
        sensor_size: [u32; 2],
    ) -> Result<Vec<DetectedMarker>, VisionError> {
        let mut corners = Vector::<Vector<Point2f>>::new();
        let mut ids = Vector::<i32>::new();
        let mut rejected = Vector::<Vector<Point2f>>::new();
        let image_side = gray.cols().max(gray.rows()).max(1) as f64;
        let sensor_side = f64::from(sensor_size[0].max(sensor_size[1]));
        let windowed = sensor_side > image_side;
        let mut scaled;
        let parameters = if windowed {
            let scale = sensor_side / image_side;
            scaled = aruco::DetectorParameters::create()?;
            copy_parameters(&self.parameters, &mut scaled);
            scaled
                .set_min_marker_perimeter_rate(self.parameters.min_marker_perimeter_rate() * scale);
            scaled
                .set_max_marker_perimeter_rate(self.parameters.max_marker_perimeter_rate() * scale);
            &scaled
        } else {
            &self.parameters
        };
        aruco::detect_markers(
            gray,
            &self.dictionary,
            &mut corners,
            &mut ids,
            parameters,
            &mut rejected,
        )?;
        let (dx, dy) = (origin[0] as f32, origin[1] as f32);
        let mut out = Vec::with_capacity(ids.len());
        for (id, quad) in ids.iter().zip(corners.iter()) {
            if quad.len() != 4 {
                continue;
            }
            let mut c = [[0.0f32; 2]; 4];
            for (k, p) in quad.iter().enumerate() {
                c[k] = [p.x + dx, p.y + dy];
            }
            out.push(DetectedMarker { id, corners_px: c });
        }
        Ok(merge_repeated_detections(out))
    }

    /// Every marker of the dictionary in an RGB frame.
    pub fn detect(&self, frame: &Frame) -> Result<Vec<DetectedMarker>, VisionError> {
        self.detect_gray(&frame.to_gray()?)
    }

    /// OpenCV's own `detectMarkers` on a grey image with the same parameters, returning only the
    /// count: the baseline our wrapper is timed against.
    pub fn detect_raw_count(&self, gray: &Mat) -> Result<usize, VisionError> {
        let mut corners = Vector::<Vector<Point2f>>::new();
        let mut ids = Vector::<i32>::new();
        let mut rejected = Vector::<Vector<Point2f>>::new();
        aruco::detect_markers(
            gray,
            &self.dictionary,
            &mut corners,
            &mut ids,
            &self.parameters,
            &mut rejected,
        )?;
        Ok(ids.len())
    }
}

/// The settings this project sets (the rest stay OpenCV's defaults in both).
fn copy_parameters(from: &Ptr<aruco::DetectorParameters>, to: &mut Ptr<aruco::DetectorParameters>) {
    to.set_corner_refinement_method(from.corner_refinement_method());
    to.set_corner_refinement_win_size(from.corner_refinement_win_size());
    to.set_corner_refinement_min_accuracy(from.corner_refinement_min_accuracy());
    to.set_corner_refinement_max_iterations(from.corner_refinement_max_iterations());
    to.set_adaptive_thresh_constant(from.adaptive_thresh_constant());
    to.set_adaptive_thresh_win_size_max(from.adaptive_thresh_win_size_max());
    to.set_adaptive_thresh_win_size_step(from.adaptive_thresh_win_size_step());
}

/// One marker found twice: OpenCV 4.6's `detectMarkers` can return the same printed marker from two
/// nested or offset contours (both decode to its id, and the sub-pixel refinement pulls both onto
/// the same corners), where later versions return it once. Two detections of one id are one marker
/// when either's centre lies inside the other's quad; the larger quad is kept (the outer contour,
/// the marker's border). Two markers of one id in different places stay two: that is a real
/// duplicate, which the tracker refuses.
pub fn merge_repeated_detections(detections: Vec<DetectedMarker>) -> Vec<DetectedMarker> {
    let mut kept: Vec<DetectedMarker> = Vec::with_capacity(detections.len());
    for d in detections {
        match kept.iter_mut().find(|k| {
            k.id == d.id
                && (inside(&k.corners_px, d.centre_px()) || inside(&d.corners_px, k.centre_px()))
        }) {
            Some(k) if quad_area(&d.corners_px) > quad_area(&k.corners_px) => *k = d,
            Some(_) => {}
            None => kept.push(d),
        }
    }
    kept
}

/// Shoelace area of a quad (px²).
fn quad_area(q: &[[f32; 2]; 4]) -> f32 {
    let mut a = 0.0;
    for i in 0..4 {
        let (p, n) = (q[i], q[(i + 1) % 4]);
        a += p[0] * n[1] - n[0] * p[1];
    }
    (a / 2.0).abs()
}

/// Whether `p` lies inside the convex quad `q` (either winding).
fn inside(q: &[[f32; 2]; 4], p: [f32; 2]) -> bool {
    let side = |i: usize| {
        let (a, b) = (q[i], q[(i + 1) % 4]);
        (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    };
    let s: Vec<f32> = (0..4).map(side).collect();
    s.iter().all(|v| *v >= 0.0) || s.iter().all(|v| *v <= 0.0)
}

/// Both IPPE_SQUARE poses of a square marker of side `side_m`, the better (lower reprojection
/// error) first. Seen square-on the two nearly coincide; seen obliquely the second is the mirrored
/// tilt, the pose flip a single-solution call can silently return.
pub fn marker_poses(
    marker: &DetectedMarker,
    side_m: f64,
    intrinsics: &CameraIntrinsics,
) -> Result<Vec<MarkerPose>, VisionError> {
    let h = (side_m / 2.0) as f32;
    let object = Vector::<Point3f>::from_slice(&[
        Point3f::new(-h, h, 0.0),
        Point3f::new(h, h, 0.0),
        Point3f::new(h, -h, 0.0),
        Point3f::new(-h, -h, 0.0),
    ]);
    let image =
        Vector::<Point2f>::from_iter(marker.corners_px.iter().map(|c| Point2f::new(c[0], c[1])));
    let mut rvecs = Vector::<Mat>::new();
    let mut tvecs = Vector::<Mat>::new();
    let mut errors = Mat::default();
    calib3d::solve_pnp_generic(
        &object,
        &image,
        &intrinsics.camera_matrix()?,
        &intrinsics.distortion_mat()?,
        &mut rvecs,
        &mut tvecs,
        false,
        calib3d::SolvePnPMethod::SOLVEPNP_IPPE_SQUARE,
        &Mat::default(),
        &Mat::default(),
        &mut errors,
    )?;
    let mut poses = Vec::with_capacity(rvecs.len());
    for (i, (rvec, tvec)) in rvecs.iter().zip(tvecs.iter()).enumerate() {
        let mut rot = Mat::default();
        calib3d::rodrigues_def(&rvec, &mut rot)?;
        let mut r = Matrix3::zeros();
        for row in 0..3 {
            for col in 0..3 {
                r[(row, col)] = *rot.at_2d::<f64>(row as i32, col as i32)?;
            }
        }
        let t = Vector3::new(
            *tvec.at::<f64>(0)?,
            *tvec.at::<f64>(1)?,
            *tvec.at::<f64>(2)?,
        );
        let reprojection_px = if errors.total() > i {
            if errors.depth() == opencv::core::CV_32F {
                f64::from(*errors.at::<f32>(i as i32)?)
            } else {
                *errors.at::<f64>(i as i32)?
            }
        } else {
            f64::NAN
        };
        poses.push(MarkerPose {
            rotation: r,
            translation_m: t,
            reprojection_px,
        });
    }
    poses.sort_by(|a, b| a.reprojection_px.total_cmp(&b.reprojection_px));
    Ok(poses)
}

/// The frame in BGR with the detected markers outlined and labelled (for a person to look at).
pub fn draw_detections(
    frame: &Frame,
    detected: &[DetectedMarker],
    caption: &str,
) -> Result<Mat, VisionError> {
    let mut bgr = frame.to_bgr()?;
    let corners = Vector::<Vector<Point2f>>::from_iter(
        detected
            .iter()
            .map(|m| Vector::from_iter(m.corners_px.iter().map(|c| Point2f::new(c[0], c[1])))),
    );
    let ids = Vector::<i32>::from_iter(detected.iter().map(|m| m.id));
    if !detected.is_empty() {
        aruco::draw_detected_markers(&mut bgr, &corners, &ids, Scalar::new(0.0, 255.0, 0.0, 0.0))?;
    }
    imgproc::put_text(
        &mut bgr,
        caption,
        Point::new(8, 20),
        imgproc::FONT_HERSHEY_SIMPLEX,
        0.5,
        Scalar::new(0.0, 0.0, 255.0, 0.0),
        1,
        imgproc::LINE_AA,
        false,
    )?;
    Ok(bgr)
}

impl From<&DetectedMarker> for vfm_core::MarkerDetection {
    fn from(marker: &DetectedMarker) -> Self {
        vfm_core::MarkerDetection {
            id: marker.id,
            corners_px: marker.corners_px,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(id: i32, x: f32, y: f32, side: f32) -> DetectedMarker {
        DetectedMarker {
            id,
            corners_px: [[x, y], [x + side, y], [x + side, y + side], [x, y + side]],
        }
    }

    #[test]
    fn one_marker_found_twice_is_one_and_two_markers_of_one_id_stay_two() {
        // the same marker from its outer border and an inner contour 1 px in
        let merged = merge_repeated_detections(vec![
            square(10, 101.0, 51.0, 28.0),
            square(10, 100.0, 50.0, 30.0),
            square(11, 200.0, 50.0, 30.0),
        ]);
        assert_eq!(merged.len(), 2);
        assert_eq!(
            merged[0],
            square(10, 100.0, 50.0, 30.0),
            "the larger quad is kept"
        );
        // two printed markers with one id, apart: a real duplicate the tracker must see
        let apart = merge_repeated_detections(vec![
            square(10, 100.0, 50.0, 30.0),
            square(10, 300.0, 50.0, 30.0),
        ]);
        assert_eq!(apart.len(), 2);
    }
}
