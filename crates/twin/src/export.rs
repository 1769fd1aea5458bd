//! The twin's model for MuJoCo's own tools (`vfm export-model`): one self-contained MJCF with the
//! parameter file's values written in, its textures alongside, the compiled `.mjb`, and a keyframe
//! that starts a `vfm sim` run (the object gripped, the ERM commanded), so `simulate` or the Python
//! bindings run what the twin runs.

use std::path::{Path, PathBuf};

use mujoco_rs::prelude::*;
use vfm_core::Spin;

use super::arm;
use super::scene::{parse_scene, SceneKind, MODEL_ASSETS};
use super::sim::{ArmMode, Twin, TwinConfig};
use super::TwinError;

/// The keyframe that starts a `vfm sim` run.
pub const DRIFT_START_KEY: &str = "vfm_sim";

/// The state of `twin` as an MJCF keyframe file named [`DRIFT_START_KEY`]: position, velocity,
/// actuator states and controls, so `mj_resetDataKeyframe` continues from exactly here.
pub fn keyframe_xml(twin: &Twin, about: &str) -> String {
    let data = twin.data();
    let numbers = |values: &[f64]| {
        values
            .iter()
            // `{:e}` is the shortest text that reads back to the same f64
            .map(|v| format!("{v:e}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let act = if data.act().is_empty() {
        String::new()
    } else {
        format!("\n       act=\"{}\"", numbers(data.act()))
    };
    format!(
        "<!-- {about}\n     Written by the twin (crates/twin/src/export.rs); a test keeps it equal to \
         the twin's. -->\n<mujoco>\n  <keyframe>\n    <key name=\"{DRIFT_START_KEY}\" time=\"{:e}\"\n       \
         qpos=\"{}\"\n       qvel=\"{}\"{act}\n       ctrl=\"{}\"/>\n  </keyframe>\n</mujoco>\n",
        data.time(),
        numbers(data.qpos()),
        numbers(data.qvel()),
        numbers(data.ctrl()),
    )
}

/// What a `vfm sim` run starts from: the ERM's frequency and spin (θ is the config's start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriftStart {
    pub freq_hz: f64,
    pub spin: Spin,
}

/// The twin built for `config`, gripped, with the ERM commanded as `start` asks: the keyframe's
/// state.
pub fn drift_start_twin(config: &TwinConfig, start: DriftStart) -> Result<Twin, TwinError> {
    if !(start.freq_hz.is_finite() && start.freq_hz >= 0.0) {
        return Err(TwinError::InvalidSetting(format!(
            "ERM frequency {} Hz must be >= 0",
            start.freq_hz
        )));
    }
    let mut twin = Twin::new(config.clone())?;
    twin.set_erm(start.freq_hz, start.spin);
    Ok(twin)
}

/// The keyframe file for `config` and `start`, with a comment saying what it starts.
pub fn drift_start_keyframe(config: &TwinConfig, start: DriftStart) -> Result<String, TwinError> {
    Ok(keyframe_of(
        &drift_start_twin(config, start)?,
        config,
        start,
    ))
}

/// The keyframe file of `twin`, built for `config` and `start`.
fn keyframe_of(twin: &Twin, config: &TwinConfig, start: DriftStart) -> String {
    let grip = twin.static_grip_n();
    let about = format!(
        "Keyframe `{DRIFT_START_KEY}`: the start of `vfm sim --object {} --freq-hz {} --spin {}` \
         ({}; gripped at {grip:.3} N, inclination {} deg, theta {} deg).",
        config.object,
        start.freq_hz,
        format!("{:?}", start.spin).to_lowercase(),
        config.scene.root_file(),
        config.inclination_deg,
        config.steer_start_rad.to_degrees(),
    );
    keyframe_xml(twin, &about)
}

/// The files one export wrote.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ExportedModel {
    pub xml: PathBuf,
    pub mjb: PathBuf,
    pub assets: Vec<PathBuf>,
    pub keyframe: String,
}

/// Writes `config`'s model into `out_dir`: `<scene>.xml` (self-contained, values written in, the
/// keyframe), `<scene>.mjb` and `assets/`. Everything is built before the first file is written,
/// and each file goes in under a temporary name, so a failure leaves no half-written model.
pub fn export_model(
    config: &TwinConfig,
    start: DriftStart,
    out_dir: &Path,
) -> Result<ExportedModel, TwinError> {
    config.validate()?;
    let twin = drift_start_twin(config, start)?;
    let keyframe = keyframe_of(&twin, config, start);
    let welded = config.scene == SceneKind::Full && config.arm == ArmMode::Fixed;
    let mut parsed = if welded {
        // The arm is welded on the scene as it is (its keyframe is the servoed arm's), then the
        // welded twin's state goes in as the keyframe: what `vfm goto` and the experiments step.
        let mut parsed = parse_scene(&config.models, config.scene, config.object, None)?;
        parsed.fix_arm_at(&arm::inclined_pose_rad(config.inclination_deg))?;
        let data = twin.data();
        let key = parsed.spec.add_key();
        key.set_name(DRIFT_START_KEY)
            .map_err(|e| TwinError::InvalidSetting(format!("naming the keyframe: {e:?}")))?;
        key.set_time(data.time());
        key.set_qpos(data.qpos());
        key.set_qvel(data.qvel());
        key.set_act(data.act());
        key.set_ctrl(data.ctrl());
        parsed
    } else {
        parse_scene(&config.models, config.scene, config.object, Some(&keyframe))?
    };
    if config.scene == SceneKind::Finger {
        // The finger scene has no arm to tilt: its inclination is gravity's, as in the twin.
        let a = config.inclination_deg.to_radians();
        parsed.spec.option_mut().gravity = [0.0, 9.81 * a.sin(), -9.81 * a.cos()];
    } else if config.inclination_deg != 0.0 && !welded {
        return Err(TwinError::InvalidSetting(
            "the full scene's inclination is the arm's pose, which the keyframe carries: export \
             it at 0 deg and tilt the arm in MuJoCo, export it with the arm welded at the \
             inclination (--arm fixed), or export --scene finger"
                .into(),
        ));
    }
    let kind = parsed.kind;
    let model = parsed.compile_model()?;
    let vfs_xml = save_xml(&parsed.spec)?;

    let io = |path: &Path, e: std::io::Error| TwinError::WriteFile {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    std::fs::create_dir_all(out_dir.join("assets")).map_err(|e| io(out_dir, e))?;
    let stem = kind.root_file().trim_end_matches(".xml");
    let xml = out_dir.join(format!("{stem}.xml"));
    let mjb = out_dir.join(format!("{stem}.mjb"));
    let mut assets = Vec::new();
    for (relative, bytes) in MODEL_ASSETS {
        let path = out_dir.join(relative);
        write_replacing(&path, |tmp| std::fs::write(tmp, bytes)).map_err(|e| io(&path, e))?;
        assets.push(path);
    }
    write_replacing(&mjb, |tmp| {
        model
            .save_to_file(tmp)
            .map_err(|e| std::io::Error::other(format!("{e:?}")))
    })
    .map_err(|e| io(&mjb, e))?;
    // The XML last: a folder with an XML in it is a complete export.
    write_replacing(&xml, |tmp| std::fs::write(tmp, &vfs_xml)).map_err(|e| io(&xml, e))?;
    Ok(ExportedModel {
        xml,
        mjb,
        assets,
        keyframe,
    })
}

/// MuJoCo's XML of a parsed model (its buffer grown until the model fits).
fn save_xml(spec: &MjSpec) -> Result<String, TwinError> {
    let mut size = 1 << 20;
    loop {
        match spec.save_xml_string(size) {
            Ok(text) => return Ok(text),
            Err(mujoco_rs::error::MjEditError::XmlBufferTooSmall { required_size }) => {
                size = required_size + 1;
            }
            Err(e) => {
                return Err(TwinError::ModelCompile {
                    scene: "export".into(),
                    reason: format!("MuJoCo cannot save the model as XML: {e:?}"),
                })
            }
        }
    }
}

/// Writes `path` through a temporary file beside it, renamed over it once complete.
fn write_replacing(
    path: &Path,
    write: impl FnOnce(&Path) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    if let Err(e) = write(&tmp).and_then(|()| std::fs::rename(&tmp, path)) {
        std::fs::remove_file(&tmp).ok();
        return Err(e);
    }
    Ok(())
}
