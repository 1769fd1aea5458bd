//! The finger state machine: requests in, actuator commands out.

use vfm_proto::{
    Faults, HomingState, NakReason, Reply, Request, Spin, Telemetry, PROTOCOL_VERSION,
};

use crate::config::FingerConfig;
use crate::encoder::EncoderExtender;
use crate::erm::{erm_drive, BridgeDirection, ErmDrive};
use crate::homing::{Homing, HomingCommand};
use crate::pi::PiController;
use crate::time::elapsed_ms;
use crate::watchdog::HostWatchdog;
use crate::FIRMWARE_VERSION;

/// Sensor readings for one control tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SensorInputs {
    /// Raw 16-bit quadrature counter of the steering motor encoder.
    pub encoder_raw: u16,
    /// Optical homing switch: true when the flag blocks the beam.
    pub optical_switch_blocked: bool,
}

/// Actuator commands for one control tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuatorOutputs {
    /// Steering motor duty, -1..=1; positive turns the shaft towards increasing encoder counts.
    pub steering_duty: f32,
    /// ERM H-bridge drive.
    pub erm: ErmDrive,
}

/// The ERM's pulse period until a `SetErmDutyCycle` sets one, ms (unused at duty cycle 1).
const DEFAULT_PULSE_PERIOD_MS: u16 = 100;

/// Longest tick gap the integrator accepts, ms: a stalled loop (debugger, flash write) must not
/// turn into one huge integral step.
const MAX_TICK_MS: i32 = 20;

/// The finger: homing, steering position loop, ERM, limits and host watchdog.
///
/// Pure logic: call [`Finger::handle_request`] for each valid request frame and
/// [`Finger::step`] once per control tick (1 kHz on the boards) with fresh sensor readings.
#[derive(Debug, Clone)]
pub struct Finger {
    config: FingerConfig,
    encoder: Option<EncoderExtender>,
    homing: Homing,
    homing_requested: bool,
    /// Extended encoder count at the switch edge, once homed.
    home_count: Option<i32>,
    steering_target_deg: Option<f32>,
    pi: PiController,
    erm_frequency_hz: u16,
    erm_spin: Spin,
    /// The ERM's pulsing: the fraction of each period it is driven, the period, and since when
    /// the pulses count (the request that set them).
    erm_duty_cycle: f32,
    erm_pulse_period_ms: u16,
    erm_pulse_start_ms: u32,
    faults: Faults,
    watchdog: HostWatchdog,
    boot_ms: u32,
    last_tick_ms: Option<u32>,
    sensors: SensorInputs,
    outputs: ActuatorOutputs,
    /// Homings started since power-up (the power-up one included).
    homing_generation: u16,
    /// The ERM's signed duty as ramped (+ forward, − reverse).
    erm_signed_duty: f32,
    /// Since when the steering has been driven hard, and the encoder count then.
    hard_drive_since: Option<(u32, i32, f32)>,
    /// The tick seen by the last [`Finger::control_ticked_since_last_check`].
    last_checked_tick_ms: Option<u32>,
}

impl Finger {
    /// A finger that has just powered up at `now_ms`.
    pub fn new(config: FingerConfig, now_ms: u32) -> Self {
        Self {
            config,
            encoder: None,
            homing: Homing::new(),
            homing_requested: config.home_on_power_up,
            home_count: None,
            steering_target_deg: None,
            pi: PiController::new(config.steering_pi),
            erm_frequency_hz: 0,
            erm_spin: Spin::Forward,
            erm_duty_cycle: 1.0,
            erm_pulse_period_ms: DEFAULT_PULSE_PERIOD_MS,
            erm_pulse_start_ms: now_ms,
            faults: Faults::default(),
            watchdog: HostWatchdog::new(now_ms, config.host_silence_timeout_ms),
            boot_ms: now_ms,
            last_tick_ms: None,
            sensors: SensorInputs::default(),
            outputs: ActuatorOutputs::default(),
            homing_generation: u16::from(config.home_on_power_up),
            erm_signed_duty: 0.0,
            hard_drive_since: None,
            last_checked_tick_ms: None,
        }
    }

    /// The configuration in use.
    pub fn config(&self) -> &FingerConfig {
        &self.config
    }

    /// Homing progress.
    pub fn homing_state(&self) -> HomingState {
        self.homing.state()
    }

    /// Latched faults.
    pub fn faults(&self) -> Faults {
        self.faults
    }

    /// The outputs computed by the last [`Finger::step`].
    pub fn outputs(&self) -> ActuatorOutputs {
        self.outputs
    }

    /// Shaft angle in degrees: from the homing reference once homed, from power-up before.
    pub fn steering_angle_deg(&self) -> f32 {
        let count = self.encoder.map_or(0, |e| e.count());
        let deg_per_count = self.config.shaft_deg_per_count();
        match self.home_count {
            Some(home) => {
                count.wrapping_sub(home) as f32 * deg_per_count + self.config.home_angle_deg
            }
            None => count as f32 * deg_per_count,
        }
    }

    /// A valid frame arrived at `now_ms` that is not executed (a retry answered from the cache, a
    /// stale one): the host is alive all the same.
    pub fn note_host(&mut self, now_ms: u32) {
        self.watchdog.feed(now_ms);
    }

    /// Act on one valid request that arrived at `now_ms`; returns the reply to send.
    pub fn handle_request(&mut self, request: Request, now_ms: u32) -> Reply {
        self.watchdog.feed(now_ms);
        match request {
            Request::Ping => Reply::Pong {
                protocol_version: PROTOCOL_VERSION,
                firmware_version: FIRMWARE_VERSION,
            },
            Request::Home => {
                self.faults.homing_timeout = false;
                self.home_count = None;
                self.steering_target_deg = None;
                // Started on the next tick, which has a fresh switch reading.
                self.homing_requested = true;
                // The old reference is gone (home_count): telemetry must not report it as Homed.
                self.homing.forget();
                self.homing_generation = self.homing_generation.wrapping_add(1);
                Reply::HomingStarted {
                    generation: self.homing_generation,
                }
            }
            Request::SetSteeringAngle { angle_deg } => {
                let in_range = angle_deg.is_finite()
                    && angle_deg >= self.config.steering_min_deg
                    && angle_deg <= self.config.steering_max_deg;
                if !in_range {
                    Reply::Nak(NakReason::OutOfRange)
                } else if self.homing.state() != HomingState::Homed || self.homing_requested {
                    Reply::Nak(NakReason::NotHomed)
                } else {
                    if self.steering_target_deg.is_none() {
                        self.pi.reset();
                    }
                    self.steering_target_deg = Some(angle_deg);
                    Reply::Ack
                }
            }
            Request::SetErm { frequency_hz, spin } => {
                let in_range = frequency_hz == 0
                    || (self.config.erm_min_hz..=self.config.erm_max_hz).contains(&frequency_hz);
                if !in_range {
                    Reply::Nak(NakReason::OutOfRange)
                } else if frequency_hz != 0 && self.faults.any() {
                    // Turning the ERM off is always allowed; turning it on needs the host to
                    // acknowledge every latched fault first.
                    Reply::Nak(NakReason::Faulted)
                } else {
                    self.erm_frequency_hz = frequency_hz;
                    self.erm_spin = spin;
                    Reply::Ack
                }
            }
            Request::SetErmDutyCycle {
                duty_cycle,
                period_ms,
            } => {
                let in_range = duty_cycle.is_finite()
                    && duty_cycle > 0.0
                    && duty_cycle <= 1.0
                    && (self.config.erm_pulse_period_min_ms..=self.config.erm_pulse_period_max_ms)
                        .contains(&period_ms);
                if !in_range {
                    Reply::Nak(NakReason::OutOfRange)
                } else {
                    self.erm_duty_cycle = duty_cycle;
                    self.erm_pulse_period_ms = period_ms;
                    self.erm_pulse_start_ms = now_ms;
                    Reply::Ack
                }
            }
            Request::Stop => {
                self.erm_frequency_hz = 0;
                self.erm_duty_cycle = 1.0;
                self.erm_pulse_period_ms = DEFAULT_PULSE_PERIOD_MS;
                self.steering_target_deg = None;
                self.homing_requested = false;
                self.homing.abort();
                Reply::Ack
            }
            Request::ClearFault => {
                self.faults = Faults::default();
                Reply::Ack
            }
            Request::ReadTelemetry => Reply::Telemetry(self.telemetry(now_ms)),
        }
    }

    /// One control tick at `now_ms` with fresh sensor readings; returns what to apply.
    pub fn step(&mut self, now_ms: u32, sensors: SensorInputs) -> ActuatorOutputs {
        let dt_ms = self
            .last_tick_ms
            .map_or(0, |last| elapsed_ms(now_ms, last).clamp(0, MAX_TICK_MS));
        self.last_tick_ms = Some(now_ms);
        let dt_s = dt_ms as f32 / 1000.0;
        self.sensors = sensors;
        let count = self
            .encoder
            .get_or_insert_with(|| EncoderExtender::new(sensors.encoder_raw))
            .update(sensors.encoder_raw);

        if core::mem::take(&mut self.homing_requested) {
            self.homing.start(now_ms, sensors.optical_switch_blocked);
        }
        let max_travel_counts =
            (self.config.homing_max_travel_deg / self.config.shaft_deg_per_count()) as i32;
        let homing = self.homing.step(
            now_ms,
            sensors.optical_switch_blocked,
            count,
            self.config.homing_seek_duty,
            self.config.homing_timeout_ms,
            max_travel_counts,
        );
        let steering_duty = match homing {
            HomingCommand::Drive { duty } => duty,
            HomingCommand::Found { count } => {
                self.home_count = Some(count);
                // Hold the reference so the shaft rests at a known angle, not wherever it coasts.
                self.steering_target_deg = Some(self.config.home_angle_deg);
                self.pi.reset();
                0.0
            }
            HomingCommand::TimedOut => {
                self.faults.homing_timeout = true;
                0.0
            }
            HomingCommand::Idle => match self.steering_target_deg {
                Some(target_deg) if self.home_count.is_some() => {
                    self.pi.update(target_deg - self.steering_angle_deg(), dt_s)
                }
                _ => 0.0,
            },
        };

        let steering_duty = self.check_stall(now_ms, count, steering_duty);

        if self.erm_frequency_hz != 0 && self.watchdog.expired(now_ms) {
            self.faults.host_silence = true;
        }
        // No vibration while any fault is latched: the host must see and clear it first.
        if self.faults.any() {
            self.erm_frequency_hz = 0;
        }
        let erm = self.ramped_erm(dt_s);
        // In a pulse's off part the bridge coasts; the ramped duty is kept (the next on part
        // resumes in the same sense, no reversal).
        let erm = if self.pulse_on(now_ms) {
            erm
        } else {
            ErmDrive::OFF
        };

        self.outputs = ActuatorOutputs { steering_duty, erm };
        self.outputs
    }

    /// Whether the ERM's pulse is in its driven part at `now_ms` (always, at a duty cycle of 1).
    fn pulse_on(&self, now_ms: u32) -> bool {
        if self.erm_duty_cycle >= 1.0 {
            return true;
        }
        let period = u32::from(self.erm_pulse_period_ms.max(1));
        let phase = now_ms.wrapping_sub(self.erm_pulse_start_ms) % period;
        // whole milliseconds on (0.3 of 100 ms is 30 ms, not 31 by f32 rounding), at least one
        let on_ms = ((self.erm_duty_cycle * period as f32 + 0.5) as u32).max(1);
        phase < on_ms
    }

    /// A hard steering drive the encoder does not follow (the commanded way) is a stall or a
    /// dead or reversed encoder: latch the fault and unpower the steering, or the PI would hold
    /// the motor saturated against whatever blocks it.
    fn check_stall(&mut self, now_ms: u32, count: i32, duty: f32) -> f32 {
        if self.faults.steering_fault {
            self.steering_target_deg = None;
            return 0.0;
        }
        if duty.abs() < self.config.stall_duty {
            self.hard_drive_since = None;
            return duty;
        }
        let (since_ms, since_count, since_duty) =
            *self.hard_drive_since.get_or_insert((now_ms, count, duty));
        if since_duty.signum() != duty.signum() {
            self.hard_drive_since = Some((now_ms, count, duty));
            return duty;
        }
        if elapsed_ms(now_ms, since_ms) >= self.config.stall_time_ms as i32 {
            // positive duty turns the shaft towards increasing counts
            let moved = count.wrapping_sub(since_count) as f32 * duty.signum();
            if moved < self.config.stall_min_counts as f32 {
                self.faults.steering_fault = true;
                self.steering_target_deg = None;
                self.homing.abort();
                self.hard_drive_since = None;
                return 0.0;
            }
            self.hard_drive_since = Some((now_ms, count, duty));
        }
        duty
    }

    /// The ERM's drive with its signed duty ramped at `erm_slew_per_s`: a change of sense passes
    /// through zero instead of reversing the bridge at speed. Off is immediate.
    fn ramped_erm(&mut self, dt_s: f32) -> ErmDrive {
        let target = erm_drive(
            self.erm_frequency_hz,
            self.erm_spin,
            self.config.erm_hz_at_full_duty,
        );
        let target_signed = match target.direction {
            BridgeDirection::Forward => target.duty,
            BridgeDirection::Reverse => -target.duty,
            BridgeDirection::Coast => 0.0,
        };
        if target_signed == 0.0 {
            // Off is off at once (a stop, a fault): only changes of speed and sense are ramped.
            self.erm_signed_duty = 0.0;
            return ErmDrive::OFF;
        }
        let step = self.config.erm_slew_per_s * dt_s;
        let delta = (target_signed - self.erm_signed_duty).clamp(-step, step);
        self.erm_signed_duty += delta;
        let duty = self.erm_signed_duty;
        if duty > 0.0 {
            ErmDrive {
                duty,
                direction: BridgeDirection::Forward,
            }
        } else if duty < 0.0 {
            ErmDrive {
                duty: -duty,
                direction: BridgeDirection::Reverse,
            }
        } else {
            ErmDrive::OFF
        }
    }

    /// Whether the control loop ran a tick since the last call: the board feeds its hardware
    /// watchdog only then, so a stalled tick source (not only a stalled main loop) resets it.
    pub fn control_ticked_since_last_check(&mut self) -> bool {
        let ticked = self.last_tick_ms != self.last_checked_tick_ms;
        self.last_checked_tick_ms = self.last_tick_ms;
        ticked
    }

    /// A snapshot for the host.
    pub fn telemetry(&self, now_ms: u32) -> Telemetry {
        Telemetry {
            uptime_ms: now_ms.wrapping_sub(self.boot_ms),
            homing: self.homing.state(),
            faults: self.faults,
            steering_angle_deg: self.steering_angle_deg(),
            steering_target_deg: self.steering_target_deg,
            steering_duty: self.outputs.steering_duty,
            encoder_count: self.encoder.map_or(0, |e| e.count()),
            optical_switch_blocked: self.sensors.optical_switch_blocked,
            erm_frequency_hz: self.erm_frequency_hz,
            erm_spin: self.erm_spin,
            erm_duty: self.outputs.erm.duty,
            homing_generation: self.homing_generation,
            erm_duty_cycle: self.erm_duty_cycle,
            erm_pulse_period_ms: self.erm_pulse_period_ms,
        }
    }
}
