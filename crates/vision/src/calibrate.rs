//! Camera calibration from a printed chessboard (`vfm calibrate-camera`): corners found in many
//! views, refined to sub-pixel, then OpenCV's `calibrateCamera` gives the intrinsics file.

use nalgebra::{Matrix3, Vector3};
use opencv::calib3d;
use opencv::core::{self, Mat, Point2f, Point3f, Scalar, Size, TermCriteria, Vector, CV_8UC1};
use opencv::imgproc;
use opencv::prelude::*;

use super::frame::Frame;
use super::intrinsics::{CameraIntrinsics, INTRINSICS_VERSION};
use super::VisionError;

/// A chessboard target: its inner corners (where four squares meet) and the printed square size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chessboard {
    pub inner_cols: u32,
    pub inner_rows: u32,
    pub square_mm: f64,
}

impl Chessboard {
    fn pattern(&self) -> Size {
        Size::new(self.inner_cols as i32, self.inner_rows as i32)
    }

    /// The inner corners on the board (m), row by row, as `findChessboardCorners` orders them.
    fn object_points(&self) -> Vector<Point3f> {
        let s = (self.square_mm * 1e-3) as f32;
        let mut v = Vector::new();
        for r in 0..self.inner_rows {
            for c in 0..self.inner_cols {
                v.push(Point3f::new(c as f32 * s, r as f32 * s, 0.0));
            }
        }
        v
    }
}

/// Collects views of the board and calibrates.
pub struct Calibrator {
    board: Chessboard,
    views: Vector<Vector<Point2f>>,
    size: Option<(u32, u32)>,
}

/// Views needed before calibrating.
pub const MIN_VIEWS: usize = 5;

impl Calibrator {
    pub fn new(board: Chessboard) -> Result<Self, VisionError> {
        if board.inner_cols < 3
            || board.inner_rows < 3
            || !board.square_mm.is_finite()
            || board.square_mm <= 0.0
        {
            return Err(VisionError::InvalidSetting(
                "a chessboard needs at least 3x3 inner corners and a positive square size".into(),
            ));
        }
        Ok(Self {
            board,
            views: Vector::new(),
            size: None,
        })
    }

    /// Looks for the board in `frame`; keeps the view and returns true when all its corners are
    /// found.
    pub fn add_frame(&mut self, frame: &Frame) -> Result<bool, VisionError> {
        if let Some((w, h)) = self.size {
            if (w, h) != (frame.width, frame.height) {
                return Err(VisionError::ImageSize {
                    got_w: frame.width,
                    got_h: frame.height,
                    want_w: w,
                    want_h: h,
                });
            }
        }
        let gray = frame.to_gray()?;
        let mut corners = Vector::<Point2f>::new();
        let flags = calib3d::CALIB_CB_ADAPTIVE_THRESH | calib3d::CALIB_CB_NORMALIZE_IMAGE;
        if !calib3d::find_chessboard_corners(&gray, self.board.pattern(), &mut corners, flags)? {
            return Ok(false);
        }
        let criteria =
            TermCriteria::new(core::TermCriteria_COUNT + core::TermCriteria_EPS, 50, 1e-3)?;
        imgproc::corner_sub_pix(
            &gray,
            &mut corners,
            Size::new(5, 5),
            Size::new(-1, -1),
            criteria,
        )?;
        self.views.push(corners);
        self.size = Some((frame.width, frame.height));
        Ok(true)
    }

    pub fn views(&self) -> usize {
        self.views.len()
    }

    /// Calibrates from the views kept (k1, k2, p1, p2, k3).
    pub fn calibrate(&self, source: &str) -> Result<CameraIntrinsics, VisionError> {
        let Some((w, h)) = self.size else {
            return Err(VisionError::Calibration(
                "the board was not found in any frame".into(),
            ));
        };
        if self.views.len() < MIN_VIEWS {
            return Err(VisionError::Calibration(format!(
                "the board was found in {} frames; at least {MIN_VIEWS} are needed",
                self.views.len()
            )));
        }
        let object = Vector::<Vector<Point3f>>::from_iter(
            (0..self.views.len()).map(|_| self.board.object_points()),
        );
        let mut k = Mat::default();
        let mut dist = Mat::default();
        let mut rvecs = Vector::<Mat>::new();
        let mut tvecs = Vector::<Mat>::new();
        let criteria =
            TermCriteria::new(core::TermCriteria_COUNT + core::TermCriteria_EPS, 100, 1e-9)?;
        let rms = calib3d::calibrate_camera(
            &object,
            &self.views,
            Size::new(w as i32, h as i32),
            &mut k,
            &mut dist,
            &mut rvecs,
            &mut tvecs,
            0,
            criteria,
        )?;
        let at = |r, c| -> Result<f64, VisionError> { Ok(*k.at_2d::<f64>(r, c)?) };
        let mut d = [0.0; 5];
        for (i, v) in d.iter_mut().enumerate() {
            *v = *dist.at::<f64>(i as i32)?;
        }
        let intrinsics = CameraIntrinsics {
            version: INTRINSICS_VERSION,
            width: w,
            height: h,
            fx: at(0, 0)?,
            fy: at(1, 1)?,
            cx: at(0, 2)?,
            cy: at(1, 2)?,
            distortion: d,
            source: format!(
                "{source}: {} views of a {}x{} chessboard, {} mm squares",
                self.views.len(),
                self.board.inner_cols,
                self.board.inner_rows,
                self.board.square_mm
            ),
            rms_reprojection_px: Some(rms),
        };
        intrinsics.validate().map_err(VisionError::Calibration)?;
        Ok(intrinsics)
    }
}

/// A synthetic view of `board` (with a one-square white margin) seen by an ideal pinhole camera
/// with the board at rotation `r` and translation `t_m` (camera frame, board origin = first inner
/// corner): for tests and for trying the command without a camera.
pub fn synthetic_view(
    board: &Chessboard,
    intrinsics: &CameraIntrinsics,
    r: &Matrix3<f64>,
    t_m: &Vector3<f64>,
) -> Result<Frame, VisionError> {
    let px = 40; // pixels per square in the flat board image
    let (cols, rows) = (board.inner_cols as i32 + 1, board.inner_rows as i32 + 1);
    let (w, h) = ((cols + 2) * px, (rows + 2) * px);
    let mut flat = Mat::new_rows_cols_with_default(h, w, CV_8UC1, Scalar::all(255.0))?;
    for r_ in 0..rows {
        for c in 0..cols {
            if (r_ + c) % 2 == 0 {
                let rect = core::Rect::new((c + 1) * px, (r_ + 1) * px, px, px);
                imgproc::rectangle(&mut flat, rect, Scalar::all(0.0), -1, imgproc::LINE_8, 0)?;
            }
        }
    }
    // flat pixel (u, v) -> board metres: the first inner corner is at pixel (2px, 2px).
    let s = board.square_mm * 1e-3 / f64::from(px);
    let to_board = Matrix3::new(
        s,
        0.0,
        -2.0 * f64::from(px) * s,
        0.0,
        s,
        -2.0 * f64::from(px) * s,
        0.0,
        0.0,
        1.0,
    );
    let k = Matrix3::new(
        intrinsics.fx,
        0.0,
        intrinsics.cx,
        0.0,
        intrinsics.fy,
        intrinsics.cy,
        0.0,
        0.0,
        1.0,
    );
    let rt = Matrix3::from_columns(&[r.column(0).into_owned(), r.column(1).into_owned(), *t_m]);
    let hmat = k * rt * to_board;
    let hm = Mat::from_slice_2d(&[
        [hmat[(0, 0)], hmat[(0, 1)], hmat[(0, 2)]],
        [hmat[(1, 0)], hmat[(1, 1)], hmat[(1, 2)]],
        [hmat[(2, 0)], hmat[(2, 1)], hmat[(2, 2)]],
    ])?;
    let mut view = Mat::default();
    let size = Size::new(intrinsics.width as i32, intrinsics.height as i32);
    imgproc::warp_perspective(
        &flat,
        &mut view,
        &hm,
        size,
        imgproc::INTER_LINEAR,
        core::BORDER_CONSTANT,
        Scalar::all(128.0),
    )?;
    let mut bgr = Mat::default();
    imgproc::cvt_color_def(&view, &mut bgr, imgproc::COLOR_GRAY2BGR)?;
    Frame::from_bgr_mat(&bgr)
}
