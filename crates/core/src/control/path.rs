//! Path tracking by "follow the carrot" (thesis §5.3.2): the path is discretised into points and
//! the next point becomes the goal once the current one is reached.

use std::path::PathBuf;

use super::{distance_m, steering_towards, Command, Controller, Observation};

/// A path in frame O (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    pub name: String,
    pub points_m: Vec<[f64; 2]>,
    pub closed: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum PathError {
    #[error("unknown path `{0}`: use rect, circle or a CSV file of x_mm,y_mm rows")]
    Unknown(String),
    #[error("cannot read path file {path}: {reason}")]
    Unreadable { path: PathBuf, reason: String },
    #[error("path file {path} line {line}: {reason}")]
    Malformed {
        path: PathBuf,
        line: usize,
        reason: String,
    },
    #[error("path file {path} has {count} points; a path needs at least 2")]
    TooShort { path: PathBuf, count: usize },
}

/// The thesis discretised each path into 60 points.
pub const THESIS_PATH_POINTS: usize = 60;

impl Path {
    /// The thesis' 15 × 15 mm square, centred on O, `n` points along its perimeter (closed).
    pub fn rectangle(side_m: f64, n: usize) -> Self {
        let h = side_m / 2.0;
        let corners = [[-h, -h], [h, -h], [h, h], [-h, h]];
        let mut points_m = Vec::with_capacity(n);
        for i in 0..n {
            let s = 4.0 * i as f64 / n as f64;
            let edge = s.floor() as usize;
            let f = s - edge as f64;
            let (a, b) = (corners[edge], corners[(edge + 1) % 4]);
            points_m.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
        }
        Self {
            name: "rectangle".into(),
            points_m,
            closed: true,
        }
    }

    /// The thesis' 9 mm-radius circle, centred on O, `n` points (closed).
    pub fn circle(radius_m: f64, n: usize) -> Self {
        let points_m = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                [radius_m * a.cos(), radius_m * a.sin()]
            })
            .collect();
        Self {
            name: "circle".into(),
            points_m,
            closed: true,
        }
    }

    /// `rect`, `circle` or a CSV file of `x_mm,y_mm` rows (a header line and `#` comments allowed).
    pub fn parse(spec: &str) -> Result<Self, PathError> {
        match spec {
            "rect" | "rectangle" => Ok(Self::rectangle(15e-3, THESIS_PATH_POINTS)),
            "circle" => Ok(Self::circle(9e-3, THESIS_PATH_POINTS)),
            file if file.ends_with(".csv") || std::path::Path::new(file).exists() => {
                Self::from_csv(std::path::Path::new(file))
            }
            other => Err(PathError::Unknown(other.to_string())),
        }
    }

    pub fn from_csv(path: &std::path::Path) -> Result<Self, PathError> {
        let text = std::fs::read_to_string(path).map_err(|e| PathError::Unreadable {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        let mut points_m = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let parsed: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
            match parsed {
                Ok(v) if v.len() == 2 && v.iter().all(|x| x.is_finite()) => {
                    points_m.push([v[0] * 1e-3, v[1] * 1e-3])
                }
                _ if points_m.is_empty() && i == 0 => continue, // a header row
                _ => {
                    return Err(PathError::Malformed {
                        path: path.to_path_buf(),
                        line: i + 1,
                        reason: format!("expected two numbers `x_mm,y_mm`, got `{line}`"),
                    })
                }
            }
        }
        if points_m.len() < 2 {
            return Err(PathError::TooShort {
                path: path.to_path_buf(),
                count: points_m.len(),
            });
        }
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "path".into());
        Ok(Self {
            name,
            points_m,
            closed: false,
        })
    }

    /// Distance (m) from a point to the path's polyline.
    pub fn distance_to_m(&self, p: [f64; 2]) -> f64 {
        let n = self.points_m.len();
        let segments = if self.closed { n } else { n - 1 };
        (0..segments)
            .map(|i| segment_distance(p, self.points_m[i], self.points_m[(i + 1) % n]))
            .fold(f64::INFINITY, f64::min)
    }
}

fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    distance_m(p, [a[0] + t * dx, a[1] + t * dy])
}

/// Follow-the-carrot along a path; closed paths end back at their first point.
#[derive(Debug, Clone)]
pub struct CarrotController {
    carrots: Vec<[f64; 2]>,
    index: usize,
    tolerance_m: f64,
    last_steer_rad: f64,
}

impl CarrotController {
    pub fn new(path: &Path, tolerance_m: f64) -> Self {
        let mut carrots = path.points_m.clone();
        if path.closed {
            carrots.push(path.points_m[0]);
        }
        Self {
            carrots,
            index: 0,
            tolerance_m,
            last_steer_rad: 0.0,
        }
    }

    /// Index of the current carrot.
    pub fn carrot_index(&self) -> usize {
        self.index
    }
}

impl Controller for CarrotController {
    fn step(&mut self, observation: &Observation) -> Command {
        let Some(point) = observation.point_m else {
            return Command {
                steer_rad: self.last_steer_rad,
                erm_on: false,
                erm_hz: None,
                erm_duty_cycle: None,
            };
        };
        while self.index < self.carrots.len()
            && distance_m(point, self.carrots[self.index]) <= self.tolerance_m
        {
            self.index += 1;
        }
        if self.finished() {
            return Command {
                steer_rad: self.last_steer_rad,
                erm_on: false,
                erm_hz: None,
                erm_duty_cycle: None,
            };
        }
        self.last_steer_rad = steering_towards(point, self.carrots[self.index]);
        Command {
            steer_rad: self.last_steer_rad,
            erm_on: true,
            erm_hz: None,
            erm_duty_cycle: None,
        }
    }

    fn current_goal_m(&self) -> Option<[f64; 2]> {
        self.carrots.get(self.index).copied()
    }

    fn finished(&self) -> bool {
        self.index >= self.carrots.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_paths_have_60_points_on_their_outline() {
        let rect = Path::rectangle(15e-3, 60);
        assert_eq!(rect.points_m.len(), 60);
        assert!(rect.points_m.iter().all(|p| rect.distance_to_m(*p) < 1e-12));
        assert!(rect
            .points_m
            .iter()
            .all(|p| (p[0].abs() - 7.5e-3).abs() < 1e-12 || (p[1].abs() - 7.5e-3).abs() < 1e-12));
        let circle = Path::circle(9e-3, 60);
        assert!(circle
            .points_m
            .iter()
            .all(|p| (p[0].hypot(p[1]) - 9e-3).abs() < 1e-12));
    }
}
