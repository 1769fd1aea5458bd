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

/// The finger: steer, vibrate, stop, report.
pub trait Finger {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError>;
    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError>;
    fn stop_erm(&mut self) -> Result<(), RigError>;
    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError>;
    /// The link's counters, where the finger is reached over one.
    fn link_counters(&self) -> Option<LinkCounters> {
        None
    }
}
