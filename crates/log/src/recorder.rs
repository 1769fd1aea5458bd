//! The [`Recorder`]: an optional Rerun stream and one plain, rig-agnostic call per stream of data.

use std::time::{SystemTime, UNIX_EPOCH};

use rerun::RecordingStream;

use super::paths;
use super::{Layout, LogError, RerunFlags};
use vfm_core::{LinkCounters, MarkerDetection, PlanarPose, Pose3};

/// The Rerun application id of every VFM recording.
pub const APPLICATION_ID: &str = "vfm";

/// Longest trail of the controlled point kept and redrawn (points).
const TRAIL_MAX_POINTS: usize = 4000;
/// A new trail point is kept only once the controlled point moved this far (m).
const TRAIL_MIN_STEP_M: f64 = 0.1e-3;
/// Length of the θ arrow on the object plane (m).
const THETA_ARROW_M: f32 = 0.015;
/// JPEG quality of the camera frames in a recording: the viewer's copy, not the tracker's input.
const CAMERA_JPEG_QUALITY: u8 = 85;

fn jpeg(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, image::ImageError> {
    let mut out = Vec::with_capacity(64 * 1024);
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut out, CAMERA_JPEG_QUALITY).encode(
        rgb,
        width,
        height,
        image::ExtendedColorType::Rgb8,
    )?;
    Ok(out)
}

/// How far a pose's label sits beside its centre (m).
const LABEL_SIDE_M: f32 = 6e-3;
/// Axis length of the object pose markers (m).
const OBJECT_AXES_M: f32 = 0.02;
/// Time series are buffered and sent as columns once they span this much of the run's time (s): one
/// message per signal instead of one row per sample (a row costs microseconds), and a live viewer
/// lags by no more than this.
const SCALAR_BATCH_S: f64 = 0.05;

/// Samples of one time series not yet sent.
#[derive(Debug, Default)]
struct ScalarColumn {
    times_s: Vec<f64>,
    frames: Vec<i64>,
    values: Vec<f64>,
}

/// Which clock the `time_s` of [`Recorder::set_time`] is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clock {
    /// The twin's simulated time: a `sim_time` duration timeline.
    Sim,
    /// Seconds since the run started on the hardware: a `wall_time` timestamp timeline.
    Wall,
}

impl Clock {
    pub fn timeline(self) -> &'static str {
        match self {
            Clock::Sim => "sim_time",
            Clock::Wall => "wall_time",
        }
    }
}

/// What the controller is doing this frame, in frame O (m, rad). Unset points are not drawn.
#[derive(Debug, Clone, Copy, Default)]
pub struct ControlView<'a> {
    pub goal_m: Option<[f64; 2]>,
    pub via_m: Option<[f64; 2]>,
    pub carrot_m: Option<[f64; 2]>,
    /// The planned path (empty: none).
    pub path_m: &'a [[f64; 2]],
    /// The point being steered (the object's COM or a point on it): the θ arrow starts here and it
    /// leaves the trail.
    pub controlled_point_m: Option<[f64; 2]>,
    /// Commanded steering angle θ.
    pub steer_rad: f64,
    pub erm_on: bool,
}

/// Time series sampled by either rig; `None` fields are not logged this frame.
#[derive(Debug, Clone, Copy, Default)]
pub struct Signals {
    pub position_error_mm: Option<f64>,
    pub steer_commanded_rad: Option<f64>,
    pub steer_measured_rad: Option<f64>,
    pub erm_commanded_hz: Option<f64>,
    /// Measured rotor frequency (signed: + ccw).
    pub erm_measured_hz: Option<f64>,
    /// +1 ccw, −1 cw, 0 off.
    pub erm_spin: Option<i8>,
    /// Grip preload f_b (N): the ball's normal force at rest.
    pub grip_force_n: Option<f64>,
    /// The ball's, the pad's normal force and the sleeve's spring force while running (N), averaged
    /// (a frame's mean, or low-passed with [`super::LowPass`]).
    pub ball_normal_force_n: Option<f64>,
    pub pad_normal_force_n: Option<f64>,
    pub sleeve_force_n: Option<f64>,
    /// Object velocity in frame O (mm/s); the speed is logged with it.
    pub object_velocity_mm_s: Option<[f64; 2]>,
    /// The ERM's duty cycle (1: continuous).
    pub erm_duty_cycle: Option<f64>,
    /// The object's orientation φ in frame O (deg): measured, true and the goal's.
    pub yaw_measured_deg: Option<f64>,
    pub yaw_true_deg: Option<f64>,
    pub yaw_goal_deg: Option<f64>,
}

/// One camera frame (rendered on the twin, webcam on hardware).
#[derive(Debug, Clone, Copy)]
pub struct CameraView<'a> {
    pub width: u32,
    pub height: u32,
    /// Row-major RGB8 pixels (`width * height * 3` bytes). `None` logs only the pinhole and the
    /// detections; do that only next to frames: in the 0.36 web viewer a pinhole that never had an
    /// image blanked the page's plots.
    pub rgb8: Option<&'a [u8]>,
    /// Intrinsics (pixels).
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    pub detections: &'a [MarkerDetection],
    /// The camera in world, OpenCV axes (x right, y down, z forward), where known.
    pub pose_world: Option<Pose3>,
}

/// Severity of an event in the text log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventLevel {
    Info,
    Warn,
    Error,
}

/// How long `--connect` waits for a viewer to accept the connection.
const CONNECT_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(3);

/// `--connect URL` with no viewer there would buffer in memory and block at the end of the run:
/// find out first, within [`CONNECT_TIMEOUT`].
fn check_viewer_listens(url: &str) -> Result<(), LogError> {
    use std::net::ToSocketAddrs;
    let fail = |why: String| LogError::Start {
        reason: format!(
            "no Rerun viewer at {url}: {why}. Start one with `rerun` (`scripts/setup.sh --viewer` \
             installs it), or record to a file with --save FILE.rrd"
        ),
    };
    let authority = url
        .split("://")
        .nth(1)
        .and_then(|rest| rest.split('/').next())
        .filter(|a| !a.is_empty())
        .ok_or_else(|| fail("not a rerun+http://HOST:PORT/proxy URL".into()))?;
    let default_port = if url.starts_with("rerun+https") {
        443
    } else {
        9876
    };
    let with_port = if authority
        .rsplit_once(':')
        .is_some_and(|(_, p)| p.parse::<u16>().is_ok())
    {
        authority.to_string()
    } else {
        format!("{authority}:{default_port}")
    };
    let addrs: Vec<_> = with_port
        .to_socket_addrs()
        .map_err(|e| fail(format!("cannot resolve {with_port}: {e}")))?
        .collect();
    let connected = addrs
        .iter()
        .any(|a| std::net::TcpStream::connect_timeout(a, CONNECT_TIMEOUT).is_ok());
    if connected {
        Ok(())
    } else {
        Err(fail(format!(
            "nothing accepted a connection on {with_port} within {} s",
            CONNECT_TIMEOUT.as_secs()
        )))
    }
}

/// Logs a run to Rerun, or does nothing when disabled.
pub struct Recorder {
    stream: Option<RecordingStream>,
    pub(super) clock: Clock,
    /// The views sent; the scene's focus is sent again with them once the scene is known.
    pub(super) layout: Option<Layout>,
    wall_start_s: f64,
    trail: Vec<[f32; 3]>,
    estimate_shown: bool,
    failures: usize,
    /// The moving bodies' entity paths, from the scene logged last (see `log_body_poses`).
    pub(super) moving_bodies: Option<std::sync::Arc<Vec<rerun::EntityPath>>>,
    /// The time of what is logged next (`set_time`), for the buffered time series.
    now: (f64, i64),
    /// Buffered time series by entity path, and the time of their oldest unsent sample.
    scalars: std::collections::BTreeMap<&'static str, ScalarColumn>,
    scalars_since_s: Option<f64>,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("enabled", &self.is_enabled())
            .field("clock", &self.clock)
            .finish()
    }
}

impl Recorder {
    /// A recorder that logs nothing.
    pub fn disabled() -> Self {
        Self {
            stream: None,
            clock: Clock::Sim,
            layout: None,
            wall_start_s: 0.0,
            trail: Vec::new(),
            estimate_shown: false,
            failures: 0,
            moving_bodies: None,
            now: (0.0, 0),
            scalars: Default::default(),
            scalars_since_s: None,
        }
    }

    /// From the command line: disabled unless a Rerun flag was given; sends the default blueprint.
    pub fn from_flags(flags: &RerunFlags, clock: Clock, layout: Layout) -> Result<Self, LogError> {
        if !flags.requested() {
            return Ok(Self::disabled());
        }
        // `--save out/run.rrd` in a fresh checkout: make the folder, as every other output file
        // does.
        if let Some(parent) = flags
            .save_path()
            .and_then(|p| p.parent())
            .filter(|p| !p.as_os_str().is_empty())
        {
            std::fs::create_dir_all(parent).map_err(|e| LogError::Start {
                reason: format!("cannot create {} for the recording: {e}", parent.display()),
            })?;
        }
        if let Some(url) = flags.connect_url() {
            check_viewer_listens(url)?;
        }
        let (stream, _serve_guard) = flags
            .rerun_args()
            .init_with_blueprint(APPLICATION_ID, super::default_blueprint(clock, layout))
            .map_err(|e| LogError::Start {
                reason: format!("{e:#}"),
            })?;
        let mut recorder = Self::from_stream(stream, clock);
        recorder.layout = Some(layout);
        Ok(recorder)
    }

    /// Wraps a stream made elsewhere and logs the static conventions (`world` up axis, series
    /// names).
    pub fn from_stream(stream: RecordingStream, clock: Clock) -> Self {
        let wall_start_s = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| d.as_secs_f64())
            .unwrap_or(0.0);
        let mut recorder = Self::disabled();
        (recorder.stream, recorder.clock, recorder.wall_start_s) =
            (Some(stream), clock, wall_start_s);
        recorder.log_conventions();
        recorder
    }

    /// A recorder into memory with the default blueprint; drain the storage for `.rrd` bytes
    /// (tests, tools).
    pub fn memory(
        clock: Clock,
        layout: Layout,
    ) -> Result<(Self, rerun::sink::MemorySinkStorage), LogError> {
        let (stream, storage) = rerun::RecordingStreamBuilder::new(APPLICATION_ID)
            .with_blueprint(super::default_blueprint(clock, layout))
            .memory()
            .map_err(|e| LogError::Start {
                reason: e.to_string(),
            })?;
        let mut recorder = Self::from_stream(stream, clock);
        recorder.layout = Some(layout);
        Ok((recorder, storage))
    }

    pub fn is_enabled(&self) -> bool {
        self.stream.is_some()
    }

    /// Log calls that Rerun refused so far (reported once on stderr, never fatal to the run).
    pub fn failures(&self) -> usize {
        self.failures
    }

    /// Sets the time of everything logged next: `time_s` on the [`Clock`]'s timeline and `frame` on
    /// `frame`.
    pub fn set_time(&mut self, time_s: f64, frame: i64) {
        let Some(rec) = &self.stream else { return };
        self.now = (time_s, frame);
        match self.clock {
            Clock::Sim => rec.set_duration_secs(Clock::Sim.timeline(), time_s),
            Clock::Wall => rec
                .set_timestamp_secs_since_epoch(Clock::Wall.timeline(), self.wall_start_s + time_s),
        }
        rec.set_time_sequence("frame", frame);
    }

    /// Sends the buffered time series and flushes to the sink (call before reading a memory sink,
    /// or at the end of a run; dropping the recorder does it too).
    pub fn flush(&mut self) {
        self.send_scalars();
        if let Some(rec) = &self.stream {
            if let Err(e) = rec.flush_blocking() {
                eprintln!("warning: Rerun flush failed: {e}");
            }
        }
    }

    pub(crate) fn stream(&self) -> Option<&RecordingStream> {
        self.stream.as_ref()
    }

    /// Runs one log call; the first failure is reported on stderr and the run goes on.
    pub(crate) fn record(&mut self, result: rerun::RecordingStreamResult<()>) {
        if let Err(e) = result {
            self.fail(&e.to_string());
        }
    }

    fn fail(&mut self, reason: &str) {
        if self.failures == 0 {
            eprintln!(
                "warning: Rerun logging failed (further failures are counted, not shown): {reason}"
            );
        }
        self.failures += 1;
    }

    fn log_conventions(&mut self) {
        let Some(rec) = self.stream.clone() else {
            return;
        };
        self.record(rec.log_static(paths::WORLD, &rerun::ViewCoordinates::RIGHT_HAND_Z_UP()));
        self.record(rec.log_static(paths::FRAME_O, &rerun::TransformAxes3D::new(0.03)));
        let series = [
            (paths::POSITION_ERROR_MM, "position error (mm)"),
            (paths::THETA_COMMANDED_DEG, "θ commanded (deg)"),
            (paths::THETA_MEASURED_DEG, "θ measured (deg)"),
            (paths::ERM_COMMANDED_HZ, "ERM commanded (Hz)"),
            (paths::ERM_MEASURED_HZ, "ERM measured (Hz, + ccw)"),
            (paths::ERM_SPIN, "ERM spin (+1 ccw, -1 cw, 0 off)"),
            (paths::GRIP_FORCE_N, "f_b: ball normal force at rest (N)"),
            (paths::BALL_NORMAL_N, "ball normal force, running mean (N)"),
            (paths::PAD_NORMAL_N, "pad normal force, running mean (N)"),
            (paths::SLEEVE_N, "sleeve spring force, running mean (N)"),
            (paths::VELOCITY_X_MM_S, "v_x in O (mm/s)"),
            (paths::VELOCITY_Y_MM_S, "v_y in O (mm/s)"),
            (paths::SPEED_MM_S, "speed (mm/s)"),
            (paths::ERM_DUTY_CYCLE, "ERM duty cycle (1 = continuous)"),
            (paths::YAW_MEASURED_DEG, "φ measured (deg)"),
            (paths::YAW_TRUE_DEG, "φ true (deg)"),
            (paths::YAW_GOAL_DEG, "φ goal (deg)"),
            (paths::ROUND_TRIP_MS, "round trip (ms)"),
            (paths::CRC_ERRORS, "CRC errors"),
            (paths::RETRIES, "retries"),
            (paths::FAULTS, "faults"),
        ];
        for (path, name) in series {
            self.record(rec.log_static(path, &rerun::SeriesLines::new().with_names([name])));
        }
    }

    /// Frame O's pose in world; the object poses and the control overlay are drawn in it.
    pub fn log_frame_o(&mut self, pose: Pose3) {
        let Some(rec) = self.stream.clone() else {
            return;
        };
        self.record(rec.log(paths::FRAME_O, &super::scene::transform(&pose)));
    }

    /// The object's pose in frame O: ground truth (twin; `None` on hardware) and the camera's
    /// estimate (`None` while not tracked: the estimate is cleared so a lost track is visible).
    pub fn log_object_pose(&mut self, truth: Option<PlanarPose>, estimate: Option<PlanarPose>) {
        let Some(rec) = self.stream.clone() else {
            return;
        };
        if let Some(pose) = truth {
            self.record(log_planar_pose(
                &rec,
                paths::OBJECT_TRUTH,
                pose,
                "truth",
                [60, 200, 60],
                LABEL_SIDE_M,
            ));
        }
        match estimate {
            Some(pose) => {
                self.record(log_planar_pose(
                    &rec,
                    paths::OBJECT_ESTIMATE,
                    pose,
                    "camera",
                    [230, 120, 30],
                    -LABEL_SIDE_M,
                ));
                self.estimate_shown = true;
            }
            None if self.estimate_shown => {
                self.record(rec.log(paths::OBJECT_ESTIMATE, &rerun::Clear::recursive()));
                self.estimate_shown = false;
            }
            None => {}
        }
    }

    /// The controller's goal, via point, carrot, path, the commanded θ as an arrow and the
    /// controlled point's trail.
    pub fn log_control(&mut self, control: &ControlView<'_>) {
        let Some(rec) = self.stream.clone() else {
            return;
        };
        for (path, point, color, radius) in [
            (paths::GOAL, control.goal_m, [220, 40, 40], 1.5e-3),
            (paths::VIA, control.via_m, [240, 180, 30], 1.0e-3),
            (paths::CARROT, control.carrot_m, [40, 140, 240], 0.8e-3),
        ] {
            if let Some(p) = point {
                let points = rerun::Points3D::new([on_plane(p)])
                    .with_colors([color])
                    .with_radii([radius as f32]);
                self.record(rec.log(path, &points));
            }
        }
        if !control.path_m.is_empty() {
            let strip: Vec<[f32; 3]> = control.path_m.iter().map(|&p| on_plane(p)).collect();
            let path = rerun::LineStrips3D::new([strip])
                .with_colors([[240, 180, 30]])
                .with_radii([0.3e-3]);
            self.record(rec.log(paths::PATH, &path));
        }
        let origin = control.controlled_point_m.unwrap_or([0.0, 0.0]);
        let (s, c) = control.steer_rad.sin_cos();
        let arrow_color = if control.erm_on {
            [40, 200, 80]
        } else {
            [150, 150, 150]
        };
        let arrow = rerun::Arrows3D::from_vectors([[
            THETA_ARROW_M * c as f32,
            THETA_ARROW_M * s as f32,
            0.0,
        ]])
        .with_origins([on_plane(origin)])
        .with_colors([arrow_color])
        .with_radii([0.4e-3]);
        self.record(rec.log(paths::THETA, &arrow));
        if let Some(p) = control.controlled_point_m {
            let point = on_plane(p);
            let moved = self.trail.last().is_none_or(|last| {
                let (dx, dy) = ((point[0] - last[0]) as f64, (point[1] - last[1]) as f64);
                dx.hypot(dy) >= TRAIL_MIN_STEP_M
            });
            if moved {
                if self.trail.len() == TRAIL_MAX_POINTS {
                    self.trail.drain(..TRAIL_MAX_POINTS / 4);
                }
                self.trail.push(point);
            }
            let trail = rerun::LineStrips3D::new([self.trail.clone()])
                .with_colors([[200, 60, 200]])
                .with_radii([0.25e-3]);
            self.record(rec.log(paths::TRAIL, &trail));
        }
    }

    /// The time series; one entity per signal under `plots/`.
    pub fn log_signals(&mut self, signals: &Signals) {
        if self.stream.is_none() {
            return;
        }
        let speed = signals.object_velocity_mm_s.map(|v| v[0].hypot(v[1]));
        let values = [
            (paths::POSITION_ERROR_MM, signals.position_error_mm),
            (
                paths::THETA_COMMANDED_DEG,
                signals.steer_commanded_rad.map(f64::to_degrees),
            ),
            (
                paths::THETA_MEASURED_DEG,
                signals.steer_measured_rad.map(f64::to_degrees),
            ),
            (paths::ERM_COMMANDED_HZ, signals.erm_commanded_hz),
            (paths::ERM_MEASURED_HZ, signals.erm_measured_hz),
            (paths::ERM_SPIN, signals.erm_spin.map(f64::from)),
            (paths::GRIP_FORCE_N, signals.grip_force_n),
            (paths::BALL_NORMAL_N, signals.ball_normal_force_n),
            (paths::PAD_NORMAL_N, signals.pad_normal_force_n),
            (paths::SLEEVE_N, signals.sleeve_force_n),
            (
                paths::VELOCITY_X_MM_S,
                signals.object_velocity_mm_s.map(|v| v[0]),
            ),
            (
                paths::VELOCITY_Y_MM_S,
                signals.object_velocity_mm_s.map(|v| v[1]),
            ),
            (paths::SPEED_MM_S, speed),
            (paths::ERM_DUTY_CYCLE, signals.erm_duty_cycle),
            (paths::YAW_MEASURED_DEG, signals.yaw_measured_deg),
            (paths::YAW_TRUE_DEG, signals.yaw_true_deg),
            (paths::YAW_GOAL_DEG, signals.yaw_goal_deg),
        ];
        for (path, value) in values {
            if let Some(v) = value {
                self.push_scalar(path, v);
            }
        }
        self.send_scalars_if_due();
    }

    fn push_scalar(&mut self, path: &'static str, value: f64) {
        let (time_s, frame) = self.now;
        let column = self.scalars.entry(path).or_default();
        column.times_s.push(time_s);
        column.frames.push(frame);
        column.values.push(value);
        self.scalars_since_s.get_or_insert(time_s);
    }

    fn send_scalars_if_due(&mut self) {
        if self
            .scalars_since_s
            .is_some_and(|since| self.now.0 - since >= SCALAR_BATCH_S)
        {
            self.send_scalars();
        }
    }

    /// Sends every buffered time series as columns on the clock's timeline and `frame`.
    fn send_scalars(&mut self) {
        self.scalars_since_s = None;
        let Some(rec) = self.stream.clone() else {
            return;
        };
        let columns = std::mem::take(&mut self.scalars);
        for (path, column) in columns {
            if column.values.is_empty() {
                continue;
            }
            let time = match self.clock {
                Clock::Sim => {
                    rerun::TimeColumn::new_duration_secs(Clock::Sim.timeline(), column.times_s)
                }
                Clock::Wall => rerun::TimeColumn::new_timestamp_secs_since_epoch(
                    Clock::Wall.timeline(),
                    column.times_s.into_iter().map(|t| self.wall_start_s + t),
                ),
            };
            let frame = rerun::TimeColumn::new_sequence("frame", column.frames);
            let result = rerun::Scalars::new(column.values)
                .columns_of_unit_batches()
                .map_err(rerun::RecordingStreamError::from)
                .and_then(|batches| rec.send_columns(path, [time, frame], batches));
            self.record(result);
        }
    }

    /// The hardware finger's serial link: round trip and cumulative error counters.
    pub fn log_link_stats(&mut self, stats: &LinkCounters) {
        if self.stream.is_none() {
            return;
        }
        for (path, value) in [
            (paths::ROUND_TRIP_MS, stats.round_trip_ms),
            (paths::CRC_ERRORS, stats.crc_errors as f64),
            (paths::RETRIES, stats.retries as f64),
            (paths::FAULTS, stats.naks as f64),
        ] {
            self.push_scalar(path, value);
        }
        self.send_scalars_if_due();
    }

    /// One camera frame: pose + pinhole, the image, and the detected markers (outline + id) over
    /// it.
    pub fn log_camera(&mut self, camera: &CameraView<'_>) {
        let Some(rec) = self.stream.clone() else {
            return;
        };
        let pinhole = rerun::Pinhole::from_focal_length_and_resolution(
            [camera.fx as f32, camera.fy as f32],
            [camera.width as f32, camera.height as f32],
        )
        .with_principal_point([camera.cx as f32, camera.cy as f32])
        .with_camera_xyz(rerun::components::ViewCoordinates::RDF)
        .with_image_plane_distance(0.1);
        match &camera.pose_world {
            Some(pose) => self.record(rec.log(
                paths::CAMERA,
                &[
                    &super::scene::transform(pose) as &dyn rerun::AsComponents,
                    &pinhole,
                ],
            )),
            None => self.record(rec.log(paths::CAMERA, &pinhole)),
        }
        if let Some(rgb) = camera.rgb8 {
            let expected = camera.width as usize * camera.height as usize * 3;
            if rgb.len() == expected {
                match jpeg(rgb, camera.width, camera.height) {
                    Ok(bytes) => self.record(
                        rec.log(
                            paths::CAMERA_IMAGE,
                            &rerun::EncodedImage::from_file_contents(bytes)
                                .with_media_type(rerun::MediaType::JPEG),
                        ),
                    ),
                    Err(e) => self.fail(&format!("cannot encode the camera frame: {e}")),
                }
            } else {
                self.fail(&format!(
                    "camera image has {} bytes, {}x{} RGB8 needs {expected}",
                    rgb.len(),
                    camera.width,
                    camera.height
                ));
            }
        }
        let outlines: Vec<Vec<[f32; 2]>> = camera
            .detections
            .iter()
            .map(|d| {
                let mut strip = d.corners_px.to_vec();
                strip.push(d.corners_px[0]);
                strip
            })
            .collect();
        let labels: Vec<String> = camera
            .detections
            .iter()
            .map(|d| format!("id {}", d.id))
            .collect();
        let markers = rerun::LineStrips2D::new(outlines)
            .with_labels(labels)
            .with_colors([[255, 40, 200]])
            .with_radii([1.5]);
        self.record(rec.log(paths::MARKERS, &markers));
    }

    /// A line in the event log (homing, goal reached, tracking lost, faults, ERM stopped by the
    /// safety wrapper).
    pub fn log_event(&mut self, level: EventLevel, text: &str) {
        let Some(rec) = self.stream.clone() else {
            return;
        };
        let level = match level {
            EventLevel::Info => rerun::TextLogLevel::INFO,
            EventLevel::Warn => rerun::TextLogLevel::WARN,
            EventLevel::Error => rerun::TextLogLevel::ERROR,
        };
        self.record(rec.log(paths::EVENTS, &rerun::TextLog::new(text).with_level(level)));
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        self.flush();
    }
}

fn on_plane(p: [f64; 2]) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, 0.0]
}

/// A pose's axes and centre in frame O, its label `label_side_m` off the centre along the object's
/// y (truth and estimate sit on top of each other: their labels go to opposite sides).
fn log_planar_pose(
    rec: &RecordingStream,
    path: &str,
    pose: PlanarPose,
    label: &str,
    color: [u8; 3],
    label_side_m: f32,
) -> rerun::RecordingStreamResult<()> {
    let half = (pose.yaw_rad * 0.5) as f32;
    let transform = rerun::Transform3D::from_translation_rotation(
        [pose.x_m as f32, pose.y_m as f32, 0.0],
        rerun::Quaternion::from_xyzw([0.0, 0.0, half.sin(), half.cos()]),
    );
    let marker = rerun::Points3D::new([[0.0f32, 0.0, 0.0], [0.0, label_side_m, 0.0]])
        .with_labels(["", label])
        .with_colors([color])
        .with_radii([0.8e-3, 0.0]);
    rec.log(
        path,
        &[
            &transform as &dyn rerun::AsComponents,
            &rerun::TransformAxes3D::new(OBJECT_AXES_M),
            &marker,
        ],
    )
}
