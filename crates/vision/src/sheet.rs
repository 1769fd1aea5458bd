//! A printable sheet of a marker layout at true scale: every marker at its printed size with its
//! id, grouped by object, and a 50 mm bar to check the print's scale with a ruler (a sheet printed
//! 1 % large biases every measured position, see docs/camera.md).

use opencv::core::{Mat, Point, Rect, Scalar, Size, CV_8UC1};
use opencv::imgproc;
use opencv::prelude::*;

use crate::frame::encode_png;
use crate::markers::{label_image, LABEL_OVER_MARKER};
use crate::{MarkerLayout, VisionError};

/// Length of the scale check bar (mm).
pub const CHECK_BAR_MM: f64 = 50.0;

/// The sheet of the reference marker and `object`'s board as PNG at `dpi`, A4 portrait
/// (210 × 297 mm), with the resolution written into the file (pHYs) so that printing at "actual
/// size" gives true scale.
pub fn layout_sheet_png(
    layout: &MarkerLayout,
    object: &str,
    dpi: f64,
) -> Result<Vec<u8>, VisionError> {
    let board = layout.object(object).ok_or_else(|| {
        VisionError::InvalidSetting(format!("object {object:?} is not in the marker layout"))
    })?;
    if !(dpi.is_finite() && (72.0..=1200.0).contains(&dpi)) {
        return Err(VisionError::InvalidSetting(format!(
            "sheet resolution {dpi} dpi (use 72 to 1200)"
        )));
    }
    let px_per_mm = dpi / 25.4;
    let px = |mm: f64| (mm * px_per_mm).round() as i32;
    let (w, h) = (px(210.0), px(297.0));
    let mut sheet = Mat::new_rows_cols_with_default(h, w, CV_8UC1, Scalar::all(255.0))?;
    let black = Scalar::all(0.0);
    let text_scale = px_per_mm / 8.0;
    let thickness = (px_per_mm / 4.0).round().max(1.0) as i32;
    let text = |sheet: &mut Mat, s: &str, x: i32, y: i32, scale: f64| {
        imgproc::put_text(
            sheet,
            s,
            Point::new(x, y),
            imgproc::FONT_HERSHEY_SIMPLEX,
            scale,
            black,
            thickness,
            imgproc::LINE_AA,
            false,
        )
    };
    let margin = px(12.0);
    let mut y = margin + px(6.0);
    text(
        &mut sheet,
        &format!(
            "VFM markers, {} - print at {dpi:.0} dpi, actual size (100 %)",
            layout.dictionary
        ),
        margin,
        y,
        text_scale,
    )?;
    // The check bar, with end ticks.
    y += px(8.0);
    let bar = Rect::new(margin, y, px(CHECK_BAR_MM), px(2.0));
    imgproc::rectangle(&mut sheet, bar, black, -1, imgproc::LINE_8, 0)?;
    for x in [margin, margin + px(CHECK_BAR_MM) - px(0.5)] {
        let tick = Rect::new(x, y - px(2.0), px(0.5), px(6.0));
        imgproc::rectangle(&mut sheet, tick, black, -1, imgproc::LINE_8, 0)?;
    }
    text(
        &mut sheet,
        &format!("this bar must measure {CHECK_BAR_MM:.0} mm; markers' black squares are their stated size"),
        margin + px(CHECK_BAR_MM + 4.0),
        y + px(2.5),
        text_scale * 0.8,
    )?;
    y += px(12.0);
    let mut groups = vec![(
        format!(
            "reference, the passive finger's flag: black square {:.1} mm",
            layout.reference.size_mm
        ),
        vec![(layout.reference.id, layout.reference.size_mm)],
    )];
    groups.push((
        format!(
            "{}: {} markers, black squares {}; their places on the object are in markers.json",
            board.object,
            board.markers.len(),
            sizes_text(&board.markers)
        ),
        board.markers.iter().map(|m| (m.id, m.size_mm)).collect(),
    ));
    for (name, markers) in groups {
        let tallest_mm = markers.iter().map(|m| m.1).fold(0.0, f64::max) * LABEL_OVER_MARKER;
        let mut x = margin;
        text(&mut sheet, &name, x, y + px(3.0), text_scale)?;
        y += px(6.0);
        for (id, size_mm) in markers {
            let label_mm = size_mm * LABEL_OVER_MARKER;
            if x + px(label_mm) > w - margin {
                x = margin;
                y += px(tallest_mm + 8.0);
            }
            if y + px(label_mm + 4.0) > h - margin {
                return Err(VisionError::InvalidSetting(format!(
                    "the markers of {object} do not fit on one A4 sheet"
                )));
            }
            let label = label_image(id, 64)?;
            let mut scaled = Mat::default();
            let side = px(label_mm);
            // Nearest-neighbour to the exact printed size: the modules may differ by a pixel, the
            // square's outer size (what the pose depends on) is exact.
            imgproc::resize(
                &label,
                &mut scaled,
                Size::new(side, side),
                0.0,
                0.0,
                imgproc::INTER_NEAREST,
            )?;
            let mut roi = Mat::roi_mut(&mut sheet, Rect::new(x, y, side, side))?;
            scaled.copy_to(&mut roi)?;
            text(
                &mut sheet,
                &format!("id {id}"),
                x,
                y + side + px(3.5),
                text_scale * 0.7,
            )?;
            x += side + px(6.0);
        }
        y += px(tallest_mm + 12.0);
    }
    with_resolution(encode_png(&sheet)?, px_per_mm * 1000.0)
}

fn sizes_text(markers: &[crate::ObjectMarker]) -> String {
    let mut sizes: Vec<String> = markers
        .iter()
        .map(|m| format!("{:.1} mm", m.size_mm))
        .collect();
    sizes.dedup();
    sizes.join(", ")
}

/// Inserts a pHYs chunk (pixels per metre) after the PNG's IHDR.
fn with_resolution(png: Vec<u8>, px_per_m: f64) -> Result<Vec<u8>, VisionError> {
    const IHDR_END: usize = 8 + 8 + 13 + 4; // signature, IHDR length+type, data, CRC
    if png.len() < IHDR_END || &png[12..16] != b"IHDR" {
        return Err(VisionError::BadBuffer("encoded PNG has no IHDR".into()));
    }
    let ppm = (px_per_m.round() as u32).to_be_bytes();
    let mut body = b"pHYs".to_vec();
    body.extend_from_slice(&ppm);
    body.extend_from_slice(&ppm);
    body.push(1); // unit: metre
    let mut chunk = 9u32.to_be_bytes().to_vec();
    chunk.extend_from_slice(&body);
    chunk.extend_from_slice(&crc32fast::hash(&body).to_be_bytes());
    let mut out = png[..IHDR_END].to_vec();
    out.extend_from_slice(&chunk);
    out.extend_from_slice(&png[IHDR_END..]);
    Ok(out)
}
