//! What the fits aim at: measured speeds per object (Table 5.3 by default, or a CSV from the rig)
//! and fig. 5.4 curves (speed against the ERM's frequency) measured on the rig.

use std::path::Path;

use serde::Serialize;

use vfm_twin::ObjectKind;

use super::*;

/// A measured speed to fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedTarget {
    pub object: ObjectKind,
    pub velocity_mm_s: f64,
}

/// Table 5.3's mean velocities (the cardboard did not translate: no target).
pub fn thesis_targets() -> Vec<SpeedTarget> {
    ObjectKind::ALL
        .into_iter()
        .filter_map(|object| {
            crate::thesis::table_5_3(object).map(|row| SpeedTarget {
                object,
                velocity_mm_s: row.velocity_mm_s[0],
            })
        })
        .collect()
}

/// Reads `object,velocity_mm_s` rows (a header line and `#` comments allowed).
pub fn read_targets_csv(path: &Path) -> Result<Vec<SpeedTarget>, CalibrationError> {
    let text = std::fs::read_to_string(path).map_err(|e| CalibrationError::Unreadable {
        path: path.into(),
        reason: e.to_string(),
    })?;
    let mut targets = Vec::new();
    let mut lines_of: Vec<(ObjectKind, usize)> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || (i == 0 && line.starts_with("object")) {
            continue;
        }
        let malformed = |reason: String| CalibrationError::Malformed {
            path: path.into(),
            line: i + 1,
            reason,
        };
        let (name, value) = line
            .split_once(',')
            .ok_or_else(|| malformed(format!("expected `object,velocity_mm_s`, got `{line}`")))?;
        let object: ObjectKind = name
            .trim()
            .parse()
            .map_err(|e: vfm_twin::TwinError| malformed(e.to_string()))?;
        let velocity_mm_s: f64 = value
            .trim()
            .parse()
            .map_err(|_| malformed(format!("`{}` is not a number", value.trim())))?;
        if !(velocity_mm_s.is_finite() && velocity_mm_s > 0.0) {
            return Err(malformed(format!("velocity {velocity_mm_s} must be > 0 (an object that does not move leaves no friction to fit)")));
        }
        if let Some(first) = lines_of.iter().find(|(o, _)| *o == object).map(|(_, l)| *l) {
            return Err(malformed(format!(
                "`{object}` already has a target on line {first}"
            )));
        }
        lines_of.push((object, i + 1));
        targets.push(SpeedTarget {
            object,
            velocity_mm_s,
        });
    }
    if targets.is_empty() {
        return Err(CalibrationError::Malformed {
            path: path.into(),
            line: 0,
            reason: "no targets".into(),
        });
    }
    Ok(targets)
}

/// One point of a measured fig. 5.4 curve: an object's random-step speed at one ERM frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrequencyTarget {
    pub object: ObjectKind,
    pub freq_hz: f64,
    pub velocity_mm_s: f64,
}

/// Reads fig. 5.4 curves: a header line naming the columns `freq_hz` and `velocity_mm_s` (or
/// `velocity_mean_mm_s`, as `vfm experiment frequency` writes its points.csv, so a run on the real
/// rig is a target file as it stands) and optionally `object` (else every row is the disk, fig.
/// 5.4's object); other columns ignored, `#` comments allowed.
pub fn read_frequency_targets_csv(path: &Path) -> Result<Vec<FrequencyTarget>, CalibrationError> {
    let text = std::fs::read_to_string(path).map_err(|e| CalibrationError::Unreadable {
        path: path.into(),
        reason: e.to_string(),
    })?;
    let malformed = |line: usize, reason: String| CalibrationError::Malformed {
        path: path.into(),
        line,
        reason,
    };
    // a byte-order mark (a spreadsheet's re-save) would hide the first column's name
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = rows.next().ok_or_else(|| {
        malformed(
            0,
            "empty: expected a header `freq_hz,velocity_mm_s` and rows".into(),
        )
    })?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let column = |names: &[&str]| columns.iter().position(|c| names.contains(c));
    let (Some(freq_col), Some(speed_col)) = (
        column(&["freq_hz"]),
        column(&["velocity_mm_s", "velocity_mean_mm_s"]),
    ) else {
        return Err(malformed(header_line, format!("the header must name `freq_hz` and `velocity_mm_s` (or `velocity_mean_mm_s`), got `{header}`")));
    };
    let object_col = column(&["object"]);
    let mut targets: Vec<(FrequencyTarget, usize)> = Vec::new();
    for (line, row) in rows {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        let number = |col: usize, what: &str| -> Result<f64, CalibrationError> {
            let cell = cells
                .get(col)
                .ok_or_else(|| malformed(line, format!("no `{what}` cell in `{row}`")))?;
            cell.parse::<f64>()
                .map_err(|_| malformed(line, format!("{what} `{cell}` is not a number")))
        };
        let (freq_hz, velocity_mm_s) =
            (number(freq_col, "freq_hz")?, number(speed_col, "velocity")?);
        let object = match object_col {
            Some(col) => {
                let name = cells
                    .get(col)
                    .ok_or_else(|| malformed(line, format!("no `object` cell in `{row}`")))?;
                name.parse()
                    .map_err(|e: vfm_twin::TwinError| malformed(line, e.to_string()))?
            }
            None => ObjectKind::Disk,
        };
        if !(freq_hz.is_finite() && freq_hz > 0.0) {
            return Err(malformed(
                line,
                format!("freq_hz {freq_hz} must be > 0 (the ERM running)"),
            ));
        }
        if !(velocity_mm_s.is_finite() && velocity_mm_s > 0.0) {
            return Err(malformed(line, format!("velocity {velocity_mm_s} must be > 0 (a curve point without motion fits nothing)")));
        }
        if let Some((_, first)) = targets
            .iter()
            .find(|(t, _)| t.freq_hz == freq_hz && t.object == object)
        {
            return Err(malformed(
                line,
                format!("{object} at {freq_hz} Hz already has a speed on line {first}"),
            ));
        }
        targets.push((
            FrequencyTarget {
                object,
                freq_hz,
                velocity_mm_s,
            },
            line,
        ));
    }
    if targets.is_empty() {
        return Err(malformed(
            header_line,
            "a header and no rows: no frequency point to fit".into(),
        ));
    }
    Ok(targets.into_iter().map(|(t, _)| t).collect())
}
