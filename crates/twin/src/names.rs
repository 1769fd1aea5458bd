//! MJCF names the code drives or reads. A test checks that every one exists in the scenes.

/// Gen3 joints (and their position actuators, which carry the same names).
pub const ARM_JOINTS: [&str; 7] = [
    "joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "joint_7",
];
/// 2F-85 joints: driver, follower and spring link of each finger.
pub const GRIPPER_JOINTS: [&str; 6] = [
    "right_driver",
    "right_follower",
    "right_spring_link",
    "left_driver",
    "left_follower",
    "left_spring_link",
];
pub const GRIPPER_ACTUATOR: &str = "gripper";
/// The passive fixture's opening slide in the finger-only scene.
pub const PASSIVE_OPENING: &str = "passive_opening";

pub const STEER_MOTOR_JOINT: &str = "vfm_steer_motor";
pub const STEER_SHAFT_JOINT: &str = "vfm_steer";
pub const STEER_ACTUATOR: &str = "vfm_steer_motor";
/// The sleeve tip's twist joint, held at -θ: the sleeve sits on the base, the shaft turns inside
/// it.
pub const SLEEVE_TWIST_JOINT: &str = "vfm_sleeve_twist";
pub const ERM_JOINT: &str = "vfm_erm";
pub const ERM_ACTUATOR: &str = "vfm_erm";
pub const SLEEVE_ACTUATOR: &str = "vfm_sleeve_preload";
pub const PAD_JOINTS: [&str; 3] = ["vfm_pad_xi", "vfm_pad_eta", "vfm_pad_zeta"];
/// The ERM rotor: its inertial is the eccentric mass (set from params.json's `mechanism`).
pub const ERM_ROTOR_BODY: &str = "vfm_erm_rotor";

pub const OBJECT_JOINTS: [&str; 4] = ["object_x", "object_y", "object_z", "object_yaw"];
pub const OBJECT_BODY: &str = "object";

/// Frame O (thesis §4.1.2): on the shaft axis at the pad's contact plane, z = pad normal.
pub const FRAME_O_SITE: &str = "vfm_O";
/// The point on the object the thesis tracked and drove (its single marker's centre, Table 5.3).
pub const OBJECT_MARKER_SITE: &str = "object_marker";
pub const PAD_GEOM: &str = "vfm_pad_contact";
/// The pad's contact pair with the grasped object (models/grasped/object_contacts.xml).
pub const PAD_OBJECT_PAIR: &str = "pad_object";
/// The sleeve tip, the body that touches the object.
pub const SLEEVE_TIP_BODY: &str = "vfm_sleeve_tip";
/// The steering shaft: its parent is the body the sleeve is mounted on.
pub const STEER_SHAFT_BODY: &str = "vfm_shaft";
pub const BALL_GEOM: &str = "passive_ball";
pub const OBJECT_COLLISION_GEOM: &str = "object_collision";
pub const OVERHEAD_CAMERA: &str = "overhead";
/// The reference marker's site on the passive fingertip (frame O for the camera); its `user` data
/// is "ArUco id, printed size mm", like the object marker's.
pub const REFERENCE_MARKER_SITE: &str = "reference_marker";
/// The object's marker board: sites `object_marker_<k>` (user "ArUco id, printed size mm") and
/// their textured label geoms of the same name (for occlusion checks by ray casting), k = 0, 1, ...
pub const OBJECT_MARKER_PREFIX: &str = "object_marker_";
/// The first marker of every object's board (site and label geom).
pub const OBJECT_MARKER_GEOM: &str = "object_marker_0";
/// The board's k-th marker site and label geom.
pub fn object_marker_name(k: usize) -> String {
    format!("{OBJECT_MARKER_PREFIX}{k}")
}
/// The reference marker's textured label geom.
pub const REFERENCE_MARKER_GEOM: &str = "reference_marker";

/// Bevel gear between the steering motor and the shaft: shaft = motor / ratio.
pub const BEVEL_GEAR_RATIO: f64 = 2.0;
