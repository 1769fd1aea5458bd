//! Rerun logging for every rig: one [`Recorder`], the same calls and entity paths for the twin and
//! the hardware. It knows no backend: geometry, poses and frames arrive as `vfm-core` values.
//!
//! Everything a person needs to debug a run visually goes through here; no other module talks to
//! Rerun. A [`Recorder`] made from no flags is disabled: every call returns at once (no allocation,
//! no I/O).
//!
//! # What a run loop calls
//! The command flattens [`RerunFlags`] into its arguments (`#[command(flatten)] rerun:
//! RerunFlags`), makes the recorder with `Recorder::from_flags(&args.rerun, Clock::Sim /* twin */
//! or Clock::Wall /* hardware */, Layout::run_loop(world, link))?`, and hands
//! `vfm_core::run_controller_observed` a [`RunLogger`] over it. The logger is a
//! `vfm_core::RunObserver`: at the start it logs the rig's geometry (`Rig::scene`, where the rig
//! has a model of itself) with [`Recorder::log_scene_static`]; at every control frame (30 Hz), from
//! the loop's `FrameRecord` and what the rig offers through the core traits:
//! 1. [`Recorder::set_time`]`(t_s, frame)`: sim time, or seconds since the run started on hardware
//!    ([`Clock::Wall`] turns it into a wall-clock timeline);
//! 2. where the rig simulates a world (`Rig::world`): [`Recorder::log_body_poses`] and
//!    [`Recorder::log_frame_o`];
//! 3. [`Recorder::log_object_pose`]`(truth, estimate)`: truth where known, the estimate `None`
//!    while not tracked;
//! 4. where the pose source has a camera (`PoseSource::camera_shot`): [`Recorder::log_camera`] with
//!    the frame,
//!    intrinsics, the tracker's own detections and the camera pose;
//! 5. [`Recorder::log_control`] with the controller's goal, path, carrot, θ and ERM command;
//! 6. [`Recorder::log_signals`]: commanded and measured θ and ERM, the grip where known
//!    ([`Signals`]: unset
//!    fields are not logged; samples are buffered and sent as columns every 50 ms of run time);
//! 7. where the finger has a link: [`Recorder::log_link_stats`] with its counters;
//! 8. [`Recorder::log_event`] when tracking is lost or regained.
//!
//! At the end, [`log_run_end`] adds the safety wrapper's events and the outcome, and flushes.
//! `tests/recording.rs` checks that every rig logs the same record.
//!
//! Physics-rate signals (the pad's contact force at 50 kHz) go through a [`LowPass`] every step and
//! a [`Decimator`] to at most [`MAX_SCALAR_RATE_HZ`] before [`Recorder::log_signals`] (the
//! open-loop `vfm sim` logger in `vfm-experiments` shows how).
//!
//! # Entity tree
//! See [`paths`]. `world` is `RIGHT_HAND_Z_UP`; the model's bodies nest as in MuJoCo's kinematic
//! tree (`world/arm_mount/base_link/shoulder_link/...` with the servoed arm; a welded arm's links
//! are fused into the world, their geoms `world/geoms/shoulder_link_geom0`, ...), each with its
//! transform relative to its parent and its geoms under `<body>/geoms/<geom>` (static).

mod args;
mod blueprint;
mod inspect;
mod recorder;
mod run_loop;
mod scene;
mod signal;

pub use args::RerunFlags;
pub use blueprint::{default_blueprint, Layout};
pub use inspect::{rows_per_entity, RowCounts};
pub use recorder::{CameraView, Clock, ControlView, EventLevel, Recorder, Signals, APPLICATION_ID};
pub use run_loop::{log_run_end, PoseVelocity, RunLogger};
pub use scene::{body_entity_paths, geom_entity_paths, moving_body_paths};
pub use signal::{Decimator, LowPass};
pub use vfm_core::{LinkCounters, MarkerDetection, Pose3};

/// Highest rate (Hz) at which any time series is logged: more is not something a person can look
/// at.
pub const MAX_SCALAR_RATE_HZ: f64 = 200.0;

/// What can go wrong setting up a recording or reading one back.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    #[error("cannot start the Rerun recording: {reason}")]
    Start { reason: String },
    #[error("cannot decode the recording: {reason}")]
    Decode { reason: String },
    #[error("invalid logging setting: {0}")]
    InvalidSetting(String),
}

/// Entity paths. The twin and the hardware rig log the same paths wherever the data is the same.
pub mod paths {
    /// Root of the 3-D scene (`RIGHT_HAND_Z_UP`); the model's body tree hangs below it.
    pub const WORLD: &str = "world";
    /// Frame O in world, with its axes; the object poses and the control overlay are children, in
    /// O's coordinates.
    pub const FRAME_O: &str = "world/frame_o";
    /// Ground-truth object pose (twin only).
    pub const OBJECT_TRUTH: &str = "world/frame_o/object/truth";
    /// Object pose estimated from the camera (cleared while not tracked).
    pub const OBJECT_ESTIMATE: &str = "world/frame_o/object/estimate";
    pub const GOAL: &str = "world/frame_o/control/goal";
    pub const VIA: &str = "world/frame_o/control/via";
    pub const CARROT: &str = "world/frame_o/control/carrot";
    pub const PATH: &str = "world/frame_o/control/path";
    /// The commanded θ as an arrow on the object plane, from the controlled point.
    pub const THETA: &str = "world/frame_o/control/theta";
    /// The trail of the controlled point.
    pub const TRAIL: &str = "world/frame_o/control/trail";
    /// The camera: pose in world + pinhole; the image and the 2-D overlays are children.
    pub const CAMERA: &str = "world/camera";
    pub const CAMERA_IMAGE: &str = "world/camera/image";
    /// Detected marker outlines and ids, drawn over the image.
    pub const MARKERS: &str = "world/camera/image/markers";
    /// Text events (homing, goal reached, tracking lost, faults, ERM stopped by the safety
    /// wrapper).
    pub const EVENTS: &str = "events";

    /// Root of the time series; one entity per signal, grouped one plot per folder.
    pub const PLOTS: &str = "plots";
    pub const POSITION_ERROR_MM: &str = "plots/error/position_mm";
    pub const THETA_COMMANDED_DEG: &str = "plots/theta/commanded_deg";
    pub const THETA_MEASURED_DEG: &str = "plots/theta/measured_deg";
    pub const ERM_COMMANDED_HZ: &str = "plots/erm/commanded_hz";
    pub const ERM_MEASURED_HZ: &str = "plots/erm/measured_hz";
    /// +1 ccw, −1 cw, 0 off.
    pub const ERM_SPIN: &str = "plots/erm/spin";
    /// The fraction of each pulse period the ERM is driven (1: continuous).
    pub const ERM_DUTY_CYCLE: &str = "plots/erm/duty_cycle";
    /// The object's orientation φ in frame O: measured, true (the twin) and the goal's (full-state
    /// goals).
    pub const YAW_MEASURED_DEG: &str = "plots/orientation/measured_deg";
    pub const YAW_TRUE_DEG: &str = "plots/orientation/true_deg";
    pub const YAW_GOAL_DEG: &str = "plots/orientation/goal_deg";
    /// f_b, the grip preload: the ball's normal force on the object at rest (ERM off).
    pub const GRIP_FORCE_N: &str = "plots/force/grip_n";
    /// The ball's normal force on the object while it runs (averaged: mean over each control frame,
    /// or low-passed at physics rate).
    pub const BALL_NORMAL_N: &str = "plots/force/ball_normal_n";
    /// The pad's normal force on the object (averaged, as the ball's).
    pub const PAD_NORMAL_N: &str = "plots/force/pad_normal_n";
    /// The sleeve's spring force (averaged): the preload as the vibration leaves it.
    pub const SLEEVE_N: &str = "plots/force/sleeve_n";
    pub const VELOCITY_X_MM_S: &str = "plots/velocity/x_mm_s";
    pub const VELOCITY_Y_MM_S: &str = "plots/velocity/y_mm_s";
    pub const SPEED_MM_S: &str = "plots/velocity/speed_mm_s";
    pub const ROUND_TRIP_MS: &str = "plots/link/round_trip_ms";
    pub const CRC_ERRORS: &str = "plots/link/crc_errors";
    pub const RETRIES: &str = "plots/link/retries";
    pub const FAULTS: &str = "plots/link/faults";
}
