//! Marker corners from the marker's whole border, not from four small windows. ArUco's sub-pixel
//! refinement places each corner from the grey levels within a few pixels of it; the black border's
//! four straight edges carry far more of the image's evidence. Each edge is found to a fraction of
//! a pixel at every pixel along the side (the centroid of the grey level's rise across it), the
//! points are undistorted, a straight line is fitted through each side's points (an edge of a
//! planar square is straight in the pinhole image) and the corners are the lines' intersections,
//! distorted back. On webcam-like frames a pose scatters about a third as much (`docs/camera.md`).

use nalgebra::{Matrix2, Vector2};
use opencv::core::{Mat, CV_8UC1};
use opencv::prelude::*;

use super::detector::DetectedMarker;
use super::intrinsics::CameraIntrinsics;
use super::VisionError;

/// A grey 8-bit image's pixels, for sampling between them.
pub struct GrayView<'a> {
    data: &'a [u8],
    width: usize,
    height: usize,
    step: usize,
    /// The sensor pixel of the image's top-left pixel (a window of the sensor); positions are
    /// asked in sensor pixels.
    origin: [f64; 2],
}

impl<'a> GrayView<'a> {
    /// The image as a window of the sensor whose top-left pixel is sensor pixel `origin`.
    pub fn of_window(gray: &'a Mat, origin: [u32; 2]) -> Result<Self, VisionError> {
        let mut view = Self::of(gray)?;
        view.origin = [f64::from(origin[0]), f64::from(origin[1])];
        Ok(view)
    }

    pub fn of(gray: &'a Mat) -> Result<Self, VisionError> {
        if gray.typ() != CV_8UC1 {
            return Err(VisionError::BadBuffer(
                "edge refinement needs a grey 8-bit image".into(),
            ));
        }
        let step = gray.mat_step().first().copied().unwrap_or(0);
        let height = gray.rows() as usize;
        let width = gray.cols() as usize;
        // `data_bytes` refuses a matrix that is not continuous (a ROI)
        let data = gray.data_bytes()?;
        if data.len() < step * height.saturating_sub(1) + width {
            return Err(VisionError::BadBuffer(
                "grey image smaller than its size".into(),
            ));
        }
        Ok(Self {
            data,
            width,
            height,
            step,
            origin: [0.0, 0.0],
        })
    }

    /// The grey level at (x, y) px (pixel centres at integers), bilinearly interpolated; `None`
    /// off the image.
    fn at(&self, x: f64, y: f64) -> Option<f64> {
        let (x, y) = (x - self.origin[0], y - self.origin[1]);
        if !(x >= 0.0 && y >= 0.0) {
            return None;
        }
        let (x0, y0) = (x.floor() as usize, y.floor() as usize);
        if x0 + 1 >= self.width || y0 + 1 >= self.height {
            return None;
        }
        let (fx, fy) = (x - x0 as f64, y - y0 as f64);
        let p = |xi: usize, yi: usize| f64::from(self.data[yi * self.step + xi]);
        let top = p(x0, y0) * (1.0 - fx) + p(x0 + 1, y0) * fx;
        let bottom = p(x0, y0 + 1) * (1.0 - fx) + p(x0 + 1, y0 + 1) * fx;
        Some(top * (1.0 - fy) + bottom * fy)
    }
}

/// A 4×4 ArUco marker is 6 modules wide (border included).
const MODULES_PER_SIDE: f64 = 6.0;
/// Sides shorter than this (px) are left to the sub-pixel corners: too few points to fit.
const MIN_SIDE_PX: f64 = 10.0;
/// Profile sampling step across the edge (px).
const PROFILE_STEP_PX: f64 = 0.25;

/// The marker's corners refined from its four edges, or `None` when an edge cannot be measured
/// (too small, off the image, too little contrast, or a result that disagrees with the detection:
/// then the detection's corners stand).
pub fn refine_corners(
    gray: &GrayView,
    marker: &DetectedMarker,
    intrinsics: &CameraIntrinsics,
) -> Option<[[f32; 2]; 4]> {
    let c: Vec<Vector2<f64>> = marker
        .corners_px
        .iter()
        .map(|p| Vector2::new(f64::from(p[0]), f64::from(p[1])))
        .collect();
    let centre = (c[0] + c[1] + c[2] + c[3]) / 4.0;
    let mut lines = Vec::with_capacity(4);
    for i in 0..4 {
        let (a, b) = (c[i], c[(i + 1) % 4]);
        lines.push(fit_edge(gray, a, b, centre, intrinsics)?);
    }
    let mut refined = [[0.0f32; 2]; 4];
    for k in 0..4 {
        // corner k ends side k-1 and starts side k
        let p = intersect(&lines[(k + 3) % 4], &lines[k])?;
        let [u, v] = intrinsics.project([p.x, p.y, 1.0]);
        let moved = (Vector2::new(u, v) - c[k]).norm();
        let side = (c[(k + 1) % 4] - c[k]).norm();
        // (a NaN fails too)
        if moved.is_nan() || moved > (0.1 * side).max(1.5) {
            return None;
        }
        refined[k] = [u as f32, v as f32];
    }
    Some(refined)
}

/// A straight line in normalised image coordinates: a point on it and its unit direction.
struct Line {
    point: Vector2<f64>,
    direction: Vector2<f64>,
}

fn intersect(l1: &Line, l2: &Line) -> Option<Vector2<f64>> {
    // l1.point + s·d1 = l2.point + t·d2
    let m = Matrix2::from_columns(&[l1.direction, -l2.direction]);
    let st = m.try_inverse()? * (l2.point - l1.point);
    Some(l1.point + l1.direction * st.x)
}

/// The outer edge of the border between corners `a` and `b` (px): edge points measured across the
/// side at every pixel of its middle 60 % (near the corners the other side's edge interferes),
/// undistorted, and a total-least-squares line through them (refitted once without the points
/// further than 3 median deviations, a speck or an occluder).
fn fit_edge(
    gray: &GrayView,
    a: Vector2<f64>,
    b: Vector2<f64>,
    centre: Vector2<f64>,
    intrinsics: &CameraIntrinsics,
) -> Option<Line> {
    let length = (b - a).norm();
    if length < MIN_SIDE_PX {
        return None;
    }
    let along = (b - a) / length;
    let mut outward = Vector2::new(-along.y, along.x);
    if outward.dot(&((a + b) / 2.0 - centre)) < 0.0 {
        outward = -outward;
    }
    // within most of a module either way: the border is one module wide, and so is the white
    // quiet zone around it
    let module = length / MODULES_PER_SIDE;
    let reach = (0.75 * module).clamp(1.0, 3.0);
    let mut points = Vec::new();
    let mut t = 0.2 * length;
    while t <= 0.8 * length {
        let foot = a + along * t;
        let mut offset = edge_offset(gray, foot, outward, 0.0, reach);
        if let Some(first) = offset {
            // again centred on the first estimate: a window off-centre pulls towards its middle
            offset = edge_offset(gray, foot, outward, first, reach).filter(|o| o.abs() <= reach);
        }
        if let Some(o) = offset {
            let p = foot + outward * o;
            let [x, y] = intrinsics.unproject([p.x, p.y]);
            points.push(Vector2::new(x, y));
        }
        t += 1.0;
    }
    let line = fit_line(&points)?;
    let distance = |p: &Vector2<f64>| {
        let d = p - line.point;
        (d.x * line.direction.y - d.y * line.direction.x).abs()
    };
    let mut deviations: Vec<f64> = points.iter().map(distance).collect();
    deviations.sort_by(f64::total_cmp);
    let limit = 3.0 * deviations[deviations.len() / 2] / 0.6745;
    let kept: Vec<Vector2<f64>> = points
        .iter()
        .copied()
        .filter(|p| distance(p) <= limit.max(1e-12))
        .collect();
    fit_line(&kept)
}

/// Where the grey level rises across the edge (px along `outward` from `foot`), searched within
/// `reach` of `centre`: the centroid of the rising gradient above a quarter of its peak (black
/// border inside, white outside). `None` without a clear rise.
fn edge_offset(
    gray: &GrayView,
    foot: Vector2<f64>,
    outward: Vector2<f64>,
    centre: f64,
    reach: f64,
) -> Option<f64> {
    let count = (2.0 * reach / PROFILE_STEP_PX).round() as usize + 1;
    let start = centre - reach;
    // one more sample either end for the central differences
    let mut profile = Vec::with_capacity(count + 2);
    for j in 0..count + 2 {
        let s = start + (j as f64 - 1.0) * PROFILE_STEP_PX;
        let p = foot + outward * s;
        profile.push(gray.at(p.x, p.y)?);
    }
    let gradient: Vec<f64> = (1..=count)
        .map(|j| (profile[j + 1] - profile[j - 1]) / (2.0 * PROFILE_STEP_PX))
        .collect();
    let peak = gradient.iter().fold(0.0f64, |m, g| m.max(*g));
    // a rise of less than ~8 grey levels per pixel is no border edge
    if peak < 8.0 {
        return None;
    }
    let (mut sum, mut weight) = (0.0, 0.0);
    for (j, g) in gradient.iter().enumerate() {
        let w = g - 0.25 * peak;
        if w > 0.0 {
            sum += w * (start + j as f64 * PROFILE_STEP_PX);
            weight += w;
        }
    }
    (weight > 0.0).then(|| sum / weight)
}

/// The total-least-squares line through `points` (at least 6).
fn fit_line(points: &[Vector2<f64>]) -> Option<Line> {
    if points.len() < 6 {
        return None;
    }
    let mean = points.iter().sum::<Vector2<f64>>() / points.len() as f64;
    let mut scatter = Matrix2::zeros();
    for p in points {
        let d = p - mean;
        scatter += d * d.transpose();
    }
    let eigen = scatter.symmetric_eigen();
    let major = if eigen.eigenvalues[0] >= eigen.eigenvalues[1] {
        0
    } else {
        1
    };
    Some(Line {
        point: mean,
        direction: eigen.eigenvectors.column(major).into_owned(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use opencv::core::{Point, Scalar, Vector};
    use opencv::imgproc;

    /// A black square of side `side` px centred at (cx, cy) and turned by `angle` on white,
    /// anti-aliased (drawn 16× larger and shrunk), and its true corners.
    fn square_image(cx: f64, cy: f64, side: f64, angle: f64) -> (Mat, [[f32; 2]; 4]) {
        let scale = 16.0;
        let (w, h) = (160, 120);
        let mut big = Mat::new_rows_cols_with_default(
            h * scale as i32,
            w * scale as i32,
            CV_8UC1,
            Scalar::all(230.0),
        )
        .unwrap();
        let (s, co) = angle.sin_cos();
        let half = side / 2.0;
        let mut truth = [[0.0f32; 2]; 4];
        let mut polygon = Vector::<Point>::new();
        for (k, (dx, dy)) in [(-half, -half), (half, -half), (half, half), (-half, half)]
            .into_iter()
            .enumerate()
        {
            let (x, y) = (cx + co * dx - s * dy, cy + s * dx + co * dy);
            truth[k] = [x as f32, y as f32];
            // pixel centres at integers: a pixel's area is [i-0.5, i+0.5); vertices in 1/16 px
            polygon.push(Point::new(
                (((x + 0.5) * scale - 0.5) * 16.0).round() as i32,
                (((y + 0.5) * scale - 0.5) * 16.0).round() as i32,
            ));
        }
        imgproc::fill_convex_poly(&mut big, &polygon, Scalar::all(20.0), imgproc::LINE_8, 4)
            .unwrap();
        let mut small = Mat::default();
        imgproc::resize(
            &big,
            &mut small,
            opencv::core::Size::new(w, h),
            0.0,
            0.0,
            imgproc::INTER_AREA,
        )
        .unwrap();
        (small, truth)
    }

    fn intrinsics() -> CameraIntrinsics {
        CameraIntrinsics::from_fovy(160, 120, 33.4, "test")
    }

    #[test]
    fn corners_a_pixel_off_are_brought_back_onto_the_square() {
        let (image, truth) = square_image(81.3, 58.7, 42.0, 0.3);
        let view = GrayView::of(&image).unwrap();
        // the detection a pixel off in every corner
        let offsets = [[0.9, -0.6], [-0.7, 0.8], [0.6, 0.9], [-0.9, -0.7]];
        let mut rough = truth;
        for (c, o) in rough.iter_mut().zip(offsets) {
            c[0] += o[0];
            c[1] += o[1];
        }
        let marker = DetectedMarker {
            id: 0,
            corners_px: rough,
        };
        let refined = refine_corners(&view, &marker, &intrinsics()).expect("refined");
        for (r, t) in refined.iter().zip(truth) {
            let error = (f64::from(r[0] - t[0])).hypot(f64::from(r[1] - t[1]));
            // (the fine raster fills its boundary pixels: the square is drawn ~1/32 px large)
            assert!(error < 0.07, "corner {r:?} is {error:.3} px from {t:?}");
        }
    }

    #[test]
    fn a_quad_that_is_no_dark_square_is_left_alone() {
        let blank = Mat::new_rows_cols_with_default(120, 160, CV_8UC1, Scalar::all(128.0)).unwrap();
        let view = GrayView::of(&blank).unwrap();
        let marker = DetectedMarker {
            id: 0,
            corners_px: [[60.0, 40.0], [100.0, 40.0], [100.0, 80.0], [60.0, 80.0]],
        };
        assert_eq!(refine_corners(&view, &marker, &intrinsics()), None);
    }
}
