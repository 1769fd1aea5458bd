//! Fig. 5.5's two grips, fitted to its inclination thresholds by straight uphill drives.

use serde::Serialize;

use vfm_twin::params::ParamsFile;

use super::*;

/// Fig. 5.5's thresholds, the targets of the grip fit: the thesis' low grip drove the object up the
/// slope to 25° and let it slide above; the higher grip gave continuous motion to 60° and none
/// above.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InclinationThresholds {
    pub slide_above_deg: f64,
    pub stop_above_deg: f64,
    /// "Above" is tested this far above each threshold (deg).
    pub margin_deg: f64,
}

impl InclinationThresholds {
    pub const THESIS: Self = Self {
        slide_above_deg: crate::thesis::FIG_5_5_SLIDE_ABOVE_DEG,
        stop_above_deg: crate::thesis::FIG_5_5_STOP_ABOVE_DEG,
        margin_deg: 5.0,
    };
}

/// One straight uphill drive of the grip search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GripProbe {
    pub grip_n: f64,
    pub angle_deg: f64,
    /// Driven up the slope (continuous motion); false: gravity won (slid, or slid out of the
    /// grasp).
    pub climbs: bool,
}

/// A grip fitted to one threshold: the object climbs at `climbs_deg` and not at `fails_deg`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GripFit {
    pub climbs_deg: f64,
    pub fails_deg: f64,
    /// The least grip found that climbs at `climbs_deg`, and the most that still loses to gravity
    /// at `fails_deg`: the window of grips with the threshold between the two angles (if lower <
    /// upper).
    pub window_n: (Option<f64>, Option<f64>),
    /// The fitted grip: the window's geometric middle (robust to either edge's noise), else the
    /// edge found.
    pub grip_n: Option<f64>,
    /// Whether the fitted grip was checked to climb at `climbs_deg` and lose at `fails_deg`.
    pub reached: bool,
    /// Whether the grip was found by the scan of [`SCAN_GRIPS`] grips above inverted edges, not as
    /// the window's middle.
    pub found_by_scan: bool,
    pub probes: Vec<GripProbe>,
}

/// Grips tried, each at both angles, when the two edges come out inverted (the least grip that
/// climbs at the lower angle above the most that loses at the upper one): where the disk hops, at a
/// grip of a few times its weight, whether it climbs is not monotonic in the grip (MuJoCo's disk at
/// 30°: climbs at 0.049 N, loses at 0.051 and 0.052, climbs at 0.055), so a window can lie just
/// above the edges.
pub const SCAN_GRIPS: usize = 6;

/// Grip range of the search (N): from a touch to a firm hold of a 15 g disk.
pub const GRIP_RANGE_N: (f64, f64) = (0.01, 1.0);

/// The grip at which the object starts to climb at `angle_deg`: more grip holds it against gravity,
/// so (below the grip that stops the drive altogether, outside the range) "climbs" turns from false
/// to true once as the grip rises. Brackets it from `start` in growing steps (×1.25, ×1.25²,
/// ×1.25⁴, ...; or from the range's ends), then bisects in log grip to `relative_tolerance`.
/// Returns (most grip that fails, least that climbs).
fn climb_boundary<E>(
    angle_deg: f64,
    start: Option<f64>,
    relative_tolerance: f64,
    max_evaluations: usize,
    probe: &mut impl FnMut(f64, f64) -> Result<bool, E>,
) -> Result<(Option<f64>, Option<f64>), E> {
    let (min, max) = GRIP_RANGE_N;
    let (mut fails, mut climbs): (Option<f64>, Option<f64>) = (None, None);
    let record = |g: f64, up: bool, fails: &mut Option<f64>, climbs: &mut Option<f64>| {
        if up {
            *climbs = Some(climbs.map_or(g, |c| c.min(g)));
        } else {
            *fails = Some(fails.map_or(g, |f| f.max(g)));
        }
    };
    let first = start.map_or(min, |s| s.clamp(min, max));
    let up = probe(first, angle_deg)?;
    record(first, up, &mut fails, &mut climbs);
    let mut evaluations = 1;
    // Galloping from the start: ×1.25, then ×1.25², ×1.25⁴, ... until the edge is bracketed.
    let mut step = 1.25f64;
    if start.is_none() && !up && evaluations < max_evaluations {
        let up = probe(max, angle_deg)?;
        record(max, up, &mut fails, &mut climbs);
        evaluations += 1;
    }
    while evaluations < max_evaluations {
        let next = match (fails, climbs) {
            (Some(f), Some(c)) if c / f > 1.0 + relative_tolerance => (f * c).sqrt(),
            (Some(_), Some(_)) => break,
            (Some(f), None) if f < max => (f * step).min(max),
            (None, Some(c)) if c > min => (c / step).max(min),
            _ => break, // the range's end without a bracket
        };
        if fails.is_none() || climbs.is_none() {
            step *= step;
        }
        let up = probe(next, angle_deg)?;
        record(next, up, &mut fails, &mut climbs);
        evaluations += 1;
    }
    Ok((fails, climbs))
}

/// Searches a grip whose slide threshold lies between `climbs_deg` and `fails_deg` (below
/// `fails_deg`): the boundary grip at each angle ([`climb_boundary`], `max_evaluations` drives
/// each, the lower angle's search starting from the upper's), then the window's geometric middle,
/// checked at both angles (two more drives).
pub fn fit_threshold_grip<E>(
    climbs_deg: f64,
    fails_deg: f64,
    start: Option<f64>,
    relative_tolerance: f64,
    max_evaluations: usize,
    mut climbs: impl FnMut(f64, f64) -> Result<bool, E>,
) -> Result<GripFit, E> {
    let mut probes = Vec::new();
    let mut probe = |grip_n: f64, angle_deg: f64| -> Result<bool, E> {
        let up = climbs(grip_n, angle_deg)?;
        probes.push(GripProbe {
            grip_n,
            angle_deg,
            climbs: up,
        });
        Ok(up)
    };
    let (upper, _) = climb_boundary(
        fails_deg,
        start,
        relative_tolerance,
        max_evaluations,
        &mut probe,
    )?;
    let (_, lower) = climb_boundary(
        climbs_deg,
        upper.or(start),
        relative_tolerance,
        max_evaluations,
        &mut probe,
    )?;
    let (grip_n, reached, found_by_scan) = match (lower, upper) {
        (Some(lo), Some(hi)) if lo < hi => {
            let grip = (lo * hi).sqrt();
            let reached = probe(grip, climbs_deg)? && !probe(grip, fails_deg)?;
            (Some(grip), reached, false)
        }
        (Some(lo), Some(hi)) => {
            // inverted edges: scan up from the lower edge to 1.25× the higher, ascending (the least
            // grip wins)
            let (from, to) = (lo.min(hi), lo.max(hi) * 1.25);
            let mut found = None;
            for k in 1..=SCAN_GRIPS {
                let grip = from * (to / from).powf(k as f64 / SCAN_GRIPS as f64);
                if !probe(grip, fails_deg)? && probe(grip, climbs_deg)? {
                    found = Some(grip);
                    break;
                }
            }
            match found {
                Some(grip) => (Some(grip), true, true),
                None => (upper.or(lower), false, false),
            }
        }
        _ => (upper.or(lower), false, false),
    };
    Ok(GripFit {
        climbs_deg,
        fails_deg,
        window_n: (lower, upper),
        grip_n,
        reached,
        found_by_scan,
        probes,
    })
}

/// The parameter file with the fitted fig. 5.5 grips written in (those fitted; the rest kept).
pub fn with_inclination_grips(
    params: &str,
    low: &GripFit,
    high: &GripFit,
    what: &str,
) -> Result<String, CalibrationError> {
    let mut file = ParamsFile::parse(params)?;
    for (fit, entry, role) in [
        (
            low,
            &mut file.mechanism.inclination_low_grip_n,
            "the low grip: climbs",
        ),
        (
            high,
            &mut file.mechanism.inclination_high_grip_n,
            "the higher grip: continuous motion",
        ),
    ] {
        if let Some(grip) = fit.grip_n {
            // 0.1 mN: well inside a window a few % wide at 0.05 N
            entry.value = (grip * 1e4).round() / 1e4;
            entry.source = format!(
                "calibrated by `vfm calibrate` to {what}: {role} at {:.0} deg{}, gravity wins at {:.0} deg (uphill drives, searched in the twin)",
                fit.climbs_deg,
                if fit.reached { "" } else { " NOT reached" },
                fit.fails_deg
            );
        }
    }
    Ok(serde_json::to_string_pretty(&file).expect("params serialize") + "\n")
}
