//! The MuJoCo model as Rerun entities: one entity per body, nested as the kinematic tree, with its geoms as Rerun
//! primitives (static), and the moving bodies' transforms over time.

use mujoco_rs::prelude::*;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::paths;
use super::Recorder;

/// A floor plane of size 0 (infinite in MuJoCo) is drawn this big (half size, m).
const INFINITE_PLANE_HALF_M: f32 = 0.75;

/// Entity path of every body, indexed by body id (`world` for body 0), following the kinematic tree.
#[allow(clippy::needless_range_loop)] // ids index several MuJoCo arrays at once
pub fn body_entity_paths(model: &MjModel) -> Vec<String> {
    let nbody = model.ffi().nbody as usize;
    let parents = model.body_parentid();
    let mut out: Vec<String> = Vec::with_capacity(nbody);
    for body in 0..nbody {
        if body == 0 {
            out.push(paths::WORLD.to_string());
            continue;
        }
        // MuJoCo orders bodies so that a parent always comes before its children.
        let parent = parents[body] as usize;
        let name = entity_name(model.id_to_name(MjtObjBase::mjOBJ_BODY, body), "body", body);
        out.push(format!("{}/{}", out[parent], name));
    }
    out
}

/// Entity paths of the bodies that move relative to their parent (they have joints or are mocap bodies), in id
/// order: one temporal row each per [`Recorder::log_twin_bodies`]. The other bodies get one static transform.
pub fn moving_body_paths(model: &MjModel) -> Vec<String> {
    let all = body_entity_paths(model);
    moving_bodies(model).into_iter().map(|b| all[b].clone()).collect()
}

/// Entity paths of the geoms [`Recorder::log_twin_scene_static`] draws (visible, of a drawable type), in id order.
pub fn geom_entity_paths(model: &MjModel) -> Vec<String> {
    let bodies = body_entity_paths(model);
    (0..model.ffi().ngeom as usize)
        .filter(|&g| color(model, g).is_some() && drawable(model.geom_type()[g]))
        .map(|g| geom_path(model, &bodies, g))
        .collect()
}

fn drawable(kind: MjtGeomBase) -> bool {
    matches!(
        kind,
        MjtGeomBase::mjGEOM_BOX
            | MjtGeomBase::mjGEOM_PLANE
            | MjtGeomBase::mjGEOM_SPHERE
            | MjtGeomBase::mjGEOM_ELLIPSOID
            | MjtGeomBase::mjGEOM_CAPSULE
            | MjtGeomBase::mjGEOM_CYLINDER
    )
}

fn geom_path(model: &MjModel, bodies: &[String], geom: usize) -> String {
    let body = model.geom_bodyid()[geom] as usize;
    let name = entity_name(model.id_to_name(MjtObjBase::mjOBJ_GEOM, geom), "geom", geom);
    format!("{}/geoms/{name}", bodies[body])
}

/// Bodies that move relative to their parent, in id order.
pub(crate) fn moving_bodies(model: &MjModel) -> Vec<usize> {
    let jntnum = model.body_jntnum();
    let mocap = model.body_mocapid();
    (1..model.ffi().nbody as usize).filter(|&b| jntnum[b] > 0 || mocap[b] >= 0).collect()
}

fn entity_name(name: Option<&str>, kind: &str, id: usize) -> String {
    match name.filter(|n| !n.is_empty()) {
        Some(n) => n.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' || c == '-' { c } else { '_' }).collect(),
        None => format!("{kind}_{id}"),
    }
}

fn quat(wxyz: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(wxyz[0], wxyz[1], wxyz[2], wxyz[3]))
}

fn transform(translation: Vector3<f64>, rotation: UnitQuaternion<f64>) -> rerun::Transform3D {
    let q = rotation.quaternion();
    rerun::Transform3D::from_translation_rotation(
        [translation.x as f32, translation.y as f32, translation.z as f32],
        rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]),
    )
}

fn color(model: &MjModel, geom: usize) -> Option<rerun::Color> {
    let mat = model.geom_matid()[geom];
    let rgba = if mat >= 0 { model.mat_rgba()[mat as usize] } else { model.geom_rgba()[geom] };
    if rgba[3] <= 0.0 {
        return None; // invisible in MuJoCo too
    }
    let c = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    Some(rerun::Color::from_unmultiplied_rgba(c(rgba[0]), c(rgba[1]), c(rgba[2]), c(rgba[3])))
}

impl Recorder {
    /// Parsed once: parsing a deep path string on every log call was a visible share of the logging cost.
    fn body_paths(&mut self, model: &MjModel) -> std::sync::Arc<Vec<(usize, rerun::EntityPath)>> {
        if let Some(cached) = &self.moving_bodies {
            return cached.clone();
        }
        let all = body_entity_paths(model);
        let moving: Vec<(usize, rerun::EntityPath)> =
            moving_bodies(model).into_iter().map(|b| (b, rerun::EntityPath::from(all[b].as_str()))).collect();
        let moving = std::sync::Arc::new(moving);
        self.moving_bodies = Some(moving.clone());
        moving
    }

    /// The model's geometry, once per recording: every body's entity (fixed bodies get their static transform),
    /// and under each body its geoms as boxes, spheres, ellipsoids, capsules, cylinders and planes (static).
    /// Meshes and height fields are not drawn (the VFM models have none).
    #[allow(clippy::needless_range_loop)] // geom ids index several MuJoCo arrays at once
    pub fn log_twin_scene_static(&mut self, model: &MjModel) {
        let Some(rec) = self.stream().cloned() else { return };
        let bodies = body_entity_paths(model);
        let moving = moving_bodies(model);
        for (body, path) in bodies.iter().enumerate().skip(1) {
            if !moving.contains(&body) {
                let offset = transform(Vector3::from(model.body_pos()[body]), quat(model.body_quat()[body]));
                self.record(rec.log_static(path.as_str(), &offset));
            }
        }
        let sizes = model.geom_size();
        for geom in 0..model.ffi().ngeom as usize {
            let Some(color) = color(model, geom) else { continue };
            let path = geom_path(model, &bodies, geom);
            let s = sizes[geom].map(|v| v as f32);
            let shape: Box<dyn rerun::AsComponents> = match model.geom_type()[geom] {
                MjtGeomBase::mjGEOM_BOX => Box::new(
                    rerun::Boxes3D::from_half_sizes([[s[0], s[1], s[2]]]).with_colors([color]).with_fill_mode(rerun::FillMode::Solid),
                ),
                MjtGeomBase::mjGEOM_PLANE => {
                    let half = |v: f32| if v > 0.0 { v } else { INFINITE_PLANE_HALF_M };
                    Box::new(
                        rerun::Boxes3D::from_half_sizes([[half(s[0]), half(s[1]), 1e-4]])
                            .with_colors([color])
                            .with_fill_mode(rerun::FillMode::Solid),
                    )
                }
                MjtGeomBase::mjGEOM_SPHERE => Box::new(
                    rerun::Ellipsoids3D::from_radii([s[0]]).with_colors([color]).with_fill_mode(rerun::FillMode::Solid),
                ),
                MjtGeomBase::mjGEOM_ELLIPSOID => Box::new(
                    rerun::Ellipsoids3D::from_half_sizes([[s[0], s[1], s[2]]])
                        .with_colors([color])
                        .with_fill_mode(rerun::FillMode::Solid),
                ),
                // MuJoCo: centred, half-length size[1] along z. Rerun: from the origin along +z.
                MjtGeomBase::mjGEOM_CAPSULE => Box::new(
                    rerun::Capsules3D::from_lengths_and_radii([2.0 * s[1]], [s[0]])
                        .with_translations([[0.0, 0.0, -s[1]]])
                        .with_colors([color]),
                ),
                MjtGeomBase::mjGEOM_CYLINDER => Box::new(
                    rerun::Cylinders3D::from_lengths_and_radii([2.0 * s[1]], [s[0]])
                        .with_colors([color])
                        .with_fill_mode(rerun::FillMode::Solid),
                ),
                _ => continue,
            };
            let offset = transform(Vector3::from(model.geom_pos()[geom]), quat(model.geom_quat()[geom]));
            self.record(rec.log_static(path.as_str(), &[&offset as &dyn rerun::AsComponents, shape.as_ref()]));
        }
    }

    /// The transforms of the bodies that move, each relative to its parent body (so the tree composes them).
    /// Log it at the run loop's rate (30 Hz): it is one row per moving body (21 in the full scene).
    pub fn log_twin_bodies<M: mujoco_rs::wrappers::mj_model::traits::ModelType>(&mut self, data: &MjData<M>) {
        let Some(rec) = self.stream().cloned() else { return };
        let model = data.model();
        let paths = self.body_paths(model);
        let parents = model.body_parentid();
        let (xpos, xquat) = (data.xpos(), data.xquat());
        for &(body, ref path) in paths.iter() {
            let parent = parents[body] as usize;
            let parent_q = quat(xquat[parent]);
            let inv = parent_q.inverse();
            let t = inv * (Vector3::from(xpos[body]) - Vector3::from(xpos[parent]));
            let r = inv * quat(xquat[body]);
            self.record(rec.log(path.clone(), &transform(t, r)));
        }
    }
}
