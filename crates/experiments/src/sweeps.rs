//! The mechanism experiments' results as results.json, points.csv and report.md have them: fig. 5.4
//! (`vfm experiment frequency`), fig. 5.5 (`inclination`) and Table 5.3 (`objects`). The command runs
//! the sweep and writes the files; the tables and the words are made here.

use std::fmt::Write as _;

use serde::Serialize;

use crate::mechanism::{
    StepProtocol, CONTINUOUS_MOTION_MM_S, ROTATES_ABOVE_DEG_S, TRANSLATES_ABOVE_MM_S,
    UPHILL_DRIVE_S,
};
use crate::MeanStd;

/// What a stored result was measured with: the rig, its physics, how poses were read, the
/// parameter file.
#[derive(Debug, Clone, Serialize)]
pub struct RunSetup {
    pub rig: String,
    pub model: String,
    pub scene: Option<String>,
    /// `camera` (rendered frames through the ArUco tracker, or the webcam) or `ground truth`.
    pub poses: String,
    pub realism: Option<String>,
    pub frame_hz: f64,
    /// The ERM's frequency (none where the sweep sets it).
    pub freq_hz: Option<f64>,
    pub spin: String,
    pub params: String,
    /// The MuJoCo twin's pad contact (`mujoco` or `exact`); none on other rigs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pad_contact: Option<String>,
}

impl std::fmt::Display for RunSetup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "rig {}, {}", self.rig, self.model)?;
        if let Some(scene) = &self.scene {
            write!(f, " ({scene} scene)")?;
        }
        if let Some(contact) = &self.pad_contact {
            write!(f, ", pad contact {contact}")?;
        }
        write!(f, "; poses: {}", self.poses)?;
        if let Some(realism) = &self.realism {
            write!(f, " ({realism} frames)")?;
        }
        write!(f, " at {} Hz; ERM {}", self.frame_hz, self.spin)?;
        if let Some(freq) = self.freq_hz {
            write!(f, " at {freq} Hz")?;
        }
        write!(f, "; parameters: {}", self.params)
    }
}

#[derive(Debug, Serialize)]
pub struct FrequencyPoint {
    pub freq_hz: f64,
    pub velocity_mm_s: MeanStd,
    pub frames: usize,
}

#[derive(Debug, Serialize)]
pub struct FrequencyResults {
    pub points: Vec<FrequencyPoint>,
    pub setup: RunSetup,
    pub model: String,
    pub object: String,
    pub grip_n: f64,
    pub protocol: StepProtocol,
}

impl FrequencyResults {
    /// `points.csv` and `report.md`. `object_name`: the object as the files name it (each row
    /// carries it: `vfm calibrate --frequency-targets` reads the file as it stands); `reduced`: the
    /// reduced model ran.
    pub fn csv_and_report(&self, object_name: &str, reduced: bool) -> (String, String) {
        let mut csv = String::from("object,freq_hz,velocity_mean_mm_s,velocity_std_mm_s,frames\n");
        let mut table = String::new();
        for p in &self.points {
            let _ = writeln!(
                csv,
                "{},{},{:.4},{:.4},{}",
                object_name, p.freq_hz, p.velocity_mm_s.mean, p.velocity_mm_s.std, p.frames
            );
            let _ = writeln!(table, "| {:.0} | {} |", p.freq_hz, p.velocity_mm_s);
        }
        let rising = self
            .points
            .windows(2)
            .all(|w| w[1].velocity_mm_s.mean >= w[0].velocity_mm_s.mean);
        let report = format!(
        "# Fig. 5.4 in the twin: velocity against ERM frequency\n\nSetup: {}.\n\nModel `{}`, object `{}`, f_b = {} N, {} random steps of {} s.\n\n\
         | frequency (Hz) | velocity (mm/s) |\n|---|---|\n{table}\nThe thesis: velocity rises with frequency (values only in its figure). \
         Here it {}.{}\n\n![plot](velocity_vs_frequency.png)\n",
        self.setup, self.model, self.object, self.grip_n, self.protocol.steps, self.protocol.step_s,
        if rising { "rises at every step of the sweep" } else { "does not rise monotonically" },
        if reduced {
            " The reduced model stands for MuJoCo's finger scene (fixed fixtures); docs/reduced-model.md, for how close it comes \
             to the finger scene and to the full scene."
        } else {
            ""
        }
    );
        (csv, report)
    }
}

#[derive(Debug, Serialize)]
pub struct InclinationPoint {
    pub inclination_deg: f64,
    pub grip_n: f64,
    pub velocity_mm_s: MeanStd,
    /// Mean downhill velocity while vibrating at the low grip (mm/s); null if it slid out of the
    /// grasp.
    pub downhill_at_low_grip_mm_s: Option<f64>,
    pub slides_at_low_grip: bool,
    /// Gravity carried the object out of the grasp at the low grip (random steps or uphill drive),
    /// and at the grip used.
    pub slid_out_at_low_grip: bool,
    pub slid_out: bool,
    /// Which run slid out, for the report's cells (the JSON's nulls do not say).
    #[serde(skip)]
    pub slid_out_in: SlidOutIn,
    /// Driving straight up the slope at the low grip and at the grip used (mm/s, + = up).
    pub uphill_at_low_grip_mm_s: Option<f64>,
    pub uphill_mm_s: Option<f64>,
    /// The ERM drives the object up the slope at the grip used (thesis: lost above 60°).
    pub continuous_motion: bool,
}

/// The runs of one inclination point that gravity carried out of the grasp.
#[derive(Debug, Clone, Copy, Default)]
pub struct SlidOutIn {
    pub steps_low: bool,
    pub steps_at_grip: bool,
    pub uphill_low: bool,
    pub uphill_at_grip: bool,
}

#[derive(Debug, Serialize)]
pub struct InclinationResults {
    pub points: Vec<InclinationPoint>,
    pub setup: RunSetup,
    pub model: String,
    pub object: String,
    pub low_grip_n: f64,
    pub high_grip_n: f64,
    pub switch_deg: f64,
    pub protocol: StepProtocol,
}

impl InclinationResults {
    /// `points.csv` and `report.md`.
    pub fn csv_and_report(&self) -> (String, String) {
        let mut csv = String::from(
        "inclination_deg,grip_n,velocity_mean_mm_s,velocity_std_mm_s,downhill_at_low_grip_mm_s,slides_at_low_grip,slid_out_at_low_grip,uphill_at_low_grip_mm_s,uphill_mm_s,slid_out,continuous_motion\n",
    );
        let mut table = String::new();
        let opt = |v: Option<f64>| v.map(|v| format!("{v:.2}")).unwrap_or_default();
        // An object that left the grasp has no velocity: an empty CSV field (null in the JSON).
        let opt4 = |v: f64| {
            if v.is_finite() {
                format!("{v:.4}")
            } else {
                String::new()
            }
        };
        let slid = |v: Option<f64>, out: bool| if out { "slid out".to_string() } else { opt(v) };
        for p in &self.points {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{},{},{}",
                p.inclination_deg,
                p.grip_n,
                opt4(p.velocity_mm_s.mean),
                opt4(p.velocity_mm_s.std),
                p.downhill_at_low_grip_mm_s.map(opt4).unwrap_or_default(),
                p.slides_at_low_grip,
                p.slid_out_at_low_grip,
                opt(p.uphill_at_low_grip_mm_s),
                opt(p.uphill_mm_s),
                p.slid_out,
                p.continuous_motion
            );
            let _ = writeln!(
                table,
                "| {:.0} | {:.2} | {} | {} | {} | {} | {} | {} |",
                p.inclination_deg,
                p.grip_n,
                if p.slid_out_in.steps_at_grip {
                    "slid out".into()
                } else {
                    p.velocity_mm_s.to_string()
                },
                slid(p.downhill_at_low_grip_mm_s, p.slid_out_in.steps_low),
                if p.slides_at_low_grip {
                    "slides"
                } else {
                    "holds"
                },
                slid(p.uphill_at_low_grip_mm_s, p.slid_out_in.uphill_low),
                slid(p.uphill_mm_s, p.slid_out_in.uphill_at_grip),
                if p.continuous_motion { "yes" } else { "no" }
            );
        }
        let first_slide = self
            .points
            .iter()
            .find(|p| p.slides_at_low_grip)
            .map(|p| p.inclination_deg);
        let first_stuck = self
            .points
            .iter()
            .find(|p| !p.continuous_motion)
            .map(|p| p.inclination_deg);
        let report = format!(
        "# Fig. 5.5 in the twin: velocity against gripper inclination\n\nSetup: {}.\n\nModel `{}`, object `{}`, grip {} N up to {}°, {} N above; {} random steps of {} s.\n\n\
         | inclination (deg) | grip (N) | velocity (mm/s) | downhill at low grip (mm/s) | low grip | uphill at low grip (mm/s) | uphill at the grip (mm/s) | continuous motion |\n\
         |---|---|---|---|---|---|---|---|\n{table}\n\
         Uphill: the ERM drives straight up the slope for {UPHILL_DRIVE_S} s; above {CONTINUOUS_MOTION_MM_S} mm/s the object is driven against gravity \
         (continuous motion), otherwise gravity wins (the low grip: slides). \
         The thesis: the low grip holds up to 25°, above it the object slides under gravity; above 60° no continuous motion. \
         Here the low grip first slides at {}; continuous motion is first lost at {}.\n\n![plot](velocity_vs_inclination.png)\n",
        self.setup, self.model, self.object, self.low_grip_n, self.switch_deg, self.high_grip_n, self.protocol.steps, self.protocol.step_s,
        first_slide.map(|a| format!("{a:.0}°")).unwrap_or_else(|| "no angle of the sweep".into()),
        first_stuck.map(|a| format!("{a:.0}°")).unwrap_or_else(|| "no angle of the sweep".into())
    );
        (csv, report)
    }
}

#[derive(Debug, Serialize)]
pub struct ObjectResult {
    pub name: String,
    /// Speed of the grasped (marker) point under the random steps.
    pub velocity_mm_s: MeanStd,
    /// |yaw rate| over the same frames (deg/s).
    pub rotation_deg_s: MeanStd,
    /// Per-step net speed of the grasped point and |yaw rate| (what `motion` is decided on).
    pub net_velocity_mm_s: MeanStd,
    pub net_rotation_deg_s: MeanStd,
    /// "translates" | "rotates" | "holds" (`vfm_experiments::mechanism::Motion`).
    pub motion: String,
    pub accuracy_mm: MeanStd,
    pub reached: usize,
    pub goals: usize,
    /// Per goal (s): shorter for an object that does not translate.
    pub goal_timeout_s: f64,
    /// Where the pad grasps the object, in the object's frame (mm): its marker.
    pub grasp_mm: [f64; 2],
    pub thesis_velocity_mm_s: Option<MeanStd>,
    pub thesis_accuracy_mm: Option<MeanStd>,
    pub thesis_motion: String,
}

#[derive(Debug, Serialize)]
pub struct ObjectsResults {
    pub objects: Vec<ObjectResult>,
    pub setup: RunSetup,
    pub model: String,
    pub grip_n: f64,
    pub protocol: StepProtocol,
}

impl ObjectsResults {
    /// `points.csv` and `report.md`; `marker_grasp_within`: the fraction of the grasp's reach within
    /// which an object is grasped at its marker; `goals`: goals per object for the accuracy.
    pub fn csv_and_report(&self, marker_grasp_within: f64, goals: usize) -> (String, String) {
        let mut csv = String::from("object,velocity_mean_mm_s,velocity_std_mm_s,rotation_mean_deg_s,rotation_std_deg_s,net_velocity_mm_s,net_rotation_deg_s,motion,accuracy_mean_mm,accuracy_std_mm,reached,goals\n");
        let mut table = String::new();
        let show = |m: &Option<MeanStd>| m.map(|m| m.to_string()).unwrap_or_else(|| "—".into());
        for o in &self.objects {
            let _ = writeln!(
                csv,
                "{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{},{:.4},{:.4},{},{}",
                o.name,
                o.velocity_mm_s.mean,
                o.velocity_mm_s.std,
                o.rotation_deg_s.mean,
                o.rotation_deg_s.std,
                o.net_velocity_mm_s.mean,
                o.net_rotation_deg_s.mean,
                o.motion,
                o.accuracy_mm.mean,
                o.accuracy_mm.std,
                o.reached,
                o.goals
            );
            let _ = writeln!(
                table,
                "| {} | {} | {} | {} | {:.2} / {:.1} | {} | {} | {} | {} | {}/{} |",
                o.name,
                o.velocity_mm_s,
                show(&o.thesis_velocity_mm_s),
                o.rotation_deg_s,
                o.net_velocity_mm_s.mean,
                o.net_rotation_deg_s.mean,
                o.motion,
                o.thesis_motion,
                o.accuracy_mm,
                show(&o.thesis_accuracy_mm),
                o.reached,
                o.goals
            );
        }
        let mut notes = String::new();
        for o in self.objects.iter().filter(|o| o.motion != "translates") {
            let _ = writeln!(
            notes,
            "- `{}` does not translate here: its goals ran {} s each instead of the full timeout.",
            o.name, o.goal_timeout_s
        );
        }
        let cardboard = match self.objects.iter().find(|o| o.name == "cardboard") {
        Some(o) => format!(
            "The cardboard in the twin {} (grasped point {:.2} mm/s net, yaw {:.1} deg/s net); the thesis: it rotated about the contact point and did not translate. {}",
            o.motion, o.net_velocity_mm_s.mean, o.net_rotation_deg_s.mean,
            if o.motion == "rotates" {
                "The twin turns it as the thesis saw: the dent locks the contact, and the drive's torque through the lever to the COM rectifies \
                 through the pad's torsional stick-slip (the torsion sticks while the normal force is high, slips while it is low; docs/reduced-model.md). "
            } else {
                "Missing for the rotation here: the drive's torque about the contact, through the lever to the COM, did not rectify over these steps. \
                 The dent does let it turn about the contact: tilted 30° with its COM 22 mm to the side, gravity swings it ~68° about the contact \
                 in 0.6 s while the contact point stays within 0.5 mm, and level with its COM 20 mm to the side of the drive it turns ~14° in 1 s \
                 (`tests/mechanism.rs`). "
            }
        ),
        None => String::new(),
    };
        let report = format!(
        "# Table 5.3 in the twin: everyday objects\n\nSetup: {}.\n\nModel `{}`, f_b = {} N, {} random steps of {} s. Each object is grasped at its COM, as calibrated, \
         except the cardboard, grasped at its marker (the point the thesis drove, with the COM off the contact; only a marker within {:.0} % of the grasp \
         reach is, so that the random steps keep the object in the grasp) (`grasp_mm` in results.json); the grasped point is tracked, and the accuracy is over {} goals driving it.\n\n\
         | object | velocity (mm/s) | thesis | yaw rate (deg/s) | net per step (mm/s / deg/s) | motion | thesis | accuracy (mm) | thesis | reached |\n|---|---|---|---|---|---|---|---|---|---|\n{table}\n\
         Motion: `translates` when the grasped point's net speed per step exceeds {} mm/s, else `rotates` when its net |yaw rate| per step > {} deg/s, else `holds` \
         (the per-frame speed of a point stuck to the vibrating pad is ~2 mm/s of aliased 200 Hz oscillation, not motion).\n{notes}\n{cardboard}\
         Missing physics: the twin's objects are rigid plates. The clamp's dent in the cardboard is modelled only as a contact property \
         (models/vfm/params.json `objects.cardboard`, see models/README.md), not as a deformable or indented board; \
         the paper sheet's flexibility is not modelled. \
         The drift is strongest where the pad and the object stuck to it resonate on the bending plate along ξ (√(k_ξ/(m_pad + M))/2π, \
         191 Hz for the 10.43 g ruler, 249 Hz the knife): so in the twin a heavier object is faster up to ~10 g, where the thesis measured heavier objects slower \
         (the plate's stiffness and the ERM's strength are assumptions; docs/experiments.md, \"Why the ruler is out of reach\").\n\n![plot](velocity_by_object.png)\n",
        self.setup, self.model, self.grip_n, self.protocol.steps, self.protocol.step_s, marker_grasp_within * 100.0, goals, TRANSLATES_ABOVE_MM_S, ROTATES_ABOVE_DEG_S
    );
        (csv, report)
    }
}
