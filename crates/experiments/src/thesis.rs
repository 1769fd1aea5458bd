//! What the thesis measured, in one place (§5.3; the same numbers as
//! `../shared/data/thesis-results.json`): every comparison, calibration target and report row
//! reads them from here. Each figure is `[mean, standard deviation]`.

use vfm_twin::ObjectKind;

/// Table 5.1, one strategy over 100 trials: final error (mm), orientation change (deg), path
/// length (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalControlRow {
    pub error_mm: [f64; 2],
    pub orientation_change_deg: [f64; 2],
    pub path_length_mm: [f64; 2],
}

/// Table 5.1, straight to the goal.
pub const TABLE_5_1_DIRECT: GoalControlRow = GoalControlRow {
    error_mm: [1.58, 0.49],
    orientation_change_deg: [11.40, 15.62],
    path_length_mm: [63.75, 42.86],
};

/// Table 5.1, through the origin first.
pub const TABLE_5_1_VIA_ORIGIN: GoalControlRow = GoalControlRow {
    error_mm: [1.47, 0.54],
    orientation_change_deg: [4.27, 4.34],
    path_length_mm: [66.55, 36.48],
};

/// Table 5.2: tracking RMSE (mm) of the 15 × 15 mm rectangle and the 9 mm radius circle.
pub const TABLE_5_2_RECTANGLE_RMSE_MM: [f64; 2] = [1.73, 0.50];
pub const TABLE_5_2_CIRCLE_RMSE_MM: [f64; 2] = [1.99, 0.31];

/// Table 5.3, one object: mean velocity (mm/s) and goal accuracy (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectRow {
    pub velocity_mm_s: [f64; 2],
    pub accuracy_mm: [f64; 2],
}

/// Table 5.3's row of `object` (the disk is not in the table; the cardboard rotated in place, so it
/// has no velocity or accuracy).
pub fn table_5_3(object: ObjectKind) -> Option<ObjectRow> {
    let row = |velocity_mm_s, accuracy_mm| {
        Some(ObjectRow {
            velocity_mm_s,
            accuracy_mm,
        })
    };
    match object {
        ObjectKind::UtilityKnife => row([9.7, 1.22], [2.01, 0.38]),
        ObjectKind::Ruler => row([1.95, 0.1], [2.56, 0.21]),
        ObjectKind::IdCard => row([12.95, 20.35], [1.82, 1.17]),
        ObjectKind::PaperSheet => row([1.41, 1.55], [2.5, 0.2]),
        ObjectKind::Paperboard => row([1.84, 1.39], [2.15, 0.59]),
        ObjectKind::Cardboard | ObjectKind::Disk => None,
    }
}

/// What Table 5.3 / §5.3.3 say each object did.
pub fn table_5_3_motion(object: ObjectKind) -> &'static str {
    match object {
        ObjectKind::Cardboard => "rotates",
        _ => "translates",
    }
}

/// Fig. 5.5: the low grip drove the disk up the slope to this inclination and let it slide above
/// (deg); the higher grip gave continuous motion to the second and none above.
pub const FIG_5_5_SLIDE_ABOVE_DEG: f64 = 25.0;
pub const FIG_5_5_STOP_ABOVE_DEG: f64 = 60.0;
