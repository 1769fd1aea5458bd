//! The model as MuJoCo's own tools see it: `models/scene.xml` and `finger_scene.xml` open from disk
//! with nothing written by the loader, carry the shipped parameter file's values, and drift as
//! `vfm sim` does from their keyframe; `vfm export-model`'s files do the same for any object.

use std::path::{Path, PathBuf};

use mujoco_rs::prelude::*;

use vfm_core::Spin;
use vfm_experiments::drift::fitted_slope;
use vfm_twin::export::{drift_start_keyframe, export_model, DriftStart, DRIFT_START_KEY};
use vfm_twin::names::OBJECT_JOINTS;
use vfm_twin::objects::ObjectParams;
use vfm_twin::scene::{grasped_files, ModelSource, SceneKind, GRASPED_OBJECT_FILE, SHIPPED_OBJECT};
use vfm_twin::{MechanismParams, ObjectKind, ParamsFile, TwinConfig};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
}

/// `vfm sim`'s defaults: 200 Hz, ccw, θ = 0, 1 s.
const SIM_START: DriftStart = DriftStart {
    freq_hz: 200.0,
    spin: Spin::Ccw,
};

fn sim_config(scene: SceneKind, object: ObjectKind) -> TwinConfig {
    TwinConfig {
        scene,
        object,
        ..TwinConfig::default()
    }
}

/// The drift speed (mm/s) of a model run from its `vfm_sim` keyframe for 1 s with plain MuJoCo
/// calls, fitted as `vfm sim` fits it (1 kHz samples from 0.12 s on).
fn keyframe_drift_mm_s(model: MjModel) -> f64 {
    let key = model
        .name_to_id(MjtObjBase::mjOBJ_KEY, DRIFT_START_KEY)
        .expect("the model has the vfm_sim keyframe");
    let joint = |name: &str| {
        let id = model.name_to_id(MjtObjBase::mjOBJ_JOINT, name).unwrap();
        model.jnt_qposadr()[id] as usize
    };
    let (qx, qy) = (joint(OBJECT_JOINTS[0]), joint(OBJECT_JOINTS[1]));
    let steps_per_sample = (1e-3 / model.opt().timestep).round() as usize;
    let mut data = MjData::new(&model);
    data.reset_keyframe(key).unwrap();
    let t0 = data.time();
    let (mut t, mut x, mut y) = (Vec::new(), Vec::new(), Vec::new());
    for sample in 0..=1000 {
        if sample > 0 {
            for _ in 0..steps_per_sample {
                data.step();
            }
        }
        let elapsed = data.time() - t0;
        if elapsed >= 0.12 {
            t.push(elapsed);
            x.push(data.qpos()[qx] * 1e3);
            y.push(data.qpos()[qy] * 1e3);
        }
    }
    fitted_slope(&t, &x).hypot(fitted_slope(&t, &y))
}

fn sim_drift_mm_s(config: TwinConfig) -> f64 {
    crate::util::drift(config, SIM_START.freq_hz, SIM_START.spin, 0.0, 1.0).speed_mm_s
}

fn assert_within_1_percent(what: &str, got: f64, sim: f64) {
    assert!(
        sim > 1.0,
        "vfm sim drifts {sim:.3} mm/s: no drift to compare"
    );
    let error = (got - sim).abs() / sim;
    assert!(
        error <= 0.01,
        "{what}: {got:.3} mm/s against vfm sim's {sim:.3} mm/s ({:.2} %)",
        error * 100.0
    );
}

/// The shipped MJCF carries the shipped parameter file (mechanism and the disk's contacts) and the
/// keyframes are the twin's `vfm sim` start. `VFM_BLESS=1` rewrites the generated files.
#[test]
fn shipped_mjcf_carries_the_shipped_parameter_file() {
    let bless = std::env::var_os("VFM_BLESS").is_some();
    let file = ParamsFile::embedded();
    let object = ObjectParams {
        kind: SHIPPED_OBJECT,
        contact: file.contact(SHIPPED_OBJECT).unwrap(),
    };
    let [(object_file, _), (contacts_file, contacts)] =
        grasped_files(&ModelSource::Embedded, &object).unwrap();
    assert_eq!(object_file, GRASPED_OBJECT_FILE);
    let shipped_object = std::fs::read_to_string(models_dir().join(object_file)).unwrap();
    let include = format!(
        "<include file=\"objects/{}.xml\"/>",
        SHIPPED_OBJECT.file_stem()
    );
    assert!(
        shipped_object.contains(&include),
        "{object_file}: {shipped_object}"
    );
    let mut stale = Vec::new();
    let mut check = |relative: &str, generated: &str, same: &dyn Fn(&str, &str) -> bool| {
        let path = models_dir().join(relative);
        let shipped = std::fs::read_to_string(&path).unwrap_or_default();
        if !same(&shipped, generated) {
            if bless {
                std::fs::write(&path, generated).unwrap();
            } else {
                stale.push(relative.to_string());
            }
        }
    };
    check(contacts_file, &contacts, &|a, b| a == b);
    for scene in [SceneKind::Full, SceneKind::Finger] {
        let key = drift_start_keyframe(&sim_config(scene, SHIPPED_OBJECT), SIM_START).unwrap();
        check(scene.keyframe_file(), &key, &same_numbers);
    }
    assert!(
        stale.is_empty(),
        "models/{stale:?} differ from what the twin generates: run `VFM_BLESS=1 cargo test \
         shipped_mjcf` and commit them"
    );

    for scene in [SceneKind::Full, SceneKind::Finger] {
        let spec = MjSpec::from_xml(models_dir().join(scene.root_file())).unwrap();
        let in_mjcf = MechanismParams::mjcf_values(&spec).unwrap();
        for (name, value) in in_mjcf {
            let (_, shipped) = file
                .mechanism
                .named_values()
                .into_iter()
                .find(|(n, _)| *n == name)
                .unwrap();
            assert!(
                (value - shipped).abs() <= 1e-12 * shipped.abs(),
                "{}: the MJCF has {name} = {value}, vfm/params.json {shipped}",
                scene.root_file()
            );
        }
    }
}

/// Two keyframe files with the same text around numbers that agree to 1e-9 (relative).
fn same_numbers(a: &str, b: &str) -> bool {
    let split = |s: &str| -> Vec<String> {
        s.split(|c: char| c.is_whitespace() || c == '"')
            .filter(|w| !w.is_empty())
            .map(str::to_string)
            .collect()
    };
    let (a, b) = (split(a), split(b));
    a.len() == b.len()
        && a.iter()
            .zip(&b)
            .all(|(x, y)| match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) => (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1e-12),
                _ => x == y,
            })
}

/// What a MuJoCo user does first: open `models/scene.xml` from disk (no loader, no virtual files),
/// reset to the `vfm_sim` keyframe and step. The disk drifts as `vfm sim` says.
#[test]
fn raw_mjcf_opens_from_disk_and_drifts_as_vfm_sim() {
    let path = models_dir().join(SceneKind::Full.root_file());
    let model = MjModel::from_xml(&path).unwrap();
    let raw = keyframe_drift_mm_s(model);
    let sim = sim_drift_mm_s(sim_config(SceneKind::Full, SHIPPED_OBJECT));
    assert_within_1_percent("models/scene.xml from its keyframe", raw, sim);
}

/// `vfm export-model` for an object the shipped files do not hold: the XML and the `.mjb` load in
/// plain MuJoCo from another folder and drift as `vfm sim` does for that object.
#[test]
fn exported_model_loads_in_mujoco_and_drifts_as_vfm_sim() {
    let out = std::env::temp_dir().join(format!("vfm-export-{}", std::process::id()));
    std::fs::remove_dir_all(&out).ok();
    let config = sim_config(SceneKind::Finger, ObjectKind::UtilityKnife);
    let exported = export_model(&config, SIM_START, &out).unwrap();
    assert!(exported.xml.ends_with("finger_scene.xml"), "{exported:?}");
    let sim = sim_drift_mm_s(config);
    let from_xml = keyframe_drift_mm_s(MjModel::from_xml(&exported.xml).unwrap());
    assert_within_1_percent("exported finger_scene.xml", from_xml, sim);
    let from_mjb = keyframe_drift_mm_s(MjModel::from_mjb(&exported.mjb).unwrap());
    assert_within_1_percent("exported finger_scene.mjb", from_mjb, sim);
    // self-contained: no include left, the knife's own friction written in
    let xml = std::fs::read_to_string(&exported.xml).unwrap();
    assert!(!xml.contains("<include"), "the export still includes files");
    let knife = ParamsFile::embedded()
        .contact(ObjectKind::UtilityKnife)
        .unwrap()
        .tangential;
    assert!(
        xml.contains(&format!("friction=\"{knife} {knife}")),
        "no knife friction"
    );
    std::fs::remove_dir_all(&out).ok();
}

/// `vfm export-model --arm fixed --inclination-deg 20`: the full scene with the Gen3 welded at a
/// 20° tilt, as `vfm goto` and the experiments step it, loads in plain MuJoCo (XML and `.mjb`)
/// without the arm's joints or its fused bodies, and drifts as the twin does.
#[test]
fn exported_welded_arm_scene_loads_in_mujoco_and_drifts_as_the_twin() {
    let out = std::env::temp_dir().join(format!("vfm-export-welded-{}", std::process::id()));
    std::fs::remove_dir_all(&out).ok();
    let config = TwinConfig {
        arm: vfm_twin::ArmMode::Fixed,
        inclination_deg: 20.0,
        ..sim_config(SceneKind::Full, SHIPPED_OBJECT)
    };
    let exported = export_model(&config, SIM_START, &out).unwrap();
    let servoed =
        vfm_twin::scene::load_scene(&ModelSource::Embedded, SceneKind::Full, SHIPPED_OBJECT)
            .unwrap()
            .model;
    let from_xml = MjModel::from_xml(&exported.xml).unwrap();
    assert!(from_xml
        .name_to_id(MjtObjBase::mjOBJ_JOINT, vfm_twin::names::ARM_JOINTS[0])
        .is_none());
    assert_eq!(from_xml.ffi().nv + 7, servoed.ffi().nv);
    assert!(from_xml.ffi().nbody + 7 <= servoed.ffi().nbody);
    let sim = sim_drift_mm_s(config);
    assert_within_1_percent(
        "exported welded scene.xml",
        keyframe_drift_mm_s(from_xml),
        sim,
    );
    let from_mjb = keyframe_drift_mm_s(MjModel::from_mjb(&exported.mjb).unwrap());
    assert_within_1_percent("exported welded scene.mjb", from_mjb, sim);
    std::fs::remove_dir_all(&out).ok();
}

/// `vfm …` under a fresh X server (Xvfb, software GL), as a headless machine runs the viewer.
fn under_xvfb(args: &[&str]) -> std::process::Output {
    let output = std::process::Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1600x900x24"])
        .arg(env!("CARGO_BIN_EXE_vfm"))
        .args(args)
        .output()
        .expect("xvfb-run (apt package xvfb, installed by scripts/setup.sh)");
    assert!(
        output.status.success(),
        "vfm {args:?} under Xvfb: {}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// `vfm view` opens MuJoCo's viewer on the twin with the ERM running: the screenshot shows a drawn
/// scene and the panel, and the disk drifted along θ = 0 while it was open.
#[test]
fn vfm_view_shows_the_twin_running_in_mujocos_viewer() {
    let shot = std::env::temp_dir().join(format!("vfm-view-{}.png", std::process::id()));
    let out = under_xvfb(&[
        "view",
        "--duration-s",
        "0.5",
        "--screenshot",
        shot.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    // "after 0.50 s: object at (x, y) mm, yaw° in frame O"
    let x_mm: f64 = stdout
        .split("object at (")
        .nth(1)
        .and_then(|rest| rest.split(',').next())
        .and_then(|x| x.trim().parse().ok())
        .unwrap_or_else(|| panic!("no pose in {stdout}"));
    assert!(x_mm > 3.0, "the disk moved {x_mm} mm along θ = 0 in 0.5 s");
    let image =
        opencv::imgcodecs::imread(shot.to_str().unwrap(), opencv::imgcodecs::IMREAD_COLOR).unwrap();
    use opencv::prelude::*;
    assert_eq!(
        (image.cols(), image.rows()),
        (1280, 720),
        "the viewer's window"
    );
    // a drawn scene has many colours; a black or failed window has a handful
    let bytes = image.data_bytes().unwrap();
    let colours: std::collections::HashSet<&[u8]> = bytes.chunks(3).collect();
    assert!(
        colours.len() > 500,
        "{} colours in the screenshot",
        colours.len()
    );
    std::fs::remove_file(&shot).ok();
}

/// The controllers run in the viewer: `vfm goto … --view` with the camera in the loop reaches the
/// goal (the camera's offscreen EGL context and the window's GLX context take turns).
#[test]
fn goto_runs_in_mujocos_viewer_with_the_camera_in_the_loop() {
    let json = std::env::temp_dir().join(format!("vfm-view-goto-{}.json", std::process::id()));
    under_xvfb(&[
        "goto",
        "--x-mm",
        "12",
        "--y-mm",
        "-8",
        "--view",
        "--json",
        json.to_str().unwrap(),
    ]);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["reached"], true, "{report}");
    assert!(
        report["final_true_error_mm"].as_f64().unwrap() < 2.0,
        "{report}"
    );
    std::fs::remove_file(&json).ok();
}
