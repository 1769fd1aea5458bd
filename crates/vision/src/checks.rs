//! What a rig check asks of the camera: is the reference marker seen, how well does its pose fit,
//! and how far is the object plane tilted from the camera's axis.

use crate::detector::marker_poses;
use crate::{CameraIntrinsics, Frame, MarkerDetector, MarkerLayout, VisionError};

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
