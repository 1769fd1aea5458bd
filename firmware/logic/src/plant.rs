//! A simulated steering motor, encoder, optical switch and ERM, for the host and for QEMU.

use crate::config::FingerConfig;
use crate::erm::BridgeDirection;
use crate::finger::{ActuatorOutputs, SensorInputs};

/// Physical parameters of the simulated hardware.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantConfig {
    /// Shaft speed at full steering duty, deg/s (≈ 300 rpm gearmotor through the 2:1 bevel).
    pub shaft_max_speed_deg_s: f32,
    /// Mechanical time constant of the steering motor, ms.
    pub motor_time_constant_ms: f32,
    /// Duty below which static friction keeps the motor still.
    pub static_friction_duty: f32,
    /// Encoder counts per motor revolution (as in [`FingerConfig`]).
    pub encoder_counts_per_motor_rev: f32,
    /// Motor revolutions per shaft revolution (as in [`FingerConfig`]).
    pub bevel_gear_ratio: f32,
    /// Shaft angle of the switch edge met while turning negative, deg.
    pub switch_edge_deg: f32,
    /// Arc below the edge over which the flag blocks the beam, deg.
    pub switch_width_deg: f32,
    /// false simulates an unplugged switch, so homing must time out.
    pub switch_connected: bool,
    /// Shaft angle at power-up, deg.
    pub initial_shaft_deg: f32,
    /// Raw counter value at power-up; near 65 535 so the counter wraps during homing.
    pub initial_encoder_raw: u16,
    /// ERM speed at full duty, Hz.
    pub erm_hz_at_full_duty: f32,
    /// ERM spin-up time constant, ms.
    pub erm_time_constant_ms: f32,
}

impl Default for PlantConfig {
    fn default() -> Self {
        let finger = FingerConfig::default();
        Self {
            shaft_max_speed_deg_s: 900.0,
            motor_time_constant_ms: 30.0,
            static_friction_duty: 0.04,
            encoder_counts_per_motor_rev: finger.encoder_counts_per_motor_rev,
            bevel_gear_ratio: finger.bevel_gear_ratio,
            switch_edge_deg: 0.0,
            switch_width_deg: 6.0,
            switch_connected: true,
            initial_shaft_deg: 40.0,
            initial_encoder_raw: 65_500,
            erm_hz_at_full_duty: finger.erm_hz_at_full_duty,
            erm_time_constant_ms: 50.0,
        }
    }
}

/// The simulated finger hardware, integrated in 1 ms steps.
#[derive(Debug, Clone)]
pub struct SimPlant {
    config: PlantConfig,
    shaft_deg: f32,
    shaft_speed_deg_s: f32,
    /// Signed: positive for forward spin.
    erm_hz: f32,
}

fn floor_f32(x: f32) -> f32 {
    // core has no floor without libm; truncation corrected for negatives is enough here.
    let t = x as i32 as f32;
    if t > x {
        t - 1.0
    } else {
        t
    }
}

impl SimPlant {
    /// A plant at rest at its initial angle.
    pub fn new(config: PlantConfig) -> Self {
        Self {
            config,
            shaft_deg: config.initial_shaft_deg,
            shaft_speed_deg_s: 0.0,
            erm_hz: 0.0,
        }
    }

    /// Advance by `dt_ms` under constant `outputs`.
    pub fn step(&mut self, dt_ms: u32, outputs: &ActuatorOutputs) {
        let c = &self.config;
        let duty = outputs.steering_duty.clamp(-1.0, 1.0);
        let magnitude = duty.abs();
        let target_speed = if magnitude <= c.static_friction_duty {
            0.0
        } else {
            duty.signum() * (magnitude - c.static_friction_duty) / (1.0 - c.static_friction_duty)
                * c.shaft_max_speed_deg_s
        };
        let erm_sign = match outputs.erm.direction {
            BridgeDirection::Forward => 1.0,
            BridgeDirection::Reverse => -1.0,
            BridgeDirection::Coast => 0.0,
        };
        let erm_target_hz = erm_sign * outputs.erm.duty * c.erm_hz_at_full_duty;
        for _ in 0..dt_ms {
            // Explicit Euler at 1 ms is stable and accurate for time constants of tens of ms.
            self.shaft_speed_deg_s +=
                (target_speed - self.shaft_speed_deg_s) / c.motor_time_constant_ms;
            self.shaft_deg += self.shaft_speed_deg_s / 1000.0;
            self.erm_hz += (erm_target_hz - self.erm_hz) / c.erm_time_constant_ms;
        }
    }

    /// What the sensors read now.
    pub fn sensors(&self) -> SensorInputs {
        let c = &self.config;
        let deg_per_count = 360.0 / (c.encoder_counts_per_motor_rev * c.bevel_gear_ratio);
        let counts = floor_f32(self.shaft_deg / deg_per_count) as i32;
        let raw = c
            .initial_encoder_raw
            .wrapping_add((counts - floor_f32(c.initial_shaft_deg / deg_per_count) as i32) as u16);
        // The flag passes the beam once per shaft revolution.
        let from_edge = self.shaft_deg - c.switch_edge_deg;
        let wrapped = from_edge - 360.0 * floor_f32((from_edge + 180.0) / 360.0);
        let blocked = c.switch_connected && wrapped <= 0.0 && wrapped >= -c.switch_width_deg;
        SensorInputs {
            encoder_raw: raw,
            optical_switch_blocked: blocked,
        }
    }

    /// True shaft angle from the switch edge, deg (not wrapped).
    pub fn shaft_angle_deg(&self) -> f32 {
        self.shaft_deg
    }

    /// ERM speed, Hz; negative when spinning in reverse.
    pub fn erm_hz(&self) -> f32 {
        self.erm_hz
    }
}
