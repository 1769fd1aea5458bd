//! The default viewer layout: the 3-D scene, the object plane, the camera, the time series and the event log, so
//! that a first opening of a recording is useful.

use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, ContainerLike, Grid, Horizontal, SelectionPanel, Spatial2DView,
    Spatial3DView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};

use super::paths;
use super::recorder::Clock;

/// Time series plots: (title, the folder under `plots/` it shows).
const PLOTS: [(&str, &str); 6] = [
    ("position error", "plots/error"),
    ("θ", "plots/theta"),
    ("ERM", "plots/erm"),
    ("forces", "plots/force"),
    ("object velocity", "plots/velocity"),
    ("serial link", "plots/link"),
];

/// Which views the default layout has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// The controller run loop on either rig: camera, all six plots.
    RunLoop,
    /// Open-loop twin runs (`vfm sim`): no camera frames, no controller, no serial link; the four plots that have
    /// data get the room.
    OpenLoopTwin,
}

/// Left: the whole rig in 3-D above a close-up of the object plane (frame O). Right: the camera image with its
/// marker overlays (with [`Layout::RunLoop`]), a grid of time series, the event log. The time panel follows the
/// clock's timeline; the blueprint and selection panels start collapsed.
pub fn default_blueprint(clock: Clock, layout: Layout) -> Blueprint {
    let scene = Vertical::new([
        Spatial3DView::new("scene").with_origin(paths::WORLD).into(),
        Spatial3DView::new("object plane (frame O)")
            .with_origin(paths::FRAME_O)
            .into(),
    ])
    .with_row_shares([0.62, 0.38]);
    let shown =
        |origin: &str| layout == Layout::RunLoop || !matches!(origin, "plots/error" | "plots/link");
    let plots: Vec<ContainerLike> = PLOTS
        .iter()
        .filter(|(_, origin)| shown(origin))
        .map(|&(name, origin)| TimeSeriesView::new(name).with_origin(origin).into())
        .collect();
    let grid = Grid::new(plots).with_grid_columns(2).into();
    let events = TextLogView::new("events").with_origin(paths::EVENTS).into();
    let right = match layout {
        Layout::RunLoop => Vertical::new([
            Spatial2DView::new("camera")
                .with_origin(paths::CAMERA)
                .into(),
            grid,
            events,
        ])
        .with_row_shares([0.36, 0.46, 0.18]),
        Layout::OpenLoopTwin => Vertical::new([grid, events]).with_row_shares([0.8, 0.2]),
    };
    Blueprint::new(Horizontal::new([scene.into(), right.into()]).with_column_shares([0.5, 0.5]))
        .with_time_panel(TimePanel::new().with_timeline(clock.timeline()))
        // The views get the room; both side panels open with one click.
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}
