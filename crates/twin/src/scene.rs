//! Loading the MJCF scenes: the embedded model files (or a user's copy of `models/`) go into
//! MuJoCo's virtual file system together with the generated `object.xml` and `object_contacts.xml`
//! for the chosen object, so one set of files serves every object without copies. The mechanism's
//! values from `vfm/params.json` are then written into the compiled model (`super::params`).

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_auxiliary::MjVfs;
use std::path::{Path, PathBuf};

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
    fn root_file(self) -> &'static str {
        match self {
            SceneKind::Full => "scene.xml",
            SceneKind::Finger => "finger_scene.xml",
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

/// Compiles a scene for one object.
pub fn load_scene(
    source: &ModelSource,
    kind: SceneKind,
    object: ObjectKind,
) -> Result<LoadedScene, TwinError> {
    let params_file = ParamsFile::load(source)?;
    let params = ObjectParams {
        kind: object,
        contact: params_file.contact(object)?,
    };
    let mut vfs = MjVfs::new();
    // Where MuJoCo reads from disk it wants real paths; in the VFS it resolves includes relative to
    // the root file.
    let root = Path::new("models");
    for (relative, _) in MODEL_FILES {
        if relative.ends_with(".json") {
            continue;
        }
        let text = source.read(relative)?;
        add_file(&mut vfs, &root.join(relative), text.as_bytes())?;
    }
    for (relative, _) in MODEL_ASSETS {
        let bytes = source.read_bytes(relative)?;
        add_file(&mut vfs, &root.join(relative), &bytes)?;
    }
    let object_xml = source.read(&format!("objects/{}.xml", object.file_stem()))?;
    add_file(&mut vfs, &root.join("object.xml"), object_xml.as_bytes())?;
    add_file(
        &mut vfs,
        &root.join("object_contacts.xml"),
        params.contacts_xml().as_bytes(),
    )?;
    let root_file = root.join(kind.root_file());
    let mut model =
        Box::new(
            MjModel::from_xml_vfs(&root_file, &vfs).map_err(|e| TwinError::ModelCompile {
                scene: kind.root_file().to_string(),
                reason: format!("{e:?}"),
            })?,
        );
    // The MJCF leaves the mechanism's values to the parameter file: write them into the compiled
    // model.
    params_file.mechanism.apply(&mut model)?;
    Ok(LoadedScene {
        model,
        kind,
        object: params,
        mechanism: params_file.mechanism,
    })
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
