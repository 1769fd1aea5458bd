//! Host-silence watchdog: how long since the last valid frame.

use crate::time::elapsed_ms;

/// Remembers when the host last sent a valid frame.
///
/// Only frames that pass COBS, CRC and the version check feed it: line noise must not keep a
/// vibrating finger alive after the host has died.
#[derive(Debug, Clone, Copy)]
pub struct HostWatchdog {
    last_valid_frame_ms: u32,
    timeout_ms: u32,
}

impl HostWatchdog {
    /// A watchdog fed at `now_ms`.
    pub const fn new(now_ms: u32, timeout_ms: u32) -> Self {
        Self {
            last_valid_frame_ms: now_ms,
            timeout_ms,
        }
    }

    /// A valid frame arrived.
    pub fn feed(&mut self, now_ms: u32) {
        self.last_valid_frame_ms = now_ms;
    }

    /// Whether the host has been silent for longer than the timeout.
    pub fn expired(&self, now_ms: u32) -> bool {
        elapsed_ms(now_ms, self.last_valid_frame_ms) > self.timeout_ms as i32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expires_after_the_timeout_and_not_on_a_later_stamp() {
        let mut w = HostWatchdog::new(0, 500);
        assert!(!w.expired(500));
        assert!(w.expired(501));
        w.feed(1000);
        assert!(!w.expired(999)); // a frame stamped after the tick must not look ancient
    }
}
