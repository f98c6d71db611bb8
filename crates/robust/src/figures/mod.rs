//! The report's figures, drawn by the `plots` crate in the designs' colours
//! ([`Kind::display_rgb`]): the disk margins of every design and loop as grouped bars
//! ([`margin_bars`]), the Nyquist curve of each design's worst loop with the disk it must avoid
//! ([`nyquist`]), and the sweep's spread: every flight's position error and the stable
//! fractions ([`spread`]). [`write()`] puts them in a report directory as PNG and SVG.

mod bars;
mod nyquist;
mod spread;

pub use bars::margin_bars;
pub use nyquist::{exclusion_disk, loop_transfer, nyquist, nyquist_points, worst_loop};
pub use spread::spread;

use crate::RobustError;
use crate::loops::{DesignLoop, design_loop};
use crate::margins::{LoopMargins, SideName};
use crate::report::RobustReport;
use crate::sweep::{Prepared, SampleResult};
use controller::Kind;
use plots::Rgb;
use std::path::{Path, PathBuf};

/// Width of one design's bar in a group of five (categories are 1 apart).
const BAR: f64 = 0.16;

fn design_color(k: Kind) -> Rgb {
    let [r, g, b] = k.display_rgb();
    Rgb(r, g, b)
}

/// What the figures are drawn from besides the report: the designs' nominal loops and every
/// sample's results.
pub struct FigureInputs<'a> {
    /// Each design's loop on the nominal plant, in [`Kind::ALL`]'s order.
    pub loops: Vec<DesignLoop>,
    /// Every sample's results (one run's, or merged shards').
    pub results: &'a [SampleResult],
}

impl<'a> FigureInputs<'a> {
    /// The loops of `prepared`'s designs, and `results`.
    ///
    /// # Errors
    /// [`RobustError::Margins`] if a design's form does not fit the plant.
    pub fn new(prepared: &Prepared, results: &'a [SampleResult]) -> Result<Self, RobustError> {
        let loops = prepared
            .designs
            .iter()
            .map(|(k, form, _)| {
                design_loop(&prepared.setup, *k, form).map_err(|e| RobustError::margins(*k, e))
            })
            .collect::<Result<_, _>>()?;
        Ok(Self { loops, results })
    }
}

/// A side's loops in the order of the tables (the input loops as δlat, δlon, δped, δcol).
fn loop_label(side: SideName, l: &LoopMargins) -> String {
    match side {
        SideName::Input => format!("δ{}", l.name),
        SideName::Output => l.name.clone(),
    }
}

/// A figure of the report directory: its file stem and what it shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// `figures/<stem>.png` and `.svg`.
    pub stem: String,
    /// One line on what it shows.
    pub caption: String,
}

/// Writes every figure to `dir` as `<stem>.png` and `<stem>.svg`.
///
/// # Errors
/// [`RobustError::Margins`] (a loop's curve), [`RobustError::Write`] (a file).
pub fn write(
    dir: &Path,
    r: &RobustReport,
    inputs: &FigureInputs,
) -> Result<Vec<Written>, RobustError> {
    let figures = [
        (
            "margins",
            "the disk margins α, gain and phase of every design, per loop and all loops of a side at once",
            margin_bars(r),
        ),
        (
            "nyquist-worst-loops",
            "each design's worst loop: its Nyquist curve near −1 and the disk of the disk margin it must avoid",
            nyquist(r, &inputs.loops)?,
        ),
        (
            "sweep-spread",
            "every stable flight's RMS position error per design, and the stable fractions at the sweep's ranges and ±10, 20, 30 %",
            spread(r, inputs.results),
        ),
    ];
    std::fs::create_dir_all(dir).map_err(|e| write_err(dir, e))?;
    let mut written = Vec::new();
    for (stem, caption, fig) in figures {
        let png: PathBuf = dir.join(format!("{stem}.png"));
        plots::write_png(&fig, &png).map_err(|e| write_err(&png, e))?;
        let svg = dir.join(format!("{stem}.svg"));
        plots::write_svg(&fig, &svg).map_err(|e| write_err(&svg, e))?;
        written.push(Written {
            stem: stem.to_owned(),
            caption: caption.to_owned(),
        });
    }
    Ok(written)
}

fn write_err(path: &Path, e: impl std::fmt::Display) -> RobustError {
    RobustError::Write {
        path: path.to_owned(),
        reason: e.to_string(),
    }
}
