//! Hardware input through the same pipeline: a real camera (device index) or a recorded video file
//! through OpenCV `videoio`, giving [`Frame`]s with their capture time.

use std::path::PathBuf;
use std::time::Instant;

use opencv::core::Mat;
use opencv::prelude::*;
use opencv::videoio;

use super::frame::Frame;
use super::VisionError;

/// Which input to open.
#[derive(Debug, Clone, PartialEq)]
pub enum VideoInput {
    /// A camera by its index (`/dev/video<N>` on Linux).
    Device(i32),
    /// A video file (or an image sequence pattern such as `frames/%04d.png`).
    File(PathBuf),
}

impl VideoInput {
    /// A bare integer is a device index; anything else is a path.
    pub fn parse(text: &str) -> Self {
        match text.parse::<i32>() {
            Ok(i) => VideoInput::Device(i),
            Err(_) => VideoInput::File(PathBuf::from(text)),
        }
    }

    fn describe(&self) -> String {
        match self {
            VideoInput::Device(i) => format!("camera {i}"),
            VideoInput::File(p) => p.display().to_string(),
        }
    }
}

/// An open camera or video file.
pub struct VideoSource {
    capture: videoio::VideoCapture,
    input: VideoInput,
    started: Instant,
    frames_read: u64,
}

impl VideoSource {
    /// Opens the input; a device is asked for `size` (width, height) at `fps` when given.
    pub fn open(
        input: VideoInput,
        size: Option<(u32, u32)>,
        fps: Option<f64>,
    ) -> Result<Self, VisionError> {
        let fail = |reason: String| VisionError::VideoOpen {
            source_name: input.describe(),
            reason,
        };
        let capture = match &input {
            VideoInput::Device(i) => videoio::VideoCapture::new(*i, videoio::CAP_ANY)?,
            VideoInput::File(p) => {
                if !p.to_string_lossy().contains('%') && !p.exists() {
                    return Err(fail("no such file".into()));
                }
                videoio::VideoCapture::from_file(p.as_os_str(), videoio::CAP_ANY)?
            }
        };
        let mut capture = capture;
        if !capture.is_opened()? {
            return Err(fail(
                "OpenCV could not open it (no such device, or an unreadable/corrupt file)".into(),
            ));
        }
        if let (VideoInput::Device(_), Some((w, h))) = (&input, size) {
            capture.set(videoio::CAP_PROP_FRAME_WIDTH, f64::from(w))?;
            capture.set(videoio::CAP_PROP_FRAME_HEIGHT, f64::from(h))?;
        }
        if let (VideoInput::Device(_), Some(fps)) = (&input, fps) {
            capture.set(videoio::CAP_PROP_FPS, fps)?;
        }
        Ok(Self {
            capture,
            input,
            started: Instant::now(),
            frames_read: 0,
        })
    }

    /// The next frame and its time stamp (s): the file's position for a video, wall time since
    /// opening for a camera. `None` at the end of a file.
    pub fn next_frame(&mut self) -> Result<Option<(Frame, f64)>, VisionError> {
        let mut mat = Mat::default();
        if !self.capture.read(&mut mat)? || mat.empty() {
            return match self.input {
                VideoInput::File(_) => Ok(None),
                VideoInput::Device(_) => Err(VisionError::VideoOpen {
                    source_name: self.input.describe(),
                    reason: "the camera stopped delivering frames".into(),
                }),
            };
        }
        self.frames_read += 1;
        let timestamp_s = match self.input {
            VideoInput::File(_) => self.capture.get(videoio::CAP_PROP_POS_MSEC)? * 1e-3,
            VideoInput::Device(_) => self.started.elapsed().as_secs_f64(),
        };
        Ok(Some((Frame::from_bgr_mat(&mat)?, timestamp_s)))
    }

    pub fn frames_read(&self) -> u64 {
        self.frames_read
    }
}
