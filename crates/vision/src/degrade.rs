//! Realism knobs for rendered frames, so the twin's tracking error can be set to match a webcam's:
//! exposure, defocus blur, sensor noise and JPEG compression (USB webcams stream MJPEG at 640×480).

use opencv::core::{self, Mat, Scalar, Size, Vector, CV_32FC3, CV_8UC3};
use opencv::prelude::*;
use opencv::{imgcodecs, imgproc};
use serde::{Deserialize, Serialize};

use super::frame::Frame;
use super::VisionError;

/// How a rendered frame is made to look like a webcam's. Applied in the order of the fields.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Degradation {
    /// Exposure: pixel values are multiplied by this (1 = as rendered; < 1 under-exposed), then
    /// clipped.
    pub exposure_gain: f64,
    /// Defocus: Gaussian blur of this standard deviation (px; 0 = none).
    pub blur_sigma_px: f64,
    /// Sensor noise: zero-mean Gaussian of this standard deviation (8-bit levels), independent per
    /// pixel and channel (0 = none).
    pub noise_sigma: f64,
    /// JPEG quality 1-100 of a compression round trip (0 = none).
    pub jpeg_quality: u8,
}

impl Degradation {
    /// Frames exactly as rendered.
    pub const CLEAN: Degradation = Degradation {
        exposure_gain: 1.0,
        blur_sigma_px: 0.0,
        noise_sigma: 0.0,
        jpeg_quality: 0,
    };

    /// A cheap 640×480 USB webcam under lab light, chosen so that the twin's tracking error sits
    /// near the thesis' ≈ 1.5 mm / 1° (measured: mean 0.9-1.0 mm, p95 ≈ 1.7 mm, 0.8° mean, 1.6°
    /// p95): under-exposed (gain 0.6: indoor light, auto exposure capped for 30 fps), defocused (σ
    /// 1.5 px: fixed-focus lenses are sharp from ~0.5 m, the camera sits 0.3 m above the grasp),
    /// sensor noise σ 8 levels (small sensor at high gain), MJPEG at quality 50 (what USB 2 cameras
    /// stream at 30 fps).
    pub const WEBCAM: Degradation = Degradation {
        exposure_gain: 0.6,
        blur_sigma_px: 1.5,
        noise_sigma: 8.0,
        jpeg_quality: 50,
    };

    pub fn is_clean(&self) -> bool {
        *self == Self::CLEAN
    }

    pub fn validate(&self) -> Result<(), VisionError> {
        let bad = |m: String| Err(VisionError::InvalidSetting(m));
        if !(self.exposure_gain.is_finite() && self.exposure_gain > 0.0) {
            return bad(format!("exposure gain {} must be > 0", self.exposure_gain));
        }
        if !(self.blur_sigma_px.is_finite() && self.blur_sigma_px >= 0.0) {
            return bad(format!("blur sigma {} px must be >= 0", self.blur_sigma_px));
        }
        if !(self.noise_sigma.is_finite() && self.noise_sigma >= 0.0) {
            return bad(format!("noise sigma {} must be >= 0", self.noise_sigma));
        }
        if self.jpeg_quality > 100 {
            return bad(format!("JPEG quality {} must be 0-100", self.jpeg_quality));
        }
        Ok(())
    }

    /// The degraded copy of `frame`; `seed` makes the noise reproducible.
    pub fn apply(&self, frame: &Frame, seed: u64) -> Result<Frame, VisionError> {
        self.validate()?;
        if self.is_clean() {
            return Ok(frame.clone());
        }
        let mut img = Mat::default();
        frame
            .as_mat()?
            .convert_to(&mut img, CV_32FC3, self.exposure_gain, 0.0)?;
        if self.blur_sigma_px > 0.0 {
            let mut blurred = Mat::default();
            imgproc::gaussian_blur(
                &img,
                &mut blurred,
                Size::new(0, 0),
                self.blur_sigma_px,
                self.blur_sigma_px,
                core::BORDER_REFLECT,
            )?;
            img = blurred;
        }
        if self.noise_sigma > 0.0 {
            core::set_rng_seed((seed % i32::MAX as u64) as i32)?;
            let mut noise = Mat::new_rows_cols_with_default(
                img.rows(),
                img.cols(),
                CV_32FC3,
                Scalar::all(0.0),
            )?;
            core::randn(
                &mut noise,
                &Scalar::all(0.0),
                &Scalar::all(self.noise_sigma),
            )?;
            let mut noisy = Mat::default();
            core::add(&img, &noise, &mut noisy, &core::no_array(), -1)?;
            img = noisy;
        }
        let mut out = Mat::default();
        img.convert_to(&mut out, CV_8UC3, 1.0, 0.0)?; // saturating
        if self.jpeg_quality > 0 {
            let mut buf = Vector::<u8>::new();
            let params = Vector::<i32>::from_slice(&[
                imgcodecs::IMWRITE_JPEG_QUALITY,
                i32::from(self.jpeg_quality),
            ]);
            // The channels are RGB; JPEG treats them as BGR, which is symmetric for the round trip.
            imgcodecs::imencode(".jpg", &out, &mut buf, &params)?;
            out = imgcodecs::imdecode(&buf, imgcodecs::IMREAD_COLOR)?;
        }
        let out = if out.is_continuous() {
            out
        } else {
            out.try_clone()?
        };
        Frame::new(frame.width, frame.height, out.data_bytes()?.to_vec())
    }
}

impl Default for Degradation {
    fn default() -> Self {
        Self::CLEAN
    }
}
