//! Pinhole camera intrinsics with lens distortion, stored as a small JSON file (`vfm
//! calibrate-camera` writes it for a real webcam; the twin derives its own from the MuJoCo camera).

use std::path::Path;

use opencv::core::{Mat, CV_64F};
use opencv::prelude::*;
use serde::{Deserialize, Serialize};

use super::VisionError;

/// Version of the intrinsics file format this build reads and writes.
pub const INTRINSICS_VERSION: u32 = 1;

/// Intrinsics of one camera at one resolution (pixels; OpenCV's conventions: origin at the top-left
/// pixel's centre, x right, y down).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraIntrinsics {
    pub version: u32,
    /// Image size (px) these intrinsics are for.
    pub width: u32,
    pub height: u32,
    /// Focal lengths (px).
    pub fx: f64,
    pub fy: f64,
    /// Principal point (px).
    pub cx: f64,
    pub cy: f64,
    /// OpenCV distortion coefficients k1, k2, p1, p2, k3 (zero for the twin's ideal pinhole).
    pub distortion: [f64; 5],
    /// Where they came from (a calibration run, the twin's camera, ...).
    #[serde(default)]
    pub source: String,
    /// RMS reprojection error of the calibration (px), when calibrated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rms_reprojection_px: Option<f64>,
}

impl CameraIntrinsics {
    /// An ideal pinhole with vertical field of view `fovy_deg` and the principal point at the image
    /// centre: f = 0.5·H / tan(fovy/2), as MuJoCo renders its cameras.
    pub fn from_fovy(width: u32, height: u32, fovy_deg: f64, source: &str) -> Self {
        let f = 0.5 * f64::from(height) / (0.5 * fovy_deg.to_radians()).tan();
        Self {
            version: INTRINSICS_VERSION,
            width,
            height,
            fx: f,
            fy: f,
            // OpenCV's pixel centres are at integer coordinates: the image centre is (W-1)/2.
            cx: 0.5 * f64::from(width) - 0.5,
            cy: 0.5 * f64::from(height) - 0.5,
            distortion: [0.0; 5],
            source: source.to_string(),
            rms_reprojection_px: None,
        }
    }

    /// Checks the numbers make a camera.
    pub fn validate(&self) -> Result<(), String> {
        if self.version != INTRINSICS_VERSION {
            return Err(format!(
                "version {} (this build reads version {INTRINSICS_VERSION})",
                self.version
            ));
        }
        if self.width == 0 || self.height == 0 {
            return Err("width and height must be positive".into());
        }
        let all = [self.fx, self.fy, self.cx, self.cy]
            .into_iter()
            .chain(self.distortion);
        if all.clone().any(|v| !v.is_finite()) {
            return Err("every number must be finite".into());
        }
        if self.fx <= 0.0 || self.fy <= 0.0 {
            return Err("focal lengths must be positive".into());
        }
        Ok(())
    }

    pub fn load(path: &Path) -> Result<Self, VisionError> {
        let text = std::fs::read_to_string(path).map_err(|e| VisionError::Read {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        let parse = |reason: String| VisionError::Parse {
            path: path.to_path_buf(),
            what: "intrinsics file",
            reason,
        };
        let intrinsics: Self = serde_json::from_str(&text).map_err(|e| parse(e.to_string()))?;
        intrinsics.validate().map_err(parse)?;
        Ok(intrinsics)
    }

    /// Writes the file through a temporary file and a rename.
    pub fn save(&self, path: &Path) -> Result<(), VisionError> {
        let write = |reason: String| VisionError::Write {
            path: path.to_path_buf(),
            reason,
        };
        let text = serde_json::to_string_pretty(self).map_err(|e| write(e.to_string()))?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| write(e.to_string()))?;
        }
        let tmp = path.with_extension("partial");
        std::fs::write(&tmp, text).map_err(|e| write(e.to_string()))?;
        std::fs::rename(&tmp, path).map_err(|e| write(e.to_string()))
    }

    /// The 3×3 camera matrix for OpenCV.
    pub fn camera_matrix(&self) -> Result<Mat, VisionError> {
        let rows = [
            [self.fx, 0.0, self.cx],
            [0.0, self.fy, self.cy],
            [0.0, 0.0, 1.0],
        ];
        Ok(Mat::from_slice_2d(&rows)?)
    }

    /// The distortion coefficients as a 1×5 matrix for OpenCV.
    pub fn distortion_mat(&self) -> Result<Mat, VisionError> {
        let m = Mat::from_slice(&self.distortion)?.try_clone()?;
        debug_assert_eq!(m.typ(), CV_64F);
        Ok(m)
    }

    /// Projects a camera-frame point (m) to pixels with OpenCV's distortion model.
    pub fn project(&self, p: [f64; 3]) -> [f64; 2] {
        let (x, y) = (p[0] / p[2], p[1] / p[2]);
        let [k1, k2, p1, p2, k3] = self.distortion;
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
        let xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
        let yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
        [self.fx * xd + self.cx, self.fy * yd + self.cy]
    }

    /// The normalised image coordinates (x/z, y/z) of a pixel, undistorted (fixed-point iteration,
    /// as OpenCV's `undistortPoints`).
    pub fn unproject(&self, uv: [f64; 2]) -> [f64; 2] {
        let xd = (uv[0] - self.cx) / self.fx;
        let yd = (uv[1] - self.cy) / self.fy;
        let [k1, k2, p1, p2, k3] = self.distortion;
        if self.distortion == [0.0; 5] {
            return [xd, yd];
        }
        let (mut x, mut y) = (xd, yd);
        for _ in 0..20 {
            let r2 = x * x + y * y;
            let radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
            let dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
            let dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
            x = (xd - dx) / radial;
            y = (yd - dy) / radial;
        }
        [x, y]
    }

    /// Projects a camera-frame point (m) to pixels, ignoring distortion (tests, drawing).
    pub fn project_ideal(&self, p: [f64; 3]) -> [f64; 2] {
        [
            self.fx * p[0] / p[2] + self.cx,
            self.fy * p[1] / p[2] + self.cy,
        ]
    }
}

impl CameraIntrinsics {
    /// The pinhole part, as the rig's value types carry it.
    pub fn pinhole(&self) -> vfm_core::PinholeIntrinsics {
        vfm_core::PinholeIntrinsics {
            fx: self.fx,
            fy: self.fy,
            cx: self.cx,
            cy: self.cy,
        }
    }
}
