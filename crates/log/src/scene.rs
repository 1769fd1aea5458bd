//! A rig's 3-D geometry (`vfm_core::SceneGeometry`) as Rerun entities: one entity per body, nested
//! as the kinematic tree, with its geoms as Rerun primitives (static), and the moving bodies'
//! transforms over time. It knows no simulator: the twin fills in the geometry, this draws it.

use vfm_core::{GeomShape, Pose3, SceneGeometry};

use super::paths;
use super::Recorder;

/// A floor plane of size 0 (unbounded in MuJoCo) is drawn this big (half size, m).
const INFINITE_PLANE_HALF_M: f32 = 0.75;

/// Entity path of every body, in body order, following the kinematic tree under `world`.
pub fn body_entity_paths(scene: &SceneGeometry) -> Vec<String> {
    let mut out: Vec<String> = Vec::with_capacity(scene.bodies.len());
    for body in &scene.bodies {
        // Parents come before their children.
        let parent = body.parent.map_or(paths::WORLD, |p| out[p].as_str());
        let path = format!("{parent}/{}", body.name);
        out.push(path);
    }
    out
}

/// Entity paths of the bodies that move relative to their parent, in body order: one temporal row
/// each per [`Recorder::log_body_poses`]. The other bodies get one static transform.
pub fn moving_body_paths(scene: &SceneGeometry) -> Vec<String> {
    let all = body_entity_paths(scene);
    scene.moving_bodies().map(|b| all[b].clone()).collect()
}

/// Entity paths of the geoms [`Recorder::log_scene_static`] draws, in order.
pub fn geom_entity_paths(scene: &SceneGeometry) -> Vec<String> {
    let bodies = body_entity_paths(scene);
    scene
        .geoms
        .iter()
        .map(|g| {
            format!(
                "{}/geoms/{}",
                g.body.map_or(paths::WORLD, |b| bodies[b].as_str()),
                g.name
            )
        })
        .collect()
}

/// The bodies the 3-D views focus on, by MJCF name: the gripper (both fingers hang below it) with
/// the object for the grasp view; the object, the VFM's pad and the passive finger's ball mount for
/// the object plane's close-up.
const GRASP_ROOTS: [&str; 2] = ["gripper_base", "object"];
const PLANE_ROOTS: [&str; 3] = ["object", "vfm_pad", "passive_mount"];

/// Where the 3-D views look in this scene. Without a gripper (the finger-only scene) the whole rig
/// is the grasp: every top-level body, not the floor.
pub fn focus_of(scene: &SceneGeometry) -> super::blueprint::Focus {
    let all = body_entity_paths(scene);
    let find = |names: &[&str]| -> Vec<String> {
        names
            .iter()
            .filter_map(|n| scene.bodies.iter().position(|b| b.name == *n))
            .map(|b| all[b].clone())
            .collect()
    };
    let mut grasp = find(&GRASP_ROOTS);
    if !scene.bodies.iter().any(|b| b.name == GRASP_ROOTS[0]) {
        grasp = scene
            .bodies
            .iter()
            .zip(&all)
            .filter(|(b, _)| b.parent.is_none())
            .map(|(_, p)| p.clone())
            .collect();
    }
    super::blueprint::Focus {
        grasp,
        plane: find(&PLANE_ROOTS),
    }
}

pub(crate) fn transform(pose: &Pose3) -> rerun::Transform3D {
    let [w, x, y, z] = pose.quaternion_wxyz();
    let t = pose.translation_m;
    rerun::Transform3D::from_translation_rotation(
        [t[0] as f32, t[1] as f32, t[2] as f32],
        rerun::Quaternion::from_xyzw([x as f32, y as f32, z as f32, w as f32]),
    )
}

impl Recorder {
    /// The rig's geometry, once per recording: every body's entity (fixed bodies get their static
    /// transform), and under each body its geoms as boxes, spheres, ellipsoids, capsules, cylinders
    /// and planes (static). Remembers the moving bodies for [`Recorder::log_body_poses`].
    pub fn log_scene_static(&mut self, scene: &SceneGeometry) {
        let all = body_entity_paths(scene);
        let moving: Vec<rerun::EntityPath> = scene
            .moving_bodies()
            .map(|b| rerun::EntityPath::from(all[b].as_str()))
            .collect();
        self.moving_bodies = Some(std::sync::Arc::new(moving));
        let Some(rec) = self.stream().cloned() else {
            return;
        };
        // Now that the scene is known, the 3-D views are narrowed to the grasp.
        if let Some(layout) = self.layout.filter(|l| l.scene) {
            let focus = focus_of(scene);
            let sent = super::blueprint::blueprint(self.clock, layout, Some(&focus)).send(
                &rec,
                rerun::blueprint::BlueprintActivation {
                    make_active: true,
                    make_default: true,
                },
            );
            self.record(sent);
        }
        for (body, path) in scene.bodies.iter().zip(&all) {
            if !body.moving {
                self.record(rec.log_static(path.as_str(), &transform(&body.offset)));
            }
        }
        for (geom, path) in scene.geoms.iter().zip(geom_entity_paths(scene)) {
            let [r, g, b, a] = geom.rgba;
            let color = rerun::Color::from_unmultiplied_rgba(r, g, b, a);
            let shape: Box<dyn rerun::AsComponents> = match geom.shape {
                GeomShape::Box { half_m } => Box::new(
                    rerun::Boxes3D::from_half_sizes([half_m.map(|v| v as f32)])
                        .with_colors([color])
                        .with_fill_mode(rerun::FillMode::Solid),
                ),
                GeomShape::Plane { half_m } => {
                    let half = |v: f64| {
                        if v > 0.0 {
                            v as f32
                        } else {
                            INFINITE_PLANE_HALF_M
                        }
                    };
                    Box::new(
                        rerun::Boxes3D::from_half_sizes([[half(half_m[0]), half(half_m[1]), 1e-4]])
                            .with_colors([color])
                            .with_fill_mode(rerun::FillMode::Solid),
                    )
                }
                GeomShape::Sphere { radius_m } => Box::new(
                    rerun::Ellipsoids3D::from_radii([radius_m as f32])
                        .with_colors([color])
                        .with_fill_mode(rerun::FillMode::Solid),
                ),
                GeomShape::Ellipsoid { half_m } => Box::new(
                    rerun::Ellipsoids3D::from_half_sizes([half_m.map(|v| v as f32)])
                        .with_colors([color])
                        .with_fill_mode(rerun::FillMode::Solid),
                ),
                // MuJoCo: centred, half-length along z. Rerun: from the origin along +z.
                GeomShape::Capsule {
                    radius_m,
                    half_length_m,
                } => Box::new(
                    rerun::Capsules3D::from_lengths_and_radii(
                        [2.0 * half_length_m as f32],
                        [radius_m as f32],
                    )
                    .with_translations([[0.0, 0.0, -half_length_m as f32]])
                    .with_colors([color]),
                ),
                GeomShape::Cylinder {
                    radius_m,
                    half_length_m,
                } => Box::new(
                    rerun::Cylinders3D::from_lengths_and_radii(
                        [2.0 * half_length_m as f32],
                        [radius_m as f32],
                    )
                    .with_colors([color])
                    .with_fill_mode(rerun::FillMode::Solid),
                ),
            };
            let offset = transform(&geom.offset);
            self.record(rec.log_static(
                path.as_str(),
                &[&offset as &dyn rerun::AsComponents, shape.as_ref()],
            ));
        }
    }

    /// The transforms of the bodies that move, each relative to its parent body (so the tree
    /// composes them), in the order of the scene given to [`Recorder::log_scene_static`]. One row
    /// per moving body.
    pub fn log_body_poses(&mut self, poses: &[Pose3]) {
        let Some(rec) = self.stream().cloned() else {
            return;
        };
        let Some(paths) = self.moving_bodies.clone() else {
            return;
        };
        for (path, pose) in paths.iter().zip(poses) {
            self.record(rec.log(path.clone(), &transform(pose)));
        }
    }
}
