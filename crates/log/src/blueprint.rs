//! The default viewer layout: the 3-D scene, the object plane, the camera, the time series and the
//! event log, so that a first opening of a recording is useful.

use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, ContainerLike, Grid, Horizontal, SelectionPanel, Spatial2DView,
    Spatial3DView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};

use super::paths;
use super::recorder::Clock;

/// Time series plots: (title, the folder under `plots/` it shows).
const PLOTS: [(&str, &str); 7] = [
    ("position error", "plots/error"),
    ("orientation φ", "plots/orientation"),
    ("θ", "plots/theta"),
    ("ERM", "plots/erm"),
    ("forces", "plots/force"),
    ("object velocity (from the poses)", "plots/velocity"),
    ("serial link", "plots/link"),
];

/// Which views the default layout has: only those the run fills with data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// The rig's model in 3-D (a rig with a model of itself: the twin, the virtual finger's world).
    pub scene: bool,
    /// The camera image with the detected markers.
    pub camera: bool,
    /// A controller: the goal, the position error, θ and the ERM.
    pub control: bool,
    /// Forces (a simulated world computes them).
    pub forces: bool,
    /// The serial link's counters.
    pub link: bool,
}

impl Layout {
    /// `vfm sim`: the twin open loop, no camera, no controller, no link.
    pub const OPEN_LOOP_TWIN: Self = Self {
        scene: true,
        camera: false,
        control: false,
        forces: true,
        link: false,
    };
    /// `vfm track-camera`: the camera and the poses it measures, nothing else.
    pub const CAMERA_ONLY: Self = Self {
        scene: false,
        camera: true,
        control: false,
        forces: false,
        link: false,
    };

    /// The run loop on a rig with (or without) a simulated world and a serial link.
    pub fn run_loop(simulated_world: bool, link: bool) -> Self {
        Self {
            scene: simulated_world,
            camera: true,
            control: true,
            forces: simulated_world,
            link,
        }
    }

    /// The entity origin of every view this layout has (what a test checks holds data).
    pub fn view_origins(&self) -> Vec<&'static str> {
        let mut origins = Vec::new();
        if self.scene {
            origins.push(paths::WORLD);
        }
        origins.push(paths::FRAME_O);
        if self.camera {
            origins.push(paths::CAMERA);
        }
        origins.extend(
            PLOTS
                .iter()
                .filter(|(_, origin)| self.shows(origin))
                .map(|(_, origin)| *origin),
        );
        origins.push(paths::EVENTS);
        origins
    }

    fn shows(&self, plot: &str) -> bool {
        match plot {
            "plots/error" | "plots/orientation" => self.control,
            "plots/theta" | "plots/erm" => self.control || self.forces,
            "plots/force" => self.forces,
            "plots/link" => self.link,
            _ => true,
        }
    }
}

/// Left: the rig in 3-D above a close-up of the object plane (frame O). Right: the camera image
/// with its marker overlays, a grid of time series, the event log. Views without data in this
/// layout are left out. The 3-D view opens looking at the grasp; the time panel follows the clock's
/// timeline; the blueprint and selection panels start collapsed.
pub fn default_blueprint(clock: Clock, layout: Layout) -> Blueprint {
    blueprint(clock, layout, None)
}

/// Where the 3-D views look, from the rig's scene: the entity subtrees of the grasp (the gripper
/// with both fingers, the object) and of the object plane's close-up (the object, the pad, the
/// ball).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Focus {
    pub grasp: Vec<String>,
    pub plane: Vec<String>,
}

/// [`default_blueprint`], its 3-D views showing only `focus`, so that they open framed on it (the
/// viewer fits the view to what it shows; the arm and the floor would make the finger a speck).
pub fn blueprint(clock: Clock, layout: Layout, focus: Option<&Focus>) -> Blueprint {
    let query = |roots: &[String], extra: &[&str]| -> Vec<String> {
        roots
            .iter()
            .map(String::as_str)
            .chain(extra.iter().copied())
            .map(|root| format!("+ /{}/**", root.trim_start_matches('/')))
            .collect()
    };
    let mut plane = Spatial3DView::new("object plane (frame O)").with_origin(paths::FRAME_O);
    let mut scene = Spatial3DView::new("scene: the grasp").with_origin(paths::WORLD);
    if let Some(focus) = focus {
        plane = plane.with_contents(query(&focus.plane, &[paths::FRAME_O]));
        scene = scene.with_contents(query(&focus.grasp, &[paths::FRAME_O]));
    }
    let plane: ContainerLike = plane.into();
    let left: ContainerLike = if layout.scene {
        Vertical::new([scene.into(), plane])
            .with_row_shares([0.6, 0.4])
            .into()
    } else {
        Vertical::new([plane]).into()
    };
    let plots: Vec<ContainerLike> = PLOTS
        .iter()
        .filter(|(_, origin)| layout.shows(origin))
        .map(|&(name, origin)| TimeSeriesView::new(name).with_origin(origin).into())
        .collect();
    let grid = Grid::new(plots).with_grid_columns(2).into();
    let events = TextLogView::new("events").with_origin(paths::EVENTS).into();
    let right = if layout.camera {
        Vertical::new([
            Spatial2DView::new("camera")
                .with_origin(paths::CAMERA)
                .into(),
            grid,
            events,
        ])
        .with_row_shares([0.36, 0.46, 0.18])
    } else {
        Vertical::new([grid, events]).with_row_shares([0.8, 0.2])
    };
    Blueprint::new(Horizontal::new([left, right.into()]).with_column_shares([0.5, 0.5]))
        .with_time_panel(TimePanel::new().with_timeline(clock.timeline()))
        // The views get the room; both side panels open with one click.
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}
