//! The real rig, described once: a TOML file naming the finger's serial port, the camera, its
//! intrinsics, the marker layout, the object, the grip and the gripper's inclination. `--rig
//! FILE.toml` is the one flag that switches a command from the twin to the hardware.
//!
//! Every problem in the file is found before anything is opened or moved, and all of them are
//! reported in one message (field, what is wrong, how to fix it): a user fixes the file once.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use vfm_vision::{CameraIntrinsics, MarkerLayout, VideoInput};

/// The rig file as written: every field is documented with its unit in [`RIG_FILE_TEMPLATE`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigFileFields {
    pub port: String,
    pub camera: CameraField,
    #[serde(default = "default_width")]
    pub camera_width_px: u32,
    #[serde(default = "default_height")]
    pub camera_height_px: u32,
    #[serde(default = "default_frame_hz")]
    pub frame_hz: f64,
    pub intrinsics: PathBuf,
    pub markers: PathBuf,
    pub object: String,
    pub grip_n: f64,
    #[serde(default)]
    pub inclination_deg: f64,
    #[serde(default)]
    pub point_mm: [f64; 2],
}

fn default_width() -> u32 {
    640
}
fn default_height() -> u32 {
    480
}
fn default_frame_hz() -> f64 {
    30.0
}

/// `camera = 0` (a device index) or `camera = "file.mp4"` / `"frames/%04d.png"` / `"http://…"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum CameraField {
    Index(i64),
    Text(String),
}

/// (name, TOML type, required) of every field: the order the template and the errors use.
const FIELDS: [(&str, &str, bool); 11] = [
    ("port", "string", true),
    ("camera", "integer or string", true),
    ("camera_width_px", "integer", false),
    ("camera_height_px", "integer", false),
    ("frame_hz", "number", false),
    ("intrinsics", "string", true),
    ("markers", "string", true),
    ("object", "string", true),
    ("grip_n", "number", true),
    ("inclination_deg", "number", false),
    ("point_mm", "array of two numbers", false),
];

/// A rig file that passed every check, with its intrinsics and marker layout loaded.
#[derive(Debug, Clone)]
pub struct RigFile {
    /// Where it was read from.
    pub path: PathBuf,
    pub port: String,
    pub camera: VideoInput,
    /// The camera's text as written (for messages).
    pub camera_text: String,
    pub camera_size_px: (u32, u32),
    pub frame_hz: f64,
    pub intrinsics_path: PathBuf,
    pub intrinsics: CameraIntrinsics,
    pub markers_path: PathBuf,
    pub layout: MarkerLayout,
    pub object: String,
    pub grip_n: f64,
    pub inclination_deg: f64,
    pub point_mm: [f64; 2],
}

/// One thing wrong in a rig file.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub field: String,
    pub what: String,
    pub fix: String,
}

/// Everything wrong with a rig file, found before anything was opened.
#[derive(Debug, thiserror::Error)]
#[error("{}", render(.path, .problems))]
pub struct RigFileError {
    pub path: PathBuf,
    pub problems: Vec<Problem>,
}

fn render(path: &Path, problems: &[Problem]) -> String {
    let mut text = format!(
        "rig file {}: {} problem{}; nothing was opened or moved",
        path.display(),
        problems.len(),
        if problems.len() == 1 { "" } else { "s" }
    );
    for p in problems {
        text.push_str(&format!(
            "\n  - {}: {}\n    fix: {}",
            p.field, p.what, p.fix
        ));
    }
    text
}

impl RigFile {
    /// Reads and checks `path`: every field's type, range and referenced file. Opens no device.
    pub fn load(path: &Path) -> Result<Self, RigFileError> {
        Self::load_with(path, true, true)
    }

    /// [`RigFile::load`] for part of the rig: with `finger` false the port need not exist (the
    /// camera alone), with `camera` false the camera's device or file need not (the finger alone).
    pub fn load_with(path: &Path, finger: bool, camera: bool) -> Result<Self, RigFileError> {
        let fail = |field: &str, what: String, fix: &str| RigFileError {
            path: path.to_path_buf(),
            problems: vec![Problem {
                field: field.into(),
                what,
                fix: fix.into(),
            }],
        };
        let text = std::fs::read_to_string(path).map_err(|e| {
            fail(
                "(file)",
                format!("cannot read it: {}", plain_io(&e)),
                "give the path of a rig file; `vfm rig init --out rig/` writes one",
            )
        })?;
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            fail(
                "(syntax)",
                format!("not valid TOML: {}", e.message().trim()),
                &e.span()
                    .map(|s| format!("see line {}", line_of(&text, s.start)))
                    .unwrap_or_else(|| "check the file's syntax".into()),
            )
        })?;
        let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        check(path, &dir, &table, finger, camera)
    }
}

fn line_of(text: &str, byte: usize) -> usize {
    text[..byte.min(text.len())].matches('\n').count() + 1
}

fn check(
    path: &Path,
    dir: &Path,
    table: &toml::Table,
    need_port: bool,
    need_camera: bool,
) -> Result<RigFile, RigFileError> {
    let mut problems = Vec::new();
    let mut problem = |field: &str, what: String, fix: String| {
        problems.push(Problem {
            field: field.to_string(),
            what,
            fix,
        })
    };
    for key in table.keys() {
        if !FIELDS.iter().any(|(name, _, _)| name == key) {
            let fix = match closest_field(key) {
                Some(name) => format!(
                    "did you mean `{name}`? (the fields are listed in `vfm rig init`'s rig.toml)"
                ),
                None => format!("remove it; the fields are {}", field_names()),
            };
            problem(key, "unknown field".into(), fix);
        }
    }
    // Each field on its own, so one wrong type does not hide the next problem.
    let mut values: BTreeMap<&str, toml::Value> = BTreeMap::new();
    for (name, kind, required) in FIELDS {
        match table.get(name) {
            None if required => problem(
                name,
                "missing".into(),
                format!("add `{name} = …` ({kind}); `vfm rig init` writes a commented example"),
            ),
            None => {}
            Some(value) => {
                values.insert(name, value.clone());
            }
        }
    }
    let typed = |name: &str| -> Option<toml::Value> { values.get(name).cloned() };
    let get_string = |name: &str, problem: &mut dyn FnMut(&str, String, String)| {
        typed(name).and_then(|v| match v {
            toml::Value::String(s) => Some(s),
            other => {
                problem(
                    name,
                    format!("is {}, not a string", other.type_str()),
                    format!("write it in quotes: {name} = \"…\""),
                );
                None
            }
        })
    };
    let number = |v: &toml::Value| match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    let get_number = |name: &str, problem: &mut dyn FnMut(&str, String, String)| {
        typed(name).and_then(|v| match number(&v) {
            Some(x) => Some(x),
            None => {
                problem(
                    name,
                    format!("is {}, not a number", v.type_str()),
                    format!("write a number: {name} = 0.5"),
                );
                None
            }
        })
    };

    let port = get_string("port", &mut problem);
    let camera_text = match typed("camera") {
        Some(toml::Value::Integer(i)) => Some(i.to_string()),
        Some(toml::Value::String(s)) => Some(s),
        Some(other) => {
            problem(
                "camera",
                format!("is {}, not a device index or a path", other.type_str()),
                "write `camera = 0` (/dev/video0), a video file, `\"frames/%04d.png\"` or a stream URL".into(),
            );
            None
        }
        None => None,
    };
    let intrinsics = get_string("intrinsics", &mut problem);
    let markers = get_string("markers", &mut problem);
    let object = get_string("object", &mut problem);
    let grip_n = get_number("grip_n", &mut problem);
    let frame_hz = get_number("frame_hz", &mut problem).or(Some(default_frame_hz()));
    let inclination_deg = get_number("inclination_deg", &mut problem).or(Some(0.0));
    let size =
        |name: &str, default: u32, problem: &mut dyn FnMut(&str, String, String)| match typed(name)
        {
            None => Some(default),
            Some(toml::Value::Integer(i)) if (16..=8192).contains(&i) => Some(i as u32),
            Some(other) => {
                problem(
                    name,
                    format!("is {other}, not a size in pixels (16 to 8192)"),
                    format!("write an integer, e.g. {name} = {default}"),
                );
                None
            }
        };
    let width = size("camera_width_px", default_width(), &mut problem);
    let height = size("camera_height_px", default_height(), &mut problem);
    // Checked here for the report; its value is the schema's (below).
    match typed("point_mm") {
        None => {}
        Some(toml::Value::Array(a)) if a.len() == 2 && a.iter().all(|v| number(v).is_some()) => {}
        Some(other) => problem(
            "point_mm",
            format!("is {other}, not two numbers"),
            "write point_mm = [x, y] in mm, in the object's frame".into(),
        ),
    }

    // Ranges and referenced files.
    if let Some(port) = &port {
        if port.trim().is_empty() {
            problem(
                "port",
                "is empty".into(),
                "name the finger's serial port, e.g. \"/dev/ttyACM0\"".into(),
            );
        } else if need_port && !Path::new(port).exists() {
            problem(
                "port",
                format!("{port} does not exist"),
                "plug in the Nucleo (`ls /dev/ttyACM*` lists it), or start `vfm virtual-finger` and copy the port it prints".into(),
            );
        }
    }
    if let Some(g) = grip_n {
        if !(g.is_finite() && g > 0.0 && g <= 20.0) {
            problem(
                "grip_n",
                format!("{g} N is out of range"),
                "the grip preload f_b in newtons, > 0 and ≤ 20 (the thesis uses 0.5)".into(),
            );
        }
    }
    if let Some(f) = frame_hz {
        if !(f.is_finite() && f > 0.0 && f <= 240.0) {
            problem(
                "frame_hz",
                format!("{f} Hz is out of range"),
                "the camera's frame rate in Hz, > 0 and ≤ 240 (the thesis' webcam: 30)".into(),
            );
        }
    }
    if let Some(i) = inclination_deg {
        if !(i.is_finite() && (-90.0..=90.0).contains(&i)) {
            problem(
                "inclination_deg",
                format!("{i}° is out of range"),
                "the gripper's inclination in degrees, -90 to 90 (0 = object plane horizontal)"
                    .into(),
            );
        }
    }
    let camera = camera_text.as_ref().and_then(|text| {
        let input = resolve_camera(dir, text);
        match &input {
            VideoInput::Device(i) if *i < 0 => {
                problem("camera", format!("device index {i} is negative"), "use 0 for /dev/video0".into());
                None
            }
            _ if !need_camera => Some(input),
            VideoInput::Device(i) if !Path::new(&format!("/dev/video{i}")).exists() => {
                problem(
                    "camera",
                    format!("/dev/video{i} does not exist"),
                    "plug in the webcam (`ls /dev/video*`), or give a video file or an image sequence".into(),
                );
                None
            }
            VideoInput::File(p) if !is_stream(text) && !camera_file_exists(p) => {
                problem(
                    "camera",
                    format!("{} does not exist", p.display()),
                    "give a device index, an existing video file, an image sequence pattern (frames/%04d.png) or a stream URL; relative paths are from the rig file's folder".into(),
                );
                None
            }
            _ => Some(input),
        }
    });
    let intrinsics = intrinsics.and_then(|p| {
        let p = dir.join(p);
        match CameraIntrinsics::load(&p) {
            Ok(i) => Some((p, i)),
            Err(e) => {
                problem(
                    "intrinsics",
                    e.to_string(),
                    "write it with `vfm calibrate-camera` (`vfm rig init` writes the twin camera's as a template)".into(),
                );
                None
            }
        }
    });
    if let (Some((p, i)), Some(w), Some(h)) = (&intrinsics, width, height) {
        if (i.width, i.height) != (w, h) {
            problem(
                "intrinsics",
                format!("{} is for {}x{} px but the camera is asked for {w}x{h}", p.display(), i.width, i.height),
                "calibrate at the camera's size, or set camera_width_px / camera_height_px to the intrinsics' size".into(),
            );
        }
    }
    let markers = markers.and_then(|p| {
        let p = dir.join(p);
        match MarkerLayout::load(&p) {
            Ok(l) => Some((p, l)),
            Err(e) => {
                problem(
                    "markers",
                    e.to_string(),
                    "`vfm rig init` writes the layout the twin's model uses".into(),
                );
                None
            }
        }
    });
    if let (Some(object), Some((p, layout))) = (&object, &markers) {
        if layout.object(object).is_none() {
            let known: Vec<&str> = layout.objects.iter().map(|o| o.object.as_str()).collect();
            problem(
                "object",
                format!("{object:?} is not in {} (it has {})", p.display(), known.join(", ")),
                "name an object of the marker layout, or add its board to the layout (`vfm rig init --object NAME`)".into(),
            );
        }
    }
    // The schema itself (serde, unknown fields denied): the checks above found every problem it
    // would, one at a time; this keeps the two from drifting apart.
    if !problems.is_empty() {
        return Err(RigFileError {
            path: path.to_path_buf(),
            problems,
        });
    }
    let fields: RigFileFields =
        toml::Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| RigFileError {
                path: path.to_path_buf(),
                problems: vec![Problem {
                    field: "(schema)".into(),
                    what: e.to_string(),
                    fix: "see `vfm rig init`'s rig.toml".into(),
                }],
            })?;
    let (intrinsics_path, intrinsics) = intrinsics.expect("checked");
    let (markers_path, layout) = markers.expect("checked");
    Ok(RigFile {
        path: path.to_path_buf(),
        port: fields.port,
        camera: camera.expect("checked"),
        camera_text: camera_text.expect("checked"),
        camera_size_px: (fields.camera_width_px, fields.camera_height_px),
        frame_hz: fields.frame_hz,
        intrinsics_path,
        intrinsics,
        markers_path,
        layout,
        object: fields.object,
        grip_n: fields.grip_n,
        inclination_deg: fields.inclination_deg,
        point_mm: fields.point_mm,
    })
}

fn is_stream(text: &str) -> bool {
    text.contains("://")
}

/// A device index, a stream URL as it is, or a path relative to the rig file's folder.
fn resolve_camera(dir: &Path, text: &str) -> VideoInput {
    match VideoInput::parse(text) {
        VideoInput::File(p) if !is_stream(text) => VideoInput::File(dir.join(p)),
        other => other,
    }
}

/// A video file exists, or an image sequence's folder holds its first frame.
fn camera_file_exists(path: &Path) -> bool {
    let text = path.to_string_lossy();
    if !text.contains('%') {
        return path.is_file();
    }
    // `frames/%04d.png`: the first frame is numbered 0 or 1.
    [0, 1].iter().any(|n| {
        let name = text
            .replace("%04d", &format!("{n:04}"))
            .replace("%d", &n.to_string());
        Path::new(&name).is_file()
    })
}

fn field_names() -> String {
    FIELDS
        .iter()
        .map(|(n, _, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The known field nearest to a misspelt one (edit distance ≤ 3).
fn closest_field(key: &str) -> Option<&'static str> {
    FIELDS
        .iter()
        .map(|(name, _, _)| (edit_distance(key, name), *name))
        .filter(|(d, _)| *d <= 3)
        .min()
        .map(|(_, name)| name)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// An OS error in plain words (`Not a typewriter` is what ENOTTY prints).
pub fn plain_io(e: &std::io::Error) -> String {
    use std::io::ErrorKind::*;
    match e.kind() {
        NotFound => "no such file or device".into(),
        PermissionDenied => "permission denied (on Linux, add yourself to the `dialout` group: `sudo usermod -aG dialout $USER`, then log in again)".into(),
        _ if e.raw_os_error() == Some(25) => "it is not a serial device (the OS says ENOTTY: it cannot set a baud rate on it)".into(),
        _ if e.raw_os_error() == Some(16) => "it is busy: another program holds it open".into(),
        _ => e.to_string(),
    }
}

/// The template `vfm rig init` writes: every field, its unit and where its value comes from.
pub const RIG_FILE_TEMPLATE: &str = r#"# The VFM rig: `vfm goto --rig {RIG} …` drives the real finger with it.
# `vfm rig check --rig {RIG}` checks every part, step by step. Relative paths are from this file's folder.

# Serial port of the finger's Nucleo (its ST-LINK virtual COM port), e.g. "/dev/ttyACM0".
# `vfm virtual-finger` prints a pty to put here to try the serial path with no hardware.
port = "{PORT}"

# The overhead camera: a device index (0 = /dev/video0), a video file, an image sequence
# ("frames/%04d.png") or a stream URL ("http://127.0.0.1:8554/camera.mjpg").
camera = {CAMERA}
# Size the camera is asked for (px); the intrinsics must be for this size.
camera_width_px = 640
camera_height_px = 480
# Camera frame rate (Hz): the control loop runs at it (the thesis: 30).
frame_hz = 30.0

# The camera's intrinsics (JSON). `vfm calibrate-camera` writes them for your webcam; the file
# written here is the twin camera's, right only for frames rendered by the twin.
intrinsics = "intrinsics.json"
# The printed markers' layout (JSON): the reference flag on the passive finger and each object's
# marker board, as in the twin's model. Print markers-sheet.png (one per object) at 100 % (check its 50 mm bar).
markers = "markers.json"

# The grasped object: one of the layout's objects.
object = "{OBJECT}"
# Grip preload f_b (N), as set on the gripper (the thesis: 0.5 N). Recorded with each run.
grip_n = 0.5
# Gripper inclination (deg): the object plane's tilt from horizontal, set on the arm. The camera
# measures it from the reference marker; runs warn when the two differ by more than 2°.
inclination_deg = 0.0
# The controlled point in the object's frame (mm): the thesis drives a marker, not the COM.
point_mm = [0.0, 0.0]
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn misspelt_fields_get_a_suggestion() {
        assert_eq!(closest_field("prot"), Some("port"));
        assert_eq!(closest_field("grip"), None.or(Some("grip_n")));
        assert_eq!(closest_field("zzzzzzzzzz"), None);
    }
}
