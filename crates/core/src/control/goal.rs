//! Goal control: law (4.20) straight to the goal, or via the origin so the force passes through the
//! COM (less rotation, thesis §4.1.3).

use super::{distance_m, steering_towards, Command, Controller, Observation};

/// Drives the controlled point to a goal, optionally through intermediate waypoints.
#[derive(Debug, Clone)]
pub struct GoalController {
    /// Waypoints still ahead; the last one is the goal.
    waypoints: Vec<[f64; 2]>,
    tolerance_m: f64,
    /// Last commanded θ, held while the object is not tracked or at rest.
    last_steer_rad: f64,
    reached: bool,
}

impl GoalController {
    /// Straight to `goal_m` (frame O, m).
    pub fn direct(goal_m: [f64; 2], tolerance_m: f64) -> Self {
        Self {
            waypoints: vec![goal_m],
            tolerance_m,
            last_steer_rad: 0.0,
            reached: false,
        }
    }

    /// Through the origin of frame O first, then to the goal.
    pub fn via_origin(goal_m: [f64; 2], tolerance_m: f64) -> Self {
        Self {
            waypoints: vec![[0.0, 0.0], goal_m],
            tolerance_m,
            last_steer_rad: 0.0,
            reached: false,
        }
    }
}

impl Controller for GoalController {
    fn step(&mut self, observation: &Observation) -> Command {
        let Some(point) = observation.point_m else {
            // Not tracked: never drive blind.
            return Command {
                steer_rad: self.last_steer_rad,
                erm_on: false,
            };
        };
        // Intermediate waypoints are passed through without stopping.
        while self.waypoints.len() > 1 && distance_m(point, self.waypoints[0]) <= self.tolerance_m {
            self.waypoints.remove(0);
        }
        let goal = self.waypoints[0];
        if self.reached || distance_m(point, goal) <= self.tolerance_m {
            self.reached = true;
            return Command {
                steer_rad: self.last_steer_rad,
                erm_on: false,
            };
        }
        self.last_steer_rad = steering_towards(point, goal);
        Command {
            steer_rad: self.last_steer_rad,
            erm_on: true,
        }
    }

    fn current_goal_m(&self) -> Option<[f64; 2]> {
        self.waypoints.first().copied()
    }

    fn finished(&self) -> bool {
        self.reached
    }
}
