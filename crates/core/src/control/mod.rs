//! Pure controllers (thesis §4.1.3, §5.3.2): observation in, command out, no I/O. They never see
//! the twin or a rig; the run loop (`crate::run_controller`) feeds them.

mod full_state;
mod goal;
mod hold;
mod path;
mod random_steps;

pub use full_state::{FullStateController, FullStateSettings};
pub use goal::{AdaptiveDrive, GoalController};
pub use hold::HoldSteerController;
pub use path::{CarrotController, Path, PathError};
pub use random_steps::RandomStepController;

/// What a controller sees each camera frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Time of the frame the pose came from (s).
    pub time_s: f64,
    /// The controlled point in frame O (m), or `None` when the object is not tracked.
    pub point_m: Option<[f64; 2]>,
    /// The object's orientation φ in frame O (rad), with the point.
    pub yaw_rad: Option<f64>,
}

/// What a controller asks of the finger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Steering angle θ in frame O (rad).
    pub steer_rad: f64,
    /// Vibrate (drive) or stop.
    pub erm_on: bool,
    /// The ERM frequency to drive at (Hz); `None`: the run's (`RunSettings::freq_hz`).
    pub erm_hz: Option<f64>,
    /// The fraction of each pulse period the ERM is driven (0 < d ≤ 1); `None`: the run's
    /// (`RunSettings::erm_duty_cycle`).
    pub erm_duty_cycle: Option<f64>,
}

/// A controller of the object's position.
pub trait Controller: Send {
    fn step(&mut self, observation: &Observation) -> Command;
    /// The goal it is driving to now (for logging), if any.
    fn current_goal_m(&self) -> Option<[f64; 2]>;
    /// The orientation φ it is turning the object to (rad), where it controls it.
    fn current_goal_yaw_rad(&self) -> Option<f64> {
        None
    }
    /// True once the final goal has been reached.
    fn finished(&self) -> bool;
}

/// Control law (4.20): θ = atan2(y_g − y, x_g − x).
pub fn steering_towards(from_m: [f64; 2], goal_m: [f64; 2]) -> f64 {
    (goal_m[1] - from_m[1]).atan2(goal_m[0] - from_m[0])
}

pub fn distance_m(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The thesis' goal tolerance: the ERM stops within 2 mm of the goal (the camera's accuracy).
pub const GOAL_TOLERANCE_M: f64 = 2e-3;
