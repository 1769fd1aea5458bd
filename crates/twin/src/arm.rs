//! The Gen3 arm: its chain from the URDF (the one source of truth), forward kinematics for the
//! hardware path, and the joint poses that hold the gripper level or inclined.

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::TwinError;

/// One revolute joint of the serial chain, as the URDF states it.
#[derive(Debug, Clone)]
pub struct ChainJoint {
    pub name: String,
    /// Parent-to-joint transform at zero angle (URDF `origin`).
    pub origin: Isometry3<f64>,
    pub axis: Vector3<f64>,
    /// `None` for continuous joints.
    pub limit_rad: Option<(f64, f64)>,
    pub effort_nm: f64,
    pub velocity_rad_s: f64,
    /// The child link's mass (kg), for comparing with the MJCF.
    pub child_mass_kg: f64,
}

/// The Gen3's kinematic chain from base_link to the tool flange.
#[derive(Debug, Clone)]
pub struct ArmChain {
    pub joints: Vec<ChainJoint>,
    /// Fixed transform from the last joint's link to the flange (URDF `end_effector`).
    pub flange: Isometry3<f64>,
}

/// URDF `origin` (xyz + fixed-axis roll-pitch-yaw) as an isometry.
fn urdf_pose(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [r, p, yaw] = pose.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yaw),
    )
}

impl ArmChain {
    /// Parses the URDF and walks it from `base_link` to `end_effector_link`.
    pub fn from_urdf(text: &str) -> Result<Self, TwinError> {
        let robot = urdf_rs::read_from_string(text).map_err(|e| TwinError::Urdf {
            reason: e.to_string(),
        })?;
        let mut joints = Vec::new();
        let mut link = "base_link".to_string();
        let mut flange = None;
        while let Some(joint) = robot.joints.iter().find(|j| j.parent.link == link) {
            match joint.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    let child_mass_kg = robot
                        .links
                        .iter()
                        .find(|l| l.name == joint.child.link)
                        .map(|l| l.inertial.mass.value)
                        .unwrap_or(0.0);
                    let limit_rad = matches!(joint.joint_type, urdf_rs::JointType::Revolute)
                        .then_some((joint.limit.lower, joint.limit.upper));
                    joints.push(ChainJoint {
                        name: joint.name.clone(),
                        origin: urdf_pose(&joint.origin),
                        axis: Vector3::from(joint.axis.xyz.0),
                        limit_rad,
                        effort_nm: joint.limit.effort,
                        velocity_rad_s: joint.limit.velocity,
                        child_mass_kg,
                    });
                }
                urdf_rs::JointType::Fixed => flange = Some(urdf_pose(&joint.origin)),
                _ => {
                    return Err(TwinError::Urdf {
                        reason: format!(
                            "joint `{}`: only revolute, continuous and fixed joints are expected",
                            joint.name
                        ),
                    })
                }
            }
            link = joint.child.link.clone();
        }
        let flange = flange.ok_or_else(|| TwinError::Urdf {
            reason: "no fixed end_effector joint".into(),
        })?;
        if joints.len() != 7 {
            return Err(TwinError::Urdf {
                reason: format!("expected 7 arm joints, found {}", joints.len()),
            });
        }
        Ok(Self { joints, flange })
    }

    /// The embedded Gen3 description.
    pub fn gen3() -> Self {
        Self::from_urdf(super::scene::GEN3_URDF).expect("the embedded gen3.urdf parses")
    }

    /// Pose of the tool flange in the base frame for the given joint angles (rad).
    pub fn flange_pose(&self, joint_rad: &[f64; 7]) -> Isometry3<f64> {
        let mut pose = Isometry3::identity();
        for (joint, &q) in self.joints.iter().zip(joint_rad) {
            let axis = nalgebra::Unit::new_normalize(joint.axis);
            pose = pose
                * joint.origin
                * Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&axis, q),
                );
        }
        pose * self.flange
    }
}

/// Arm pose in which the gripper's approach axis is horizontal (world +x) and its closing axis
/// vertical with the VFM finger below: the object plane is level, gravity along the pad normal
/// (thesis' 0° inclination). Found with `ArmChain::flange_pose` (test `home_pose_is_level`).
pub const LEVEL_POSE_RAD: [f64; 7] = [0.0, 0.8533, 0.0, 2.4844, 0.0, -1.766_903_673, 0.0];

/// Joint 7 turns the gripper about its approach axis, which is horizontal in the level pose:
/// turning it by A tilts the object plane by A about that horizontal axis.
pub fn inclined_pose_rad(inclination_deg: f64) -> [f64; 7] {
    let mut q = LEVEL_POSE_RAD;
    q[6] += inclination_deg.to_radians();
    q
}

/// Inclination (deg) of the object plane from level: the angle between its normal and the vertical.
pub fn plane_inclination_deg(plane_normal_world: &Vector3<f64>) -> f64 {
    let cos = plane_normal_world.normalize().z.clamp(-1.0, 1.0);
    cos.acos().to_degrees()
}

/// Rotation about z by `angle` (rad), used for frame O headings.
pub fn yaw(angle_rad: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), angle_rad)
}
