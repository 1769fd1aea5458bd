//! Where object poses come from (a rendered camera, a webcam, ground truth), and why a frame gave
//! none.

use serde::{Deserialize, Serialize};

use crate::{PlanarPose, Pose3, RigError};

/// Why a frame gave no pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "reason")]
pub enum NotTracked {
    /// No frame has arrived yet.
    NoFrame,
    /// The video or image sequence ended.
    VideoEnded,
    /// The camera failed to deliver a frame.
    CameraFailed { detail: String },
    /// A frame arrived but does not decode (a corrupt image of a sequence): it is skipped, and the
    /// next frame is read as usual.
    CorruptFrame { detail: String },
    /// No marker of the dictionary in the image.
    NoMarker,
    /// None of the object's markers is in view (occluded, out of frame); ids that were seen are
    /// listed (a marker with another id is ignored, never taken for the object).
    ObjectMarkerMissing { seen_ids: Vec<i32> },
    /// The reference marker (frame O) is not in view.
    ReferenceMissing { seen_ids: Vec<i32> },
    /// The same id was found more than once: which one is the object is ambiguous.
    DuplicateMarker { id: i32 },
    /// No object marker's pose solutions agree with the reference's on the plane: a pose flip.
    PoseFlip { normal_disagreement_deg: f64 },
    /// No plane and pose explain the reference and any object marker well: a misdetected corner, a
    /// bent or partly hidden marker (a marker that disagrees with the others is dropped first).
    BadFit { residual_mm: f64 },
    /// The markers seen fix the object's position too loosely: few corners far from its origin (a
    /// yaw error times a long lever arm) predict a larger error than the tracker accepts.
    Uncertain {
        predicted_error_mm: f64,
        markers_used: u32,
    },
}

impl std::fmt::Display for NotTracked {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NotTracked::NoFrame => write!(f, "no frame yet"),
            NotTracked::VideoEnded => write!(f, "the video ended"),
            NotTracked::CameraFailed { detail } => write!(f, "camera: {detail}"),
            NotTracked::CorruptFrame { detail } => write!(f, "corrupt frame: {detail}"),
            NotTracked::NoMarker => write!(f, "no marker in view"),
            NotTracked::ObjectMarkerMissing { seen_ids } => {
                write!(f, "no object marker in view (seen ids {seen_ids:?})")
            }
            NotTracked::ReferenceMissing { seen_ids } => write!(
                f,
                "the reference marker is not in view (seen ids {seen_ids:?})"
            ),
            NotTracked::DuplicateMarker { id } => write!(f, "marker id {id} seen more than once"),
            NotTracked::PoseFlip {
                normal_disagreement_deg,
            } => {
                write!(
                    f,
                    "pose flip (normals {normal_disagreement_deg:.1} deg apart)"
                )
            }
            NotTracked::BadFit { residual_mm } => {
                write!(f, "bad fit (residual {residual_mm:.2} mm)")
            }
            NotTracked::Uncertain {
                predicted_error_mm,
                markers_used,
            } => write!(
                f,
                "uncertain pose ({markers_used} markers predict {predicted_error_mm:.2} mm)"
            ),
        }
    }
}

/// What the tracker made of the frame a reading came from, for the run's records: enough to judge
/// a pose (or its absence) offline.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FrameMarkers {
    /// Every marker id detected in the frame.
    pub ids: Vec<i32>,
    /// How many of the object's markers the pose was fitted to, the fit's residual (mm) and the
    /// position error it predicts (1σ, mm): `None` when the frame gave no pose.
    pub markers_used: Option<u32>,
    pub residual_mm: Option<f64>,
    pub predicted_error_mm: Option<f64>,
}

/// The latest object pose, with the time of the frame it came from.
#[derive(Debug, Clone, PartialEq)]
pub enum PoseReading {
    Tracked { pose: PlanarPose, stamp_s: f64 },
    NotTracked { stamp_s: f64, reason: NotTracked },
}

impl PoseReading {
    pub fn stamp_s(&self) -> f64 {
        match self {
            PoseReading::Tracked { stamp_s, .. } | PoseReading::NotTracked { stamp_s, .. } => {
                *stamp_s
            }
        }
    }

    pub fn pose(&self) -> Option<PlanarPose> {
        match self {
            PoseReading::Tracked { pose, .. } => Some(*pose),
            PoseReading::NotTracked { .. } => None,
        }
    }

    pub fn not_tracked(&self) -> Option<&NotTracked> {
        match self {
            PoseReading::Tracked { .. } => None,
            PoseReading::NotTracked { reason, .. } => Some(reason),
        }
    }
}

/// A pinhole camera's intrinsics (pixels).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PinholeIntrinsics {
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
}

/// A rectangle of a camera's sensor that an image covers: the image's pixel (0, 0) is sensor pixel
/// (`x`, `y`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SensorWindow {
    pub x: u32,
    pub y: u32,
    pub sensor_width: u32,
    pub sensor_height: u32,
}

impl SensorWindow {
    /// The whole sensor's RGB8 image with `rgb` (this window's pixels, `width` wide) at its place,
    /// black elsewhere: a window shown in the frame it was cut from. Rows that would fall off the
    /// sensor are left out.
    pub fn paste_rgb8(&self, rgb: &[u8], width: u32) -> Vec<u8> {
        let (sw, sh) = (self.sensor_width as usize, self.sensor_height as usize);
        let mut whole = vec![0u8; sw * sh * 3];
        let row = width as usize * 3;
        let (x0, y0) = (self.x as usize, self.y as usize);
        if row == 0 || x0 + width as usize > sw {
            return whole;
        }
        for (r, src) in rgb
            .chunks_exact(row)
            .enumerate()
            .take(sh.saturating_sub(y0))
        {
            let start = ((y0 + r) * sw + x0) * 3;
            whole[start..start + row].copy_from_slice(src);
        }
        whole
    }
}

/// One detected marker: its id and its four corners in image pixels (OpenCV order).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MarkerDetection {
    pub id: i32,
    pub corners_px: [[f32; 2]; 4],
}

/// The frame behind the latest reading, as the pose source saw it: for viewers, borrowed, never
/// copied.
#[derive(Debug, Clone, Copy)]
pub struct CameraShot<'a> {
    pub width: u32,
    pub height: u32,
    /// Row-major RGB8 pixels (`width * height * 3` bytes).
    pub rgb8: &'a [u8],
    /// Where the image lies on the sensor when it is a window of it (the twin renders only the
    /// pixels its tracker needs); `None`: the whole sensor.
    pub window: Option<SensorWindow>,
    pub intrinsics: PinholeIntrinsics,
    /// The markers the tracker detected in this frame.
    pub detections: &'a [MarkerDetection],
    /// The camera in world, OpenCV axes (x right, y down, z forward), where the rig knows it.
    pub pose_world: Option<Pose3>,
}

/// Where object poses come from.
pub trait PoseSource {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError>;
    /// The camera frame rate (Hz): the loop runs at it.
    fn frame_hz(&self) -> f64;
    /// Starts the frame grid at the clock's now, with a frame taken now, so that a loop counting
    /// frame periods from here finds each frame taken at its own tick. A simulated camera is
    /// triggered that way; a real one runs free (the default: nothing to do).
    fn sync_frames(&mut self) -> Result<(), RigError> {
        Ok(())
    }
    /// The markers of the frame the latest reading came from, where the source tracks markers.
    fn latest_markers(&self) -> Option<FrameMarkers> {
        None
    }
    /// The frame the latest reading came from, where the source has a camera.
    fn camera_shot(&self) -> Option<CameraShot<'_>> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::SensorWindow;

    #[test]
    fn a_window_is_pasted_at_its_place_on_black() {
        let window = SensorWindow {
            x: 1,
            y: 1,
            sensor_width: 4,
            sensor_height: 3,
        };
        // a 2×2 window: pixel values 1, 2 / 3, 4 (grey)
        let rgb: Vec<u8> = [1u8, 2, 3, 4].iter().flat_map(|&v| [v; 3]).collect();
        let whole = window.paste_rgb8(&rgb, 2);
        let grey: Vec<u8> = whole.chunks_exact(3).map(|p| p[0]).collect();
        assert_eq!(grey, [0, 0, 0, 0, 0, 1, 2, 0, 0, 3, 4, 0]);
    }
}
