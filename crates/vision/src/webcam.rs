//! Hardware input through the same pipeline: a real camera (device index) or a recorded video file
//! through OpenCV `videoio`, giving [`Frame`]s with their capture time.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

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
    /// A network stream (`http://…/camera.mjpg` of an IP camera or `vfm virtual-finger`, `rtsp://…`).
    Stream(String),
}

impl VideoInput {
    /// A bare integer is a device index, `scheme://…` a stream; anything else is a path.
    pub fn parse(text: &str) -> Self {
        match text.parse::<i32>() {
            Ok(i) => VideoInput::Device(i),
            Err(_) if text.contains("://") => VideoInput::Stream(text.to_string()),
            Err(_) => VideoInput::File(PathBuf::from(text)),
        }
    }

    fn describe(&self) -> String {
        match self {
            VideoInput::Device(i) => format!("camera {i}"),
            VideoInput::File(p) => p.display().to_string(),
            VideoInput::Stream(url) => url.clone(),
        }
    }
}

/// An open camera, stream or video file. A live input (camera, stream) is read on its own thread
/// as fast as it delivers, so [`VideoSource::next_frame`] gives the newest frame, never one that
/// waited in a driver's or a socket's queue (V4L2 keeps four: 130 ms of lag at 30 fps).
pub struct VideoSource {
    input: VideoInput,
    reader: Reader,
    started: Instant,
    frames_read: u64,
    frames_dropped: u64,
    last_capture: Instant,
    /// The last frame's time stamp (s), also for a frame that did not decode.
    last_stamp_s: f64,
}

enum Reader {
    File(videoio::VideoCapture),
    /// An image sequence, read file by file: one unreadable image is one corrupt frame (an error
    /// the caller can pass over), not the end of the sequence as OpenCV's reader makes it.
    Sequence(ImageSequence),
    Live(LiveGrabber),
}

/// The files of a `printf`-style pattern with one integer field (`frames/%04d.png`), from the
/// first index that exists (0 or 1, as cameras and exporters number them).
struct ImageSequence {
    /// The pattern split around its field, and the field's zero-padded width.
    prefix: String,
    suffix: String,
    width: usize,
    next: u64,
    first: u64,
    fps: f64,
}

/// Frame rate of an image sequence opened without one: OpenCV's for image sequences.
const SEQUENCE_DEFAULT_FPS: f64 = 25.0;

impl ImageSequence {
    /// `None` when `pattern` has no single `%d`/`%0Nd` field (then OpenCV reads it).
    fn parse(pattern: &str, fps: Option<f64>) -> Option<Self> {
        let start = pattern.find('%')?;
        let rest = &pattern[start + 1..];
        let digits = rest.chars().take_while(char::is_ascii_digit).count();
        if !rest[digits..].starts_with('d') || rest[digits + 1..].contains('%') {
            return None;
        }
        let width = if digits == 0 {
            0
        } else {
            rest[..digits].parse().ok()?
        };
        Some(Self {
            prefix: pattern[..start].to_string(),
            suffix: rest[digits + 1..].to_string(),
            width,
            next: 0,
            first: 0,
            fps: fps
                .filter(|f| f.is_finite() && *f > 0.0)
                .unwrap_or(SEQUENCE_DEFAULT_FPS),
        })
    }

    /// The time stamp of the file numbered `index` (s).
    fn stamp_s(&self, index: u64) -> f64 {
        index.saturating_sub(self.first) as f64 / self.fps
    }

    fn path(&self, index: u64) -> PathBuf {
        PathBuf::from(format!(
            "{}{index:0width$}{}",
            self.prefix,
            self.suffix,
            width = self.width
        ))
    }

    /// Starts at the first file that exists among indices 0 and 1.
    fn start(mut self) -> Option<Self> {
        let first = (0..=1).find(|&i| self.path(i).is_file())?;
        self.first = first;
        self.next = first;
        Some(self)
    }

    /// The next image and its time stamp; `Ok(None)` past the last file; a file that does not
    /// decode is `Err(CorruptImage)`, and the next call reads the one after it.
    fn next_frame(&mut self) -> Result<Option<(Frame, f64)>, VisionError> {
        let path = self.path(self.next);
        if !path.is_file() {
            return Ok(None);
        }
        let stamp = self.stamp_s(self.next);
        self.next += 1;
        let mat = opencv::imgcodecs::imread(path.as_os_str(), opencv::imgcodecs::IMREAD_COLOR)
            .ok()
            .filter(|m| !m.empty())
            .ok_or(VisionError::CorruptImage { path })?;
        Ok(Some((Frame::from_bgr_mat(&mat)?, stamp)))
    }
}

/// The newest frame of a live input, written by the grab thread.
#[derive(Default)]
struct Slot {
    /// Frames grabbed so far.
    seq: u64,
    latest: Option<(Frame, Instant)>,
    failure: Option<String>,
}

struct LiveGrabber {
    shared: Arc<(Mutex<Slot>, Condvar)>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
    last_seq: u64,
}

impl Drop for LiveGrabber {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// A live input that gives no frame for this long has stopped.
const LIVE_FRAME_TIMEOUT: Duration = Duration::from_secs(3);

fn grab(mut capture: videoio::VideoCapture, shared: &(Mutex<Slot>, Condvar), stop: &AtomicBool) {
    let (slot, ready) = shared;
    while !stop.load(Ordering::Relaxed) {
        let mut mat = Mat::default();
        let outcome = match capture.read(&mut mat) {
            Ok(true) if !mat.empty() => {
                let captured = Instant::now();
                Frame::from_bgr_mat(&mat)
                    .map(|f| (f, captured))
                    .map_err(|e| e.to_string())
            }
            Ok(_) => Err("the camera stopped delivering frames".to_string()),
            Err(e) => Err(e.to_string()),
        };
        let mut slot = slot.lock().expect("grab slot");
        match outcome {
            Ok(frame) => {
                slot.seq += 1;
                slot.latest = Some(frame);
                ready.notify_all();
            }
            Err(reason) => {
                slot.failure = Some(reason);
                ready.notify_all();
                return;
            }
        }
    }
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
        if let VideoInput::File(p) = &input {
            if let Some(sequence) = ImageSequence::parse(&p.to_string_lossy(), fps) {
                let sequence = sequence.start().ok_or_else(|| {
                    fail(
                        "no image of the sequence exists (its first file is numbered 0 or 1)"
                            .into(),
                    )
                })?;
                let now = Instant::now();
                return Ok(Self {
                    input,
                    reader: Reader::Sequence(sequence),
                    started: now,
                    frames_read: 0,
                    frames_dropped: 0,
                    last_capture: now,
                    last_stamp_s: 0.0,
                });
            }
        }
        let capture = match &input {
            VideoInput::Device(i) => videoio::VideoCapture::new(*i, videoio::CAP_ANY)?,
            VideoInput::File(p) => {
                if !p.to_string_lossy().contains('%') && !p.exists() {
                    return Err(fail("no such file".into()));
                }
                videoio::VideoCapture::from_file(p.as_os_str(), videoio::CAP_ANY)?
            }
            VideoInput::Stream(url) => videoio::VideoCapture::from_file(url, videoio::CAP_FFMPEG)?,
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
        let reader = match &input {
            VideoInput::File(_) => Reader::File(capture),
            VideoInput::Device(_) | VideoInput::Stream(_) => {
                let shared = Arc::new((Mutex::new(Slot::default()), Condvar::new()));
                let stop = Arc::new(AtomicBool::new(false));
                let thread = {
                    let (shared, stop) = (Arc::clone(&shared), Arc::clone(&stop));
                    std::thread::Builder::new()
                        .name("vfm-camera-grab".into())
                        .spawn(move || grab(capture, &shared, &stop))
                        .map_err(|e| fail(format!("cannot start its reader thread: {e}")))?
                };
                Reader::Live(LiveGrabber {
                    shared,
                    stop,
                    thread: Some(thread),
                    last_seq: 0,
                })
            }
        };
        let now = Instant::now();
        Ok(Self {
            input,
            reader,
            started: now,
            frames_read: 0,
            frames_dropped: 0,
            last_capture: now,
            last_stamp_s: 0.0,
        })
    }

    /// The next frame and its time stamp (s): the file's position for a video, the capture time
    /// since opening for a camera or a stream (the newest frame; older ones are dropped and
    /// counted). `None` at the end of a file.
    pub fn next_frame(&mut self) -> Result<Option<(Frame, f64)>, VisionError> {
        let source_name = self.input.describe();
        let (frame, timestamp_s) = match &mut self.reader {
            Reader::Sequence(sequence) => {
                let next = sequence.next_frame();
                self.last_capture = Instant::now();
                // the file just read, decoded or not
                self.last_stamp_s = sequence.stamp_s(sequence.next.saturating_sub(1));
                match next? {
                    Some(frame) => frame,
                    None => return Ok(None),
                }
            }
            Reader::File(capture) => {
                let mut mat = Mat::default();
                if !capture.read(&mut mat)? || mat.empty() {
                    return Ok(None);
                }
                self.last_capture = Instant::now();
                let stamp = capture.get(videoio::CAP_PROP_POS_MSEC)? * 1e-3;
                (Frame::from_bgr_mat(&mat)?, stamp)
            }
            Reader::Live(grabber) => {
                let (slot, ready) = &*grabber.shared;
                let mut slot = slot.lock().expect("grab slot");
                let deadline = Instant::now() + LIVE_FRAME_TIMEOUT;
                while slot.seq <= grabber.last_seq && slot.failure.is_none() {
                    let left = deadline.saturating_duration_since(Instant::now());
                    if left.is_zero() {
                        return Err(VisionError::VideoOpen {
                            source_name,
                            reason: format!(
                                "no frame for {} s (unplugged, or another program took it?)",
                                LIVE_FRAME_TIMEOUT.as_secs()
                            ),
                        });
                    }
                    slot = ready.wait_timeout(slot, left).expect("grab slot").0;
                }
                if slot.seq <= grabber.last_seq {
                    let reason = slot.failure.clone().unwrap_or_default();
                    return Err(VisionError::VideoOpen {
                        source_name,
                        reason,
                    });
                }
                self.frames_dropped += slot.seq - grabber.last_seq - 1;
                grabber.last_seq = slot.seq;
                let (frame, captured) = slot.latest.take().expect("a grabbed frame");
                self.last_capture = captured;
                let stamp = captured
                    .saturating_duration_since(self.started)
                    .as_secs_f64();
                (frame, stamp)
            }
        };
        self.frames_read += 1;
        self.last_stamp_s = timestamp_s;
        Ok(Some((frame, timestamp_s)))
    }

    /// The time stamp of the last frame read (s), as [`VideoSource::next_frame`] gives it; after a
    /// sequence's image that did not decode, the time that image would have had.
    pub fn last_stamp_s(&self) -> f64 {
        self.last_stamp_s
    }

    pub fn frames_read(&self) -> u64 {
        self.frames_read
    }

    /// Live frames that arrived while the reader was busy and were skipped for a newer one.
    pub fn frames_dropped(&self) -> u64 {
        self.frames_dropped
    }

    /// When the last frame given out was captured (grabbed from the driver or the stream; read, for
    /// a file): the time stamp a wall-clock rig puts on its pose.
    pub fn last_capture(&self) -> Instant {
        self.last_capture
    }
}
