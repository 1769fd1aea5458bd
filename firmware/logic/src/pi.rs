//! PI position controller with anti-windup, on shaft degrees.

/// Gains and output limit of the steering PI loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiConfig {
    /// Proportional gain, duty per degree of error: 10° of error gives 0.3 duty.
    pub kp_duty_per_deg: f32,
    /// Integral gain, duty per degree-second: enough to break the motor's static friction
    /// (a few % duty) from a sub-degree error within a fraction of a second.
    pub ki_duty_per_deg_s: f32,
    /// Output is clamped to ±this duty; the integrator stops growing while clamped.
    pub max_duty: f32,
}

impl Default for PiConfig {
    fn default() -> Self {
        Self {
            kp_duty_per_deg: 0.03,
            ki_duty_per_deg_s: 0.15,
            max_duty: 0.8,
        }
    }
}

/// A PI controller; `update` is called once per control tick.
#[derive(Debug, Clone, Copy)]
pub struct PiController {
    config: PiConfig,
    /// Integral term, already in duty units, so clamping it is a plain bound.
    integral_duty: f32,
}

impl PiController {
    /// A controller with an empty integrator.
    pub const fn new(config: PiConfig) -> Self {
        Self {
            config,
            integral_duty: 0.0,
        }
    }

    /// Empty the integrator, e.g. when the loop is (re-)engaged.
    pub fn reset(&mut self) {
        self.integral_duty = 0.0;
    }

    /// One step: error in degrees (target − measured), `dt_s` since the last step; returns duty.
    pub fn update(&mut self, error_deg: f32, dt_s: f32) -> f32 {
        let max = self.config.max_duty;
        let proportional = self.config.kp_duty_per_deg * error_deg;
        let candidate = self.integral_duty + self.config.ki_duty_per_deg_s * error_deg * dt_s;
        let unclamped = proportional + candidate;
        // Conditional integration: while the output saturates, accept only integrator changes that
        // pull it back, so a long slew does not wind up an overshoot. The bound on the integral
        // itself keeps it from ever holding more than full output.
        let saturating_further = (unclamped > max && candidate > self.integral_duty)
            || (unclamped < -max && candidate < self.integral_duty);
        if !saturating_further {
            self.integral_duty = candidate.clamp(-max, max);
        }
        (proportional + self.integral_duty).clamp(-max, max)
    }

    /// Current integral term, duty.
    pub const fn integral_duty(&self) -> f32 {
        self.integral_duty
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrator_does_not_wind_up_while_saturated() {
        let mut pi = PiController::new(PiConfig::default());
        for _ in 0..10_000 {
            assert_eq!(pi.update(90.0, 0.001), 0.8);
        }
        // A huge error for 10 s must not have stored more than what the clamp lets through.
        assert!(pi.integral_duty() <= 0.8);
        // On reversal the output leaves saturation at once instead of after unwinding.
        assert!(pi.update(-30.0, 0.001) < 0.0);
    }

    #[test]
    fn integral_removes_a_steady_error() {
        let mut pi = PiController::new(PiConfig::default());
        let first = pi.update(0.5, 0.001);
        for _ in 0..1000 {
            pi.update(0.5, 0.001);
        }
        assert!(pi.update(0.5, 0.001) > first);
    }
}
