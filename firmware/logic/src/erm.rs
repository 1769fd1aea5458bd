//! ERM vibration motor: frequency to PWM duty and H-bridge direction.

use vfm_proto::Spin;

/// H-bridge state for a DC motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BridgeDirection {
    /// Both low-side inputs off: the motor free-wheels.
    #[default]
    Coast,
    /// Current from OUT1 to OUT2.
    Forward,
    /// Current from OUT2 to OUT1.
    Reverse,
}

/// What the ERM's H-bridge should do.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ErmDrive {
    /// PWM duty, 0..=1.
    pub duty: f32,
    /// Bridge polarity.
    pub direction: BridgeDirection,
}

impl ErmDrive {
    /// The ERM unpowered.
    pub const OFF: ErmDrive = ErmDrive {
        duty: 0.0,
        direction: BridgeDirection::Coast,
    };

    /// Whether the ERM is being driven.
    pub fn is_on(&self) -> bool {
        self.duty > 0.0 && self.direction != BridgeDirection::Coast
    }
}

/// Map a frequency to a drive.
///
/// An ERM's speed is close to proportional to its mean voltage, so the duty is the frequency
/// over the frequency at full duty. `0 Hz` is off; the caller has checked the limits.
pub fn erm_drive(frequency_hz: u16, spin: Spin, hz_at_full_duty: f32) -> ErmDrive {
    if frequency_hz == 0 {
        return ErmDrive::OFF;
    }
    let duty = (frequency_hz as f32 / hz_at_full_duty).clamp(0.0, 1.0);
    let direction = match spin {
        Spin::Forward => BridgeDirection::Forward,
        Spin::Reverse => BridgeDirection::Reverse,
    };
    ErmDrive { duty, direction }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duty_scales_with_frequency_and_spin_sets_polarity() {
        let d = erm_drive(160, Spin::Reverse, 320.0);
        assert_eq!(
            d,
            ErmDrive {
                duty: 0.5,
                direction: BridgeDirection::Reverse
            }
        );
        assert_eq!(erm_drive(400, Spin::Forward, 320.0).duty, 1.0);
        assert_eq!(erm_drive(0, Spin::Forward, 320.0), ErmDrive::OFF);
        assert!(!ErmDrive::OFF.is_on());
    }
}
