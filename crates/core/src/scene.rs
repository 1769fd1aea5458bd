//! The rig's 3-D geometry as plain data, for viewers: bodies in a kinematic tree, each with its
//! shapes. A backend that has a model (the twin) fills it in; the viewer never sees the backend.

use serde::{Deserialize, Serialize};

use crate::Pose3;

/// A shape, sized as MuJoCo sizes its geoms (half sizes, m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum GeomShape {
    Box {
        half_m: [f64; 3],
    },
    /// A plane's half sizes; 0 means unbounded.
    Plane {
        half_m: [f64; 2],
    },
    Sphere {
        radius_m: f64,
    },
    Ellipsoid {
        half_m: [f64; 3],
    },
    /// Centred, along its local z.
    Capsule {
        radius_m: f64,
        half_length_m: f64,
    },
    /// Centred, along its local z.
    Cylinder {
        radius_m: f64,
        half_length_m: f64,
    },
}

/// One body of the kinematic tree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneBody {
    /// A name safe for entity paths, unique among its siblings.
    pub name: String,
    /// Index of the parent body in [`SceneGeometry::bodies`] (`None`: the world).
    pub parent: Option<usize>,
    /// Whether it moves relative to its parent (it has joints or is mocap);
    /// [`crate::WorldView::body_poses`] has one pose per moving body, in body order.
    pub moving: bool,
    /// Its pose relative to its parent at rest (what a fixed body keeps).
    pub offset: Pose3,
}

/// One visible shape, fixed to a body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneGeom {
    /// Index of its body in [`SceneGeometry::bodies`] (`None`: fixed to the world).
    pub body: Option<usize>,
    pub name: String,
    pub shape: GeomShape,
    pub rgba: [u8; 4],
    /// Its pose relative to its body.
    pub offset: Pose3,
}

/// The static part of a rig's scene, logged once.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SceneGeometry {
    /// Parents come before their children.
    pub bodies: Vec<SceneBody>,
    pub geoms: Vec<SceneGeom>,
}

impl SceneGeometry {
    /// The bodies that move, in order: the bodies [`crate::WorldView::body_poses`] reports.
    pub fn moving_bodies(&self) -> impl Iterator<Item = usize> + '_ {
        self.bodies
            .iter()
            .enumerate()
            .filter(|(_, b)| b.moving)
            .map(|(i, _)| i)
    }
}
