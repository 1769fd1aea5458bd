//! The host side of the serial protocol: one request, one matching reply.

use std::io::{self, Read, Write};
use std::path::Path;
use std::thread;
use std::time::{Duration, Instant};

use serialport::SerialPort;
use vfm_proto::{
    encode_frame, DecodeError, FirmwareVersion, FrameDecoder, HomingState, NakReason, Reply,
    Request, Spin, Telemetry, MAX_ENCODED_FRAME_LEN, PROTOCOL_VERSION,
};

use crate::error::LinkError;

/// Timing and retry policy of a [`Link`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LinkConfig {
    /// Baud rate; the NUCLEO's ST-LINK virtual COM port runs 115200 8N1. Ignored by ptys.
    pub baud_rate: u32,
    /// How long to wait for the reply to one attempt. 150 ms is ~90 ping round trips at
    /// 115200 baud, yet short enough for the 500 ms host-silence watchdog to survive a retry.
    pub reply_timeout: Duration,
    /// Attempts per request, each with the same sequence number: the finger answers a repeat
    /// from its reply cache, so a retry never executes a request twice (`Home` included).
    pub attempts: u32,
    /// How often to try reopening a port that disappeared (USB re-enumeration takes ~1 s).
    pub reconnect_attempts: u32,
    /// Pause between reopen attempts.
    pub reconnect_delay: Duration,
}

impl Default for LinkConfig {
    fn default() -> Self {
        Self {
            baud_rate: 115_200,
            reply_timeout: Duration::from_millis(150),
            attempts: 5,
            reconnect_attempts: 10,
            reconnect_delay: Duration::from_millis(200),
        }
    }
}

/// What [`Link::ping`] learns about the firmware.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FirmwareInfo {
    /// Protocol version (equal to ours, or `ping` fails with [`LinkError::VersionMismatch`]).
    pub protocol_version: u8,
    /// Firmware build version.
    pub firmware_version: FirmwareVersion,
}

/// Granularity of blocking reads: short so a reply deadline is kept to within a few ms.
const READ_POLL: Duration = Duration::from_millis(5);

/// Counters of a link since it was opened, for monitoring (cumulative).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LinkStats {
    /// Requests answered.
    pub replies: u64,
    /// Round trip of the last answered request, ms.
    pub last_round_trip_ms: f64,
    /// Frames from the finger that failed their checksum or framing, plus NAKs for a bad CRC.
    pub crc_errors: u64,
    /// Attempts repeated after a timeout or a corrupted frame.
    pub retries: u64,
    /// Requests the finger refused (NAK).
    pub naks: u64,
}

/// A connection to one finger.
pub struct Link {
    port: Box<dyn SerialPort>,
    /// Set when opened by path: what a reconnect reopens.
    path: Option<String>,
    config: LinkConfig,
    /// This connection's epoch (random): the finger orders sequence numbers within it.
    epoch: u16,
    next_seq: u16,
    decoder: FrameDecoder<Reply>,
    stats: LinkStats,
    /// The homing this link started last ([`Link::home`]): what [`Link::wait_homed`] waits for.
    homing_generation: Option<u16>,
    /// The finger's uptime at the last telemetry: a smaller one means it restarted.
    last_uptime_ms: Option<u32>,
}

/// A connection epoch that differs between connections and host restarts (never 0).
fn fresh_epoch() -> u16 {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos() ^ (d.as_secs() as u32));
    let mixed = nanos ^ std::process::id().rotate_left(16) ^ (nanos >> 16);
    (mixed as u16).max(1)
}

impl std::fmt::Debug for Link {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Link")
            .field("path", &self.path)
            .field("next_seq", &self.next_seq)
            .finish()
    }
}

fn open_port(path: &str, baud_rate: u32) -> Result<Box<dyn SerialPort>, LinkError> {
    if !Path::new(path).exists() {
        return Err(LinkError::PortNotFound {
            path: path.to_owned(),
        });
    }
    serialport::new(path, baud_rate)
        .timeout(READ_POLL)
        .open()
        .map_err(|source| {
            let path = path.to_owned();
            match source.kind() {
                // serialport reports a held TIOCEXCL/flock as NoDevice; the path exists, so it is busy.
                serialport::ErrorKind::NoDevice => LinkError::PortBusy { path },
                serialport::ErrorKind::Io(io::ErrorKind::NotFound) => {
                    LinkError::PortNotFound { path }
                }
                serialport::ErrorKind::Io(io::ErrorKind::PermissionDenied) => {
                    LinkError::PermissionDenied { path }
                }
                _ => LinkError::Open { path, source },
            }
        })
}

/// Whether an I/O error means the device went away (USB unplug, QEMU exit, pty closed).
///
/// serialport turns errno into text for most errors, so besides the kind and the raw errno the
/// message is matched against the libc descriptions of EIO, ENXIO, ENODEV and EPIPE.
fn is_disconnect(error: &io::Error) -> bool {
    const LOST: [i32; 4] = [
        5,  /* EIO */
        6,  /* ENXIO */
        19, /* ENODEV */
        32, /* EPIPE */
    ];
    if matches!(
        error.kind(),
        io::ErrorKind::BrokenPipe | io::ErrorKind::NotConnected
    ) {
        return true;
    }
    if error
        .raw_os_error()
        .is_some_and(|code| LOST.contains(&code))
    {
        return true;
    }
    let text = error.to_string();
    [
        "I/O error",
        "No such device",
        "Broken pipe",
        "Input/output error",
    ]
    .iter()
    .any(|lost| text.contains(lost))
}

/// How one attempt ended.
enum Attempt {
    Replied(Reply),
    TimedOut,
    CorruptedOnTheWay,
}

impl Link {
    /// Open the port at `path` (e.g. `/dev/ttyACM0`, or a pty from QEMU or a virtual finger).
    /// Nothing is sent; call [`Link::ping`] to check the firmware and its protocol version.
    pub fn open(path: &str, config: LinkConfig) -> Result<Self, LinkError> {
        let port = open_port(path, config.baud_rate)?;
        Ok(Self {
            port,
            path: Some(path.to_owned()),
            config,
            epoch: fresh_epoch(),
            next_seq: 0,
            decoder: FrameDecoder::new(),
            stats: LinkStats::default(),
            homing_generation: None,
            last_uptime_ms: None,
        })
    }

    /// Use an already open port, e.g. one end of `serialport::TTYPort::pair()`.
    /// Such a link cannot reconnect: a lost port is a [`LinkError::Disconnected`].
    pub fn from_port(mut port: Box<dyn SerialPort>, config: LinkConfig) -> Self {
        // Best effort: a pty end may refuse the timeout setting, and the default works too.
        let _ = port.set_timeout(READ_POLL);
        Self {
            port,
            path: None,
            config,
            epoch: fresh_epoch(),
            next_seq: 0,
            decoder: FrameDecoder::new(),
            stats: LinkStats::default(),
            homing_generation: None,
            last_uptime_ms: None,
        }
    }

    /// The path this link was opened with, if any.
    pub fn path(&self) -> Option<&str> {
        self.path.as_deref()
    }

    fn port_name(&self) -> String {
        self.path
            .clone()
            .or_else(|| self.port.name())
            .unwrap_or_else(|| "<unnamed>".into())
    }

    /// Send `request` and return the finger's reply, NAKs included.
    ///
    /// Every attempt carries the same sequence number, and the finger answers a repeat from its
    /// reply cache: a retry after a lost reply returns what the first execution answered, so the
    /// outcome is known before anything is reported. A corrupted frame from the finger triggers
    /// the retry at once; replies to other sequence numbers or epochs are dropped; a lost port is
    /// reopened.
    pub fn request(&mut self, request: Request) -> Result<Reply, LinkError> {
        let attempts = self.config.attempts.max(1);
        let seq = self.next_seq;
        self.next_seq = self.next_seq.wrapping_add(1);
        for attempt in 0..attempts {
            if attempt > 0 {
                self.stats.retries += 1;
            }
            let sent = Instant::now();
            match self.attempt(seq, request)? {
                Attempt::Replied(reply) => {
                    self.stats.replies += 1;
                    self.stats.last_round_trip_ms = sent.elapsed().as_secs_f64() * 1e3;
                    if matches!(reply, Reply::Nak(_)) {
                        self.stats.naks += 1;
                    }
                    return Ok(reply);
                }
                Attempt::CorruptedOnTheWay => {
                    self.stats.crc_errors += 1;
                    continue;
                }
                Attempt::TimedOut => continue,
            }
        }
        Err(LinkError::Timeout {
            request,
            attempts,
            timeout: self.config.reply_timeout,
        })
    }

    fn attempt(&mut self, seq: u16, request: Request) -> Result<Attempt, LinkError> {
        let mut frame = [0u8; MAX_ENCODED_FRAME_LEN];
        let len = encode_frame(self.epoch, seq, &request, &mut frame)
            .expect("every request fits a frame");
        if let Err(error) = self
            .port
            .write_all(&frame[..len])
            .and_then(|()| self.port.flush())
        {
            self.recover(error)?;
            // Reopened: this attempt is lost, the caller's retry loop sends again.
            return Ok(Attempt::TimedOut);
        }

        let deadline = Instant::now() + self.config.reply_timeout;
        let mut buffer = [0u8; 64];
        while Instant::now() < deadline {
            let read = match self.port.read(&mut buffer) {
                Ok(0) => continue,
                Ok(n) => n,
                Err(e)
                    if matches!(
                        e.kind(),
                        io::ErrorKind::TimedOut
                            | io::ErrorKind::WouldBlock
                            | io::ErrorKind::Interrupted
                    ) =>
                {
                    continue
                }
                Err(error) => {
                    self.recover(error)?;
                    return Ok(Attempt::TimedOut);
                }
            };
            for &byte in &buffer[..read] {
                match self.decoder.push(byte) {
                    Some(Ok(frame)) if frame.seq == seq && frame.epoch == self.epoch => {
                        return Ok(match frame.message {
                            Reply::Nak(NakReason::BadCrc) => Attempt::CorruptedOnTheWay,
                            reply => Attempt::Replied(reply),
                        });
                    }
                    Some(Err(DecodeError::VersionMismatch { version, .. })) => {
                        return Err(LinkError::VersionMismatch {
                            host: PROTOCOL_VERSION,
                            firmware: version,
                        });
                    }
                    // A damaged frame is most likely our reply: ask again now rather than wait
                    // out the timeout (a repeat is answered from the finger's cache).
                    Some(Err(DecodeError::BadCrc { .. } | DecodeError::Malformed { .. })) => {
                        self.decoder.reset();
                        return Ok(Attempt::CorruptedOnTheWay);
                    }
                    Some(Err(_)) => self.stats.crc_errors += 1,
                    // Stale replies: the sequence number and the epoch protect us.
                    _ => {}
                }
            }
        }
        Ok(Attempt::TimedOut)
    }

    /// Handle an I/O error: reopen the port if it was lost and we know its path, else fail.
    fn recover(&mut self, error: io::Error) -> Result<(), LinkError> {
        let name = self.port_name();
        if !is_disconnect(&error) {
            return Err(LinkError::Io {
                path: name,
                source: error,
            });
        }
        let Some(path) = self.path.clone() else {
            return Err(LinkError::Disconnected {
                path: name,
                source: error,
            });
        };
        for _ in 0..self.config.reconnect_attempts {
            thread::sleep(self.config.reconnect_delay);
            if let Ok(port) = open_port(&path, self.config.baud_rate) {
                self.port = port;
                self.decoder.reset();
                return Ok(());
            }
        }
        Err(LinkError::Disconnected {
            path,
            source: error,
        })
    }

    /// Counters since the link was opened.
    pub fn stats(&self) -> LinkStats {
        self.stats
    }

    /// Send a command that is answered with `Ack`; a NAK becomes [`LinkError::Refused`].
    pub fn command(&mut self, request: Request) -> Result<(), LinkError> {
        match self.request(request)? {
            Reply::Ack => Ok(()),
            Reply::Nak(reason) => Err(LinkError::Refused { request, reason }),
            reply => Err(LinkError::UnexpectedReply { request, reply }),
        }
    }

    /// Check that the finger answers and speaks our protocol version.
    pub fn ping(&mut self) -> Result<FirmwareInfo, LinkError> {
        match self.request(Request::Ping)? {
            Reply::Pong {
                protocol_version,
                firmware_version,
            } if protocol_version == PROTOCOL_VERSION => Ok(FirmwareInfo {
                protocol_version,
                firmware_version,
            }),
            Reply::Pong {
                protocol_version, ..
            } => Err(LinkError::VersionMismatch {
                host: PROTOCOL_VERSION,
                firmware: protocol_version,
            }),
            Reply::Nak(reason) => Err(LinkError::Refused {
                request: Request::Ping,
                reason,
            }),
            reply => Err(LinkError::UnexpectedReply {
                request: Request::Ping,
                reply,
            }),
        }
    }

    /// Start homing (returns at once; see [`Link::wait_homed`]); returns the homing's generation.
    pub fn home(&mut self) -> Result<u16, LinkError> {
        match self.request(Request::Home)? {
            Reply::HomingStarted { generation } => {
                self.homing_generation = Some(generation);
                Ok(generation)
            }
            Reply::Nak(reason) => Err(LinkError::Refused {
                request: Request::Home,
                reason,
            }),
            reply => Err(LinkError::UnexpectedReply {
                request: Request::Home,
                reply,
            }),
        }
    }

    /// Poll telemetry until the homing this link started last ([`Link::home`]; else whichever
    /// ran, e.g. the power-up one) finishes: a finished earlier homing does not count. Fails if
    /// the finger latches a homing timeout or `timeout` passes. Polling also keeps the
    /// host-silence watchdog fed.
    pub fn wait_homed(&mut self, timeout: Duration) -> Result<Telemetry, LinkError> {
        let deadline = Instant::now() + timeout;
        loop {
            let telemetry = self.read_telemetry()?;
            let ours = self
                .homing_generation
                .map_or(true, |g| telemetry.homing_generation == g);
            if ours && telemetry.homing == HomingState::Homed {
                return Ok(telemetry);
            }
            let given_up = ours
                && telemetry.faults.homing_timeout
                && telemetry.homing == HomingState::NotHomed;
            if given_up || Instant::now() >= deadline {
                return Err(LinkError::HomingFailed {
                    timeout,
                    state: telemetry.homing,
                    faulted: telemetry.faults.homing_timeout,
                });
            }
            thread::sleep(Duration::from_millis(20));
        }
    }

    /// Move the steering shaft to `angle_deg` (needs a homed finger).
    pub fn set_steering_angle_deg(&mut self, angle_deg: f32) -> Result<(), LinkError> {
        self.command(Request::SetSteeringAngle { angle_deg })
    }

    /// Spin the ERM at `frequency_hz` (0 = off) in the sense `spin`.
    pub fn set_erm(&mut self, frequency_hz: u16, spin: Spin) -> Result<(), LinkError> {
        self.command(Request::SetErm { frequency_hz, spin })
    }

    /// Pulse the ERM: driven for `duty_cycle` (0 < d ≤ 1) of every `period_ms`, coasting the rest
    /// (1: continuous). It never starts the ERM.
    pub fn set_erm_duty_cycle(&mut self, duty_cycle: f32, period_ms: u16) -> Result<(), LinkError> {
        self.command(Request::SetErmDutyCycle {
            duty_cycle,
            period_ms,
        })
    }

    /// ERM off, steering unpowered, homing aborted.
    pub fn stop(&mut self) -> Result<(), LinkError> {
        self.command(Request::Stop)
    }

    /// Clear latched faults.
    pub fn clear_fault(&mut self) -> Result<(), LinkError> {
        self.command(Request::ClearFault)
    }

    /// Read a telemetry snapshot.
    /// A smaller uptime than the last one means the finger restarted (its watchdog, a brown-out,
    /// the reset button): reported once as [`LinkError::FingerRestarted`], since its homing and
    /// every setting were lost.
    pub fn read_telemetry(&mut self) -> Result<Telemetry, LinkError> {
        match self.request(Request::ReadTelemetry)? {
            Reply::Telemetry(telemetry) => {
                let before = self.last_uptime_ms.replace(telemetry.uptime_ms);
                if let Some(before) = before.filter(|&b| telemetry.uptime_ms < b) {
                    self.homing_generation = None;
                    return Err(LinkError::FingerRestarted {
                        was_up_ms: before,
                        now_up_ms: telemetry.uptime_ms,
                    });
                }
                Ok(telemetry)
            }
            Reply::Nak(reason) => Err(LinkError::Refused {
                request: Request::ReadTelemetry,
                reason,
            }),
            reply => Err(LinkError::UnexpectedReply {
                request: Request::ReadTelemetry,
                reply,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lost_device_errors_are_disconnects_and_others_are_not() {
        for lost in [
            io::Error::from_raw_os_error(5), // EIO: pty master closed, USB gone mid-read
            io::Error::from_raw_os_error(6), // ENXIO
            io::Error::from_raw_os_error(32), // EPIPE
            io::Error::new(io::ErrorKind::BrokenPipe, "Broken pipe"),
            // serialport keeps only the text of errno for most errors:
            io::Error::other("I/O error"),
            io::Error::other("No such device or address"),
        ] {
            assert!(is_disconnect(&lost), "{lost}");
        }
        for other in [
            io::Error::new(io::ErrorKind::InvalidInput, "bad baud rate"),
            io::Error::from_raw_os_error(13), // EACCES
        ] {
            assert!(!is_disconnect(&other), "{other}");
        }
    }
}
