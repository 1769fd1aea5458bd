//! Where the markers are: the reference marker fixed relative to frame O and one marker per object,
//! with their printed sizes. The twin builds it from the model; the real rig reads it from a JSON file.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::markers;
use super::VisionError;

/// Version of the layout file format.
pub const LAYOUT_VERSION: u32 = 1;

/// The reference marker: rigid with frame O's in-plane pose (on the passive finger's back, whose
/// in-plane position over O is fixed by the parallel gripper; its height over O changes with the
/// object's thickness, which drops out of the planar pose).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceMarker {
    pub id: i32,
    /// Printed side of the black square (mm).
    pub size_mm: f64,
    /// Marker centre projected on frame O's plane (m, in O).
    pub position_o_m: [f64; 2],
    /// Angle from O's x to the marker's x (rad); its normal is O's z.
    pub yaw_o_rad: f64,
    /// Height of the marker's face over the object markers' plane (m): fixed by the design (the
    /// flag is flush with the roller-ball housing, whose ball rides on the object's top face).
    pub height_above_object_m: f64,
}

/// A marker printed on an object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectMarker {
    /// Object name (`disk`, `ruler`, ...).
    pub object: String,
    pub id: i32,
    /// Printed side of the black square (mm).
    pub size_mm: f64,
    /// Marker centre in the object's frame (m, the object's origin = its centre of mass).
    pub offset_m: [f64; 2],
    /// Angle from the object's x to the marker's x (rad).
    pub yaw_rad: f64,
}

/// The whole set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkerLayout {
    pub version: u32,
    /// Always `DICT_4X4_50`.
    pub dictionary: String,
    pub reference: ReferenceMarker,
    pub objects: Vec<ObjectMarker>,
}

impl MarkerLayout {
    pub fn object(&self, name: &str) -> Option<&ObjectMarker> {
        self.objects.iter().find(|o| o.object == name)
    }

    pub fn validate(&self) -> Result<(), String> {
        if self.version != LAYOUT_VERSION {
            return Err(format!("version {} (this build reads version {LAYOUT_VERSION})", self.version));
        }
        if self.dictionary != markers::DICTIONARY_NAME {
            return Err(format!("dictionary {} (only {} is supported)", self.dictionary, markers::DICTIONARY_NAME));
        }
        let mut ids = vec![self.reference.id];
        for o in &self.objects {
            if ids.contains(&o.id) {
                return Err(format!("marker id {} is used twice", o.id));
            }
            ids.push(o.id);
        }
        for (id, size) in std::iter::once((self.reference.id, self.reference.size_mm)).chain(self.objects.iter().map(|o| (o.id, o.size_mm))) {
            if !(0..50).contains(&id) {
                return Err(format!("marker id {id} is not in {}", markers::DICTIONARY_NAME));
            }
            if !(size.is_finite() && size > 0.0) {
                return Err(format!("marker {id} has size {size} mm"));
            }
        }
        Ok(())
    }

    pub fn load(path: &Path) -> Result<Self, VisionError> {
        let text = std::fs::read_to_string(path).map_err(|e| VisionError::Read { path: path.to_path_buf(), reason: e.to_string() })?;
        let parse = |reason: String| VisionError::Parse { path: path.to_path_buf(), what: "marker layout file", reason };
        let layout: Self = serde_json::from_str(&text).map_err(|e| parse(e.to_string()))?;
        layout.validate().map_err(parse)?;
        Ok(layout)
    }
}
