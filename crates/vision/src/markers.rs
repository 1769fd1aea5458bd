//! The ArUco markers of the rig: which dictionary and which ids go where, and the printable labels
//! (`models/assets/aruco_4x4_50_id<N>.png`) generated from OpenCV's own dictionary.

use opencv::aruco;
use opencv::core::{Mat, Ptr, Rect, Scalar, CV_8UC1};
use opencv::prelude::*;

use super::frame::encode_png;
use super::VisionError;

/// OpenCV's predefined dictionary used everywhere: 4×4 bits, 50 ids.
pub const DICTIONARY_NAME: &str = "DICT_4X4_50";
/// Id 0: the reference marker on the passive finger's back, fixed relative to frame O.
pub const REFERENCE_MARKER_ID: i32 = 0;
/// Ids of each object's marker board (in the order of the thesis' objects; the boards' poses on the
/// objects are in the models, `models/objects/*.xml`): disk 10-19, utility_knife 20-23, ruler
/// 24-27, id_card 28-31, paper_sheet 32-35, paperboard 36-39, cardboard 40-43.
pub const OBJECT_MARKER_IDS: [(&str, std::ops::Range<i32>); 7] = [
    ("disk", 10..20),
    ("utility_knife", 20..24),
    ("ruler", 24..28),
    ("id_card", 28..32),
    ("paper_sheet", 32..36),
    ("paperboard", 36..40),
    ("cardboard", 40..44),
];
/// Id 9: a spare label, for wrong-id tests.
pub const SPARE_MARKER_ID: i32 = 9;
/// Ids with a generated label (reference, the spare, the objects' boards).
pub const GENERATED_IDS: [i32; 36] = [
    0, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31,
    32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43,
];
/// A 4×4 marker is 6 modules wide with its black border; the label adds this many white modules on
/// each side (the quiet zone the detector needs around the border): label = 8/6 of the marker.
pub const MARGIN_MODULES: i32 = 1;
/// Label side over marker side (printed black square).
pub const LABEL_OVER_MARKER: f64 = (6 + 2 * MARGIN_MODULES) as f64 / 6.0;
/// Pixels per module in the generated labels (256 px labels).
pub const MODULE_PX: i32 = 32;

pub fn dictionary() -> Result<Ptr<aruco::Dictionary>, VisionError> {
    Ok(aruco::get_predefined_dictionary(
        aruco::PREDEFINED_DICTIONARY_NAME::DICT_4X4_50,
    )?)
}

/// File name of the label for `id` (inside `models/assets/`).
pub fn label_file_name(id: i32) -> String {
    format!("aruco_4x4_50_id{id}.png")
}

/// The label of marker `id`: the marker drawn by `aruco::drawMarker` with `module_px` pixels per
/// module, centred on white with a `MARGIN_MODULES` border. Grey, 8-bit.
pub fn label_image(id: i32, module_px: i32) -> Result<Mat, VisionError> {
    if !(0..50).contains(&id) {
        return Err(VisionError::InvalidSetting(format!(
            "marker id {id} is not in {DICTIONARY_NAME} (0..49)"
        )));
    }
    let dict = dictionary()?;
    let side = 6 * module_px;
    let mut marker = Mat::default();
    aruco::draw_marker(&dict, id, side, &mut marker, 1)?;
    let full = side + 2 * MARGIN_MODULES * module_px;
    let mut label = Mat::new_rows_cols_with_default(full, full, CV_8UC1, Scalar::all(255.0))?;
    let offset = MARGIN_MODULES * module_px;
    let mut roi = Mat::roi_mut(&mut label, Rect::new(offset, offset, side, side))?;
    marker.copy_to(&mut roi)?;
    Ok(label)
}

/// PNG bytes of the label of `id` as stored in `models/assets/`.
pub fn label_png(id: i32) -> Result<Vec<u8>, VisionError> {
    encode_png(&label_image(id, MODULE_PX)?)
}
