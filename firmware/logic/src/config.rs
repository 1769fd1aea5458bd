//! Parameters of the finger: geometry, controller gains, limits and timeouts.

use crate::pi::PiConfig;

/// Everything a [`crate::Finger`] needs to know about its hardware.
///
/// The defaults describe a plausible build of the thesis' finger (its chapter 5 gives no numbers
/// for these): a 100:1 gearmotor with a 12 CPR magnetic encoder, a 2:1 bevel gear to the shaft,
/// and a Pololu 10 × 3.4 mm ERM. Calibrate before trusting them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerConfig {
    /// Quadrature counts (all four edges) per revolution of the gearmotor output, i.e. of the
    /// bevel pinion: a 12 CPR motor encoder (Pololu counts every edge) × 100:1 = 1200.
    pub encoder_counts_per_motor_rev: f32,
    /// Bevel gear reduction: motor (pinion) revolutions per steering shaft revolution.
    pub bevel_gear_ratio: f32,
    /// Steering position loop gains (on shaft degrees, output duty -1..=1).
    pub steering_pi: PiConfig,
    /// Lowest accepted steering target, degrees. ±180° covers every direction of the force.
    pub steering_min_deg: f32,
    /// Highest accepted steering target, degrees.
    pub steering_max_deg: f32,
    /// Shaft angle assigned to the encoder count at which the switch beam gets blocked while
    /// seeking, degrees.
    pub home_angle_deg: f32,
    /// Steering duty while homing; its sign is the seek direction (towards the switch edge).
    pub homing_seek_duty: f32,
    /// Homing gives up (and latches a fault) after this long without finding the edge, ms.
    /// One slow shaft revolution takes about 1.6 s at the default duty.
    pub homing_timeout_ms: u32,
    /// Homing also gives up after the shaft turned this far without the switch's edge, deg: one
    /// turn always meets the edge, so a switch that never changes is broken.
    pub homing_max_travel_deg: f32,
    /// Start homing at power-up, as the thesis' controller does.
    pub home_on_power_up: bool,
    /// A steering duty at least this large (either sign)...
    pub stall_duty: f32,
    /// ...held this long (ms) while the encoder moves fewer than `stall_min_counts` counts the
    /// commanded way is a stalled shaft or a dead or reversed encoder: steering is unpowered and
    /// `faults.steering_fault` latched.
    pub stall_time_ms: u32,
    /// See `stall_time_ms`.
    pub stall_min_counts: i32,
    /// Fastest change of the ERM's signed duty, per second: a change of sense ramps through zero
    /// (full scale in 1/this s) instead of reversing the bridge at speed.
    pub erm_slew_per_s: f32,
    /// Lowest accepted non-zero ERM frequency, Hz: below it the ERM stalls.
    pub erm_min_hz: u16,
    /// Highest accepted ERM frequency, Hz.
    pub erm_max_hz: u16,
    /// ERM frequency reached at 100 % duty (free-running speed at the supply voltage), Hz.
    pub erm_hz_at_full_duty: f32,
    /// Shortest accepted ERM pulse period (`SetErmDutyCycle`), ms: shorter than the motor's
    /// spin-up, pulses only lower its speed.
    pub erm_pulse_period_min_ms: u16,
    /// Longest accepted ERM pulse period, ms (1 s: a slow burst).
    pub erm_pulse_period_max_ms: u16,
    /// Without a valid frame for this long, a running ERM is stopped and a fault latched, ms.
    pub host_silence_timeout_ms: u32,
}

impl Default for FingerConfig {
    fn default() -> Self {
        Self {
            encoder_counts_per_motor_rev: 1200.0,
            bevel_gear_ratio: 2.0,
            steering_pi: PiConfig::default(),
            steering_min_deg: -180.0,
            steering_max_deg: 180.0,
            home_angle_deg: 0.0,
            homing_seek_duty: -0.25,
            homing_timeout_ms: 6000,
            homing_max_travel_deg: 540.0,
            home_on_power_up: true,
            stall_duty: 0.5,
            stall_time_ms: 300,
            stall_min_counts: 8,
            erm_slew_per_s: 10.0,
            erm_min_hz: 50,
            erm_max_hz: 300,
            erm_hz_at_full_duty: 320.0,
            erm_pulse_period_min_ms: 10,
            erm_pulse_period_max_ms: 1000,
            host_silence_timeout_ms: 500,
        }
    }
}

impl FingerConfig {
    /// Shaft degrees per encoder count, through the bevel gear.
    pub fn shaft_deg_per_count(&self) -> f32 {
        360.0 / (self.encoder_counts_per_motor_rev * self.bevel_gear_ratio)
    }
}
