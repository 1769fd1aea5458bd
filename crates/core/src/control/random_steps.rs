//! Random steering steps (thesis §5.3.1: velocity measured over 200 random steps of the VFM).

use rand::{Rng, SeedableRng};

use super::{steering_towards, Command, Controller, Observation};

/// Holds a random θ for `step_s`, `steps` times. Beyond `recentre_m` from O the draw is biased
/// towards O (±60°) so a long random walk stays in the grasp.
#[derive(Debug, Clone)]
pub struct RandomStepController {
    rng: rand::rngs::StdRng,
    steps: usize,
    step_s: f64,
    recentre_m: f64,
    done_steps: usize,
    step_started_s: Option<f64>,
    theta_rad: f64,
}

impl RandomStepController {
    pub fn new(steps: usize, step_s: f64, recentre_m: f64, seed: u64) -> Self {
        Self {
            rng: rand::rngs::StdRng::seed_from_u64(seed),
            steps,
            step_s,
            recentre_m,
            done_steps: 0,
            step_started_s: None,
            theta_rad: 0.0,
        }
    }

    /// Index of the step under way.
    pub fn step_index(&self) -> usize {
        self.done_steps
    }
}

impl Controller for RandomStepController {
    fn step(&mut self, observation: &Observation) -> Command {
        let Some(point) = observation.point_m else {
            return Command {
                steer_rad: self.theta_rad,
                erm_on: false,
                erm_hz: None,
                erm_duty_cycle: None,
            };
        };
        let new_step = match self.step_started_s {
            None => true,
            Some(start) if observation.time_s - start >= self.step_s - 1e-9 => {
                self.done_steps += 1;
                true
            }
            Some(_) => false,
        };
        if self.finished() {
            return Command {
                steer_rad: self.theta_rad,
                erm_on: false,
                erm_hz: None,
                erm_duty_cycle: None,
            };
        }
        if new_step {
            self.step_started_s = Some(observation.time_s);
            self.theta_rad = if point[0].hypot(point[1]) > self.recentre_m {
                steering_towards(point, [0.0, 0.0])
                    + self.rng.gen_range(-1.0..1.0) * std::f64::consts::FRAC_PI_3
            } else {
                self.rng
                    .gen_range(-std::f64::consts::PI..std::f64::consts::PI)
            };
        }
        Command {
            steer_rad: self.theta_rad,
            erm_on: true,
            erm_hz: None,
            erm_duty_cycle: None,
        }
    }

    fn current_goal_m(&self) -> Option<[f64; 2]> {
        None
    }

    fn finished(&self) -> bool {
        self.done_steps >= self.steps
    }
}
