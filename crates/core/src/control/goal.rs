//! Goal control: law (4.20) straight to the goal, or via the origin so the force passes through the
//! COM (less rotation, thesis §4.1.3).

use super::{distance_m, steering_towards, Command, Controller, Observation};

/// Drive that eases off near the goal: beyond `slow_within_m` of the final goal the ERM runs at
/// `full_hz`, closer it runs slower, linearly down to `min_hz` at the goal, and the goal counts as
/// reached within `tolerance_m`. Slower drift near the goal means less travel in the frame (and
/// the camera's delay) between the last reading outside the tolerance and the ERM's stop, so a
/// tolerance well under the thesis' 2 mm can be met without overshooting it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveDrive {
    pub slow_within_m: f64,
    pub full_hz: f64,
    pub min_hz: f64,
    pub tolerance_m: f64,
}

/// After the ERM stops inside an adaptive tolerance, this many frames pass (the object settling,
/// a frame still in the camera's pipeline), then the mean of the next ones decides: reached, or
/// drive on. One webcam frame's noise (~0.35 mm) is most of a 0.5 mm tolerance.
const SETTLE_FRAMES: usize = 2;
const CHECK_FRAMES: usize = 4;
/// Inside the slow zone θ is steered from the mean of this many readings.
const STEER_MEAN_FRAMES: usize = 3;
/// A nudge drives this far per frame at the lowest frequency (m; the disk at 175 Hz: ~9 mm/s).
const NUDGE_M_PER_FRAME: f64 = 0.3e-3;

impl AdaptiveDrive {
    /// Slow within 6 mm, from the run's 200 Hz to 175 Hz (the disk drifts ~0.3 mm a frame there;
    /// at 150-160 Hz short bursts from rest no longer start it), reached within 0.5 mm.
    pub const DEFAULT: AdaptiveDrive = AdaptiveDrive {
        slow_within_m: 6e-3,
        full_hz: 200.0,
        min_hz: 175.0,
        tolerance_m: 0.5e-3,
    };

    /// The frequency at distance `d_m` from the goal.
    pub fn freq_hz(&self, d_m: f64) -> f64 {
        let s =
            ((d_m - self.tolerance_m) / (self.slow_within_m - self.tolerance_m)).clamp(0.0, 1.0);
        self.min_hz + (self.full_hz - self.min_hz) * s
    }
}

/// Drives the controlled point to a goal, optionally through intermediate waypoints.
#[derive(Debug, Clone)]
pub struct GoalController {
    /// Waypoints still ahead; the last one is the goal.
    waypoints: Vec<[f64; 2]>,
    tolerance_m: f64,
    /// Slows near the final goal (`None`: the run's frequency all the way).
    adaptive: Option<AdaptiveDrive>,
    /// With adaptive drive: the readings at rest since the ERM stopped inside the tolerance (the
    /// goal counts as reached only when their mean is inside it too).
    at_rest: Option<Vec<[f64; 2]>>,
    /// With adaptive drive, after a check at rest found the object outside: frames of drive left
    /// along a θ fixed from the resting mean (single readings this close are mostly noise).
    nudge: Option<(f64, usize)>,
    /// With adaptive drive: the last readings, whose mean steers inside the slow zone (a single
    /// reading's noise turns θ by tens of degrees a millimetre from the goal).
    recent: Vec<[f64; 2]>,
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
            adaptive: None,
            at_rest: None,
            nudge: None,
            recent: Vec::new(),
            last_steer_rad: 0.0,
            reached: false,
        }
    }

    /// Through the origin of frame O first, then to the goal.
    pub fn via_origin(goal_m: [f64; 2], tolerance_m: f64) -> Self {
        Self {
            waypoints: vec![[0.0, 0.0], goal_m],
            tolerance_m,
            adaptive: None,
            at_rest: None,
            nudge: None,
            recent: Vec::new(),
            last_steer_rad: 0.0,
            reached: false,
        }
    }
}

impl GoalController {
    /// The same goals, with the drive easing off near the final one and its tolerance
    /// (intermediate waypoints keep the controller's own tolerance and full drive).
    pub fn with_adaptive_drive(mut self, drive: AdaptiveDrive) -> Self {
        self.adaptive = Some(drive);
        self
    }
}

impl GoalController {
    /// One frame of a nudge: the ERM at the lowest frequency along its fixed θ; after its last
    /// frame, another look at rest.
    fn nudge_step(&mut self, drive: AdaptiveDrive) -> Command {
        let (theta, left) = self.nudge.expect("a nudge under way");
        self.nudge = (left > 1).then(|| (theta, left - 1));
        if left <= 1 {
            self.at_rest = Some(Vec::new());
        }
        self.last_steer_rad = theta;
        Command {
            steer_rad: theta,
            erm_on: true,
            erm_hz: Some(drive.min_hz),
            erm_duty_cycle: None,
        }
    }
}

/// The mean of some points.
pub(super) fn mean_point(points: &[[f64; 2]]) -> [f64; 2] {
    let n = points.len() as f64;
    points
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n])
}

impl Controller for GoalController {
    fn step(&mut self, observation: &Observation) -> Command {
        let Some(point) = observation.point_m else {
            // Not tracked: never drive blind.
            return Command {
                steer_rad: self.last_steer_rad,
                erm_on: false,
                erm_hz: None,
                erm_duty_cycle: None,
            };
        };
        // Intermediate waypoints are passed through without stopping.
        while self.waypoints.len() > 1 && distance_m(point, self.waypoints[0]) <= self.tolerance_m {
            self.waypoints.remove(0);
        }
        let goal = self.waypoints[0];
        let last = self.waypoints.len() == 1;
        let adaptive = self.adaptive.filter(|_| last);
        let tolerance_m = adaptive.map_or(self.tolerance_m, |a| a.tolerance_m);
        let d = distance_m(point, goal);
        let stop = Command {
            steer_rad: self.last_steer_rad,
            erm_on: false,
            erm_hz: None,
            erm_duty_cycle: None,
        };
        if self.reached {
            return stop;
        }
        if let (Some(a), Some(_)) = (adaptive, self.nudge) {
            return self.nudge_step(a);
        }
        match (adaptive, self.at_rest.as_mut()) {
            (None, _) if d <= tolerance_m => {
                self.reached = true;
                return stop;
            }
            (None, _) => {}
            (Some(_), None) if d <= tolerance_m => {
                self.at_rest = Some(Vec::new());
                return stop;
            }
            (Some(_), None) => {}
            (Some(_), Some(readings)) => {
                readings.push(point);
                if readings.len() < SETTLE_FRAMES + CHECK_FRAMES {
                    return stop;
                }
                let mean = mean_point(&readings[SETTLE_FRAMES..]);
                self.at_rest = None;
                let off = distance_m(mean, goal);
                if off <= tolerance_m {
                    self.reached = true;
                    return stop;
                }
                // outside after all: nudge from where it rests, to the tolerance's middle
                let frames = ((off - 0.5 * tolerance_m) / NUDGE_M_PER_FRAME).ceil();
                self.nudge = Some((steering_towards(mean, goal), frames.max(1.0) as usize));
                return self.nudge_step(adaptive.expect("checks are adaptive"));
            }
        }
        let steer_from = match adaptive {
            Some(a) if d < a.slow_within_m => {
                self.recent.push(point);
                if self.recent.len() > STEER_MEAN_FRAMES {
                    self.recent.remove(0);
                }
                mean_point(&self.recent)
            }
            _ => {
                self.recent.clear();
                point
            }
        };
        self.last_steer_rad = steering_towards(steer_from, goal);
        Command {
            steer_rad: self.last_steer_rad,
            erm_on: true,
            erm_hz: adaptive.map(|a| a.freq_hz(d)),
            erm_duty_cycle: None,
        }
    }

    fn current_goal_m(&self) -> Option<[f64; 2]> {
        self.waypoints.first().copied()
    }

    fn finished(&self) -> bool {
        self.reached
    }
}
