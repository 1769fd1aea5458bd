//! Time of each realism stage on a 640×480 frame (ms per frame, 100 frames).
use opencv::core::{self, Mat, Scalar, Size, Vector, CV_16SC3, CV_8U, CV_8UC3};
use opencv::prelude::*;
use opencv::{imgcodecs, imgproc};
use std::time::Instant;

fn main() -> anyhow::Result<()> {
    let mut src = Mat::new_rows_cols_with_default(480, 640, CV_8UC3, Scalar::all(128.0))?;
    core::randu(&mut src, &Scalar::all(0.0), &Scalar::all(255.0))?;
    let n = 100;
    let time = |name: &str, f: &mut dyn FnMut() -> anyhow::Result<()>| -> anyhow::Result<()> {
        let t = Instant::now();
        for _ in 0..n {
            f()?;
        }
        println!(
            "{name}: {:.2} ms",
            t.elapsed().as_secs_f64() * 1e3 / n as f64
        );
        Ok(())
    };
    let mut img = Mat::default();
    time("exposure", &mut || {
        Ok(src.convert_to(&mut img, CV_8UC3, 0.6, 0.0)?)
    })?;
    let mut blurred = Mat::default();
    time("blur", &mut || {
        Ok(imgproc::gaussian_blur(
            &img,
            &mut blurred,
            Size::new(0, 0),
            1.5,
            1.5,
            core::BORDER_REFLECT,
        )?)
    })?;
    let mut noise = Mat::new_rows_cols_with_default(480, 640, CV_16SC3, Scalar::all(0.0))?;
    time("randn", &mut || {
        Ok(core::randn(
            &mut noise,
            &Scalar::all(0.0),
            &Scalar::all(8.0),
        )?)
    })?;
    let mut noisy = Mat::default();
    time("add", &mut || {
        Ok(core::add(
            &blurred,
            &noise,
            &mut noisy,
            &core::no_array(),
            CV_8U,
        )?)
    })?;
    let mut buf = Vector::<u8>::new();
    let params = Vector::<i32>::from_slice(&[imgcodecs::IMWRITE_JPEG_QUALITY, 50]);
    time("jpeg encode", &mut || {
        Ok(imgcodecs::imencode(".jpg", &noisy, &mut buf, &params).map(|_| ())?)
    })?;
    let mut out = Mat::default();
    time("jpeg decode", &mut || {
        out = imgcodecs::imdecode(&buf, imgcodecs::IMREAD_COLOR)?;
        Ok(())
    })?;
    println!("threads {}", core::get_num_threads()?);
    Ok(())
}
