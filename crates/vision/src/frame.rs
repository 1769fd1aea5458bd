//! An 8-bit RGB image, the pipeline's one image type, with conversions to OpenCV and image files.

use std::path::Path;

use opencv::core::{Mat, Vec3b, Vector};
use opencv::prelude::*;
use opencv::{imgcodecs, imgproc};

use super::VisionError;

/// A packed 8-bit RGB image, row-major, top row first (what the renderer and a webcam give).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// `width * height * 3` bytes, R G B per pixel.
    pub rgb: Vec<u8>,
    /// Where the pixels lie on the camera's sensor when the frame is a window of it (the twin
    /// renders only the pixels its markers can occupy); `None`: the whole sensor.
    pub window: Option<SensorWindow>,
}

pub use vfm_core::SensorWindow;

impl Frame {
    /// Wraps a buffer, checking its length.
    pub fn new(width: u32, height: u32, rgb: Vec<u8>) -> Result<Self, VisionError> {
        if width == 0 || height == 0 || rgb.len() != width as usize * height as usize * 3 {
            return Err(VisionError::BadBuffer(format!(
                "{} bytes for a {width}x{height} RGB image (want {})",
                rgb.len(),
                width as usize * height as usize * 3
            )));
        }
        Ok(Self {
            width,
            height,
            rgb,
            window: None,
        })
    }

    /// The frame as the window of a `sensor_width`×`sensor_height` sensor whose top-left pixel is
    /// sensor pixel (`x`, `y`).
    pub fn in_window(
        mut self,
        x: u32,
        y: u32,
        sensor_width: u32,
        sensor_height: u32,
    ) -> Result<Self, VisionError> {
        if x + self.width > sensor_width || y + self.height > sensor_height {
            return Err(VisionError::BadBuffer(format!(
                "a {}x{} window at ({x}, {y}) does not fit a {sensor_width}x{sensor_height} sensor",
                self.width, self.height
            )));
        }
        self.window = Some(SensorWindow {
            x,
            y,
            sensor_width,
            sensor_height,
        });
        Ok(self)
    }

    /// The sensor pixel of the frame's top-left pixel.
    pub fn origin_px(&self) -> [u32; 2] {
        self.window.map_or([0, 0], |w| [w.x, w.y])
    }

    /// The size of the sensor the frame comes from (its own size when it is the whole sensor).
    pub fn sensor_size(&self) -> [u32; 2] {
        self.window.map_or([self.width, self.height], |w| {
            [w.sensor_width, w.sensor_height]
        })
    }

    /// The whole sensor's image: a window pasted at its place on black (for viewing), the frame
    /// itself when it is the whole sensor.
    pub fn on_sensor(&self) -> Frame {
        match self.window {
            None => self.clone(),
            Some(w) => Frame {
                width: w.sensor_width,
                height: w.sensor_height,
                rgb: w.paste_rgb8(&self.rgb, self.width),
                window: None,
            },
        }
    }

    /// A view of the pixels as an OpenCV 3-channel matrix (RGB order).
    pub fn as_mat(&self) -> Result<opencv::boxed_ref::BoxedRef<'_, Mat>, VisionError> {
        Ok(Mat::new_rows_cols_with_bytes::<Vec3b>(
            self.height as i32,
            self.width as i32,
            &self.rgb,
        )?)
    }

    /// The grey image the detector works on.
    pub fn to_gray(&self) -> Result<Mat, VisionError> {
        let mut gray = Mat::default();
        imgproc::cvt_color_def(&self.as_mat()?, &mut gray, imgproc::COLOR_RGB2GRAY)?;
        Ok(gray)
    }

    /// The image in OpenCV's usual BGR order (for drawing and writing files).
    pub fn to_bgr(&self) -> Result<Mat, VisionError> {
        let mut bgr = Mat::default();
        imgproc::cvt_color_def(&self.as_mat()?, &mut bgr, imgproc::COLOR_RGB2BGR)?;
        Ok(bgr)
    }

    /// From an OpenCV BGR (3-channel) or grey (1-channel) 8-bit matrix, as `videoio` and `imread`
    /// give.
    pub fn from_bgr_mat(mat: &Mat) -> Result<Self, VisionError> {
        if mat.empty() {
            return Err(VisionError::BadBuffer("empty image".into()));
        }
        let mut rgb = Mat::default();
        let code = match mat.channels() {
            1 => imgproc::COLOR_GRAY2RGB,
            3 => imgproc::COLOR_BGR2RGB,
            4 => imgproc::COLOR_BGRA2RGB,
            n => return Err(VisionError::BadBuffer(format!("{n}-channel image"))),
        };
        if mat.depth() != opencv::core::CV_8U {
            return Err(VisionError::BadBuffer(
                "only 8-bit images are supported".into(),
            ));
        }
        imgproc::cvt_color_def(mat, &mut rgb, code)?;
        let rgb = if rgb.is_continuous() {
            rgb
        } else {
            rgb.try_clone()?
        };
        Frame::new(
            rgb.cols() as u32,
            rgb.rows() as u32,
            rgb.data_bytes()?.to_vec(),
        )
    }

    /// Reads an image file (PNG, JPEG, ...). A missing file and a corrupt one give distinct errors.
    pub fn load(path: &Path) -> Result<Self, VisionError> {
        let bytes = std::fs::read(path).map_err(|e| VisionError::Read {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        let buf = Vector::<u8>::from_slice(&bytes);
        let mat = imgcodecs::imdecode(&buf, imgcodecs::IMREAD_COLOR).map_err(|_| {
            VisionError::CorruptImage {
                path: path.to_path_buf(),
            }
        })?;
        if mat.empty() {
            return Err(VisionError::CorruptImage {
                path: path.to_path_buf(),
            });
        }
        Frame::from_bgr_mat(&mat)
    }

    /// Encodes as PNG.
    pub fn to_png(&self) -> Result<Vec<u8>, VisionError> {
        encode_png(&self.to_bgr()?)
    }
}

/// PNG bytes of an OpenCV matrix (BGR or grey).
pub fn encode_png(mat: &Mat) -> Result<Vec<u8>, VisionError> {
    let mut buf = Vector::<u8>::new();
    imgcodecs::imencode(".png", mat, &mut buf, &Vector::new())?;
    Ok(buf.to_vec())
}
