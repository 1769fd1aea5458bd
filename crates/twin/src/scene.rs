//! Loading the MJCF scenes: the embedded model files (or a user's copy of `models/`) go into
//! MuJoCo's virtual file system. `models/grasped/` holds the grasped object as shipped (the disk,
//! so the scenes open as they are in MuJoCo's own tools); the loader replaces those files with the
//! chosen object's, so one set of files serves every object without copies. The mechanism's values
//! from the parameter file are written into the parsed model before it is compiled
//! (`super::params`), so a `--params` file overrides what the MJCF ships.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_auxiliary::MjVfs;
use std::path::{Path, PathBuf};

use super::names::ARM_JOINTS;
use super::objects::{ObjectKind, ObjectParams};
use super::params::{MechanismParams, ParamsFile};
use super::TwinError;

/// The model files the scenes are built from, relative to `models/`.
const MODEL_FILES: &[(&str, &str)] = &[
    ("scene.xml", include_str!("../../../models/scene.xml")),
    (
        "finger_scene.xml",
        include_str!("../../../models/finger_scene.xml"),
    ),
    ("defaults.xml", include_str!("../../../models/defaults.xml")),
    (
        "materials.xml",
        include_str!("../../../models/materials.xml"),
    ),
    (
        "kinova_gen3/gen3.xml",
        include_str!("../../../models/kinova_gen3/gen3.xml"),
    ),
    (
        "kinova_gen3/gen3_actuators.xml",
        include_str!("../../../models/kinova_gen3/gen3_actuators.xml"),
    ),
    (
        "robotiq_2f85/2f85.xml",
        include_str!("../../../models/robotiq_2f85/2f85.xml"),
    ),
    (
        "robotiq_2f85/2f85_actuators.xml",
        include_str!("../../../models/robotiq_2f85/2f85_actuators.xml"),
    ),
    (
        "vfm/vfm_finger.xml",
        include_str!("../../../models/vfm/vfm_finger.xml"),
    ),
    (
        "vfm/passive_finger.xml",
        include_str!("../../../models/vfm/passive_finger.xml"),
    ),
    (
        "vfm/vfm_actuators.xml",
        include_str!("../../../models/vfm/vfm_actuators.xml"),
    ),
    (
        "vfm/params.json",
        include_str!("../../../models/vfm/params.json"),
    ),
    (
        UNCALIBRATED_PARAMS_FILE,
        include_str!("../../../models/vfm/params-uncalibrated.json"),
    ),
    (
        GRASPED_OBJECT_FILE,
        include_str!("../../../models/grasped/object.xml"),
    ),
    (
        GRASPED_CONTACTS_FILE,
        include_str!("../../../models/grasped/object_contacts.xml"),
    ),
    (
        "grasped/scene_key.xml",
        include_str!("../../../models/grasped/scene_key.xml"),
    ),
    (
        "grasped/finger_scene_key.xml",
        include_str!("../../../models/grasped/finger_scene_key.xml"),
    ),
    (
        "objects/disk.xml",
        include_str!("../../../models/objects/disk.xml"),
    ),
    (
        "objects/utility_knife.xml",
        include_str!("../../../models/objects/utility_knife.xml"),
    ),
    (
        "objects/ruler.xml",
        include_str!("../../../models/objects/ruler.xml"),
    ),
    (
        "objects/id_card.xml",
        include_str!("../../../models/objects/id_card.xml"),
    ),
    (
        "objects/paper_sheet.xml",
        include_str!("../../../models/objects/paper_sheet.xml"),
    ),
    (
        "objects/paperboard.xml",
        include_str!("../../../models/objects/paperboard.xml"),
    ),
    (
        "objects/cardboard.xml",
        include_str!("../../../models/objects/cardboard.xml"),
    ),
];

/// The object the shipped `models/grasped/` files hold: the scenes open with it in MuJoCo's tools.
pub const SHIPPED_OBJECT: ObjectKind = ObjectKind::Disk;
/// The grasped object's body (an include of `objects/<name>.xml`), its contact pairs with the pad
/// and the ball (generated from the parameter file), relative to `models/`.
pub const GRASPED_OBJECT_FILE: &str = "grasped/object.xml";
pub const GRASPED_CONTACTS_FILE: &str = "grasped/object_contacts.xml";
/// A keyframe file with no key (MuJoCo refuses an include with nothing in it).
pub const NO_KEYFRAME: &str = "<mujoco><keyframe/></mujoco>\n";
/// The parameter set before `vfm calibrate` (`--params uncalibrated`), relative to `models/`.
pub const UNCALIBRATED_PARAMS_FILE: &str = "vfm/params-uncalibrated.json";
/// The name `--params` takes for [`UNCALIBRATED_PARAMS_FILE`].
pub const UNCALIBRATED_PARAMS_NAME: &str = "uncalibrated";

/// Binary assets (textures), relative to `models/`: the ArUco labels written by `vfm make-markers`.
pub const MODEL_ASSETS: &[(&str, &[u8])] = &[
    (
        "assets/aruco_4x4_50_id0.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id0.png"),
    ),
    (
        "assets/aruco_4x4_50_id9.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id9.png"),
    ),
    (
        "assets/aruco_4x4_50_id10.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id10.png"),
    ),
    (
        "assets/aruco_4x4_50_id11.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id11.png"),
    ),
    (
        "assets/aruco_4x4_50_id12.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id12.png"),
    ),
    (
        "assets/aruco_4x4_50_id13.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id13.png"),
    ),
    (
        "assets/aruco_4x4_50_id14.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id14.png"),
    ),
    (
        "assets/aruco_4x4_50_id15.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id15.png"),
    ),
    (
        "assets/aruco_4x4_50_id16.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id16.png"),
    ),
    (
        "assets/aruco_4x4_50_id17.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id17.png"),
    ),
    (
        "assets/aruco_4x4_50_id18.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id18.png"),
    ),
    (
        "assets/aruco_4x4_50_id19.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id19.png"),
    ),
    (
        "assets/aruco_4x4_50_id20.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id20.png"),
    ),
    (
        "assets/aruco_4x4_50_id21.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id21.png"),
    ),
    (
        "assets/aruco_4x4_50_id22.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id22.png"),
    ),
    (
        "assets/aruco_4x4_50_id23.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id23.png"),
    ),
    (
        "assets/aruco_4x4_50_id24.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id24.png"),
    ),
    (
        "assets/aruco_4x4_50_id25.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id25.png"),
    ),
    (
        "assets/aruco_4x4_50_id26.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id26.png"),
    ),
    (
        "assets/aruco_4x4_50_id27.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id27.png"),
    ),
    (
        "assets/aruco_4x4_50_id28.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id28.png"),
    ),
    (
        "assets/aruco_4x4_50_id29.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id29.png"),
    ),
    (
        "assets/aruco_4x4_50_id30.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id30.png"),
    ),
    (
        "assets/aruco_4x4_50_id31.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id31.png"),
    ),
    (
        "assets/aruco_4x4_50_id32.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id32.png"),
    ),
    (
        "assets/aruco_4x4_50_id33.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id33.png"),
    ),
    (
        "assets/aruco_4x4_50_id34.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id34.png"),
    ),
    (
        "assets/aruco_4x4_50_id35.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id35.png"),
    ),
    (
        "assets/aruco_4x4_50_id36.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id36.png"),
    ),
    (
        "assets/aruco_4x4_50_id37.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id37.png"),
    ),
    (
        "assets/aruco_4x4_50_id38.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id38.png"),
    ),
    (
        "assets/aruco_4x4_50_id39.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id39.png"),
    ),
    (
        "assets/aruco_4x4_50_id40.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id40.png"),
    ),
    (
        "assets/aruco_4x4_50_id41.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id41.png"),
    ),
    (
        "assets/aruco_4x4_50_id42.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id42.png"),
    ),
    (
        "assets/aruco_4x4_50_id43.png",
        include_bytes!("../../../models/assets/aruco_4x4_50_id43.png"),
    ),
];

/// The Gen3 description, shipped as URDF too: the one source of truth for the arm's chain.
pub const GEN3_URDF: &str = include_str!("../../../models/kinova_gen3/gen3.urdf");

/// Which scene to build.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "snake_case")]
pub enum SceneKind {
    /// Gen3 arm + 2F-85 gripper + VFM + passive finger + object + overhead camera.
    Full,
    /// The VFM and the passive finger on fixed fixtures + object (no arm, no gripper).
    Finger,
}

impl SceneKind {
    /// The scene's root file, relative to `models/`.
    pub fn root_file(self) -> &'static str {
        match self {
            SceneKind::Full => "scene.xml",
            SceneKind::Finger => "finger_scene.xml",
        }
    }

    /// The scene's keyframe file, relative to `models/`: the `vfm sim` start for the grasped object
    /// (`super::keyframe`).
    pub fn keyframe_file(self) -> &'static str {
        match self {
            SceneKind::Full => "grasped/scene_key.xml",
            SceneKind::Finger => "grasped/finger_scene_key.xml",
        }
    }
}

/// Where the model files come from.
#[derive(Debug, Clone, Default)]
pub enum ModelSource {
    /// The files compiled into the binary (the default scene needs nothing on disk).
    #[default]
    Embedded,
    /// A directory laid out like the repository's `models/`.
    Dir(PathBuf),
    /// Another source with its `vfm/params.json` replaced (a calibrated parameter file, `--params`;
    /// `path`, where it was read from, names it in errors).
    WithParams {
        base: Box<ModelSource>,
        params_json: String,
        path: Option<PathBuf>,
    },
}

impl ModelSource {
    /// This source with the parameter file `--params` names: a path, or `uncalibrated` for the
    /// set before `vfm calibrate` (a file of that name wins).
    pub fn with_params_arg(self, path: &Path) -> Result<Self, TwinError> {
        if path == Path::new(UNCALIBRATED_PARAMS_NAME) && !path.exists() {
            let params_json = self.read(UNCALIBRATED_PARAMS_FILE)?;
            return Ok(ModelSource::WithParams {
                base: Box::new(self),
                params_json,
                path: Some(PathBuf::from(format!("models/{UNCALIBRATED_PARAMS_FILE}"))),
            });
        }
        self.with_params_file(path)
    }

    /// This source with the parameter file read from `path` instead.
    pub fn with_params_file(self, path: &Path) -> Result<Self, TwinError> {
        let params_json = std::fs::read_to_string(path).map_err(|e| TwinError::ModelFile {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Ok(ModelSource::WithParams {
            base: Box::new(self),
            params_json,
            path: Some(path.to_path_buf()),
        })
    }

    /// How errors name this source's parameter file: the `--params` path, else `vfm/params.json`.
    pub fn params_file_name(&self) -> String {
        match self {
            ModelSource::WithParams {
                path: Some(path), ..
            } => path.display().to_string(),
            _ => "vfm/params.json".to_string(),
        }
    }

    /// Reads one binary asset (a texture) by its path relative to `models/`.
    pub fn read_bytes(&self, relative: &str) -> Result<Vec<u8>, TwinError> {
        match self {
            ModelSource::Embedded => MODEL_ASSETS
                .iter()
                .find(|(name, _)| *name == relative)
                .map(|(_, bytes)| bytes.to_vec())
                .ok_or_else(|| TwinError::ModelFile {
                    path: PathBuf::from(relative),
                    reason: "not an embedded asset".into(),
                }),
            ModelSource::Dir(dir) => {
                let path = dir.join(relative);
                std::fs::read(&path).map_err(|e| TwinError::ModelFile {
                    path,
                    reason: e.to_string(),
                })
            }
            ModelSource::WithParams { base, .. } => base.read_bytes(relative),
        }
    }
}

impl ModelSource {
    /// Reads one model file by its path relative to `models/`.
    pub fn read(&self, relative: &str) -> Result<String, TwinError> {
        match self {
            ModelSource::Embedded => MODEL_FILES
                .iter()
                .find(|(name, _)| *name == relative)
                .map(|(_, text)| text.to_string())
                .ok_or_else(|| TwinError::ModelFile {
                    path: PathBuf::from(relative),
                    reason: "not an embedded model file".into(),
                }),
            ModelSource::Dir(dir) => {
                let path = dir.join(relative);
                std::fs::read_to_string(&path).map_err(|e| TwinError::ModelFile {
                    path,
                    reason: e.to_string(),
                })
            }
            ModelSource::WithParams { params_json, .. } if relative == "vfm/params.json" => {
                Ok(params_json.clone())
            }
            ModelSource::WithParams { base, .. } => base.read(relative),
        }
    }
}

/// A compiled scene and what it was built from.
pub struct LoadedScene {
    pub model: Box<MjModel>,
    pub kind: SceneKind,
    pub object: ObjectParams,
    /// The mechanism written into `model` from the parameter file.
    pub mechanism: MechanismParams,
}

/// A scene parsed but not compiled, with the files it was parsed from: what the twin compiles and
/// what `vfm export-model` saves.
pub struct ParsedScene {
    /// The model as parsed, with the parameter file's mechanism written in.
    pub spec: MjSpec,
    /// The files it was parsed from (the textures are read from here when it compiles).
    pub vfs: MjVfs,
    pub kind: SceneKind,
    pub object: ObjectParams,
    pub mechanism: MechanismParams,
}

impl ParsedScene {
    /// Compiles the model, keeping the spec (MuJoCo saves only a compiled spec as XML).
    pub fn compile_model(&mut self) -> Result<MjModel, TwinError> {
        self.spec
            .compile_with_vfs(&self.vfs)
            .map_err(|e| compile_error(self.kind, e))
    }

    /// Welds the Gen3 at the joint angles `joint_rad` (the full scene): each arm body takes its
    /// joint's rotation into its own frame, and the joints and their servos are deleted. The
    /// bodies' frames come from the scene compiled as it is, so the pose is MuJoCo's own.
    pub fn fix_arm_at(&mut self, joint_rad: &[f64; 7]) -> Result<(), TwinError> {
        use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};
        let model = self.compile_model()?;
        let mut frames = Vec::with_capacity(7);
        let mut welded_bodies = Vec::with_capacity(7);
        for (name, &q) in ARM_JOINTS.iter().zip(joint_rad) {
            let missing =
                || TwinError::InvalidSetting(format!("the scene has no arm joint `{name}`"));
            let joint = model
                .name_to_id(MjtObjBase::mjOBJ_JOINT, name)
                .ok_or_else(missing)?;
            let body = model.jnt_bodyid()[joint] as usize;
            // the joints sit at their bodies' origins (a joint elsewhere would also move the body)
            if model.jnt_pos()[joint].iter().any(|c| c.abs() > 1e-12) {
                return Err(TwinError::InvalidSetting(format!(
                    "arm joint `{name}` is off its body's origin: cannot weld it"
                )));
            }
            let [w, x, y, z] = model.body_quat()[body];
            let frame = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
                * UnitQuaternion::from_axis_angle(
                    &Unit::new_normalize(Vector3::from(model.jnt_axis()[joint])),
                    q,
                );
            let body_name = model
                .id_to_name(MjtObjBase::mjOBJ_BODY, body)
                .ok_or_else(missing)?
                .to_string();
            frames.push((name, body_name, model.body_pos()[body], frame));
            welded_bodies.push(body);
        }
        for (joint, body_name, pos, frame) in frames {
            let body = self
                .spec
                .body_mut(&body_name)
                .ok_or_else(|| TwinError::InvalidSetting(format!("no body `{body_name}`")))?;
            *body.pos_mut() = pos;
            let q = frame.quaternion();
            *body.quat_mut() = [q.w, q.i, q.j, q.k];
            body.alt_mut().switch_quat();
            // SAFETY: each element is deleted once, and no handle of the spec is held across.
            unsafe {
                self.spec
                    .joint_mut(joint)
                    .ok_or_else(|| TwinError::InvalidSetting(format!("no joint `{joint}`")))?
                    .delete()
            }
            .map_err(|e| TwinError::InvalidSetting(format!("deleting joint `{joint}`: {e:?}")))?;
            if let Some(servo) = self.spec.actuator_mut(joint) {
                // SAFETY: as above.
                unsafe { servo.delete() }.map_err(|e| {
                    TwinError::InvalidSetting(format!("deleting servo `{joint}`: {e:?}"))
                })?;
            }
        }
        // With its joints gone the arm is rigid on the world: fusing the jointless bodies into
        // their parents takes them out of every step's kinematics and inertia passes. Their
        // unnamed geoms are named after their bodies first, so that a viewer still tells the
        // links apart (`shoulder_link_geom0`) once they hang off the world.
        let fused: Vec<String> = (1..model.ffi().nbody as usize)
            .filter(|&b| model.body_jntnum()[b] == 0 || welded_bodies.contains(&b))
            .filter_map(|b| model.id_to_name(MjtObjBase::mjOBJ_BODY, b))
            .map(str::to_string)
            .collect();
        for body_name in fused {
            let Some(body) = self.spec.body_mut(&body_name) else {
                continue;
            };
            let mut unnamed = 0;
            for geom in body.geom_iter_mut(false) {
                if geom.name().is_empty() {
                    let name = format!("{body_name}_geom{unnamed}");
                    geom.set_name(&name).map_err(|e| {
                        TwinError::InvalidSetting(format!("naming geom `{name}`: {e:?}"))
                    })?;
                    unnamed += 1;
                }
            }
        }
        self.spec.compiler_mut().set_fusestatic(true);
        Ok(())
    }

    /// Compiles the model.
    pub fn compile(mut self) -> Result<LoadedScene, TwinError> {
        let model = self.compile_model()?;
        Ok(LoadedScene {
            model: Box::new(model),
            kind: self.kind,
            object: self.object,
            mechanism: self.mechanism,
        })
    }
}

/// The grasped object's files for `object` (its body and its contact pairs), relative to
/// `models/`: what `models/grasped/` ships for [`SHIPPED_OBJECT`].
pub fn grasped_files(
    source: &ModelSource,
    object: &ObjectParams,
) -> Result<[(&'static str, String); 2], TwinError> {
    let object_xml = source.read(&format!("objects/{}.xml", object.kind.file_stem()))?;
    Ok([
        (GRASPED_OBJECT_FILE, object_xml),
        (GRASPED_CONTACTS_FILE, object.contacts_xml()),
    ])
}

/// Parses a scene for one object. `keyframe` replaces the scene's keyframe file (`None`: no
/// keyframe; the shipped one holds the shipped object's state, which another object's twin must
/// not carry).
pub fn parse_scene(
    source: &ModelSource,
    kind: SceneKind,
    object: ObjectKind,
    keyframe: Option<&str>,
) -> Result<ParsedScene, TwinError> {
    let params_file = ParamsFile::load(source)?;
    let params = ObjectParams {
        kind: object,
        contact: params_file.contact(object)?,
    };
    let mut vfs = MjVfs::new();
    // Where MuJoCo reads from disk it wants real paths; in the VFS it resolves includes relative to
    // the root file.
    let root = Path::new("models");
    let grasped = grasped_files(source, &params)?;
    for (relative, _) in MODEL_FILES {
        if relative.ends_with(".json") || relative.starts_with("grasped/") {
            continue;
        }
        let text = source.read(relative)?;
        add_file(&mut vfs, &root.join(relative), text.as_bytes())?;
    }
    for (relative, text) in &grasped {
        add_file(&mut vfs, &root.join(relative), text.as_bytes())?;
    }
    for scene in [SceneKind::Full, SceneKind::Finger] {
        let text = if scene == kind {
            keyframe.unwrap_or(NO_KEYFRAME)
        } else {
            NO_KEYFRAME
        };
        add_file(&mut vfs, &root.join(scene.keyframe_file()), text.as_bytes())?;
    }
    for (relative, _) in MODEL_ASSETS {
        let bytes = source.read_bytes(relative)?;
        add_file(&mut vfs, &root.join(relative), &bytes)?;
    }
    let root_file = root.join(kind.root_file());
    let mut spec = MjSpec::from_xml_vfs(&root_file, &vfs).map_err(|e| compile_error(kind, e))?;
    params_file.mechanism.apply(&mut spec)?;
    Ok(ParsedScene {
        spec,
        vfs,
        kind,
        object: params,
        mechanism: params_file.mechanism,
    })
}

/// Compiles a scene for one object.
pub fn load_scene(
    source: &ModelSource,
    kind: SceneKind,
    object: ObjectKind,
) -> Result<LoadedScene, TwinError> {
    parse_scene(source, kind, object, None)?.compile()
}

fn compile_error(kind: SceneKind, error: mujoco_rs::error::MjEditError) -> TwinError {
    use mujoco_rs::error::MjEditError;
    let reason = match error {
        MjEditError::ParseFailed(reason) | MjEditError::CompileFailed(reason) => reason,
        other => format!("{other:?}"),
    };
    TwinError::ModelCompile {
        scene: kind.root_file().to_string(),
        reason,
    }
}

fn add_file(vfs: &mut MjVfs, path: &Path, bytes: &[u8]) -> Result<(), TwinError> {
    vfs.add_from_buffer(path, bytes)
        .map_err(|e| TwinError::ModelFile {
            path: path.to_path_buf(),
            reason: format!("{e:?}"),
        })
}

/// Where the object's marker sits in the object's frame (m): the point the thesis drove (Table
/// 5.3).
pub fn marker_offset_m(source: &ModelSource, object: ObjectKind) -> Result<[f64; 2], TwinError> {
    let scene = load_scene(source, SceneKind::Finger, object)?;
    let site = scene
        .model
        .name_to_id(MjtObjBase::mjOBJ_SITE, super::names::OBJECT_MARKER_SITE)
        .ok_or_else(|| TwinError::MissingName {
            kind: "site",
            name: super::names::OBJECT_MARKER_SITE.into(),
        })?;
    let p = scene.model.site_pos()[site];
    Ok([p[0], p[1]])
}

/// How far (m) the object's centre can go from O in any direction with the pad still on it, less a
/// 3 mm margin: the workspace the experiments draw goals and random steps in.
pub fn grasp_reach_m(source: &ModelSource, object: ObjectKind) -> Result<f64, TwinError> {
    let scene = load_scene(source, SceneKind::Finger, object)?;
    let geom = scene
        .model
        .name_to_id(MjtObjBase::mjOBJ_GEOM, super::names::OBJECT_COLLISION_GEOM)
        .ok_or_else(|| TwinError::MissingName {
            kind: "geom",
            name: super::names::OBJECT_COLLISION_GEOM.into(),
        })?;
    let half = scene.model.geom_size()[geom];
    Ok((half[0].min(half[1]) - 3e-3).max(1e-3))
}
