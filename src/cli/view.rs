//! `vfm view`: the twin live in MuJoCo's interactive viewer, driven from its panel and keys.

use std::path::{Path, PathBuf};

use clap::Args;
use vfm_core::Spin;
use vfm_twin::view::{Controls, LiveView, KEYS, VIEWER_TITLE};
use vfm_twin::{Grip, ObjectKind, SceneKind, Twin, TwinConfig, TwinError};

#[derive(Debug, Args)]
pub struct ViewArgs {
    #[arg(long, default_value = "disk")]
    pub object: String,
    #[arg(long, value_enum, default_value_t = SceneKind::Full)]
    pub scene: SceneKind,
    /// Grip preload f_b (N) [default: the parameter file's].
    #[arg(long, allow_negative_numbers = true)]
    pub grip_n: Option<f64>,
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub inclination_deg: f64,
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub steer_deg: f64,
    #[arg(long, default_value_t = 200.0, allow_negative_numbers = true)]
    pub freq_hz: f64,
    #[arg(long, value_enum, default_value_t = Spin::Ccw)]
    pub spin: Spin,
    /// Start with the ERM off (Space starts it).
    #[arg(long)]
    pub erm_off: bool,
    /// Close the viewer after this much simulated time (s) [default: when the window is closed].
    #[arg(long, allow_negative_numbers = true)]
    pub duration_s: Option<f64>,
    /// At the end, write the viewer's window as a PNG (X11, e.g. under xvfb-run).
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Twin parameter file (default: the shipped, calibrated set; `uncalibrated` for the set
    /// before calibration).
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Read the models from this directory instead of the embedded copy.
    #[arg(long)]
    pub models: Option<PathBuf>,
}

pub fn run(args: ViewArgs) -> anyhow::Result<()> {
    let object: ObjectKind = args.object.parse()?;
    if let Some(d) = args.duration_s {
        anyhow::ensure!(
            d.is_finite() && d > 0.0,
            "--duration-s must be > 0 (got {d})"
        );
    }
    super::rig_args::check_erm_hz("--freq-hz", args.freq_hz, true)?;
    super::rig_args::check_steer_deg("--steer-deg", args.steer_deg)?;
    let models = super::rig_args::model_source(args.models.as_deref(), args.params.as_deref())?;
    let grip_n = super::rig_args::grip_or_default_n(args.grip_n, &models)?;
    let config = TwinConfig {
        scene: args.scene,
        object,
        inclination_deg: args.inclination_deg,
        grip: Grip::Force { newtons: grip_n },
        steer_start_rad: args.steer_deg.to_radians(),
        models,
        ..TwinConfig::default()
    };
    let mut twin = Twin::new(config)?;
    let controls = Controls {
        steer_deg: args.steer_deg,
        erm_on: !args.erm_off,
        freq_hz: args.freq_hz,
        spin: args.spin,
        grip_n,
        inclination_deg: args.inclination_deg,
    };
    let mut view = LiveView::open(&twin, Some(controls))?;
    eprintln!(
        "MuJoCo's viewer: the VFM twin ({object}, {:?} scene)",
        args.scene
    );
    for (key, what) in KEYS {
        eprintln!("  {key:<10} {what}");
    }
    let start_s = twin.sim_time_s();
    let frame_steps = twin.steps_for(1.0 / 60.0);
    let mut lost: Option<TwinError> = None;
    let mut grip_n = None;
    while view.running() {
        if lost.is_none() {
            view.apply_controls(&mut twin)?;
            let (mut sum, mut n) = (0.0, 0);
            match twin.step_n_observed(frame_steps, |t| {
                sum += t.ball_normal_force_n();
                n += 1;
            }) {
                Ok(()) => grip_n = Some(sum / n.max(1) as f64),
                // The object slid out: the scene stays on screen as it ended.
                Err(e @ TwinError::ObjectLost { .. }) => {
                    eprintln!("{e}");
                    lost = Some(e);
                }
                Err(e) => return Err(e.into()),
            }
        }
        view.show(&mut twin, grip_n)?;
        if args
            .duration_s
            .is_some_and(|d| twin.sim_time_s() - start_s >= d - 1e-9)
            || (lost.is_some() && args.duration_s.is_some())
        {
            break;
        }
    }
    if let Some(path) = &args.screenshot {
        // the panel lays itself out over a frame or two
        for _ in 0..3 {
            view.show(&mut twin, grip_n)?;
        }
        grab_window_png(VIEWER_TITLE, path)?;
        eprintln!("screenshot {}", path.display());
    }
    let pose = twin.object_pose_o();
    println!(
        "after {:.2} s: object at ({:.2}, {:.2}) mm, {:.1}° in frame O",
        twin.sim_time_s() - start_s,
        pose.x_m * 1e3,
        pose.y_m * 1e3,
        pose.yaw_rad.to_degrees()
    );
    Ok(())
}

/// Reads the window titled `title` (else the whole screen) back from the X server into a PNG.
fn grab_window_png(title: &str, path: &Path) -> anyhow::Result<()> {
    use opencv::core::{Mat, Vector};
    use opencv::prelude::*;
    use x11rb::connection::Connection;
    use x11rb::protocol::xproto::{ConnectionExt, ImageFormat};

    let (conn, screen) = x11rb::connect(None).map_err(|e| {
        anyhow::anyhow!("--screenshot reads the window from an X server, and none answers: {e}")
    })?;
    let root = conn.setup().roots[screen].root;
    let window = find_window(&conn, root, title)?.unwrap_or(root);
    let geometry = conn.get_geometry(window)?.reply()?;
    let image = conn
        .get_image(
            ImageFormat::Z_PIXMAP,
            window,
            0,
            0,
            geometry.width,
            geometry.height,
            !0,
        )?
        .reply()?;
    let (w, h) = (i32::from(geometry.width), i32::from(geometry.height));
    anyhow::ensure!(
        image.data.len() == (w * h * 4) as usize,
        "the X server sent {} bytes for a {w}×{h} window of depth {} (a 24- or 32-bit screen is \
         needed)",
        image.data.len(),
        image.depth
    );
    // Z pixmap at depth 24/32: B, G, R, pad per pixel
    let bgrx = Mat::new_rows_cols_with_data(h, w * 4, &image.data)?;
    let bgrx = bgrx.reshape(4, h)?;
    let mut bgr = Mat::default();
    opencv::imgproc::cvt_color_def(&bgrx, &mut bgr, opencv::imgproc::COLOR_BGRA2BGR)?;
    let mut png = Vector::<u8>::new();
    anyhow::ensure!(
        opencv::imgcodecs::imencode_def(".png", &bgr, &mut png)?,
        "OpenCV could not encode the screenshot as PNG"
    );
    super::write_atomically(path, png.as_slice())
}

/// The first window under `parent` whose name is `title`.
fn find_window(
    conn: &impl x11rb::connection::Connection,
    parent: u32,
    title: &str,
) -> anyhow::Result<Option<u32>> {
    use x11rb::protocol::xproto::{AtomEnum, ConnectionExt};
    for child in conn.query_tree(parent)?.reply()?.children {
        let name = conn
            .get_property(false, child, AtomEnum::WM_NAME, AtomEnum::ANY, 0, 1024)?
            .reply()?;
        if name.value == title.as_bytes() {
            return Ok(Some(child));
        }
        if let Some(found) = find_window(conn, child, title)? {
            return Ok(Some(found));
        }
    }
    Ok(None)
}
