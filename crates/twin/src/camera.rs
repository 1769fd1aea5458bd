//! The twin's overhead webcam: off-screen frames of the MuJoCo scene (mujoco-rs `renderer`, an EGL
//! pbuffer; Mesa's llvmpipe where there is no GPU and no display), its intrinsics from the MuJoCo
//! camera, the marker layout read from the model, a 30 Hz frame clock in simulated time, and the
//! kinematic posing and ground-truth visibility that `vfm camera-check` needs. The tracking itself
//! is `vfm_vision`, the same code that reads the real webcam.

use mujoco_rs::prelude::*;
use mujoco_rs::renderer::MjRenderer;
use nalgebra::{Matrix3, Vector3};

use super::arm;
use super::names::*;
use super::scene::SceneKind;
use super::sim::{ArmMode, Twin};
use super::TwinError;
use vfm_vision::layout::LAYOUT_VERSION;
use vfm_vision::markers::DICTIONARY_NAME;
use vfm_vision::tracker::TrackerSettings;
use vfm_vision::{
    CameraIntrinsics, Degradation, Frame, MarkerLayout, ObjectBoard, ObjectMarker, ObjectTracker,
    Observation, ReferenceMarker, VisionError,
};

/// Frame rate of the thesis' webcam (Hz); the twin renders at this rate of simulated time.
pub const CAMERA_RATE_HZ: f64 = 30.0;
/// Image size of the overhead camera (px).
pub const IMAGE_WIDTH: u32 = 640;
pub const IMAGE_HEIGHT: u32 = 480;
/// MuJoCo maps a 2-D texture onto a box's +z face with the image's right along the geom's x and
/// its top along the geom's +y, so a label's marker frame is its geom frame (measured: the detected
/// marker yaw matches the site yaw within 0.1 deg).
pub const TEXTURE_YAW_RAD: f64 = 0.0;

/// What can go wrong rendering the twin's camera.
#[derive(Debug, thiserror::Error)]
pub enum CameraError {
    #[error("off-screen renderer: {0} (needs libegl1, libegl-mesa0 and libgl1-mesa-dri)")]
    Renderer(String),
    #[error("model is missing the {kind} `{name}` the camera needs")]
    MissingName { kind: &'static str, name: String },
    #[error("the {site} site needs user data \"ArUco id, printed size mm\" (got {got:?})")]
    MarkerUserData { site: String, got: Vec<f64> },
    #[error(transparent)]
    Twin(#[from] TwinError),
    #[error(transparent)]
    Vision(#[from] VisionError),
}

fn find(
    model: &MjModel,
    kind: MjtObjBase,
    kind_name: &'static str,
    name: &str,
) -> Result<usize, CameraError> {
    model
        .name_to_id(kind, name)
        .ok_or_else(|| CameraError::MissingName {
            kind: kind_name,
            name: name.to_string(),
        })
}

/// Ideal pinhole intrinsics of a MuJoCo camera rendered at `width`×`height`: f = 0.5·H/tan(fovy/2),
/// principal point at the image centre, no distortion.
pub fn intrinsics_of(
    model: &MjModel,
    camera: &str,
    width: u32,
    height: u32,
) -> Result<CameraIntrinsics, CameraError> {
    let id = find(model, MjtObjBase::mjOBJ_CAMERA, "camera", camera)?;
    let fovy = model.cam_fovy()[id];
    Ok(CameraIntrinsics::from_fovy(
        width,
        height,
        fovy,
        &format!("MuJoCo camera `{camera}` (fovy {fovy} deg)"),
    ))
}

/// The twin's overhead camera.
pub struct TwinCamera {
    /// A copy of the twin's model (without multisampling) and of its state: the camera's
    /// intrinsics are set per window on this copy, and the state to render is loaded into it.
    data: MjData<Box<MjModel>>,
    /// The whole frame's renderer, and the tracking windows' (MuJoCo's renderer has a fixed size:
    /// every window is rendered at the largest size asked so far, so it is made a few times at
    /// the start and then kept).
    whole: MjRenderer,
    window: Option<((u32, u32), MjRenderer)>,
    intrinsics: CameraIntrinsics,
    camera_id: usize,
    /// The marker sites a tracking window must hold (the reference's and the object's) and each
    /// one's printed side (m).
    marker_sites: Vec<(usize, f64)>,
    /// The 30 Hz grid, by physics step from the first frame.
    schedule: Option<vfm_core::FrameSchedule>,
    /// Each geom's own visibility group, restored on geoms in view; `None` when a light casts
    /// shadows (a geom out of view may shade one in view, so none is culled).
    geom_groups: Option<Vec<i32>>,
}

/// A tracking window's corners lie on this grid of sensor pixels, so that its JPEG blocks are the
/// whole frame's; its size grows in steps of [`WINDOW_SIZE_STEP_PX`].
const WINDOW_ORIGIN_STEP_PX: u32 = 16;
const WINDOW_SIZE_STEP_PX: u32 = 32;
/// Pixels kept around each marker's quiet zone: the blur's reach and a JPEG block (8), then the
/// largest adaptive-threshold window's half (16), so the markers' pixels and their thresholds are
/// the whole frame's.
const WINDOW_MARGIN_PX: f64 = 24.0;
/// A window larger than this share of the sensor is rendered as the whole frame.
const MAX_WINDOW_SHARE: f64 = 0.6;
/// The visibility group a geom out of a frame's view is moved to: one the renderers hide (MuJoCo
/// shows groups 0-2 by default; the models put nothing in 5).
const CULLED_GROUP: i32 = 5;
/// Pixel pitch of the sensor MuJoCo is given for a window (m): only ratios matter.
const PIXEL_PITCH_M: f32 = 1e-6;

/// A rectangle of sensor pixels.
#[derive(Debug, Clone, Copy)]
struct PixelRect {
    x: u32,
    y: u32,
    width: u32,
    height: u32,
}

impl TwinCamera {
    /// A 640×480 renderer of the `overhead` camera for this twin's model.
    pub fn new(twin: &Twin) -> Result<Self, CameraError> {
        Self::for_model(twin.model())
    }

    /// The same for a model (a copy of the twin's, on another thread).
    pub fn for_model(model: &MjModel) -> Result<Self, CameraError> {
        let camera_id = find(model, MjtObjBase::mjOBJ_CAMERA, "camera", OVERHEAD_CAMERA)?;
        // The tracking frame is rendered without multisampling: a webcam does not antialias
        // either, and 4x MSAA is most of llvmpipe's cost (the screenshot and the viewer keep it).
        let mut tracking_model = model.clone();
        tracking_model.vis_mut().quality.offsamples = 0;
        // Round geoms tessellated less finely than MuJoCo's 28 × 16: the triangles are a fixed
        // cost of every frame, however small the window (llvmpipe: 1.5 ms of a 256×256 window's
        // 3.2), and the tracker sees only the flat markers; at 20 slices a round silhouette is
        // within 1.2 % of its radius (a pixel of the disk's rim).
        tracking_model.vis_mut().quality.numslices = 20;
        tracking_model.vis_mut().quality.numstacks = 10;
        let reference = find(model, MjtObjBase::mjOBJ_SITE, "site", REFERENCE_MARKER_SITE)?;
        let mut marker_sites = vec![(
            reference,
            marker_user(model, reference, REFERENCE_MARKER_SITE)?.1 * 1e-3,
        )];
        for (site, name) in object_marker_sites(model) {
            marker_sites.push((site, marker_user(model, site, &name)?.1 * 1e-3));
        }
        let shadows = tracking_model.light_castshadow().iter().any(|&c| c);
        let geom_groups = (!shadows).then(|| tracking_model.geom_group().to_vec());
        let whole = renderer_of(&tracking_model, camera_id, IMAGE_WIDTH, IMAGE_HEIGHT)?;
        Ok(Self {
            data: MjData::new(Box::new(tracking_model)),
            whole,
            window: None,
            intrinsics: intrinsics_of(model, OVERHEAD_CAMERA, IMAGE_WIDTH, IMAGE_HEIGHT)?,
            camera_id,
            marker_sites,
            schedule: None,
            geom_groups,
        })
    }

    pub fn intrinsics(&self) -> &CameraIntrinsics {
        &self.intrinsics
    }

    /// Renders the twin's current state: the whole frame.
    pub fn render(&mut self, twin: &Twin) -> Result<Frame, CameraError> {
        self.load_state(twin.data().qpos());
        self.render_window(None)
    }

    /// Renders what the tracker needs of the twin's current state: the window of the sensor that
    /// holds every marker (the reference's and the object's, with their quiet zones and margins
    /// for the realism's and the detector's reach), or the whole frame when that is most of it.
    /// Its pixels are the whole frame's there (to a grey level on a pixel or two of thousands:
    /// the rasteriser's rounding), at a fraction of the cost.
    pub fn render_tracking(&mut self, twin: &Twin) -> Result<Frame, CameraError> {
        self.render_tracking_state(twin.data().qpos())
    }

    /// The same for a state given by its joint positions (the only thing that moves a body).
    pub fn render_tracking_state(&mut self, qpos: &[f64]) -> Result<Frame, CameraError> {
        self.load_state(qpos);
        let window = self.tracking_window();
        self.render_window(window)
    }

    /// Poses, then the camera's and the lights' frames, of a state.
    fn load_state(&mut self, qpos: &[f64]) {
        self.data.qpos_mut().copy_from_slice(qpos);
        self.data.kinematics();
        self.data.camlight();
    }

    /// The tracking window of the loaded state, `None` for the whole frame.
    fn tracking_window(&self) -> Option<PixelRect> {
        let (cam_pos, cam_rot) = camera_pose_cv(&self.data, self.camera_id);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for &(site, side_m) in &self.marker_sites {
            let p = self.data.site_xpos()[site];
            let r = Matrix3::from_row_slice(&self.data.site_xmat()[site]);
            // the border and a module of quiet zone around it (a 4×4 marker is 6 modules wide)
            let half = side_m * (0.5 + 1.0 / 6.0);
            for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let corner =
                    Vector3::new(p[0], p[1], p[2]) + r * Vector3::new(sx * half, sy * half, 0.0);
                let c = cam_rot.transpose() * (corner - cam_pos);
                if c.z <= 0.0 {
                    return None;
                }
                let [u, v] = self.intrinsics.project([c.x / c.z, c.y / c.z, 1.0]);
                lo = [lo[0].min(u), lo[1].min(v)];
                hi = [hi[0].max(u), hi[1].max(v)];
            }
        }
        let (w, h) = (IMAGE_WIDTH, IMAGE_HEIGHT);
        let clamp = |v: f64, max: u32| v.clamp(0.0, f64::from(max)) as u32;
        let snap_down = |v: u32| v / WINDOW_ORIGIN_STEP_PX * WINDOW_ORIGIN_STEP_PX;
        let x0 = snap_down(clamp(lo[0] - WINDOW_MARGIN_PX, w));
        let y0 = snap_down(clamp(lo[1] - WINDOW_MARGIN_PX, h));
        let x1 = clamp(hi[0] + WINDOW_MARGIN_PX, w);
        let y1 = clamp(hi[1] + WINDOW_MARGIN_PX, h);
        let size = |from: u32, to: u32, max: u32| {
            (to.saturating_sub(from).div_ceil(WINDOW_SIZE_STEP_PX) * WINDOW_SIZE_STEP_PX).min(max)
        };
        // at least the window renderer's size (the window is rendered at that size anyway); a
        // window that outgrows it grows by a step more, so the renderer is seldom made again
        let (have_w, have_h) = self.window.as_ref().map_or((0, 0), |(size, _)| *size);
        let grown = |need: u32, have: u32, max: u32| {
            if need <= have {
                have
            } else {
                (need + WINDOW_SIZE_STEP_PX).min(max)
            }
        };
        let (width, height) = (
            grown(size(x0, x1, w), have_w, w),
            grown(size(y0, y1, h), have_h, h),
        );
        if width == 0
            || height == 0
            || f64::from(width * height) > MAX_WINDOW_SHARE * f64::from(w * h)
        {
            return None;
        }
        // a window that would overhang the sensor is moved back onto it (off the 16-px grid only
        // at the sensor's far edge)
        Some(PixelRect {
            x: x0.min(w - width),
            y: y0.min(h - height),
            width,
            height,
        })
    }

    /// Renders the loaded state: the window `rect` of the sensor, or the whole frame. A window
    /// is MuJoCo's camera with its sensor cut down to the window and the principal point moved
    /// with it (an off-centre frustum), so the window shows exactly the whole frame's pixels.
    fn render_window(&mut self, rect: Option<PixelRect>) -> Result<Frame, CameraError> {
        let (w, h) = (IMAGE_WIDTH, IMAGE_HEIGHT);
        let rect = rect.unwrap_or(PixelRect {
            x: 0,
            y: 0,
            width: w,
            height: h,
        });
        let whole = rect.width == w && rect.height == h;
        let id = self.camera_id;
        let f_px = self.intrinsics.fx as f32;
        {
            // SAFETY: only the overhead camera's sensor description changes; nothing holds a
            // reference into the model's arrays.
            let model = unsafe { self.data.model_mut() };
            if whole {
                // the field of view as the model gives it
                model.cam_sensorsize_mut()[id] = [0.0, 0.0];
            } else {
                let p = PIXEL_PITCH_M;
                let offset = |from: u32, size: u32, sensor: u32| {
                    (from as f32 + size as f32 / 2.0 - sensor as f32 / 2.0) * p
                };
                model.cam_sensorsize_mut()[id] = [rect.width as f32 * p, rect.height as f32 * p];
                model.cam_intrinsic_mut()[id] = [
                    f_px * p,
                    f_px * p,
                    offset(rect.x, rect.width, w),
                    offset(rect.y, rect.height, h),
                ];
            }
        }
        self.cull_geoms_out_of(rect);
        let renderer = if whole {
            &mut self.whole
        } else {
            let size = (rect.width, rect.height);
            if self.window.as_ref().is_none_or(|(have, _)| *have != size) {
                let renderer = renderer_of(self.data.model(), id, rect.width, rect.height)?;
                self.window = Some((size, renderer));
            }
            &mut self.window.as_mut().expect("just made").1
        };
        renderer
            .sync_data(&mut self.data)
            .map_err(|e| CameraError::Renderer(format!("{e:?}")))?;
        renderer
            .render()
            .map_err(|e| CameraError::Renderer(format!("{e:?}")))?;
        let rgb = renderer
            .rgb_flat()
            .ok_or_else(|| CameraError::Renderer("RGB rendering is off".into()))?;
        let frame = Frame::new(rect.width, rect.height, rgb.to_vec())?;
        Ok(if whole {
            frame
        } else {
            frame.in_window(rect.x, rect.y, w, h)?
        })
    }

    /// Hides the geoms whose bounding spheres lie wholly outside the frustum of `rect` (a pixel
    /// more on each side, against the rasteriser's rounding): they draw no pixel of it, and every
    /// frame's triangles cost llvmpipe whatever the window's size (the arm's capsules are most
    /// of a small window's render). Planes, unbounded, always stay.
    fn cull_geoms_out_of(&mut self, rect: PixelRect) {
        let Some(groups) = &self.geom_groups else {
            return;
        };
        let (cam_pos, cam_rot) = camera_pose_cv(&self.data, self.camera_id);
        let k = &self.intrinsics;
        // inward normals of the window's four side planes, in the camera's frame
        let (left, right) = (
            (f64::from(rect.x) - 1.0 - k.cx) / k.fx,
            (f64::from(rect.x + rect.width) + 1.0 - k.cx) / k.fx,
        );
        let (top, bottom) = (
            (f64::from(rect.y) - 1.0 - k.cy) / k.fy,
            (f64::from(rect.y + rect.height) + 1.0 - k.cy) / k.fy,
        );
        let planes = [
            Vector3::new(1.0, 0.0, -left).normalize(),
            Vector3::new(-1.0, 0.0, right).normalize(),
            Vector3::new(0.0, 1.0, -top).normalize(),
            Vector3::new(0.0, -1.0, bottom).normalize(),
        ];
        let in_view: Vec<bool> = (0..groups.len())
            .map(|g| {
                let r = self.data.model().geom_rbound()[g];
                if r <= 0.0 {
                    return true;
                }
                let p = self.data.geom_xpos()[g];
                let c = cam_rot.transpose() * (Vector3::new(p[0], p[1], p[2]) - cam_pos);
                c.z > -r && planes.iter().all(|n| n.dot(&c) > -r)
            })
            .collect();
        // SAFETY: only the visibility groups change; nothing holds a reference into the model.
        let model = unsafe { self.data.model_mut() };
        for ((group, &own), shown) in model.geom_group_mut().iter_mut().zip(groups).zip(in_view) {
            *group = if shown { own } else { CULLED_GROUP };
        }
    }

    /// The 30 Hz clock in simulated time: a frame and its time stamp (the simulated time it shows)
    /// when the twin has reached the step of the next frame of the 30 Hz grid (frame k at the step
    /// nearest k/30 s from the first), `None` between frames. The first call renders and starts
    /// the grid.
    pub fn render_if_due(&mut self, twin: &mut Twin) -> Result<Option<(Frame, f64)>, CameraError> {
        match self.due(twin) {
            Some(now) => Ok(Some((self.render(twin)?, now))),
            None => Ok(None),
        }
    }

    /// The same, rendering what the tracker needs ([`TwinCamera::render_tracking`]).
    pub fn render_tracking_if_due(
        &mut self,
        twin: &mut Twin,
    ) -> Result<Option<(Frame, f64)>, CameraError> {
        match self.due(twin) {
            Some(now) => Ok(Some((self.render_tracking(twin)?, now))),
            None => Ok(None),
        }
    }

    /// The simulated time when a frame of the 30 Hz grid is due now (and counts it as taken).
    fn due(&mut self, twin: &Twin) -> Option<f64> {
        let now = twin.sim_time_s();
        let schedule = self.schedule.get_or_insert_with(|| {
            vfm_core::FrameSchedule::new(now, twin.timestep_s(), 1.0 / CAMERA_RATE_HZ)
        });
        if !schedule.due(now) {
            return None;
        }
        schedule.taken(now);
        Some(now)
    }

    /// World pose of the camera: position and rotation with OpenCV's axes (x right, y down, z
    /// forward).
    pub fn pose_world(&self, twin: &Twin) -> (Vector3<f64>, Matrix3<f64>) {
        camera_pose_cv(twin.data(), self.camera_id)
    }
}

/// An off-screen RGB renderer of camera `camera_id`.
fn renderer_of(
    model: &MjModel,
    camera_id: usize,
    width: u32,
    height: u32,
) -> Result<MjRenderer, CameraError> {
    MjRenderer::builder()
        .width(width)
        .height(height)
        .rgb(true)
        .depth(false)
        .camera(MjvCamera::new_fixed(camera_id))
        .build(model)
        .map(|mut renderer| {
            renderer.opts_mut().geomgroup[CULLED_GROUP as usize] = 0;
            renderer
        })
        .map_err(|e| CameraError::Renderer(format!("{e:?}")))
}

/// A camera's world position and rotation with OpenCV's axes (x right, y down, z forward).
fn camera_pose_cv(data: &MjData<Box<MjModel>>, camera_id: usize) -> (Vector3<f64>, Matrix3<f64>) {
    let p = data.cam_xpos()[camera_id];
    let m = Matrix3::from_row_slice(&data.cam_xmat()[camera_id]);
    // MuJoCo cameras look along -z with y up: flip y and z.
    let cv = Matrix3::from_columns(&[m.column(0).into_owned(), -m.column(1), -m.column(2)]);
    (Vector3::new(p[0], p[1], p[2]), cv)
}

fn marker_user(model: &MjModel, site: usize, name: &str) -> Result<(i32, f64), CameraError> {
    let n = model.ffi().nuser_site.max(0) as usize;
    let user = model
        .site_user()
        .get(site * n..(site + 1) * n)
        .map(|u| u.to_vec())
        .unwrap_or_default();
    match user.as_slice() {
        [id, size, ..] if *id >= 0.0 && id.fract() == 0.0 && *size > 0.0 => Ok((*id as i32, *size)),
        _ => Err(CameraError::MarkerUserData {
            site: name.to_string(),
            got: user,
        }),
    }
}

fn site_world(twin: &Twin, site: usize) -> (Vector3<f64>, Matrix3<f64>) {
    let p = twin.data().site_xpos()[site];
    (
        Vector3::new(p[0], p[1], p[2]),
        Matrix3::from_row_slice(&twin.data().site_xmat()[site]),
    )
}

/// The object's marker board sites (`object_marker_0`, `object_marker_1`, ... while they exist).
pub fn object_marker_sites(model: &MjModel) -> Vec<(usize, String)> {
    (0..)
        .map(object_marker_name)
        .map_while(|name| {
            model
                .name_to_id(MjtObjBase::mjOBJ_SITE, &name)
                .map(|id| (id, name))
        })
        .collect()
}

/// The marker layout of the twin's model: the reference marker's pose in frame O and the object's
/// marker board (each marker's place on the object), with the ids and printed sizes from the sites'
/// user data.
pub fn marker_layout(twin: &Twin) -> Result<MarkerLayout, CameraError> {
    let model = twin.model();
    let ref_site = find(model, MjtObjBase::mjOBJ_SITE, "site", REFERENCE_MARKER_SITE)?;
    let sites = object_marker_sites(model);
    if sites.is_empty() {
        return Err(CameraError::MissingName {
            kind: "site",
            name: object_marker_name(0),
        });
    }
    let body = find(model, MjtObjBase::mjOBJ_BODY, "body", OBJECT_BODY)?;
    let (ref_id, ref_mm) = marker_user(model, ref_site, REFERENCE_MARKER_SITE)?;
    let (o, ro) = twin.frame_o_world();
    let (p, r) = site_world(twin, ref_site);
    let p_o = ro.transpose() * (p - o);
    let r_o = ro.transpose() * r;
    let (pb, rb) = {
        let x = twin.data().xpos()[body];
        (
            Vector3::new(x[0], x[1], x[2]),
            Matrix3::from_row_slice(&twin.data().xmat()[body]),
        )
    };
    let mut markers = Vec::new();
    let mut top_o = f64::NEG_INFINITY;
    for (site, name) in &sites {
        let (id, size_mm) = marker_user(model, *site, name)?;
        let (ps, rs) = site_world(twin, *site);
        let offset = rb.transpose() * (ps - pb);
        let r_local = rb.transpose() * rs;
        top_o = top_o.max((ro.transpose() * (ps - o)).z);
        markers.push(ObjectMarker {
            id,
            size_mm,
            offset_m: [offset.x, offset.y],
            yaw_rad: r_local[(1, 0)].atan2(r_local[(0, 0)]) + TEXTURE_YAW_RAD,
        });
    }
    Ok(MarkerLayout {
        version: LAYOUT_VERSION,
        dictionary: DICTIONARY_NAME.to_string(),
        reference: ReferenceMarker {
            id: ref_id,
            size_mm: ref_mm,
            position_o_m: [p_o.x, p_o.y],
            yaw_o_rad: r_o[(1, 0)].atan2(r_o[(0, 0)]) + TEXTURE_YAW_RAD,
            height_above_object_m: p_o.z - top_o,
        },
        objects: vec![ObjectBoard {
            object: twin.config().object.file_stem().to_string(),
            markers,
        }],
    })
}

/// Puts the arm at `inclination_deg` and the object at (x, y, yaw) in frame O without dynamics (the
/// grip as made by `Twin::new` is kept), for rendering known poses.
pub fn pose_kinematically(
    twin: &mut Twin,
    inclination_deg: f64,
    x_m: f64,
    y_m: f64,
    yaw_rad: f64,
) -> Result<(), CameraError> {
    let q = arm::inclined_pose_rad(inclination_deg);
    let mut adr = Vec::new();
    {
        let model = twin.model();
        let servoed = model
            .name_to_id(MjtObjBase::mjOBJ_JOINT, ARM_JOINTS[0])
            .is_some();
        let fixed_arm =
            twin.config().scene == SceneKind::Full && twin.config().arm == ArmMode::Fixed;
        if fixed_arm && (inclination_deg - twin.config().inclination_deg).abs() > 1e-9 {
            return Err(CameraError::Twin(TwinError::InvalidSetting(format!(
                "the arm is compiled rigid at {}°: posing it at {inclination_deg}° needs \
                 ArmMode::Servoed",
                twin.config().inclination_deg
            ))));
        }
        if servoed {
            for name in ARM_JOINTS {
                adr.push(
                    model.jnt_qposadr()[find(model, MjtObjBase::mjOBJ_JOINT, "joint", name)?]
                        as usize,
                );
            }
        }
        for name in [OBJECT_JOINTS[0], OBJECT_JOINTS[1], OBJECT_JOINTS[3]] {
            adr.push(
                model.jnt_qposadr()[find(model, MjtObjBase::mjOBJ_JOINT, "joint", name)?] as usize,
            );
        }
    }
    let data = twin.data_mut();
    let n_arm = adr.len() - 3;
    for (i, &a) in adr[..n_arm].iter().enumerate() {
        data.qpos_mut()[a] = q[i];
    }
    for (v, &a) in [x_m, y_m, yaw_rad].iter().zip(&adr[n_arm..]) {
        data.qpos_mut()[a] = *v;
    }
    data.forward();
    Ok(())
}

/// Ground-truth visibility from the camera: the reference marker and at least one marker of the
/// object's board in full view.
pub fn markers_visible(twin: &mut Twin, camera: &TwinCamera) -> Result<bool, CameraError> {
    Ok(marker_visible(twin, camera, REFERENCE_MARKER_GEOM)?
        && visible_object_markers(twin, camera)? > 0)
}

/// How many of the object's board markers are in full view by ground truth ([`marker_visible`]).
pub fn visible_object_markers(twin: &mut Twin, camera: &TwinCamera) -> Result<usize, CameraError> {
    let names: Vec<String> = object_marker_sites(twin.model())
        .into_iter()
        .map(|(_, n)| n)
        .collect();
    let mut count = 0;
    for name in names {
        if marker_visible(twin, camera, &name)? {
            count += 1;
        }
    }
    Ok(count)
}

/// Ground-truth visibility of a marker label geom from the camera: rays from the camera to the
/// label's centre, corners and edge midpoints (quiet zone included) must first hit the label, rays
/// to a ring 12 % outside it must hit nothing in front of the label's plane but the body carrying
/// it (no occluder's edge next to the marker), and all must fall inside the image. Visible geom
/// groups 0-2 only.
pub fn marker_visible(
    twin: &mut Twin,
    camera: &TwinCamera,
    label_geom: &str,
) -> Result<bool, CameraError> {
    let (geom, body, size, centre, rot) = {
        let model = twin.model();
        let g = find(model, MjtObjBase::mjOBJ_GEOM, "geom", label_geom)?;
        let s = model.geom_size()[g];
        let p = twin.data().geom_xpos()[g];
        (
            g,
            model.geom_bodyid()[g] as usize,
            s,
            Vector3::new(p[0], p[1], p[2]),
            Matrix3::from_row_slice(&twin.data().geom_xmat()[g]),
        )
    };
    let (cam, cam_rot) = camera.pose_world(twin);
    let groups: [u8; 6] = [1, 1, 1, 0, 0, 0];
    let points = [
        (0.0, 0.0),
        (1.0, 1.0),
        (1.0, -1.0),
        (-1.0, 1.0),
        (-1.0, -1.0),
        (1.0, 0.0),
        (-1.0, 0.0),
        (0.0, 1.0),
        (0.0, -1.0),
    ];
    for (scale, ring) in [(0.99, false), (1.12, true)] {
        for (a, b) in points.iter().skip(usize::from(ring)) {
            // the label faces the camera with its +z face (both labels are built that way)
            let target =
                centre + rot * Vector3::new(a * size[0] * scale, b * size[1] * scale, size[2]);
            let dir = target - cam;
            let c = cam_rot.transpose() * dir;
            let [u, v] = camera.intrinsics().project_ideal([c.x, c.y, c.z]);
            if c.z <= 0.0
                || u < 0.0
                || v < 0.0
                || u > f64::from(IMAGE_WIDTH - 1)
                || v > f64::from(IMAGE_HEIGHT - 1)
            {
                return Ok(false);
            }
            // mj_ray's distance is in units of `dir`: below 1 means hit before the label's plane.
            let (hit, distance) = twin.data_mut().ray(
                &[cam.x, cam.y, cam.z],
                &[dir.x, dir.y, dir.z],
                Some(&groups),
                true,
                None,
                None,
            );
            let ok = match hit {
                Some(h) if ring => {
                    twin.model().geom_bodyid()[h] as usize == body || distance > 0.995
                }
                Some(h) => h == geom,
                None => ring,
            };
            if !ok {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

/// The twin's pose source for closed loops: the overhead camera at 30 Hz of simulated time, the
/// realism knobs, and the same tracker a real webcam feeds.
pub struct TwinTracking {
    camera: TwinCamera,
    tracker: ObjectTracker,
    degradation: Degradation,
    seed: u64,
    frames: u64,
    /// The last frame the tracker saw (after the realism knobs) and its detections, for the viewer.
    last_frame: Option<Frame>,
    last_detections: Vec<vfm_core::MarkerDetection>,
    last_markers: vfm_core::FrameMarkers,
}

impl TwinTracking {
    /// Tracks the twin's object with its own marker layout and camera intrinsics.
    pub fn new(twin: &Twin, degradation: Degradation, seed: u64) -> Result<Self, CameraError> {
        degradation.validate()?;
        let camera = TwinCamera::new(twin)?;
        let layout = marker_layout(twin)?;
        let object = twin.config().object.file_stem();
        let tracker = ObjectTracker::new(
            camera.intrinsics().clone(),
            &layout,
            object,
            TrackerSettings::default(),
        )?;
        Ok(Self {
            camera,
            tracker,
            degradation,
            seed,
            frames: 0,
            last_frame: None,
            last_detections: Vec::new(),
            last_markers: vfm_core::FrameMarkers::default(),
        })
    }

    /// Call after every stepping chunk: an observation when a 30 Hz frame was due, `None`
    /// otherwise.
    pub fn poll(&mut self, twin: &mut Twin) -> Result<Option<Observation>, CameraError> {
        let Some((frame, t)) = self.camera.render_tracking_if_due(twin)? else {
            return Ok(None);
        };
        self.observe(frame, t).map(Some)
    }

    /// A frame now, whatever the camera's own 30 Hz grid says: for a caller that keeps the schedule
    /// (the twin's rig, on the run loop's ticks).
    pub fn capture(&mut self, twin: &mut Twin) -> Result<Observation, CameraError> {
        let t = twin.sim_time_s();
        let frame = self.camera.render_tracking(twin)?;
        self.observe(frame, t)
    }

    fn observe(&mut self, frame: Frame, t: f64) -> Result<Observation, CameraError> {
        self.frames += 1;
        let captured = track_frame(
            &self.degradation,
            self.seed,
            self.frames,
            &mut self.tracker,
            &frame,
            t,
        )?;
        self.last_detections = captured.detections;
        self.last_markers = captured.markers;
        self.last_frame = Some(captured.frame);
        Ok(captured.observation)
    }

    /// The ids and fit of the last frame the tracker saw.
    pub fn last_markers(&self) -> &vfm_core::FrameMarkers {
        &self.last_markers
    }

    /// The last frame the tracker saw, if any.
    pub fn last_frame(&self) -> Option<&Frame> {
        self.last_frame.as_ref()
    }

    /// The markers detected in the last frame.
    pub fn last_detections(&self) -> &[vfm_core::MarkerDetection] {
        &self.last_detections
    }

    pub fn camera(&self) -> &TwinCamera {
        &self.camera
    }

    pub fn tracker(&self) -> &ObjectTracker {
        &self.tracker
    }
}

/// Frame number `frame_number` of a camera with these realism knobs and seed, degraded and
/// tracked: what [`TwinTracking`] and [`CameraThread`] both do with a rendered frame.
fn track_frame(
    degradation: &Degradation,
    seed: u64,
    frame_number: u64,
    tracker: &mut ObjectTracker,
    rendered: &Frame,
    t: f64,
) -> Result<CapturedFrame, CameraError> {
    let frame = degradation.apply(
        rendered,
        seed.wrapping_mul(1_000_003).wrapping_add(frame_number),
    )?;
    let observation = tracker.observe(&frame, t)?;
    Ok(CapturedFrame {
        markers: observation.frame_markers(tracker.last_detections()),
        detections: tracker
            .last_detections()
            .iter()
            .map(vfm_core::MarkerDetection::from)
            .collect(),
        observation,
        frame,
    })
}

/// What the camera thread made of one frame.
pub struct CapturedFrame {
    pub observation: Observation,
    pub markers: vfm_core::FrameMarkers,
    /// The frame as the tracker saw it (after the realism knobs) and its detections.
    pub frame: Frame,
    pub detections: Vec<vfm_core::MarkerDetection>,
}

/// The twin's camera on a thread of its own, for a camera that delivers frames late anyway (a
/// webcam, `latency_frames ≥ 1`): the frame taken at one tick is rendered, degraded and tracked on a
/// second core while the physics steps to the next, where it is delivered. The thread holds a copy
/// of the model and renders the state sent to it (the joints' positions: nothing else moves a
/// body), with the same realism seeds and tracker as [`TwinTracking`]'s.
pub struct CameraThread {
    jobs: Option<std::sync::mpsc::Sender<(Vec<f64>, f64)>>,
    done: std::sync::mpsc::Receiver<Result<CapturedFrame, String>>,
    in_flight: usize,
    handle: Option<std::thread::JoinHandle<()>>,
}

impl CameraThread {
    /// A camera thread carrying on from `from` (its frame count, for the realism's seeds, and its
    /// tracker's memory), so that it delivers what `from` would have.
    pub fn spawn(twin: &Twin, from: &TwinTracking) -> Result<Self, CameraError> {
        let (degradation, seed, frames_before) = (from.degradation, from.seed, from.frames);
        let learnt = from.tracker.learnt_corner_noise();
        degradation.validate()?;
        let model = twin.model().clone();
        let layout = marker_layout(twin)?;
        let object = twin.config().object.file_stem().to_string();
        let (job_tx, job_rx) = std::sync::mpsc::channel::<(Vec<f64>, f64)>();
        let (done_tx, done_rx) = std::sync::mpsc::channel();
        let (ready_tx, ready_rx) = std::sync::mpsc::channel::<Result<(), String>>();
        let handle = std::thread::Builder::new()
            .name("twin-camera".into())
            .spawn(move || {
                let setup = TwinCamera::for_model(&model).and_then(|camera| {
                    let tracker = ObjectTracker::new(
                        camera.intrinsics().clone(),
                        &layout,
                        &object,
                        TrackerSettings::default(),
                    )?;
                    Ok((camera, tracker))
                });
                let (mut camera, mut tracker) = match setup {
                    Ok(parts) => {
                        let _ = ready_tx.send(Ok(()));
                        parts
                    }
                    Err(e) => {
                        let _ = ready_tx.send(Err(e.to_string()));
                        return;
                    }
                };
                tracker.set_learnt_corner_noise(learnt);
                // frame numbers (the realism's seeds) carry on from the tracking's
                for (frames, (qpos, time_s)) in (frames_before + 1..).zip(job_rx) {
                    let captured = camera.render_tracking_state(&qpos).and_then(|frame| {
                        track_frame(&degradation, seed, frames, &mut tracker, &frame, time_s)
                    });
                    if done_tx.send(captured.map_err(|e| e.to_string())).is_err() {
                        break;
                    }
                }
            })
            .map_err(|e| CameraError::Renderer(format!("cannot start the camera thread: {e}")))?;
        match ready_rx.recv() {
            Ok(Ok(())) => {}
            Ok(Err(reason)) => return Err(CameraError::Renderer(reason)),
            Err(_) => return Err(CameraError::Renderer("the camera thread died".into())),
        }
        Ok(Self {
            jobs: Some(job_tx),
            done: done_rx,
            in_flight: 0,
            handle: Some(handle),
        })
    }

    /// Takes a frame of the twin's state now; it is rendered and tracked while the caller goes on.
    pub fn submit(&mut self, twin: &Twin) -> Result<(), CameraError> {
        let job = (twin.data().qpos().to_vec(), twin.sim_time_s());
        self.jobs
            .as_ref()
            .and_then(|jobs| jobs.send(job).ok())
            .ok_or_else(|| CameraError::Renderer("the camera thread stopped".into()))?;
        self.in_flight += 1;
        Ok(())
    }

    /// Every frame submitted but the newest, oldest first, waiting for them.
    pub fn collect_all_but_newest(&mut self) -> Result<Vec<CapturedFrame>, CameraError> {
        let mut out = Vec::new();
        while self.in_flight > 1 {
            out.extend(self.collect()?);
        }
        Ok(out)
    }

    /// The oldest frame submitted and not yet collected, waiting for it (`None`: none is).
    pub fn collect(&mut self) -> Result<Option<CapturedFrame>, CameraError> {
        if self.in_flight == 0 {
            return Ok(None);
        }
        self.in_flight -= 1;
        match self.done.recv() {
            Ok(Ok(captured)) => Ok(Some(captured)),
            Ok(Err(reason)) => Err(CameraError::Renderer(reason)),
            Err(_) => Err(CameraError::Renderer("the camera thread died".into())),
        }
    }
}

impl Drop for CameraThread {
    fn drop(&mut self) {
        self.jobs = None; // ends the thread's loop
        if let Some(handle) = self.handle.take() {
            let _ = handle.join();
        }
    }
}
