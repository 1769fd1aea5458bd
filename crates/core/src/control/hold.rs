//! Holding one steering angle: the straight drives of the mechanism experiments (uphill, fig. 5.5).

use super::{Command, Controller, Observation};

/// Drives along a fixed θ for `duration_s` from the first tracked frame, then stops; never blind.
#[derive(Debug, Clone)]
pub struct HoldSteerController {
    steer_rad: f64,
    duration_s: f64,
    started_s: Option<f64>,
    done: bool,
}

impl HoldSteerController {
    pub fn new(steer_rad: f64, duration_s: f64) -> Self {
        Self {
            steer_rad,
            duration_s,
            started_s: None,
            done: false,
        }
    }
}

impl Controller for HoldSteerController {
    fn step(&mut self, observation: &Observation) -> Command {
        if observation.point_m.is_none() || self.done {
            return Command {
                steer_rad: self.steer_rad,
                erm_on: false,
                erm_hz: None,
                erm_duty_cycle: None,
            };
        }
        let started = *self.started_s.get_or_insert(observation.time_s);
        self.done = observation.time_s - started >= self.duration_s - 1e-9;
        Command {
            steer_rad: self.steer_rad,
            erm_on: !self.done,
            erm_hz: None,
            erm_duty_cycle: None,
        }
    }

    fn current_goal_m(&self) -> Option<[f64; 2]> {
        None
    }

    fn finished(&self) -> bool {
        self.done
    }
}
