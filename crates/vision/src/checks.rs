//! What a rig check asks of the camera: is the reference marker seen, how well does its pose fit,
//! and how far is the object plane tilted from the camera's axis.

use opencv::calib3d;
use opencv::core::{Mat, Point2f, Point3f, Vector};
use opencv::prelude::*;

use crate::detector::marker_poses;
use crate::{
    CameraIntrinsics, DetectedMarker, Frame, MarkerDetector, MarkerLayout, ObjectBoard, VisionError,
};

/// The reference marker as one frame shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceView {
    /// Angle between the marker's normal and the camera's optical axis (deg). With the camera
    /// looking straight down, as on the rig and in the twin, this is the gripper's inclination.
    pub tilt_deg: f64,
    /// RMS reprojection error of its four corners at the fitted pose (px).
    pub reprojection_px: f64,
    /// Distance from the camera (m).
    pub distance_m: f64,
}

/// The reference marker's view in `frame`, or `None` when it is not detected.
pub fn reference_view(
    detector: &MarkerDetector,
    frame: &Frame,
    intrinsics: &CameraIntrinsics,
    layout: &MarkerLayout,
) -> Result<Option<ReferenceView>, VisionError> {
    let detections = detector.detect(frame)?;
    let Some(marker) = detections.iter().find(|m| m.id == layout.reference.id) else {
        return Ok(None);
    };
    let poses = marker_poses(marker, layout.reference.size_mm * 1e-3, intrinsics)?;
    Ok(poses.first().map(|pose| ReferenceView {
        tilt_deg: pose.normal().z.abs().clamp(0.0, 1.0).acos().to_degrees(),
        reprojection_px: pose.reprojection_px,
        distance_m: pose.translation_m.norm(),
    }))
}

/// The tilt from the camera's optical axis (deg) of the mean of unit plane normals (camera frame):
/// averaging the vectors first cancels the noise that averaging tilts would add up.
pub fn tilt_deg(normals: &[[f64; 3]]) -> f64 {
    let sum = normals
        .iter()
        .fold([0.0; 3], |a, n| [a[0] + n[0], a[1] + n[1], a[2] + n[2]]);
    let norm = (sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]).sqrt();
    if norm == 0.0 {
        return f64::NAN;
    }
    (sum[2].abs() / norm).clamp(0.0, 1.0).acos().to_degrees()
}

/// The object plane's unit normal in the camera frame (towards the camera) from one pose fit to
/// every corner of the board's detected markers: spread over the whole board, far better
/// conditioned than any one small marker's pose (the tracker's plane normal, from single-marker
/// candidates, reads 1-2° on a level twin). `None` with fewer than two of the board's markers.
pub fn board_plane_normal(
    detections: &[DetectedMarker],
    board: &ObjectBoard,
    intrinsics: &CameraIntrinsics,
) -> Result<Option<[f64; 3]>, VisionError> {
    let mut object = Vector::<Point3f>::new();
    let mut image = Vector::<Point2f>::new();
    let mut markers = 0;
    for d in detections {
        let Some(m) = board.markers.iter().find(|m| m.id == d.id) else {
            continue;
        };
        markers += 1;
        for (corner, px) in m.corners_m().iter().zip(d.corners_px) {
            object.push(Point3f::new(corner[0] as f32, corner[1] as f32, 0.0));
            image.push(Point2f::new(px[0], px[1]));
        }
    }
    if markers < 2 {
        return Ok(None);
    }
    let mut rvec = Mat::default();
    let mut tvec = Mat::default();
    let solved = calib3d::solve_pnp(
        &object,
        &image,
        &intrinsics.camera_matrix()?,
        &intrinsics.distortion_mat()?,
        &mut rvec,
        &mut tvec,
        false,
        calib3d::SOLVEPNP_IPPE,
    )?;
    if !solved {
        return Ok(None);
    }
    let mut rot = Mat::default();
    calib3d::rodrigues_def(&rvec, &mut rot)?;
    let n = [
        *rot.at_2d::<f64>(0, 2)?,
        *rot.at_2d::<f64>(1, 2)?,
        *rot.at_2d::<f64>(2, 2)?,
    ];
    Ok(Some(n))
}
