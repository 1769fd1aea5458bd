//! PNG plots of the experiments' curves (mean ± std as error bars), with plotters.

use std::path::Path;
use std::sync::OnceLock;

use plotters::prelude::*;

/// Text needs a TrueType font; Debian's fonts-dejavu-core (installed by scripts/setup.sh) has one.
const FONT_FILES: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
];

fn register_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let bytes = FONT_FILES
                .iter()
                .find_map(|f| std::fs::read(f).ok())
                .ok_or_else(|| format!("no font for plot labels: install fonts-dejavu-core (looked in {FONT_FILES:?})"))?;
            plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(bytes.into_boxed_slice()))
                .map_err(|_| "the DejaVu font file is not a valid TrueType font".to_string())
        })
        .clone()
}

/// One curve: a name and its points (x, mean, std).
pub struct Series<'a> {
    pub name: &'a str,
    pub points: Vec<(f64, f64, f64)>,
}

/// Writes a 900×600 PNG with one line + error bars per series.
pub fn plot_with_error_bars(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    plot(path, title, x_label, y_label, series, None)
}

/// The same for categories (objects): series points at x = 0, 1, ... are labelled with `names`.
pub fn plot_categories_with_error_bars(
    path: &Path,
    title: &str,
    names: &[String],
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    plot(path, title, "", y_label, series, Some(names))
}

fn plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    names: Option<&[String]>,
) -> Result<(), String> {
    register_font()?;
    let all: Vec<&(f64, f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.1.is_finite())
        .collect();
    if all.is_empty() {
        return Err("nothing to plot".into());
    }
    let (x0, x1) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let y1 = all
        .iter()
        .map(|p| p.1 + p.2.max(0.0))
        .fold(0.0f64, f64::max)
        * 1.1
        + 1e-9;
    // Speeds are >= 0 and their bars stop at 0; a signed value (an uphill drive that loses) extends
    // the axis down.
    let low_end = |p: &(f64, f64, f64)| {
        if p.1 >= 0.0 {
            (p.1 - p.2).max(0.0)
        } else {
            p.1 - p.2.max(0.0)
        }
    };
    let y0 = all.iter().map(|p| low_end(p)).fold(0.0f64, f64::min) * 1.1;
    let pad = ((x1 - x0) * 0.05).max(1e-9);
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    }
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d((x0 - pad)..(x1 + pad), y0..y1)
        .map_err(|e| e.to_string())?;
    let name_of = |x: &f64| match names {
        Some(names) if (x - x.round()).abs() < 1e-6 && x.round() >= 0.0 => {
            names.get(x.round() as usize).cloned().unwrap_or_default()
        }
        Some(_) => String::new(),
        None => format!("{x}"),
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 16));
    if let Some(names) = names {
        // one tick per category, on the category
        mesh.x_labels(names.len().max(2))
            .x_label_formatter(&name_of)
            .disable_x_mesh();
    }
    mesh.draw().map_err(|e| e.to_string())?;
    for (i, s) in series.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let pts: Vec<(f64, f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.1.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|p| (p.0, p.1)),
                color.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?
            .label(s.name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        chart
            .draw_series(pts.iter().map(|p| {
                ErrorBar::new_vertical(p.0, low_end(p), p.1, p.1 + p.2, color.filled(), 8)
            }))
            .map_err(|e| e.to_string())?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}
