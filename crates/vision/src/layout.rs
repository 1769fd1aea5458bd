//! Where the markers are: the reference marker fixed relative to frame O and each object's marker
//! board (several markers of known ids and poses on the object), with their printed sizes. The twin
//! builds it from the model; the real rig reads it from a JSON file.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::markers;
use super::VisionError;

/// Version of the layout file format.
pub const LAYOUT_VERSION: u32 = 2;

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

/// One marker printed on an object (a member of the object's marker board).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectMarker {
    pub id: i32,
    /// Printed side of the black square (mm).
    pub size_mm: f64,
    /// Marker centre in the object's frame (m, the object's origin = its centre of mass).
    pub offset_m: [f64; 2],
    /// Angle from the object's x to the marker's x (rad).
    pub yaw_rad: f64,
}

impl ObjectMarker {
    /// The marker's corners in the object's frame (m), in OpenCV's order (top-left, top-right,
    /// bottom-right, bottom-left of the marker's own x right, y up).
    pub fn corners_m(&self) -> [[f64; 2]; 4] {
        let h = self.size_mm * 1e-3 / 2.0;
        let (s, c) = self.yaw_rad.sin_cos();
        [(-h, h), (h, h), (h, -h), (-h, -h)].map(|(a, b)| {
            [
                self.offset_m[0] + c * a - s * b,
                self.offset_m[1] + s * a + c * b,
            ]
        })
    }
}

/// An object and its marker board: several markers of known ids and poses, so that the gripper's
/// fingers never hide them all.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObjectBoard {
    /// Object name (`disk`, `ruler`, ...).
    pub object: String,
    pub markers: Vec<ObjectMarker>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoardEntry {
    object: String,
    markers: Vec<ObjectMarker>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SingleEntry {
    object: String,
    id: i32,
    size_mm: f64,
    offset_m: [f64; 2],
    yaw_rad: f64,
}

/// An object entry as read: a board (version 2) or one marker (version 1 files).
#[derive(Deserialize)]
#[serde(untagged)]
enum ObjectEntry {
    Board(BoardEntry),
    Single(SingleEntry),
}

impl<'de> Deserialize<'de> for ObjectBoard {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(match ObjectEntry::deserialize(d)? {
            ObjectEntry::Board(BoardEntry { object, markers }) => Self { object, markers },
            ObjectEntry::Single(SingleEntry {
                object,
                id,
                size_mm,
                offset_m,
                yaw_rad,
            }) => Self {
                object,
                markers: vec![ObjectMarker {
                    id,
                    size_mm,
                    offset_m,
                    yaw_rad,
                }],
            },
        })
    }
}

/// The whole set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkerLayout {
    /// 2 (version 1 files, one marker per object, are read too).
    pub version: u32,
    /// Always `DICT_4X4_50`.
    pub dictionary: String,
    pub reference: ReferenceMarker,
    pub objects: Vec<ObjectBoard>,
}

impl MarkerLayout {
    pub fn object(&self, name: &str) -> Option<&ObjectBoard> {
        self.objects.iter().find(|o| o.object == name)
    }

    pub fn validate(&self) -> Result<(), String> {
        if !(1..=LAYOUT_VERSION).contains(&self.version) {
            return Err(format!(
                "version {} (this build reads versions 1 to {LAYOUT_VERSION})",
                self.version
            ));
        }
        if self.dictionary != markers::DICTIONARY_NAME {
            return Err(format!(
                "dictionary {} (only {} is supported)",
                self.dictionary,
                markers::DICTIONARY_NAME
            ));
        }
        let mut ids = vec![self.reference.id];
        for o in &self.objects {
            if o.markers.is_empty() {
                return Err(format!("object {} has no marker", o.object));
            }
            for m in &o.markers {
                if ids.contains(&m.id) {
                    return Err(format!("marker id {} is used twice", m.id));
                }
                ids.push(m.id);
            }
        }
        let all = std::iter::once((self.reference.id, self.reference.size_mm)).chain(
            self.objects
                .iter()
                .flat_map(|o| o.markers.iter().map(|m| (m.id, m.size_mm))),
        );
        for (id, size) in all {
            if !(0..50).contains(&id) {
                return Err(format!(
                    "marker id {id} is not in {}",
                    markers::DICTIONARY_NAME
                ));
            }
            if !(size.is_finite() && size > 0.0) {
                return Err(format!("marker {id} has size {size} mm"));
            }
        }
        Ok(())
    }

    pub fn load(path: &Path) -> Result<Self, VisionError> {
        let text = std::fs::read_to_string(path).map_err(|e| VisionError::Read {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        let parse = |reason: String| VisionError::Parse {
            path: path.to_path_buf(),
            what: "marker layout file",
            reason,
        };
        let layout: Self = serde_json::from_str(&text).map_err(|e| parse(e.to_string()))?;
        layout.validate().map_err(parse)?;
        Ok(layout)
    }
}
