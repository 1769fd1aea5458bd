//! The thesis' objects (the PLA disk of §5.3 and the six everyday objects of Table 5.3) and their
//! contact contact parameters from `models/vfm/params.json` (`super::params`).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::TwinError;

/// One of the objects the thesis manipulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectKind {
    Disk,
    UtilityKnife,
    Ruler,
    IdCard,
    PaperSheet,
    Paperboard,
    Cardboard,
}

impl ObjectKind {
    pub const ALL: [ObjectKind; 7] = [
        ObjectKind::Disk,
        ObjectKind::UtilityKnife,
        ObjectKind::Ruler,
        ObjectKind::IdCard,
        ObjectKind::PaperSheet,
        ObjectKind::Paperboard,
        ObjectKind::Cardboard,
    ];

    /// The name used on the command line and in files (`objects/<name>.xml`).
    pub fn file_stem(self) -> &'static str {
        match self {
            ObjectKind::Disk => "disk",
            ObjectKind::UtilityKnife => "utility_knife",
            ObjectKind::Ruler => "ruler",
            ObjectKind::IdCard => "id_card",
            ObjectKind::PaperSheet => "paper_sheet",
            ObjectKind::Paperboard => "paperboard",
            ObjectKind::Cardboard => "cardboard",
        }
    }

    /// Thickness (mm) and mass (g) as the thesis reports them (§5.3, Table 5.3).
    pub fn thesis_thickness_mm_and_mass_g(self) -> (f64, f64) {
        match self {
            ObjectKind::Disk => (2.0, 14.84),
            ObjectKind::UtilityKnife => (0.2, 4.68),
            ObjectKind::Ruler => (0.2, 10.43),
            ObjectKind::IdCard => (0.6, 3.77),
            ObjectKind::PaperSheet => (0.05, 0.71),
            ObjectKind::Paperboard => (0.1, 1.00),
            ObjectKind::Cardboard => (3.8, 3.1),
        }
    }

    pub fn thickness_m(self) -> f64 {
        self.thesis_thickness_mm_and_mass_g().0 * 1e-3
    }
}

impl fmt::Display for ObjectKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.file_stem())
    }
}

impl FromStr for ObjectKind {
    type Err = TwinError;
    fn from_str(name: &str) -> Result<Self, TwinError> {
        let wanted = name.trim().to_ascii_lowercase().replace(['-', ' '], "_");
        ObjectKind::ALL
            .into_iter()
            .find(|o| o.file_stem() == wanted)
            .ok_or_else(|| TwinError::UnknownObject {
                name: name.to_string(),
                known: ObjectKind::ALL
                    .iter()
                    .map(|o| o.file_stem())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }
}

/// Contact parameters of the pad-object pair.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactParams {
    /// Coulomb friction coefficient between the TPU sleeve and the object.
    pub tangential: f64,
    /// Torsional friction length (m): the patch radius that resists spinning (thesis eq. 4.8).
    pub torsional_m: f64,
    /// Where the value came from.
    pub source: String,
}

/// An object with its contact parameters.
#[derive(Debug, Clone)]
pub struct ObjectParams {
    pub kind: ObjectKind,
    pub contact: ContactParams,
}

impl ObjectParams {
    /// The explicit contact pairs: stiff pad contact with torsional friction (condim 4: without it
    /// the object pivots on an incline), frictionless roller ball (condim 1).
    pub fn contacts_xml(&self) -> String {
        let mu = self.contact.tangential;
        let torsion = self.contact.torsional_m;
        // solref 1e-4 s and solimp 0.99: MuJoCo's default softness (0.02 s) gives x3-x10 wrong
        // drift speeds.
        let name = self.kind.file_stem();
        format!(
            r#"<!-- The pad's and the ball's contact pairs with the grasped object ({name}), generated from
     vfm/params.json (objects.{name}): the twin writes them for the object it grasps, and a test
     keeps the shipped models/grasped/object_contacts.xml equal to the shipped object's. -->
<mujoco>
  <contact>
    <pair name="pad_object" geom1="vfm_pad_contact" geom2="object_collision" condim="4"
          friction="{mu} {mu} {torsion} 0 0" solref="1e-4 1" solimp="0.99 0.99 0.001"/>
    <pair name="ball_object" geom1="passive_ball" geom2="object_collision" condim="1"
          solref="1e-4 1" solimp="0.99 0.99 0.001"/>
  </contact>
</mujoco>
"#
        )
    }
}
