//! Extension of a 16-bit hardware quadrature counter to a wrap-free 32-bit count.

/// Tracks a free-running 16-bit timer counter and accumulates its signed steps.
///
/// Correct as long as the counter moves less than half its range (32 767 counts) between two
/// updates; at 1 kHz that is far beyond any speed of the steering motor.
#[derive(Debug, Clone, Copy)]
pub struct EncoderExtender {
    last_raw: u16,
    count: i32,
}

impl EncoderExtender {
    /// Start from the counter's current raw value; the extended count starts at 0.
    pub const fn new(raw: u16) -> Self {
        Self {
            last_raw: raw,
            count: 0,
        }
    }

    /// Feed the current raw counter value; returns the extended count.
    pub fn update(&mut self, raw: u16) -> i32 {
        // The wrapping difference reinterpreted as i16 is the shortest signed step.
        let step = raw.wrapping_sub(self.last_raw) as i16;
        self.last_raw = raw;
        self.count = self.count.wrapping_add(step as i32);
        self.count
    }

    /// The extended count after the last update.
    pub const fn count(&self) -> i32 {
        self.count
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_across_the_wrap_in_both_directions() {
        let mut e = EncoderExtender::new(65_530);
        assert_eq!(e.update(65_535), 5);
        assert_eq!(e.update(4), 10); // forward over the wrap
        assert_eq!(e.update(65_534), 4); // backward over the wrap
        let mut raw = 65_534u16;
        for _ in 0..1000 {
            raw = raw.wrapping_add(200);
            e.update(raw);
        }
        assert_eq!(e.count(), 4 + 200_000);
    }
}
