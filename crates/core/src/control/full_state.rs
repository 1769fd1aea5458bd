//! Full-state goals (x, y, φ): beyond the thesis, which controls the position only.
//!
//! The finger's drive acts at the contact, O, and the object turns with the torque of that force
//! about its centre of mass. The twin shows what that comes to: the object's turn over a move is
//! proportional to the signed area its COM sweeps about O (the direct moves of Table 5.1: |Δφ|
//! against |area| correlate at 0.99, ~0.05-0.06° per mm², counter-clockwise sweeps turning it
//! counter-clockwise; `docs/full-state.md`). A move along a line through O sweeps none, which is why
//! the thesis' via-origin strategy turns the object less. So the orientation is set by circling the
//! COM about O (Binyamin et al.'s cyclic motion of the COM about the grasp point), the sense chosen
//! by the sign of the orientation error, until the error is within a degree, and the position then
//! by the via-origin strategy, whose legs sweep almost no area. At rest the controller checks both
//! and goes round again where one is off.

use super::goal::mean_point;
use super::{
    distance_m, steering_towards, AdaptiveDrive, Command, Controller, GoalController, Observation,
};
use crate::wrap_pi;

/// How a full-state goal is approached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullStateSettings {
    /// The radius of the circle the COM is driven round about O to turn the object (m): the
    /// turn per revolution grows with its area, and the pad must stay on the object.
    pub orbit_radius_m: f64,
    /// How far ahead on the circle the steering aims (rad).
    pub orbit_lead_rad: f64,
    /// Circling stops once the orientation error is within this (rad).
    pub orient_within_rad: f64,
    /// At rest the goal counts as reached with the position within `position_tolerance_m` and the
    /// orientation within `yaw_tolerance_rad`.
    pub position_tolerance_m: f64,
    pub yaw_tolerance_rad: f64,
    /// The ERM frequency while circling (Hz; `None`: the run's).
    pub orbit_hz: Option<f64>,
}

impl FullStateSettings {
    /// Circles of 12 mm (a turn of ~25° per revolution on the disk), aimed 35° ahead; circling
    /// stops within 1°, and the goal is reached within the thesis' 2 mm and 2° (3° is the
    /// experiment's bar: the margin is the webcam's noise).
    pub const DEFAULT: FullStateSettings = FullStateSettings {
        orbit_radius_m: 12e-3,
        orbit_lead_rad: 0.61,
        orient_within_rad: 0.0175,
        position_tolerance_m: super::GOAL_TOLERANCE_M,
        yaw_tolerance_rad: 0.035,
        orbit_hz: None,
    };
}

/// After the ERM stops, this many frames pass before the readings at rest are averaged, over
/// `CHECK_FRAMES` (the last frame in the camera's pipeline, the object settling).
const SETTLE_FRAMES: usize = 2;
const CHECK_FRAMES: usize = 4;
/// The orientation while circling is the circular mean of this many readings.
const YAW_MEAN_FRAMES: usize = 3;
/// Swept area (m²) after which the turn's sense is checked against the one assumed.
const SENSE_CHECK_AREA_M2: f64 = 150e-6;

#[derive(Debug, Clone)]
enum Phase {
    /// Circling about O (or first out to the circle).
    Orient,
    /// The position, by the inner goal controller.
    Position(GoalController),
    /// At rest, collecting readings.
    Check(Vec<([f64; 2], f64)>),
    Reached,
}

/// Drives the object to a position and an orientation in frame O.
#[derive(Debug, Clone)]
pub struct FullStateController {
    goal_m: [f64; 2],
    goal_yaw_rad: f64,
    settings: FullStateSettings,
    adaptive: Option<AdaptiveDrive>,
    phase: Phase,
    /// +1: a counter-clockwise sweep turns the object counter-clockwise (the twin's); flipped if
    /// the object is seen to turn the other way.
    sense: f64,
    /// While circling: the signed area swept since the last sense check (m²) and the yaw there.
    swept_m2: f64,
    swept_from_yaw: Option<f64>,
    last_point: Option<[f64; 2]>,
    recent_yaw: Vec<f64>,
    carrot_m: Option<[f64; 2]>,
    last_steer_rad: f64,
}

impl FullStateController {
    pub fn new(goal_m: [f64; 2], goal_yaw_rad: f64, settings: FullStateSettings) -> Self {
        Self {
            goal_m,
            goal_yaw_rad,
            settings,
            adaptive: None,
            phase: Phase::Orient,
            sense: 1.0,
            swept_m2: 0.0,
            swept_from_yaw: None,
            last_point: None,
            recent_yaw: Vec::new(),
            carrot_m: None,
            last_steer_rad: 0.0,
        }
    }

    /// The position phase with the drive easing off near the goal and its tolerance.
    pub fn with_adaptive_drive(mut self, drive: AdaptiveDrive) -> Self {
        self.adaptive = Some(drive);
        self.settings.position_tolerance_m = drive.tolerance_m;
        self
    }

    fn stop(&self) -> Command {
        Command {
            steer_rad: self.last_steer_rad,
            erm_on: false,
            erm_hz: None,
            erm_duty_cycle: None,
        }
    }

    fn drive_towards(&mut self, from: [f64; 2], target: [f64; 2], hz: Option<f64>) -> Command {
        self.last_steer_rad = steering_towards(from, target);
        self.carrot_m = Some(target);
        Command {
            steer_rad: self.last_steer_rad,
            erm_on: true,
            erm_hz: hz,
            erm_duty_cycle: None,
        }
    }

    fn position_controller(&self, point: [f64; 2]) -> GoalController {
        let tolerance = self.settings.position_tolerance_m;
        // far from the goal: along lines through O, which turn the object least; a short hop
        // straight
        let mut inner = if distance_m(point, self.goal_m) > 3.0 * tolerance {
            GoalController::via_origin(self.goal_m, super::GOAL_TOLERANCE_M)
        } else {
            GoalController::direct(self.goal_m, super::GOAL_TOLERANCE_M)
        };
        if let Some(drive) = self.adaptive {
            inner = inner.with_adaptive_drive(drive);
        }
        inner
    }

    /// One frame of circling: out to the circle along a line through O, then round it in the
    /// sense that turns the object towards its goal.
    fn orbit(&mut self, point: [f64; 2], yaw_error: f64) -> Command {
        let radius = self.settings.orbit_radius_m;
        let r = point[0].hypot(point[1]);
        if let Some(last) = self.last_point {
            self.swept_m2 += 0.5 * (last[0] * point[1] - last[1] * point[0]);
        }
        self.last_point = Some(point);
        let hz = self.settings.orbit_hz;
        if r < 0.6 * radius {
            let direction = if r > 1e-3 {
                [point[0] / r, point[1] / r]
            } else {
                [1.0, 0.0]
            };
            return self.drive_towards(point, [direction[0] * radius, direction[1] * radius], hz);
        }
        let alpha = point[1].atan2(point[0]);
        let ahead = alpha + self.sense * yaw_error.signum() * self.settings.orbit_lead_rad;
        self.drive_towards(point, [radius * ahead.cos(), radius * ahead.sin()], hz)
    }
}

/// The circular mean of some angles.
fn mean_angle(angles: &[f64]) -> f64 {
    let (s, c) = angles
        .iter()
        .fold((0.0, 0.0), |a, x| (a.0 + x.sin(), a.1 + x.cos()));
    s.atan2(c)
}

impl Controller for FullStateController {
    fn step(&mut self, observation: &Observation) -> Command {
        let (Some(point), Some(yaw)) = (observation.point_m, observation.yaw_rad) else {
            // Not tracked: never drive blind.
            return self.stop();
        };
        self.recent_yaw.push(yaw);
        if self.recent_yaw.len() > YAW_MEAN_FRAMES {
            self.recent_yaw.remove(0);
        }
        let yaw_error = wrap_pi(self.goal_yaw_rad - mean_angle(&self.recent_yaw));
        match &mut self.phase {
            Phase::Reached => self.stop(),
            Phase::Orient => {
                if yaw_error.abs() <= self.settings.orient_within_rad {
                    self.phase = Phase::Position(self.position_controller(point));
                    self.carrot_m = None;
                    self.last_point = None;
                    return self.step_position(observation);
                }
                let from_yaw = *self.swept_from_yaw.get_or_insert(yaw);
                if self.swept_m2.abs() >= SENSE_CHECK_AREA_M2 {
                    // the object turned against the sense assumed: the other one
                    let turned = wrap_pi(yaw - from_yaw);
                    if turned * self.swept_m2 * self.sense < 0.0
                        && turned.abs() > 2.0 * self.settings.orient_within_rad
                    {
                        self.sense = -self.sense;
                    }
                    self.swept_m2 = 0.0;
                    self.swept_from_yaw = Some(yaw);
                }
                self.orbit(point, yaw_error)
            }
            Phase::Position(_) => self.step_position(observation),
            Phase::Check(readings) => {
                readings.push((point, yaw));
                if readings.len() < SETTLE_FRAMES + CHECK_FRAMES {
                    return self.stop();
                }
                let kept = &readings[SETTLE_FRAMES..];
                let points: Vec<[f64; 2]> = kept.iter().map(|r| r.0).collect();
                let yaws: Vec<f64> = kept.iter().map(|r| r.1).collect();
                let mean = mean_point(&points);
                let yaw_off = wrap_pi(self.goal_yaw_rad - mean_angle(&yaws));
                self.recent_yaw.clear();
                if yaw_off.abs() > self.settings.yaw_tolerance_rad {
                    self.phase = Phase::Orient;
                    self.swept_m2 = 0.0;
                    self.swept_from_yaw = None;
                    return self.stop();
                }
                if distance_m(mean, self.goal_m) > self.settings.position_tolerance_m {
                    self.phase = Phase::Position(self.position_controller(mean));
                    return self.stop();
                }
                self.phase = Phase::Reached;
                self.stop()
            }
        }
    }

    fn current_goal_m(&self) -> Option<[f64; 2]> {
        match &self.phase {
            Phase::Orient => self.carrot_m.or(Some(self.goal_m)),
            Phase::Position(inner) => inner.current_goal_m(),
            _ => Some(self.goal_m),
        }
    }

    fn current_goal_yaw_rad(&self) -> Option<f64> {
        Some(self.goal_yaw_rad)
    }

    fn finished(&self) -> bool {
        matches!(self.phase, Phase::Reached)
    }
}

impl FullStateController {
    fn step_position(&mut self, observation: &Observation) -> Command {
        let Phase::Position(inner) = &mut self.phase else {
            unreachable!("called in the position phase")
        };
        let command = inner.step(observation);
        if inner.finished() {
            self.phase = Phase::Check(Vec::new());
        }
        self.last_steer_rad = command.steer_rad;
        command
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A toy world obeying the area law the controller is built on: each frame the COM moves
    /// `step_m` along θ and the object turns by `gain` times the area swept about O.
    fn simulate(goal: [f64; 2], goal_yaw: f64, gain: f64, start: [f64; 2]) -> (f64, f64, usize) {
        let mut c = FullStateController::new(goal, goal_yaw, FullStateSettings::DEFAULT);
        let (mut p, mut yaw) = (start, 0.0);
        for frame in 0..5000 {
            let command = c.step(&Observation {
                time_s: frame as f64 / 30.0,
                point_m: Some(p),
                yaw_rad: Some(yaw),
            });
            if c.finished() {
                return (distance_m(p, goal), wrap_pi(goal_yaw - yaw), frame);
            }
            if command.erm_on {
                let step_m = 0.5e-3;
                let next = [
                    p[0] + step_m * command.steer_rad.cos(),
                    p[1] + step_m * command.steer_rad.sin(),
                ];
                yaw += gain * 0.5 * (p[0] * next[1] - p[1] * next[0]);
                p = next;
            }
        }
        panic!("not reached: at {p:?}, yaw {yaw}");
    }

    #[test]
    fn circling_about_the_contact_sets_the_orientation_and_lines_through_it_the_position() {
        // the twin's gain: ~0.055° per mm²
        let gain = 0.055f64.to_radians() / 1e-6;
        for (goal, yaw_deg) in [
            ([0.01, -0.005], 40.0f64),
            ([-0.012, 0.004], -35.0),
            ([0.0, 0.0], 10.0),
        ] {
            let (d, e, _) = simulate(goal, yaw_deg.to_radians(), gain, [0.004, 0.003]);
            assert!(d <= 2e-3, "{goal:?}: {:.2} mm off", d * 1e3);
            assert!(e.abs() <= 0.035, "{goal:?}: {:.2}° off", e.to_degrees());
        }
    }

    #[test]
    fn an_object_that_turns_the_other_way_is_still_brought_round() {
        let gain = -0.055f64.to_radians() / 1e-6;
        let (d, e, _) = simulate([0.008, 0.006], 30f64.to_radians(), gain, [0.0, 0.0]);
        assert!(d <= 2e-3 && e.abs() <= 0.035, "{d} m, {e} rad");
    }
}
