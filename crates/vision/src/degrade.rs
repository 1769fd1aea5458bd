//! Realism knobs for rendered frames, so the twin's tracking error can be set to match a webcam's:
//! exposure, defocus blur, sensor noise and JPEG compression (USB webcams stream MJPEG at 640×480).

use opencv::core::{self, Mat, Size, Vector, CV_32F, CV_8U};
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
    /// pixel and channel (0 = none; applied to the luma as its share, [`LUMA_NOISE_FACTOR`]).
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

    /// The degraded copy of `frame`, as the tracker sees it: grey (luma), since the tracker works
    /// on luma alone and every knob acts on it as on the colour frame's luma (the exposure and the
    /// blur are linear, a JPEG's luma is coded on its own, and independent noise of σ per channel
    /// is noise of σ·[`LUMA_NOISE_FACTOR`] in the luma), at a third of the cost. `seed` makes the
    /// noise reproducible; it is keyed by the pixel's place on the sensor, so a window of a frame
    /// gets the noise the whole frame has there, and a window aligned to the 16-px grid degrades to
    /// the whole frame's pixels away from its edges (the blur's and the JPEG blocks' reach).
    pub fn apply(&self, frame: &Frame, seed: u64) -> Result<Frame, VisionError> {
        self.validate()?;
        if self.is_clean() {
            return Ok(frame.clone());
        }
        let mut img = Mat::default();
        frame
            .to_gray()?
            .convert_to(&mut img, CV_32F, self.exposure_gain, 0.0)?;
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
            add_sensor_noise(
                &mut img,
                frame.origin_px(),
                seed,
                self.noise_sigma * LUMA_NOISE_FACTOR,
            )?;
        }
        let mut out = Mat::default();
        img.convert_to(&mut out, CV_8U, 1.0, 0.0)?; // saturating
        if self.jpeg_quality > 0 {
            let mut buf = Vector::<u8>::new();
            let params = Vector::<i32>::from_slice(&[
                imgcodecs::IMWRITE_JPEG_QUALITY,
                i32::from(self.jpeg_quality),
            ]);
            imgcodecs::imencode(".jpg", &out, &mut buf, &params)?;
            out = imgcodecs::imdecode(&buf, imgcodecs::IMREAD_GRAYSCALE)?;
        }
        let mut rgb = Mat::default();
        imgproc::cvt_color_def(&out, &mut rgb, imgproc::COLOR_GRAY2RGB)?;
        let rgb = if rgb.is_continuous() {
            rgb
        } else {
            rgb.try_clone()?
        };
        let mut degraded = Frame::new(frame.width, frame.height, rgb.data_bytes()?.to_vec())?;
        degraded.window = frame.window;
        Ok(degraded)
    }
}

/// The standard deviation of the luma (Y = 0.299 R + 0.587 G + 0.114 B, JPEG's and the tracker's)
/// of independent unit noise on each channel: √(0.299² + 0.587² + 0.114²).
pub const LUMA_NOISE_FACTOR: f64 = 0.668_555;

/// Noise draws come in runs of this many pixels along a row, each run from its own generator seeded
/// by its place on the sensor.
const NOISE_RUN_PX: u32 = 16;

/// Adds zero-mean Gaussian noise of `sigma` to a grey float image whose pixel (0, 0) is sensor
/// pixel `origin`; each pixel's draw depends only on `seed` and its sensor position.
fn add_sensor_noise(
    img: &mut Mat,
    origin: [u32; 2],
    seed: u64,
    sigma: f64,
) -> Result<(), VisionError> {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let (width, height) = (img.cols() as u32, img.rows() as u32);
    let sigma = sigma as f32;
    let key = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut run = [0f32; NOISE_RUN_PX as usize];
    for row in 0..height {
        let y = u64::from(origin[1] + row);
        let pixels = img.at_row_mut::<f32>(row as i32)?;
        let first_run = origin[0] / NOISE_RUN_PX;
        let last_run = (origin[0] + width - 1) / NOISE_RUN_PX;
        for r in first_run..=last_run {
            let mut rng = rand::rngs::SmallRng::seed_from_u64(key ^ (y << 24 | u64::from(r)));
            for v in run.iter_mut() {
                *v = StandardNormal.sample(&mut rng);
            }
            let run_start = r * NOISE_RUN_PX;
            let from = run_start.max(origin[0]);
            let to = (run_start + NOISE_RUN_PX).min(origin[0] + width);
            for x in from..to {
                pixels[(x - origin[0]) as usize] += sigma * run[(x - run_start) as usize];
            }
        }
    }
    Ok(())
}

impl Default for Degradation {
    fn default() -> Self {
        Self::CLEAN
    }
}
