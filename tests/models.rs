//! The MJCF models: the arm matches its URDF, every name the code drives exists, every scene steps
//! under random control without a warning, and bad model input fails clearly.

use mujoco_rs::prelude::*;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

use vfm_core::Spin;
use vfm_twin::arm::ArmChain;
use vfm_twin::names::*;
use vfm_twin::reduced::ReducedParams;
use vfm_twin::scene::{load_scene, ModelSource, SceneKind};
use vfm_twin::{Grip, ObjectKind, ParamsFile, Twin, TwinConfig, TwinError};

fn id(model: &MjModel, kind: MjtObjBase, name: &str) -> usize {
    model
        .name_to_id(kind, name)
        .unwrap_or_else(|| panic!("model has no {kind:?} `{name}`"))
}

#[test]
fn mjcf_arm_chain_matches_the_urdf() {
    let chain = ArmChain::gen3();
    let scene = load_scene(&ModelSource::Embedded, SceneKind::Full, ObjectKind::Disk).unwrap();
    let model = &scene.model;
    let bodies = [
        "shoulder_link",
        "half_arm_1_link",
        "half_arm_2_link",
        "forearm_link",
        "spherical_wrist_1_link",
        "spherical_wrist_2_link",
        "bracelet_link",
    ];
    for (joint, body) in chain.joints.iter().zip(bodies) {
        let b = id(model, MjtObjBase::mjOBJ_BODY, body);
        let pos = Vector3::from(model.body_pos()[b]);
        assert!(
            (pos - joint.origin.translation.vector).norm() < 1e-6,
            "{body} offset {pos:?} vs URDF {:?}",
            joint.origin.translation
        );
        let q = model.body_quat()[b];
        let mj = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        assert!(
            mj.angle_to(&joint.origin.rotation) < 1e-4,
            "{body} orientation differs from URDF {}",
            joint.name
        );
        let j = id(model, MjtObjBase::mjOBJ_JOINT, &joint.name);
        let axis = Vector3::from(model.jnt_axis()[j]);
        assert!((axis - joint.axis).norm() < 1e-9, "{} axis", joint.name);
        match joint.limit_rad {
            Some((lo, hi)) => {
                assert!(model.jnt_limited()[j], "{} must be limited", joint.name);
                let r = model.jnt_range()[j];
                assert!(
                    (r[0] - lo).abs() < 1e-4 && (r[1] - hi).abs() < 1e-4,
                    "{} range {r:?} vs URDF ({lo}, {hi})",
                    joint.name
                );
            }
            None => assert!(
                !model.jnt_limited()[j],
                "{} is continuous in the URDF",
                joint.name
            ),
        }
        assert!(
            (model.body_mass()[b] - joint.child_mass_kg).abs() < 1e-9,
            "{body} mass"
        );
    }
    let flange = id(model, MjtObjBase::mjOBJ_BODY, "end_effector_link");
    let pos = Vector3::from(model.body_pos()[flange]);
    assert!(
        (pos - chain.flange.translation.vector).norm() < 1e-6,
        "flange offset"
    );
}

#[test]
fn urdf_forward_kinematics_agrees_with_mujoco() {
    let chain = ArmChain::gen3();
    let scene = load_scene(&ModelSource::Embedded, SceneKind::Full, ObjectKind::Disk).unwrap();
    let mut data = MjData::new(scene.model);
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    for _ in 0..5 {
        let q: [f64; 7] = std::array::from_fn(|_| rng.gen_range(-1.2..1.2));
        for (i, name) in ARM_JOINTS.iter().enumerate() {
            let adr = data.model().jnt_qposadr()[id(data.model(), MjtObjBase::mjOBJ_JOINT, name)]
                as usize;
            data.qpos_mut()[adr] = q[i];
        }
        data.forward();
        let site = id(data.model(), MjtObjBase::mjOBJ_SITE, "flange");
        let base = id(data.model(), MjtObjBase::mjOBJ_BODY, "base_link");
        let mj = Vector3::from(data.site_xpos()[site]) - Vector3::from(data.xpos()[base]);
        let urdf = chain.flange_pose(&q).translation.vector;
        assert!(
            (mj - urdf).norm() < 1e-6,
            "flange at {mj:?} (MuJoCo) vs {urdf:?} (URDF)"
        );
    }
}

#[test]
fn level_pose_points_the_gripper_horizontally_with_the_vfm_below() {
    let chain = ArmChain::gen3();
    let pose = chain.flange_pose(&vfm_twin::arm::LEVEL_POSE_RAD);
    let r = pose.rotation.to_rotation_matrix();
    let approach = r.matrix().column(2);
    let closing = r.matrix().column(0);
    assert!(
        approach.z.abs() < 1e-6 && approach.x > 0.999,
        "approach axis {approach:?}"
    );
    assert!(
        closing.z < -0.999,
        "the VFM finger (+x of the gripper) points down: {closing:?}"
    );
}

#[test]
fn every_name_the_code_drives_exists_in_the_scenes() {
    for scene in [SceneKind::Full, SceneKind::Finger] {
        let model = load_scene(&ModelSource::Embedded, scene, ObjectKind::Disk)
            .unwrap()
            .model;
        let mut joints = vec![
            STEER_MOTOR_JOINT,
            STEER_SHAFT_JOINT,
            SLEEVE_TWIST_JOINT,
            ERM_JOINT,
        ];
        joints.extend(PAD_JOINTS);
        joints.extend(OBJECT_JOINTS);
        let mut actuators = vec![STEER_ACTUATOR, ERM_ACTUATOR, SLEEVE_ACTUATOR];
        if scene == SceneKind::Full {
            joints.extend(ARM_JOINTS);
            joints.extend(GRIPPER_JOINTS);
            actuators.extend(ARM_JOINTS);
            actuators.push(GRIPPER_ACTUATOR);
            id(&model, MjtObjBase::mjOBJ_CAMERA, OVERHEAD_CAMERA);
        } else {
            joints.push(PASSIVE_OPENING);
            actuators.push(PASSIVE_OPENING);
        }
        for j in joints {
            id(&model, MjtObjBase::mjOBJ_JOINT, j);
        }
        for a in actuators {
            id(&model, MjtObjBase::mjOBJ_ACTUATOR, a);
        }
        for s in [
            FRAME_O_SITE,
            OBJECT_MARKER_SITE,
            OBJECT_MARKER_GEOM,
            REFERENCE_MARKER_SITE,
        ] {
            id(&model, MjtObjBase::mjOBJ_SITE, s);
        }
        for g in [
            PAD_GEOM,
            BALL_GEOM,
            OBJECT_COLLISION_GEOM,
            OBJECT_MARKER_GEOM,
            REFERENCE_MARKER_GEOM,
        ] {
            id(&model, MjtObjBase::mjOBJ_GEOM, g);
        }
        for b in [OBJECT_BODY, SLEEVE_TIP_BODY, STEER_SHAFT_BODY] {
            id(&model, MjtObjBase::mjOBJ_BODY, b);
        }
        id(&model, MjtObjBase::mjOBJ_PAIR, PAD_OBJECT_PAIR);
    }
}

#[test]
fn objects_carry_the_thesis_mass_and_thickness() {
    for object in ObjectKind::ALL {
        let model = load_scene(&ModelSource::Embedded, SceneKind::Finger, object)
            .unwrap()
            .model;
        let body = id(&model, MjtObjBase::mjOBJ_BODY, OBJECT_BODY);
        let (thickness_mm, mass_g) = object.thesis_thickness_mm_and_mass_g();
        assert!(
            (model.body_mass()[body] * 1e3 - mass_g).abs() < 1e-6,
            "{object} mass"
        );
        let geom = id(&model, MjtObjBase::mjOBJ_GEOM, OBJECT_COLLISION_GEOM);
        let half = model.geom_size()[geom][2];
        assert!(
            (2.0 * half * 1e3 - thickness_mm).abs() < 1e-6,
            "{object} thickness"
        );
    }
}

/// Every scene and object steps 1 s under random actuator commands with no MuJoCo warning and no
/// NaN.
#[test]
fn every_scene_steps_one_second_under_random_control_without_warnings() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(42);
    for scene in [SceneKind::Finger, SceneKind::Full] {
        let objects: &[ObjectKind] = if scene == SceneKind::Full {
            &[ObjectKind::Disk, ObjectKind::Ruler]
        } else {
            &ObjectKind::ALL
        };
        for &object in objects {
            let config = vfm_twin::TwinConfig {
                scene,
                object,
                ..Default::default()
            };
            let mut twin =
                vfm_twin::Twin::new(config).unwrap_or_else(|e| panic!("{scene:?}/{object}: {e}"));
            let home: Vec<f64> = twin.data().ctrl().to_vec();
            let ranges: Vec<[f64; 2]> = twin.model().actuator_ctrlrange().to_vec();
            let limited: Vec<bool> = twin.model().actuator_ctrllimited().to_vec();
            for _ in 0..20 {
                // new random commands every 50 ms: within ctrlrange where one is set, near home
                // otherwise
                for (i, ctrl) in twin.data_mut().ctrl_mut().iter_mut().enumerate() {
                    *ctrl = if limited[i] {
                        rng.gen_range(ranges[i][0]..=ranges[i][1])
                    } else {
                        home[i] + rng.gen_range(-0.2..0.2)
                    };
                }
                let steps = twin.steps_for(0.05);
                match twin.step_n(steps) {
                    Ok(()) => {}
                    // Random grip and steering can push the object out of the grasp: physics, not a
                    // fault.
                    Err(TwinError::ObjectLost { .. }) => break,
                    Err(e) => panic!("{scene:?}/{object}: {e}"),
                }
            }
        }
    }
}

#[test]
fn malformed_mjcf_is_reported_with_the_file_that_failed() {
    let dir = tempdir();
    crate::util::copy_models(&dir);
    std::fs::write(
        dir.join("vfm/vfm_finger.xml"),
        "<mujoco><body name=\"vfm_mount\"><geom type=\"sphere\"",
    )
    .unwrap();
    match load_scene(
        &ModelSource::Dir(dir.clone()),
        SceneKind::Finger,
        ObjectKind::Disk,
    ) {
        Err(TwinError::ModelCompile { scene, reason }) => {
            assert_eq!(scene, "finger_scene.xml");
            assert!(!reason.is_empty());
        }
        Err(other) => panic!("expected a compile error, got {other}"),
        Ok(_) => panic!("a truncated MJCF file compiled"),
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn params_file_of_another_version_is_refused() {
    let dir = tempdir();
    crate::util::copy_models(&dir);
    let text = std::fs::read_to_string(dir.join("vfm/params.json"))
        .unwrap()
        .replace("\"version\": 4", "\"version\": 99");
    std::fs::write(dir.join("vfm/params.json"), text).unwrap();
    let error = load_scene(
        &ModelSource::Dir(dir.clone()),
        SceneKind::Finger,
        ObjectKind::Disk,
    )
    .err()
    .expect("refused");
    assert!(error.to_string().contains("version 99"), "{error}");
    std::fs::remove_dir_all(dir).ok();
}

/// Older files are refused for their version, not read with fields missing: version 1 (friction
/// only) and version 2 (no fig. 5.5 grips).
#[test]
fn older_params_files_are_refused() {
    let mut v1 = shipped_params();
    v1["version"] = 1.into();
    v1.as_object_mut().unwrap().remove("mechanism");
    let error = load_scene(&with_params(&v1), SceneKind::Finger, ObjectKind::Disk)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        error.contains("version 1") && error.contains("reads versions 3 and 4"),
        "{error}"
    );
    let mut v2 = shipped_params();
    v2["version"] = 2.into();
    for field in ["inclination_low_grip_n", "inclination_high_grip_n"] {
        v2["mechanism"].as_object_mut().unwrap().remove(field);
    }
    let error = load_scene(&with_params(&v2), SceneKind::Finger, ObjectKind::Disk)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        error.contains("version 2") && error.contains("reads versions 3 and 4"),
        "{error}"
    );
}

/// The shipped set is the calibrated one (params.json v4): the mechanism the MJCF always carried,
/// the fig. 5.5 grips `vfm calibrate` fitted, and each value's source; the set before calibration
/// stays as `--params uncalibrated`.
#[test]
fn shipped_params_file_is_the_calibrated_set_and_reaches_the_model() {
    let file = ParamsFile::embedded();
    let m = &file.mechanism;
    let mut expected = [
        ("erm_eccentric_mass_kg", 0.0003),
        ("erm_arm_m", 0.00075),
        ("plate_stiffness_n_m", 2e4),
        ("plate_damping_n_s_m", 0.5),
        ("sleeve_shear_stiffness_n_m", 2e4),
        ("sleeve_shear_damping_n_s_m", 0.5),
        ("sleeve_normal_stiffness_n_m", 1000.0),
        ("sleeve_normal_damping_n_s_m", 0.3),
        ("grip_preload_n", 0.5),
        ("inclination_low_grip_n", 0.3),
        ("inclination_high_grip_n", 1.0),
    ];
    let uncalibrated = ModelSource::Embedded
        .with_params_arg(std::path::Path::new("uncalibrated"))
        .unwrap();
    assert_eq!(
        ParamsFile::load(&uncalibrated)
            .unwrap()
            .mechanism
            .named_values(),
        expected
    );
    for (name, value) in m.named_values() {
        if name.starts_with("inclination_") {
            continue;
        }
        assert_eq!(
            expected.iter().find(|(n, _)| *n == name).unwrap().1,
            value,
            "{name}"
        );
    }
    for (field, sourced) in [
        ("inclination_low_grip_n", &m.inclination_low_grip_n),
        ("inclination_high_grip_n", &m.inclination_high_grip_n),
    ] {
        assert!(
            sourced.source.contains("vfm calibrate") && sourced.value < 0.5,
            "{field}: {sourced:?}"
        );
        expected.iter_mut().find(|(n, _)| *n == field).unwrap().1 = sourced.value;
    }
    assert_eq!(m.named_values(), expected);
    let calibrated_friction: Vec<&str> = file
        .objects
        .iter()
        .filter(|(_, c)| c.source.starts_with("calibrated by `vfm calibrate`"))
        .map(|(name, _)| name.as_str())
        .collect();
    for object in ["utility_knife", "id_card", "paper_sheet", "paperboard"] {
        assert!(
            calibrated_friction.contains(&object),
            "{object} not calibrated"
        );
    }
    for (name, value) in [
        ("erm_eccentric_mass_kg", &m.erm_eccentric_mass_kg),
        ("grip_preload_n", &m.grip_preload_n),
    ] {
        assert!(!value.source.trim().is_empty(), "{name} has no source");
    }

    for scene in [SceneKind::Finger, SceneKind::Full] {
        let model = load_scene(&ModelSource::Embedded, scene, ObjectKind::Disk)
            .unwrap()
            .model;
        let rotor = id(&model, MjtObjBase::mjOBJ_BODY, ERM_ROTOR_BODY);
        assert_eq!(model.body_mass()[rotor], 0.0003, "{scene:?}");
        assert_eq!(model.body_ipos()[rotor], [0.00075, 0.0, 0.0], "{scene:?}");
        for (joint, k, c) in [(PAD_JOINTS[0], 2e4, 0.5), (PAD_JOINTS[1], 2e4, 0.5)] {
            let j = id(&model, MjtObjBase::mjOBJ_JOINT, joint);
            assert_eq!(model.jnt_stiffness()[j], k, "{joint}");
            assert_eq!(
                model.dof_damping()[model.jnt_dofadr()[j] as usize],
                c,
                "{joint}"
            );
        }
        let sleeve = id(&model, MjtObjBase::mjOBJ_ACTUATOR, SLEEVE_ACTUATOR);
        assert_eq!(model.actuator_gainprm()[sleeve][0], 1000.0);
        assert_eq!(model.actuator_biasprm()[sleeve][..3], [0.0, -1000.0, -0.3]);
    }

    let reduced = ReducedParams::from_model(&ModelSource::Embedded, ObjectKind::Disk).unwrap();
    assert_eq!(reduced.erm_mass_kg, 0.0003);
    assert_eq!(reduced.erm_arm_m, 0.00075);
    assert_eq!(
        (reduced.plate_stiffness_n_m, reduced.plate_damping_n_s_m),
        (2e4, 0.5)
    );
    assert_eq!(
        (reduced.sleeve_stiffness_n_m, reduced.sleeve_damping_n_s_m),
        (1000.0, 0.3)
    );
    assert_eq!(TwinConfig::default().grip, Grip::Force { newtons: 0.5 });
}

/// The ERM's force is m l ω²: doubling the eccentric mass in the file must raise the swing of the
/// pad's normal force accordingly. The pad still leaves the object each cycle (the force peaks are
/// impacts, not a sine), so the swing is not exactly proportional: x2.2 at 1.5 N of grip.
#[test]
fn doubling_the_erm_mass_in_the_params_file_raises_the_pad_force_swing() {
    let swing = |source: ModelSource| {
        let config = TwinConfig {
            scene: SceneKind::Finger,
            grip: Grip::Force { newtons: 1.5 },
            models: source,
            ..TwinConfig::default()
        };
        let mut twin = Twin::new(config).unwrap();
        twin.set_erm(200.0, Spin::Ccw);
        let spin_up = twin.steps_for(0.15);
        twin.step_n(spin_up).unwrap();
        let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
        let window = twin.steps_for(0.03);
        twin.step_n_observed(window, |t| {
            let f = t.pad_normal_force_n();
            low = low.min(f);
            high = high.max(f);
        })
        .unwrap();
        high - low
    };
    let shipped = swing(ModelSource::Embedded);
    let mut doubled = shipped_params();
    let mass = &mut doubled["mechanism"]["erm_eccentric_mass_kg"]["value"];
    *mass = (mass.as_f64().unwrap() * 2.0).into();
    let heavier = swing(with_params(&doubled));
    let ratio = heavier / shipped;
    assert!(
        (1.6..3.0).contains(&ratio),
        "pad force swing {shipped:.3} N -> {heavier:.3} N (x{ratio:.2}) with twice the ERM mass"
    );
}

#[test]
fn invalid_mechanism_values_are_refused_naming_the_field() {
    let cases: [(&str, serde_json::Value, &str); 4] = [
        (
            "plate_stiffness_n_m",
            serde_json::json!(-2e4),
            "mechanism.plate_stiffness_n_m must be finite and > 0",
        ),
        (
            "erm_arm_m",
            serde_json::json!(0.0),
            "mechanism.erm_arm_m must be finite and > 0",
        ),
        (
            "sleeve_normal_damping_n_s_m",
            serde_json::json!("0.3"),
            "mechanism.sleeve_normal_damping_n_s_m",
        ),
        (
            "grip_preload_n",
            serde_json::json!(null),
            "mechanism.grip_preload_n",
        ),
    ];
    for (field, value, message) in cases {
        let mut params = shipped_params();
        params["mechanism"][field]["value"] = value;
        let error = load_scene(&with_params(&params), SceneKind::Finger, ObjectKind::Disk)
            .err()
            .expect("refused")
            .to_string();
        assert!(error.contains(message), "{field}: {error}");
    }
    let mut missing = shipped_params();
    missing["mechanism"]
        .as_object_mut()
        .unwrap()
        .remove("erm_eccentric_mass_kg");
    let error = ParamsFile::parse(&missing.to_string())
        .unwrap_err()
        .to_string();
    assert!(error.contains("erm_eccentric_mass_kg"), "{error}");
    let mut unknown = shipped_params();
    unknown["mechanism"]["erm_mass_g"] = serde_json::json!({"value": 0.3, "source": "a typo"});
    let error = ParamsFile::parse(&unknown.to_string())
        .unwrap_err()
        .to_string();
    assert!(error.contains("erm_mass_g"), "{error}");
}

/// The parameter file the binary ships, as JSON to edit.
fn shipped_params() -> serde_json::Value {
    serde_json::from_str(&ModelSource::Embedded.read("vfm/params.json").unwrap()).unwrap()
}

fn with_params(params: &serde_json::Value) -> ModelSource {
    ModelSource::WithParams {
        base: Box::new(ModelSource::Embedded),
        params_json: params.to_string(),
        path: None,
    }
}

#[test]
fn unknown_object_names_the_known_ones() {
    let error = "spoon".parse::<ObjectKind>().unwrap_err().to_string();
    assert!(
        error.contains("spoon") && error.contains("utility_knife"),
        "{error}"
    );
    assert_eq!(
        "utility knife".parse::<ObjectKind>().unwrap(),
        ObjectKind::UtilityKnife
    );
}

fn tempdir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "vfm-test-{}-{}",
        std::process::id(),
        rand::random::<u64>()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
