//! The clock, and the rig: everything the run loop needs, plus what only a simulated world knows.

use crate::{Finger, PlanarPose, Pose3, PoseSource, RigError, SceneGeometry};

/// Time: simulated (the twin steps its physics to reach it) or wall time (hardware sleeps).
pub trait Clock {
    fn now_s(&self) -> f64;
    fn wait_until(&mut self, t_s: f64) -> Result<(), RigError>;
}

/// What a simulated world knows at this instant that no real rig measures, for viewers and reports.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldView {
    /// Frame O (the object plane) in world.
    pub frame_o_world: Pose3,
    /// The pose of every moving body of [`Rig::scene`], relative to its parent, in body order.
    pub body_poses: Vec<Pose3>,
    /// f_b, the grip preload: the ball's normal force on the object at rest (N), where the world
    /// computes it.
    pub grip_force_n: Option<f64>,
    /// The ball's and the pad's normal forces on the object and the sleeve's spring force (N), each
    /// the mean since the previous camera frame (they vibrate at the ERM's frequency).
    pub ball_normal_force_n: Option<f64>,
    pub pad_normal_force_n: Option<f64>,
    pub sleeve_force_n: Option<f64>,
}

/// Everything the run loop needs: a finger, a pose source and a clock.
pub trait Rig: Finger + PoseSource + Clock {
    /// Short name for reports (`twin`, `reduced`, `hardware`, `virtual-finger`).
    fn name(&self) -> &'static str;
    /// Ground truth of the controlled point's pose, where the rig knows it (a simulated world).
    fn true_pose(&self) -> Option<PlanarPose> {
        None
    }
    /// The rig's static 3-D geometry, where it has a model of itself.
    fn scene(&self) -> Option<SceneGeometry> {
        None
    }
    /// The world's state now, where the rig simulates one.
    fn world(&self) -> Option<WorldView> {
        None
    }
}
