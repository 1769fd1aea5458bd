//! Homing state machine: find the optical switch edge, or give up after a timeout or a travel
//! longer than one turn needs.

use vfm_proto::HomingState;

use crate::time::elapsed_ms;

/// What homing asks of the steering motor in one control tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HomingCommand {
    /// Homing is not running: the position loop (or nothing) owns the motor.
    Idle,
    /// Drive the steering motor at this duty.
    Drive {
        /// Steering duty, -1..=1.
        duty: f32,
    },
    /// The edge was found at this extended encoder count; homing is done.
    Found {
        /// Encoder count at the edge.
        count: i32,
    },
    /// The edge was not found in time; homing is abandoned.
    TimedOut,
}

/// Homing on an optical switch whose beam a flag on the shaft blocks over a short arc.
///
/// The reference is the edge met while moving in the seek direction. If the flag already blocks
/// the beam at the start, the shaft first backs off until the beam clears, so the edge is always
/// approached from the same side and the reference does not depend on where the shaft woke up.
#[derive(Debug, Clone, Copy)]
pub struct Homing {
    state: HomingState,
    started_ms: u32,
    /// Encoder count at the homing's first tick: the travel is measured from it.
    start_count: Option<i32>,
}

impl Default for Homing {
    fn default() -> Self {
        Self::new()
    }
}

impl Homing {
    /// Not homed, not running.
    pub const fn new() -> Self {
        Self {
            state: HomingState::NotHomed,
            started_ms: 0,
            start_count: None,
        }
    }

    /// Current state.
    pub const fn state(&self) -> HomingState {
        self.state
    }

    /// Whether homing is moving the motor.
    pub fn is_running(&self) -> bool {
        matches!(self.state, HomingState::BackingOff | HomingState::Seeking)
    }

    /// Begin (or restart) homing; any previous reference is forgotten.
    pub fn start(&mut self, now_ms: u32, switch_blocked: bool) {
        self.started_ms = now_ms;
        self.start_count = None;
        self.state = if switch_blocked {
            HomingState::BackingOff
        } else {
            HomingState::Seeking
        };
    }

    /// Stop a homing in progress without a reference. A finished homing is kept.
    pub fn abort(&mut self) {
        if self.is_running() {
            self.state = HomingState::NotHomed;
        }
    }

    /// Forget any reference (a new homing was asked for): reads `NotHomed` until it starts, so a
    /// host polling for `Homed` never sees the previous homing's result.
    pub fn forget(&mut self) {
        self.state = HomingState::NotHomed;
    }

    /// One control tick.
    pub fn step(
        &mut self,
        now_ms: u32,
        switch_blocked: bool,
        count: i32,
        seek_duty: f32,
        timeout_ms: u32,
        max_travel_counts: i32,
    ) -> HomingCommand {
        if !self.is_running() {
            return HomingCommand::Idle;
        }
        let start = *self.start_count.get_or_insert(count);
        let travelled = count.wrapping_sub(start).unsigned_abs();
        if elapsed_ms(now_ms, self.started_ms) > timeout_ms as i32
            || travelled > max_travel_counts.unsigned_abs()
        {
            self.state = HomingState::NotHomed;
            return HomingCommand::TimedOut;
        }
        match (self.state, switch_blocked) {
            (HomingState::BackingOff, true) => HomingCommand::Drive { duty: -seek_duty },
            (HomingState::BackingOff, false) => {
                self.state = HomingState::Seeking;
                HomingCommand::Drive { duty: seek_duty }
            }
            (HomingState::Seeking, false) => HomingCommand::Drive { duty: seek_duty },
            (HomingState::Seeking, true) => {
                self.state = HomingState::Homed;
                HomingCommand::Found { count }
            }
            _ => HomingCommand::Idle,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backs_off_a_blocked_switch_then_seeks_the_edge() {
        let mut h = Homing::new();
        h.start(0, true);
        assert_eq!(
            h.step(1, true, 0, -0.25, 1000, 10_000),
            HomingCommand::Drive { duty: 0.25 }
        );
        assert_eq!(
            h.step(2, false, 5, -0.25, 1000, 10_000),
            HomingCommand::Drive { duty: -0.25 }
        );
        assert_eq!(h.state(), HomingState::Seeking);
        assert_eq!(
            h.step(3, true, 4, -0.25, 1000, 10_000),
            HomingCommand::Found { count: 4 }
        );
        assert_eq!(h.state(), HomingState::Homed);
        assert_eq!(h.step(4, true, 4, -0.25, 1000, 10_000), HomingCommand::Idle);
    }

    #[test]
    fn times_out_without_an_edge() {
        let mut h = Homing::new();
        h.start(u32::MAX - 10, false); // across the tick wrap on purpose
        assert_eq!(
            h.step(500, false, 0, -0.25, 1000, 10_000),
            HomingCommand::Drive { duty: -0.25 }
        );
        assert_eq!(
            h.step(990, false, 0, -0.25, 1000, 10_000),
            HomingCommand::TimedOut
        );
        assert_eq!(h.state(), HomingState::NotHomed);
    }
}
