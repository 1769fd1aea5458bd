//! `vfm camera-check`: the camera pipeline against MuJoCo's ground truth on rendered frames.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};

use vfm_experiments::camera_check::{run_camera_check, CameraCheckConfig};
use vfm_twin::{ModelSource, ObjectKind, TwinConfig};
use vfm_vision::Degradation;

/// Starting point of the realism knobs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Realism {
    /// Frames exactly as rendered.
    Clean,
    /// A 640×480 USB webcam: exposure 0.6, blur σ 1.5 px, noise σ 8 levels, JPEG 50.
    Webcam,
}

#[derive(Debug, Args)]
pub struct CameraCheckArgs {
    /// Number of random poses to render and track.
    #[arg(long, default_value_t = 200)]
    pub frames: usize,
    /// Realism preset; --noise, --blur, --exposure and --jpeg-quality override its values.
    #[arg(long, value_enum, default_value_t = Realism::Clean)]
    pub realism: Realism,
    /// Sensor noise σ (8-bit levels).
    #[arg(long)]
    pub noise: Option<f64>,
    /// Defocus blur σ (px).
    #[arg(long)]
    pub blur: Option<f64>,
    /// Exposure gain (1 = as rendered).
    #[arg(long)]
    pub exposure: Option<f64>,
    /// JPEG quality of a compression round trip (0 = none).
    #[arg(long)]
    pub jpeg_quality: Option<u8>,
    /// Object: disk, utility_knife, ruler, id_card, paper_sheet, paperboard, cardboard.
    #[arg(long, default_value = "disk")]
    pub object: String,
    /// The object's centre is drawn within this distance of frame O (mm).
    #[arg(long, default_value_t = 20.0)]
    pub max_offset_mm: f64,
    /// Inclinations are drawn in 0..this (deg).
    #[arg(long, default_value_t = 30.0)]
    pub max_inclination_deg: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Read the models from this directory instead of the embedded copy.
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// Write every frame, with the detections drawn, into this directory.
    #[arg(long)]
    pub save_frames: Option<PathBuf>,
    /// Write every frame as the tracker saw it (no drawing: ArUco re-detects them) into this
    /// directory: `%04d.png`, the same frames as `frames.avi` (MJPG, 30 fps), `truth.csv` (MuJoCo's
    /// pose of each frame), `intrinsics.json` and `markers.json` (the files a rig reads). A camera
    /// input for `vfm track-camera` and rig files.
    #[arg(long)]
    pub save_raw: Option<PathBuf>,
    /// Write the report here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

pub fn run(args: CameraCheckArgs) -> anyhow::Result<()> {
    let object: ObjectKind = args.object.parse()?;
    if args.frames == 0 {
        anyhow::bail!("--frames must be at least 1");
    }
    if !(args.max_offset_mm >= 0.0 && args.max_offset_mm <= 40.0) {
        anyhow::bail!("--max-offset-mm must be within 0..40 (the object must stay between the pad and the ball)");
    }
    if !(0.0..=80.0).contains(&args.max_inclination_deg) {
        anyhow::bail!("--max-inclination-deg must be within 0..80");
    }
    let mut degradation = match args.realism {
        Realism::Clean => Degradation::CLEAN,
        Realism::Webcam => Degradation::WEBCAM,
    };
    if let Some(v) = args.noise {
        degradation.noise_sigma = v;
    }
    if let Some(v) = args.blur {
        degradation.blur_sigma_px = v;
    }
    if let Some(v) = args.exposure {
        degradation.exposure_gain = v;
    }
    if let Some(v) = args.jpeg_quality {
        degradation.jpeg_quality = v;
    }
    degradation.validate()?;
    let models = args
        .models
        .clone()
        .map(ModelSource::Dir)
        .unwrap_or_default();
    let config = CameraCheckConfig {
        twin: TwinConfig {
            object,
            models,
            ..TwinConfig::default()
        },
        frames: args.frames,
        max_offset_m: args.max_offset_mm * 1e-3,
        max_inclination_deg: args.max_inclination_deg,
        degradation,
        seed: args.seed,
        // kept frames are a camera input (`vfm track-camera`): whole frames
        whole_frames: args.save_raw.is_some(),
    };
    for dir in [&args.save_frames, &args.save_raw].into_iter().flatten() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let mut raw_video = match &args.save_raw {
        Some(dir) => Some(RawVideo::create(&dir.join("frames.avi"))?),
        None => None,
    };
    let bar = super::progress_bar(args.frames as u64, "camera-check");
    let mut save_error = None;
    let report = run_camera_check(&config, |index, frame, draw| {
        bar.inc(1);
        if let (Some(dir), None) = (&args.save_raw, &save_error) {
            let result = frame
                .to_png()
                .map_err(anyhow::Error::from)
                .and_then(|png| super::write_atomically(&dir.join(format!("{index:04}.png")), &png))
                .and_then(|()| raw_video.as_mut().expect("with save_raw").write(frame));
            if let Err(e) = result {
                save_error = Some(e);
            }
        }
        if let (Some(dir), None) = (&args.save_frames, &save_error) {
            let path = dir.join(format!("frame_{index:04}.png"));
            let result = draw()
                .map_err(anyhow::Error::from)
                .and_then(|png| super::write_atomically(&path, &png));
            if let Err(e) = result {
                save_error = Some(e);
            }
        }
    })?;
    bar.finish_and_clear();
    if let Some(e) = save_error {
        return Err(e.context("saving frames"));
    }
    if let (Some(dir), Some(video)) = (&args.save_raw, raw_video) {
        video.finish()?;
        let mut csv = String::from("frame,inclination_deg,x_mm,y_mm,yaw_deg\n");
        for f in &report.per_frame {
            let [x, y, yaw] = f.truth_mm_deg;
            csv.push_str(&format!(
                "{},{:.4},{x:.5},{y:.5},{yaw:.5}\n",
                f.index, f.inclination_deg
            ));
        }
        super::write_atomically(&dir.join("truth.csv"), csv.as_bytes())?;
        // The files a rig reads, so the frames can be tracked again (`vfm track-camera`).
        report.intrinsics.save(&dir.join("intrinsics.json"))?;
        super::write_json_atomically(&dir.join("markers.json"), &report.layout)?;
        println!(
            "raw frames: {0}/%04d.png and {0}/frames.avi; truth.csv, intrinsics.json and markers.json beside them",
            dir.display()
        );
    }
    let p = &report.position_error_mm;
    let o = &report.orientation_error_deg;
    println!(
        "camera-check {} frames ({}), object {}: detection {:.1} %, position error mean {:.3} / p95 {:.3} / max {:.3} mm, orientation error mean {:.3} / p95 {:.3} / max {:.3} deg",
        report.frames,
        if degradation.is_clean() { "clean".to_string() } else { format!("{degradation:?}") },
        report.object,
        report.detection_rate * 100.0,
        p.mean, p.p95, p.max, o.mean, o.p95, o.max
    );
    println!(
        "time per frame: render {:.1} ms ({:.0} fps), degrade {:.1} ms, track {:.1} ms ({:.0} fps); detector {:.2} ms vs OpenCV detectMarkers {:.2} ms: ratio {:.2}",
        report.render_ms, report.render_fps, report.degrade_ms, report.detect_ms, report.detect_fps, report.wrapper_detect_ms, report.opencv_detect_ms, report.detect_overhead_ratio
    );
    println!(
        "ground truth: {} frames with no object marker in full view, {} with the reference hidden; detection {:.1} % of the frames with both in view; object markers in view {:.2} per frame, used {:.2} per tracked frame",
        report.no_visible_marker_draws, report.reference_hidden_draws, report.detection_rate_visible * 100.0, report.mean_visible_object_markers, report.mean_markers_used
    );
    if let Some(path) = &args.json {
        super::write_json_atomically(path, &report)?;
    }
    Ok(())
}

/// The raw frames as an MJPG AVI at the camera's 30 fps (OpenCV's own writer).
struct RawVideo {
    writer: opencv::videoio::VideoWriter,
    path: PathBuf,
}

impl RawVideo {
    fn create(path: &std::path::Path) -> anyhow::Result<Self> {
        use opencv::prelude::*;
        use opencv::videoio::VideoWriter;
        let fourcc = VideoWriter::fourcc('M', 'J', 'P', 'G')?;
        let (w, h) = (
            vfm_twin::camera::IMAGE_WIDTH as i32,
            vfm_twin::camera::IMAGE_HEIGHT as i32,
        );
        let mut writer = VideoWriter::new(
            path.as_os_str(),
            fourcc,
            vfm_twin::camera::CAMERA_RATE_HZ,
            opencv::core::Size::new(w, h),
            true,
        )?;
        // The highest MJPG quality: the frames' own realism (noise, blur, JPEG) is the test.
        let _ = writer.set(opencv::videoio::VIDEOWRITER_PROP_QUALITY, 100.0);
        if !writer.is_opened()? {
            anyhow::bail!("OpenCV cannot write {}", path.display());
        }
        Ok(Self {
            writer,
            path: path.to_path_buf(),
        })
    }

    fn write(&mut self, frame: &vfm_vision::Frame) -> anyhow::Result<()> {
        use opencv::prelude::*;
        self.writer
            .write(&frame.to_bgr()?)
            .with_context(|| format!("writing {}", self.path.display()))
    }

    fn finish(mut self) -> anyhow::Result<()> {
        use opencv::prelude::*;
        self.writer.release()?;
        Ok(())
    }
}
