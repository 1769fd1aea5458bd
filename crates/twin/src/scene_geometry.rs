//! The MuJoCo model as plain geometry for viewers (`vfm_core::SceneGeometry`): one body per MuJoCo
//! body, nested as the kinematic tree, with its visible geoms; and the moving bodies' poses now.

use mujoco_rs::prelude::*;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use vfm_core::{GeomShape, Pose3, SceneBody, SceneGeom, SceneGeometry};

/// A name safe for entity paths: MuJoCo's own, or `body_N` / `geom_N` where it has none.
fn entity_name(name: Option<&str>, kind: &str, id: usize) -> String {
    match name.filter(|n| !n.is_empty()) {
        Some(n) => n
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect(),
        None => format!("{kind}_{id}"),
    }
}

fn rgba(model: &MjModel, geom: usize) -> Option<[u8; 4]> {
    let mat = model.geom_matid()[geom];
    let rgba = if mat >= 0 {
        model.mat_rgba()[mat as usize]
    } else {
        model.geom_rgba()[geom]
    };
    if rgba[3] <= 0.0 {
        return None; // invisible in MuJoCo too
    }
    let c = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    Some([c(rgba[0]), c(rgba[1]), c(rgba[2]), c(rgba[3])])
}

fn shape(kind: MjtGeomBase, s: [f64; 3]) -> Option<GeomShape> {
    Some(match kind {
        MjtGeomBase::mjGEOM_BOX => GeomShape::Box { half_m: s },
        MjtGeomBase::mjGEOM_PLANE => GeomShape::Plane {
            half_m: [s[0], s[1]],
        },
        MjtGeomBase::mjGEOM_SPHERE => GeomShape::Sphere { radius_m: s[0] },
        MjtGeomBase::mjGEOM_ELLIPSOID => GeomShape::Ellipsoid { half_m: s },
        MjtGeomBase::mjGEOM_CAPSULE => GeomShape::Capsule {
            radius_m: s[0],
            half_length_m: s[1],
        },
        MjtGeomBase::mjGEOM_CYLINDER => GeomShape::Cylinder {
            radius_m: s[0],
            half_length_m: s[1],
        },
        // Meshes and height fields are not drawn (the VFM models have none).
        _ => return None,
    })
}

/// Bodies that move relative to their parent (they have joints or are mocap bodies).
fn moving(model: &MjModel, body: usize) -> bool {
    model.body_jntnum()[body] > 0 || model.body_mocapid()[body] >= 0
}

/// The model's bodies (the world body 0 left out: it is the viewer's root) and visible geoms.
#[allow(clippy::needless_range_loop)] // ids index several MuJoCo arrays at once
pub fn scene_geometry(model: &MjModel) -> SceneGeometry {
    let nbody = model.ffi().nbody as usize;
    let parents = model.body_parentid();
    // SceneGeometry index = MuJoCo body id − 1 (MuJoCo orders parents before children).
    let bodies = (1..nbody)
        .map(|b| SceneBody {
            name: entity_name(model.id_to_name(MjtObjBase::mjOBJ_BODY, b), "body", b),
            parent: (parents[b] > 0).then(|| parents[b] as usize - 1),
            moving: moving(model, b),
            offset: Pose3::from_quaternion(model.body_pos()[b], model.body_quat()[b]),
        })
        .collect();
    let mut geoms = Vec::new();
    // Unnamed geoms are numbered within their body (`<body>/geoms/geom0`, ...): stable when other
    // bodies gain or lose geoms.
    let mut unnamed_in_body = vec![0usize; model.ffi().nbody as usize];
    for g in 0..model.ffi().ngeom as usize {
        let body = model.geom_bodyid()[g] as usize;
        let (Some(rgba), Some(shape)) = (
            rgba(model, g),
            shape(model.geom_type()[g], model.geom_size()[g]),
        ) else {
            continue;
        };
        let name = match model
            .id_to_name(MjtObjBase::mjOBJ_GEOM, g)
            .filter(|n| !n.is_empty())
        {
            Some(n) => entity_name(Some(n), "geom", g),
            None => {
                unnamed_in_body[body] += 1;
                format!("geom{}", unnamed_in_body[body] - 1)
            }
        };
        geoms.push(SceneGeom {
            body: body.checked_sub(1),
            name,
            shape,
            rgba,
            offset: Pose3::from_quaternion(model.geom_pos()[g], model.geom_quat()[g]),
        });
    }
    SceneGeometry { bodies, geoms }
}

fn quat(wxyz: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(wxyz[0], wxyz[1], wxyz[2], wxyz[3]))
}

/// The pose of every moving body relative to its parent now, in body order (what
/// `vfm_core::WorldView::body_poses` holds for [`scene_geometry`]'s bodies).
pub fn body_poses<M: mujoco_rs::wrappers::mj_model::traits::ModelType>(
    data: &MjData<M>,
) -> Vec<Pose3> {
    let model = data.model();
    let parents = model.body_parentid();
    let (xpos, xquat) = (data.xpos(), data.xquat());
    (1..model.ffi().nbody as usize)
        .filter(|&b| moving(model, b))
        .map(|body| {
            let parent = parents[body] as usize;
            let inv = quat(xquat[parent]).inverse();
            let t = inv * (Vector3::from(xpos[body]) - Vector3::from(xpos[parent]));
            let r = inv * quat(xquat[body]);
            let q = r.quaternion();
            Pose3::from_quaternion([t.x, t.y, t.z], [q.w, q.i, q.j, q.k])
        })
        .collect()
}
