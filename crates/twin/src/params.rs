//! `models/vfm/params.json`: the twin's parameters the thesis does not state, each with its unit
//! and where it came from. The shipped MJCF carries the shipped file's values (a test keeps them
//! equal), so the model opens as it is in MuJoCo's own tools; a `--params` file overrides them:
//! `objects` becomes the generated contact pairs, `mechanism` is written into the parsed model by
//! [`MechanismParams::apply`] and gives the default grip preload.

use std::collections::BTreeMap;

use mujoco_rs::prelude::*;
use serde::{Deserialize, Serialize};

use super::names::{ERM_ROTOR_BODY, PAD_JOINTS, SLEEVE_ACTUATOR};
use super::objects::{ContactParams, ObjectKind};
use super::scene::ModelSource;
use super::TwinError;

/// Version of `models/vfm/params.json` this build writes (2: the `mechanism` section; 3: the fig.
/// 5.5 grips; 4: the calibrated set is the shipped one, the layout of 3).
pub const PARAMS_VERSION: u32 = 4;
/// Versions this build reads: 3 has 4's layout (a calibrated version-3 file reads as it is).
pub const READABLE_PARAMS_VERSIONS: [u32; 2] = [3, 4];

/// `models/vfm/params.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamsFile {
    pub version: u32,
    pub about: String,
    pub objects: BTreeMap<String, ContactParams>,
    pub mechanism: MechanismParams,
}

/// One value with where it came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sourced {
    pub value: f64,
    pub source: String,
}

/// The VFM's mechanism (SI units, named in each field).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MechanismParams {
    /// ERM eccentric mass (kg) and its distance from the rotor axis (m): F0 = m l ω².
    pub erm_eccentric_mass_kg: Sourced,
    pub erm_arm_m: Sourced,
    /// Bending plate along ξ (joint `vfm_pad_xi`): stiffness (N/m), damping (N s/m).
    pub plate_stiffness_n_m: Sourced,
    pub plate_damping_n_s_m: Sourced,
    /// TPU sleeve in shear along η (joint `vfm_pad_eta`).
    pub sleeve_shear_stiffness_n_m: Sourced,
    pub sleeve_shear_damping_n_s_m: Sourced,
    /// TPU sleeve's normal compliance along ζ (the spring of actuator `vfm_sleeve_preload`).
    pub sleeve_normal_stiffness_n_m: Sourced,
    pub sleeve_normal_damping_n_s_m: Sourced,
    /// Grip preload f_b (N) when none is asked for (`--grip-n`, `TwinConfig::default()`).
    pub grip_preload_n: Sourced,
    /// The low grip (N) of the fig. 5.5 protocol (up to 25°) and the higher grip used above it
    /// (`vfm experiment inclination`; `vfm calibrate` fits both to the slide and stop thresholds).
    pub inclination_low_grip_n: Sourced,
    pub inclination_high_grip_n: Sourced,
}

impl MechanismParams {
    /// Every value with its field name, in file order.
    pub fn named_values(&self) -> [(&'static str, f64); 11] {
        [
            ("erm_eccentric_mass_kg", self.erm_eccentric_mass_kg.value),
            ("erm_arm_m", self.erm_arm_m.value),
            ("plate_stiffness_n_m", self.plate_stiffness_n_m.value),
            ("plate_damping_n_s_m", self.plate_damping_n_s_m.value),
            (
                "sleeve_shear_stiffness_n_m",
                self.sleeve_shear_stiffness_n_m.value,
            ),
            (
                "sleeve_shear_damping_n_s_m",
                self.sleeve_shear_damping_n_s_m.value,
            ),
            (
                "sleeve_normal_stiffness_n_m",
                self.sleeve_normal_stiffness_n_m.value,
            ),
            (
                "sleeve_normal_damping_n_s_m",
                self.sleeve_normal_damping_n_s_m.value,
            ),
            ("grip_preload_n", self.grip_preload_n.value),
            ("inclination_low_grip_n", self.inclination_low_grip_n.value),
            (
                "inclination_high_grip_n",
                self.inclination_high_grip_n.value,
            ),
        ]
    }

    fn validate(&self, file_name: &str) -> Result<(), TwinError> {
        for (name, value) in self.named_values() {
            if !(value.is_finite() && value > 0.0) {
                return Err(TwinError::Params {
                    reason: format!(
                        "{file_name}: mechanism.{name} must be finite and > 0 (got {value})"
                    ),
                });
            }
        }
        Ok(())
    }

    /// The values the MJCF itself carries for the mechanism (the model as parsed, before
    /// [`Self::apply`]), named as in the file: the shipped MJCF must carry the shipped file's.
    /// The grips are run-time settings, not model values, and are not among them.
    pub fn mjcf_values(spec: &MjSpec) -> Result<[(&'static str, f64); 8], TwinError> {
        let rotor = spec
            .body(ERM_ROTOR_BODY)
            .ok_or_else(|| missing("body", ERM_ROTOR_BODY))?;
        let plate = spec
            .joint(PAD_JOINTS[0])
            .ok_or_else(|| missing("joint", PAD_JOINTS[0]))?;
        let shear = spec
            .joint(PAD_JOINTS[1])
            .ok_or_else(|| missing("joint", PAD_JOINTS[1]))?;
        let sleeve = spec
            .actuator(SLEEVE_ACTUATOR)
            .ok_or_else(|| missing("actuator", SLEEVE_ACTUATOR))?;
        let arm = rotor.ipos().iter().map(|c| c * c).sum::<f64>().sqrt();
        Ok([
            ("erm_eccentric_mass_kg", rotor.mass()),
            ("erm_arm_m", arm),
            ("plate_stiffness_n_m", plate.stiffness()[0]),
            ("plate_damping_n_s_m", plate.damping()[0]),
            ("sleeve_shear_stiffness_n_m", shear.stiffness()[0]),
            ("sleeve_shear_damping_n_s_m", shear.damping()[0]),
            ("sleeve_normal_stiffness_n_m", sleeve.gainprm()[0]),
            ("sleeve_normal_damping_n_s_m", -sleeve.biasprm()[2]),
        ])
    }

    /// Writes the mechanism into a parsed model before it is compiled (the shipped MJCF already
    /// carries the shipped values; a `--params` file overrides them here).
    pub fn apply(&self, spec: &mut MjSpec) -> Result<(), TwinError> {
        let rotor = spec
            .body_mut(ERM_ROTOR_BODY)
            .ok_or_else(|| missing("body", ERM_ROTOR_BODY))?;
        // The MJCF's inertial pos gives the mass's direction from the axis (ξ at zero phase); the
        // file its distance.
        let ipos = *rotor.ipos();
        let norm = ipos.iter().map(|c| c * c).sum::<f64>().sqrt();
        let direction = if norm > 0.0 {
            ipos.map(|c| c / norm)
        } else {
            [1.0, 0.0, 0.0]
        };
        *rotor.ipos_mut() = direction.map(|c| c * self.erm_arm_m.value);
        rotor.set_mass(self.erm_eccentric_mass_kg.value);

        for (joint, stiffness, damping) in [
            (
                PAD_JOINTS[0],
                &self.plate_stiffness_n_m,
                &self.plate_damping_n_s_m,
            ),
            (
                PAD_JOINTS[1],
                &self.sleeve_shear_stiffness_n_m,
                &self.sleeve_shear_damping_n_s_m,
            ),
        ] {
            let joint_spec = spec
                .joint_mut(joint)
                .ok_or_else(|| missing("joint", joint))?;
            joint_spec.stiffness_mut()[0] = stiffness.value;
            joint_spec.damping_mut()[0] = damping.value;
        }

        // The sleeve spring is an affine actuator: force = k ctrl - k ζ - c ζ' (ctrl = the spring's
        // rest offset).
        let k = self.sleeve_normal_stiffness_n_m.value;
        let sleeve = spec
            .actuator_mut(SLEEVE_ACTUATOR)
            .ok_or_else(|| missing("actuator", SLEEVE_ACTUATOR))?;
        sleeve.gainprm_mut()[0] = k;
        let bias = sleeve.biasprm_mut();
        bias[0] = 0.0;
        bias[1] = -k;
        bias[2] = -self.sleeve_normal_damping_n_s_m.value;
        Ok(())
    }
}

fn missing(kind: &'static str, name: &str) -> TwinError {
    TwinError::MissingName {
        kind,
        name: name.to_string(),
    }
}

impl ParamsFile {
    pub fn parse(text: &str) -> Result<Self, TwinError> {
        Self::parse_named(text, "vfm/params.json")
    }

    /// [`Self::parse`], naming the file `file_name` in its errors.
    pub fn parse_named(text: &str, file_name: &str) -> Result<Self, TwinError> {
        // The version first: a file of another layout must be refused for its version, not for the
        // fields it lacks.
        #[derive(Deserialize)]
        struct VersionOnly {
            version: u32,
        }
        let version = serde_json::from_str::<VersionOnly>(text)
            .map_err(|e| TwinError::Params {
                reason: format!("{file_name}: {e}"),
            })?
            .version;
        if !READABLE_PARAMS_VERSIONS.contains(&version) {
            return Err(TwinError::Params {
                reason: format!(
                    "{file_name} is version {version}, this build reads versions 3 and \
                     {PARAMS_VERSION}"
                ),
            });
        }
        let file: ParamsFile = serde_json::from_str(text).map_err(|e| TwinError::Params {
            reason: describe_parse_error(text, file_name, e),
        })?;
        file.mechanism.validate(file_name)?;
        Ok(file)
    }

    /// The parameter file of `source` (`vfm/params.json`, or the one given with `--params`).
    pub fn load(source: &ModelSource) -> Result<Self, TwinError> {
        Self::parse_named(&source.read("vfm/params.json")?, &source.params_file_name())
    }

    /// The file compiled into the binary (its validity is a test).
    pub fn embedded() -> Self {
        Self::load(&ModelSource::Embedded).expect("the embedded models/vfm/params.json is valid")
    }

    /// The contact parameters of one object.
    pub fn contact(&self, kind: ObjectKind) -> Result<ContactParams, TwinError> {
        let contact =
            self.objects
                .get(kind.file_stem())
                .cloned()
                .ok_or_else(|| TwinError::Params {
                    reason: format!("vfm/params.json has no entry for object `{kind}`"),
                })?;
        if !(contact.tangential > 0.0 && contact.torsional_m >= 0.0) {
            return Err(TwinError::Params {
                reason: format!(
                    "vfm/params.json: `{kind}` needs tangential > 0 and torsional_m >= 0"
                ),
            });
        }
        Ok(contact)
    }
}

/// The grip preload (N) of `source`'s parameter file: the default f_b.
pub fn default_grip_n(source: &ModelSource) -> Result<f64, TwinError> {
    Ok(ParamsFile::load(source)?.mechanism.grip_preload_n.value)
}

/// The fig. 5.5 protocol's low and high grips (N) of `source`'s parameter file.
pub fn inclination_grips_n(source: &ModelSource) -> Result<(f64, f64), TwinError> {
    let m = ParamsFile::load(source)?.mechanism;
    Ok((
        m.inclination_low_grip_n.value,
        m.inclination_high_grip_n.value,
    ))
}

/// serde_json names a missing or unknown field but not the field whose value has the wrong type:
/// find that entry so the error says which value to fix.
fn describe_parse_error(text: &str, file_name: &str, error: serde_json::Error) -> String {
    let Ok(raw) = serde_json::from_str::<serde_json::Value>(text) else {
        return format!("{file_name}: {error}");
    };
    // a section that is not a map at all (serde_json says only "expected a map")
    if let Some(section) = ["objects", "mechanism"]
        .into_iter()
        .find(|&name| raw.get(name).is_some_and(|v| !v.is_object()))
    {
        return format!("{file_name}: `{section}` must be a map of named entries ({error})");
    }
    let entry_error = |section: &str, check: &dyn Fn(serde_json::Value) -> Option<String>| {
        raw.get(section)?
            .as_object()?
            .iter()
            .find_map(|(name, value)| {
                check(value.clone()).map(|e| format!("{section}.{name}: {e}"))
            })
    };
    let mechanism = entry_error("mechanism", &|v| {
        serde_json::from_value::<Sourced>(v)
            .err()
            .map(|e| e.to_string())
    });
    let objects = entry_error("objects", &|v| {
        serde_json::from_value::<ContactParams>(v)
            .err()
            .map(|e| e.to_string())
    });
    match mechanism.or(objects) {
        Some(entry) => format!(
            "{file_name}: {entry} (line {}, column {})",
            error.line(),
            error.column()
        ),
        None => format!("{file_name}: {error}"),
    }
}
