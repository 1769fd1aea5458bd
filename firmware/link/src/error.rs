//! Errors of the host link, each naming what failed and where.

use std::io;
use std::time::Duration;

use vfm_proto::{NakReason, Reply, Request};

/// Everything that can go wrong talking to the finger.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// The device path does not exist (board unplugged, wrong name).
    #[error("serial port {path} not found: is the finger plugged in?")]
    PortNotFound {
        /// Port path.
        path: String,
    },
    /// Another program holds the port (an open terminal, a second host process).
    #[error("serial port {path} is busy: another program has it open")]
    PortBusy {
        /// Port path.
        path: String,
    },
    /// No permission to open the port.
    #[error("no permission to open serial port {path} (add the user to the dialout group)")]
    PermissionDenied {
        /// Port path.
        path: String,
    },
    /// Opening or configuring the port failed otherwise.
    #[error("cannot open serial port {path}: {source}")]
    Open {
        /// Port path.
        path: String,
        /// Cause from the serial layer.
        source: serialport::Error,
    },
    /// The port went away and could not be reopened (or was not opened by path).
    #[error("serial port {path} disconnected and could not be reopened: {source}")]
    Disconnected {
        /// Port path, or "<unnamed>".
        path: String,
        /// The I/O error that signalled the loss.
        source: io::Error,
    },
    /// Any other I/O error on the port.
    #[error("I/O error on serial port {path}: {source}")]
    Io {
        /// Port path, or "<unnamed>".
        path: String,
        /// Cause.
        source: io::Error,
    },
    /// No matching reply arrived.
    #[error("no reply to {request:?} after {attempts} attempt(s) of {timeout:?} each")]
    Timeout {
        /// The request that went unanswered.
        request: Request,
        /// How many times it was sent.
        attempts: u32,
        /// Reply timeout per attempt.
        timeout: Duration,
    },
    /// The finger restarted since the last telemetry (its uptime went back): homing and every
    /// setting were lost.
    #[error("the finger restarted (up {was_up_ms} ms before, {now_up_ms} ms now: watchdog, power or reset): home it again")]
    FingerRestarted {
        /// Uptime at the telemetry before.
        was_up_ms: u32,
        /// Uptime now.
        now_up_ms: u32,
    },
    /// The firmware speaks another protocol version; nothing was exchanged.
    #[error("protocol version mismatch: this host speaks v{host}, the firmware speaks v{firmware}; flash matching firmware")]
    VersionMismatch {
        /// Our [`vfm_proto::PROTOCOL_VERSION`].
        host: u8,
        /// The firmware's version, from its frame header.
        firmware: u8,
    },
    /// The finger refused the request.
    #[error("finger refused {request:?}: {reason:?}")]
    Refused {
        /// The refused request.
        request: Request,
        /// The finger's reason.
        reason: NakReason,
    },
    /// A reply of the wrong kind (e.g. telemetry to a ping): a firmware bug.
    #[error("unexpected reply {reply:?} to {request:?}")]
    UnexpectedReply {
        /// The request.
        request: Request,
        /// What came back.
        reply: Reply,
    },
    /// Homing did not finish in time or failed on the finger.
    #[error("homing did not finish within {timeout:?} (last state {state:?}, homing timeout fault: {faulted})")]
    HomingFailed {
        /// How long the host waited.
        timeout: Duration,
        /// Last homing state seen.
        state: vfm_proto::HomingState,
        /// Whether the finger latched its own homing-timeout fault.
        faulted: bool,
    },
}
