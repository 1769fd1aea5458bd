//! The finger: steer the shaft, drive the ERM, report what it measures.

use serde::{Deserialize, Serialize};

use crate::RigError;

/// ERM spin direction: counter-clockwise or clockwise seen from the rotor's +η end. In the twin
/// `Ccw` drives the object along +θ and `Cw` along θ + 180° (the sign comes from the pad
/// suspension's phase lag).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum Spin {
    Ccw,
    Cw,
}

impl Spin {
    pub fn sign(self) -> f64 {
        match self {
            Spin::Ccw => 1.0,
            Spin::Cw => -1.0,
        }
    }
}

/// What the finger reports.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FingerTelemetry {
    /// Measured steering angle θ (rad).
    pub steer_rad: f64,
    /// ERM speed (Hz, signed: + ccw).
    pub erm_hz: f64,
    pub homed: bool,
    pub faulted: bool,
}

/// A serial link's counters (cumulative), where the finger has a link.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LinkCounters {
    /// The last request's round trip (ms).
    pub round_trip_ms: f64,
    pub crc_errors: u64,
    pub retries: u64,
    /// Requests the finger refused (NAK).
    pub naks: u64,
}

/// The ERM duty cycles a finger accepts: more than 0, at most 1 (continuous), and pulse periods
/// (s).
pub const MIN_ERM_PULSE_PERIOD_S: f64 = 0.01;
pub const MAX_ERM_PULSE_PERIOD_S: f64 = 1.0;

/// Checks a duty cycle and pulse period before any finger sees them.
pub fn check_erm_duty_cycle(duty_cycle: f64, period_s: f64) -> Result<(), RigError> {
    if !(duty_cycle > 0.0 && duty_cycle <= 1.0) {
        return Err(RigError::Setup(format!(
            "ERM duty cycle {duty_cycle} is outside (0, 1] (1: continuous)"
        )));
    }
    if !(MIN_ERM_PULSE_PERIOD_S..=MAX_ERM_PULSE_PERIOD_S).contains(&period_s) {
        return Err(RigError::Setup(format!(
            "ERM pulse period {:.0} ms is outside {:.0}..{:.0} ms",
            period_s * 1e3,
            MIN_ERM_PULSE_PERIOD_S * 1e3,
            MAX_ERM_PULSE_PERIOD_S * 1e3
        )));
    }
    Ok(())
}

/// The finger: steer, vibrate, stop, report.
pub trait Finger {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError>;
    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError>;
    fn stop_erm(&mut self) -> Result<(), RigError>;
    /// Pulse the ERM: while it runs, drive it for `duty_cycle` (0 < d ≤ 1) of every `period_s` and
    /// let it coast for the rest; 1 runs it continuously. It never starts the ERM. A finger that
    /// cannot pulse accepts 1 only.
    fn set_erm_duty_cycle(&mut self, duty_cycle: f64, period_s: f64) -> Result<(), RigError> {
        let _ = period_s;
        if duty_cycle >= 1.0 {
            Ok(())
        } else {
            Err(RigError::Setup(format!(
                "this finger cannot pulse its ERM (duty cycle {duty_cycle}): use the MuJoCo twin or the serial finger"
            )))
        }
    }
    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError>;
    /// The link's counters, where the finger is reached over one.
    fn link_counters(&self) -> Option<LinkCounters> {
        None
    }
}
