//! Figures as data — panels of line series, horizontal limit lines, per-category spreads and
//! bars —
//! drawn to PNG and SVG with `plotters` (pure Rust: PNG through the `image` crate, text through
//! ab_glyph from an embedded DejaVu Sans, so nothing is needed from the system). Knows nothing
//! of helicopters.
//!
//! ```
//! use plots::{Figure, Panel, Series, Rgb};
//! let mut p = Panel::new("step", "t [s]", "u [ft/s]");
//! p.series.push(Series::line("u", Rgb(40, 90, 200), vec![(0.0, 0.0), (1.0, 1.0)]));
//! let fig = Figure { title: "demo".into(), columns: 1, panels: vec![p], size_px: (400, 300) };
//! let dir = std::env::temp_dir().join(format!("plots-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! plots::write_png(&fig, &dir.join("demo.png")).unwrap();
//! plots::write_svg(&fig, &dir.join("demo.svg")).unwrap();
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```

mod clip;
mod draw;

pub use draw::{write_png, write_svg};

/// A color.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line.
    Solid,
    /// A dashed line (references).
    Dashed,
    /// Dots, no line (one point per seed).
    Dots,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend entry (empty: not in the legend).
    pub name: String,
    /// Color.
    pub color: Rgb,
    /// Line or dots.
    pub stroke: Stroke,
    /// Line width or dot radius, px.
    pub width: u32,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A solid line, 2 px.
    pub fn line(name: &str, color: Rgb, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.to_owned(),
            color,
            stroke: Stroke::Solid,
            width: 2,
            points,
        }
    }
}

/// A horizontal line across the panel (a limit), in the legend under `name`.
#[derive(Debug, Clone, PartialEq)]
pub struct HLine {
    /// y.
    pub y: f64,
    /// Legend entry (empty: not in the legend).
    pub name: String,
    /// Color.
    pub color: Rgb,
}

/// A mean with its interval at one category.
#[derive(Debug, Clone, PartialEq)]
pub struct Interval {
    /// Category position (0, 1, …).
    pub x: f64,
    /// Mean.
    pub mean: f64,
    /// Interval, if known.
    pub lo_hi: Option<(f64, f64)>,
    /// Color.
    pub color: Rgb,
}

/// Filled bars of one series, each from 0 to its height; a grouped bar chart has one `Bars`
/// per member of the groups, each offset from the group's category by its own x.
#[derive(Debug, Clone, PartialEq)]
pub struct Bars {
    /// The legend entry (empty: not in the legend).
    pub name: String,
    /// Color.
    pub color: Rgb,
    /// Width of every bar, in x units.
    pub width: f64,
    /// (x of the bar's centre, height) of each bar; a height that is not finite is not drawn.
    pub bars: Vec<(f64, f64)>,
}

/// Where a panel's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Corner {
    /// Upper right (the default).
    #[default]
    UpperRight,
    /// Lower right.
    LowerRight,
    /// Upper left.
    UpperLeft,
    /// Lower left.
    LowerLeft,
}

/// One plot area.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Caption above it.
    pub title: String,
    /// x axis label, with its unit.
    pub x_label: String,
    /// y axis label, with its unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Horizontal limit lines.
    pub hlines: Vec<HLine>,
    /// Means with intervals (seed spreads).
    pub intervals: Vec<Interval>,
    /// Bars, drawn under the series.
    pub bars: Vec<Bars>,
    /// The x range shown, instead of the data's padded range (a series is cut at its edges).
    pub x_range: Option<(f64, f64)>,
    /// The y range shown, instead of the data's padded range.
    pub y_range: Option<(f64, f64)>,
    /// Names of the categories at x = 0, 1, … (then the x axis is categorical).
    pub categories: Vec<String>,
    /// Same scale on both axes (a map).
    pub equal_aspect: bool,
    /// Where the legend goes.
    pub legend: Corner,
}

impl Panel {
    /// An empty panel with a title and axis labels.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            ..Self::default()
        }
    }
}

/// A figure: a title over a grid of panels, filled row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// Panels per row.
    pub columns: usize,
    /// The panels.
    pub panels: Vec<Panel>,
    /// Width and height, px (the PNG's size; the SVG's view box).
    pub size_px: (u32, u32),
}

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The drawing backend failed (file not writable, encoder error).
    #[error("{path}: cannot draw the figure: {reason}")]
    Draw {
        /// The file.
        path: std::path::PathBuf,
        /// The backend's message.
        reason: String,
    },
    /// The embedded font could not be registered.
    #[error("the embedded DejaVu Sans font is not a valid font")]
    Font,
}
