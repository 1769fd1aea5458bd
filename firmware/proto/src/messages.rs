//! Requests (host → finger) and replies (finger → host), serialised with postcard.

use serde::{Deserialize, Serialize};

/// A command or query sent by the host. Each one is answered by exactly one [`Reply`]
/// carrying the same sequence number.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Request {
    /// Liveness and version check; answered with [`Reply::Pong`].
    Ping,
    /// Start (or restart) homing of the steering shaft on the optical switch; answered with
    /// [`Reply::HomingStarted`] at once. Poll [`Request::ReadTelemetry`] until its
    /// `homing_generation` is that one and [`HomingState::Homed`].
    Home,
    /// Move the steering shaft (the direction of the vibration force) to an absolute angle.
    /// Refused with [`NakReason::NotHomed`] before homing has finished.
    SetSteeringAngle {
        /// Target shaft angle in degrees, relative to the homing reference.
        angle_deg: f32,
    },
    /// Spin the ERM at a frequency in a given sense; `frequency_hz == 0` turns it off.
    SetErm {
        /// Rotation frequency of the eccentric mass, Hz (0 = off).
        frequency_hz: u16,
        /// Sense of rotation, which decides the sense of the stick-slip drift.
        spin: Spin,
    },
    /// Stop everything: ERM off, steering motor unpowered, any homing aborted.
    Stop,
    /// Clear latched faults (host silence, homing timeout) once the host has dealt with them.
    ClearFault,
    /// Read a [`Telemetry`] snapshot.
    ReadTelemetry,
    /// Pulse the ERM: while it runs, drive it for `duty_cycle` of every `period_ms` and let it coast
    /// for the rest. 1.0, the power-up default, runs it continuously. It applies to the running ERM
    /// and to later [`Request::SetErm`]s until changed; [`Request::Stop`] resets it to 1.0. It
    /// never starts the ERM, so it is accepted with faults latched.
    SetErmDutyCycle {
        /// Fraction of each period the ERM is driven, in (0, 1].
        duty_cycle: f32,
        /// The pulse period, ms (10..=1000).
        period_ms: u16,
    },
}

impl Request {
    /// Whether sending this request twice has the same effect as sending it once. `Home` restarts
    /// homing, so it is not; it is still safe to retry with the same sequence number, which the
    /// finger answers from its reply cache instead of executing again.
    pub const fn is_idempotent(&self) -> bool {
        !matches!(self, Request::Home)
    }
}

/// The finger's answer to one [`Request`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Reply {
    /// Answer to [`Request::Ping`].
    Pong {
        /// The protocol version the firmware speaks (also in every frame header).
        protocol_version: u8,
        /// Version of the firmware build.
        firmware_version: FirmwareVersion,
    },
    /// The request was accepted.
    Ack,
    /// The request was refused; nothing changed.
    Nak(NakReason),
    /// Answer to [`Request::ReadTelemetry`].
    Telemetry(Telemetry),
    /// Answer to [`Request::Home`]: homing number `generation` (counted from 1 since power-up)
    /// has started.
    HomingStarted {
        /// Telemetry's `homing_generation` while this homing runs and after it ends.
        generation: u16,
    },
}

/// Why a request was refused. Stable numeric meaning only within one protocol version.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum NakReason {
    /// A parameter is outside its limits (angle range, ERM frequency range, not finite).
    OutOfRange,
    /// Steering needs a homed shaft (homing not done yet, in progress, or failed).
    NotHomed,
    /// A latched fault forbids this command; send [`Request::ClearFault`] first.
    Faulted,
    /// The request frame carried another protocol version; the reply header carries ours.
    BadVersion,
    /// The request frame failed its CRC (the echoed sequence number is a best guess).
    BadCrc,
    /// The frame passed its CRC but its body is not a request of this version.
    Malformed,
    /// The frame's sequence number is older than the last one executed in its epoch (a replay or
    /// a frame overtaken on the way): not executed.
    Stale,
}

/// Sense of rotation of the ERM, i.e. the H-bridge polarity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Spin {
    /// Positive sense (H-bridge forward).
    #[default]
    Forward,
    /// Negative sense (H-bridge reversed).
    Reverse,
}

/// Progress of the homing state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum HomingState {
    /// No reference yet (power-up before homing starts, after `Stop` during homing, or after a timeout).
    #[default]
    NotHomed,
    /// The switch was blocked at the start: moving off it before the approach.
    BackingOff,
    /// Moving towards the switch edge.
    Seeking,
    /// Reference found; steering commands are accepted.
    Homed,
}

/// Latched faults. Each stays set until [`Request::ClearFault`] (or a new `Home` for the homing one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Faults {
    /// No valid frame arrived for the silence timeout while the ERM ran, so the ERM was stopped.
    pub host_silence: bool,
    /// Homing did not see the optical switch's edge within its timeout or its travel (a broken
    /// switch that reads blocked, a flag that fell off).
    pub homing_timeout: bool,
    /// The steering motor was driven hard without the encoder following (a stalled shaft, a dead,
    /// unplugged or reversed encoder): steering was unpowered.
    pub steering_fault: bool,
}

impl Faults {
    /// Whether any fault is latched.
    pub const fn any(&self) -> bool {
        self.host_silence || self.homing_timeout || self.steering_fault
    }
}

/// Firmware build version, semver-like.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct FirmwareVersion {
    /// Major version.
    pub major: u8,
    /// Minor version.
    pub minor: u8,
    /// Patch version.
    pub patch: u8,
}

/// Snapshot of the finger's state, sensors and actuator commands.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Telemetry {
    /// Milliseconds since the firmware started (wraps after ~49 days).
    pub uptime_ms: u32,
    /// Homing progress.
    pub homing: HomingState,
    /// Latched faults.
    pub faults: Faults,
    /// Measured steering shaft angle, degrees (meaningful once homed).
    pub steering_angle_deg: f32,
    /// Steering set point, degrees, when the position loop is active.
    pub steering_target_deg: Option<f32>,
    /// Steering motor command, -1..=1 (sign = direction).
    pub steering_duty: f32,
    /// Extended (wrap-free) encoder count since power-up.
    pub encoder_count: i32,
    /// Optical homing switch: true when the flag blocks the beam.
    pub optical_switch_blocked: bool,
    /// Commanded ERM frequency, Hz (0 = off).
    pub erm_frequency_hz: u16,
    /// Commanded ERM sense of rotation.
    pub erm_spin: Spin,
    /// ERM PWM duty, 0..=1.
    pub erm_duty: f32,
    /// Homings started since power-up (0: none yet); [`Reply::HomingStarted`] names each.
    pub homing_generation: u16,
    /// The ERM's duty cycle ([`Request::SetErmDutyCycle`]; 1.0: continuous).
    pub erm_duty_cycle: f32,
    /// The ERM's pulse period, ms.
    pub erm_pulse_period_ms: u16,
}
