//! Signal conditioning before logging: a first-order low-pass for chattering contact forces and a
//! decimator that turns physics-rate signals into a rate a person can look at.

/// First-order low-pass `y += α (x − y)` with `α = dt / (τ + dt)`, `τ = 1 / (2π f_c)`.
///
/// MuJoCo's instantaneous pad normal force is zero in most steps during slip and spikes in the
/// others (feasibility §3); feed it every physics step and log the output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPass {
    time_constant_s: f64,
    value: Option<f64>,
}

impl LowPass {
    /// A filter with the −3 dB cut-off `cutoff_hz` (> 0). The first sample sets the output.
    pub fn new(cutoff_hz: f64) -> Self {
        assert!(
            cutoff_hz > 0.0 && cutoff_hz.is_finite(),
            "low-pass cut-off must be > 0 Hz, got {cutoff_hz}"
        );
        Self {
            time_constant_s: 1.0 / (std::f64::consts::TAU * cutoff_hz),
            value: None,
        }
    }

    /// Feeds one sample taken `dt_s` after the previous one; returns the filtered value.
    pub fn update(&mut self, sample: f64, dt_s: f64) -> f64 {
        let y = match self.value {
            None => sample,
            Some(y) => y + dt_s / (self.time_constant_s + dt_s) * (sample - y),
        };
        self.value = Some(y);
        y
    }

    /// The filtered value (`None` before the first sample).
    pub fn value(&self) -> Option<f64> {
        self.value
    }
}

/// Says when a signal sampled at any rate is due to be logged at `rate_hz` (on its own clock, in
/// seconds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decimator {
    period_s: f64,
    next_s: Option<f64>,
}

impl Decimator {
    /// A decimator to at most `rate_hz` (> 0).
    pub fn new(rate_hz: f64) -> Self {
        assert!(
            rate_hz > 0.0 && rate_hz.is_finite(),
            "decimator rate must be > 0 Hz, got {rate_hz}"
        );
        Self {
            period_s: 1.0 / rate_hz,
            next_s: None,
        }
    }

    /// True for the first sample and then once per period; call it with every sample's time.
    pub fn due(&mut self, time_s: f64) -> bool {
        match self.next_s {
            Some(next) if time_s + 1e-9 < next => false,
            Some(next) => {
                // Keep the grid (no drift) but never fall behind by more than one period.
                let mut n = next + self.period_s;
                if n <= time_s {
                    n = time_s + self.period_s;
                }
                self.next_s = Some(n);
                true
            }
            None => {
                self.next_s = Some(time_s + self.period_s);
                true
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_pass_reaches_63_percent_of_a_step_after_one_time_constant() {
        let cutoff_hz = 50.0;
        let tau = 1.0 / (std::f64::consts::TAU * cutoff_hz);
        let dt = 2e-5;
        let mut filter = LowPass::new(cutoff_hz);
        filter.update(0.0, dt);
        let mut y = 0.0;
        for _ in 0..(tau / dt).round() as usize {
            y = filter.update(1.0, dt);
        }
        assert!((y - (1.0 - (-1.0f64).exp())).abs() < 0.01, "{y}");
    }

    #[test]
    fn low_pass_averages_a_chattering_force() {
        // Zero in 60 % of the steps, 2.5 N in the others: the mean is 1 N.
        let mut filter = LowPass::new(20.0);
        let mut y = 0.0;
        for i in 0..200_000 {
            y = filter.update(if i % 5 < 3 { 0.0 } else { 2.5 }, 2e-5);
        }
        assert!((y - 1.0).abs() < 0.05, "{y}");
    }

    #[test]
    fn decimator_passes_one_sample_per_period() {
        let mut decimator = Decimator::new(200.0);
        let passed = (0..50_000)
            .filter(|&i| decimator.due(i as f64 * 2e-5))
            .count(); // 1 s at 50 kHz
        assert_eq!(passed, 200);
        let mut slow = Decimator::new(1000.0);
        let passed = (0..30).filter(|&i| slow.due(i as f64 / 30.0)).count(); // slower input passes whole
        assert_eq!(passed, 30);
    }
}
