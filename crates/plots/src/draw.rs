//! Drawing a [`Figure`] with plotters, the same code for the bitmap (PNG) and SVG backends.

use crate::clip::{Bounds, clip_series};
use crate::{Bars, Corner, Figure, Interval, Panel, PlotError, Rgb, Series, Stroke};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// The font family every text uses (registered from the embedded DejaVu Sans).
const FONT: &str = "sans-serif";

fn register_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok()
    });
    if *ok { Ok(()) } else { Err(PlotError::Font) }
}

fn color(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Writes `fig` as a PNG of `fig.size_px`.
///
/// # Errors
/// [`PlotError`] if the file cannot be written or the font not loaded.
pub fn write_png(fig: &Figure, path: &Path) -> Result<(), PlotError> {
    register_font()?;
    let fail = |e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.to_owned(),
        reason: e.to_string(),
    };
    let root = BitMapBackend::new(path, fig.size_px).into_drawing_area();
    draw(&root, fig, Joins::Segments).map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))
}

/// Writes `fig` as an SVG (text as `<text>` in the sans-serif family).
///
/// # Errors
/// [`PlotError`] if the file cannot be written.
pub fn write_svg(fig: &Figure, path: &Path) -> Result<(), PlotError> {
    register_font()?;
    let fail = |e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.to_owned(),
        reason: e.to_string(),
    };
    let root = SVGBackend::new(path, fig.size_px).into_drawing_area();
    draw(&root, fig, Joins::Polyline).map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    joins: Joins,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let body = root.titled(&fig.title, (FONT, 22))?;
    let columns = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(columns).max(1);
    for (area, panel) in body.split_evenly((rows, columns)).iter().zip(&fig.panels) {
        draw_panel(area, panel, joins)?;
    }
    Ok(())
}

/// The data range of a panel, padded by 5 % (categories: −0.5 … n − 0.5 on x).
fn ranges(p: &Panel) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    let add = |r: &mut (f64, f64), v: f64| {
        if v.is_finite() {
            r.0 = r.0.min(v);
            r.1 = r.1.max(v);
        }
    };
    for (px, py) in p.series.iter().flat_map(|s| s.points.iter()) {
        add(&mut x, *px);
        add(&mut y, *py);
    }
    for h in &p.hlines {
        add(&mut y, h.y);
    }
    for i in &p.intervals {
        add(&mut y, i.mean);
        if let Some((lo, hi)) = i.lo_hi {
            add(&mut y, lo);
            add(&mut y, hi);
        }
    }
    for b in &p.bars {
        for (bx, h) in b.bars.iter().filter(|(_, h)| h.is_finite()) {
            add(&mut x, bx - 0.5 * b.width);
            add(&mut x, bx + 0.5 * b.width);
            add(&mut y, 0.0);
            add(&mut y, *h);
        }
    }
    let pad = |(lo, hi): (f64, f64)| {
        if !lo.is_finite() {
            return (0.0, 1.0);
        }
        let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    let x = if p.categories.is_empty() {
        pad(x)
    } else {
        (-0.5, p.categories.len() as f64 - 0.5)
    };
    (p.x_range.unwrap_or(x), p.y_range.unwrap_or_else(|| pad(y)))
}

/// Widens the smaller of the two spans so that one unit is as long on both axes.
fn equalize(x: (f64, f64), y: (f64, f64), plot_px: (f64, f64)) -> ((f64, f64), (f64, f64)) {
    let (sx, sy) = (x.1 - x.0, y.1 - y.0);
    let per_px = (sx / plot_px.0).max(sy / plot_px.1);
    let grow = |r: (f64, f64), want: f64| {
        let mid = 0.5 * (r.0 + r.1);
        (mid - 0.5 * want, mid + 0.5 * want)
    };
    (grow(x, per_px * plot_px.0), grow(y, per_px * plot_px.1))
}

/// Tick labels with as many decimals as ticks about a tenth of `span` apart need, and no "-0".
fn tick_format(span: f64) -> impl Fn(&f64) -> String {
    let step = (span / 10.0).abs();
    let decimals = if step > 0.0 && step.is_finite() {
        (-step.log10().floor()).clamp(0.0, 4.0) as usize
    } else {
        1
    };
    move |v: &f64| {
        let text = format!("{v:.decimals$}");
        if text
            .trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            text.trim_start_matches('-').to_owned()
        } else {
            text
        }
    }
}

const X_LABEL_PX: u32 = 40;
const Y_LABEL_PX: u32 = 62;

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// How a line wider than a pixel is drawn. Plotters joins a thick polyline with unlimited
/// miters, which turn every sharp corner of a noisy signal into a long spike on a bitmap; drawn
/// segment by segment there are no joins. SVG renderers limit miters themselves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Joins {
    Polyline,
    Segments,
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    joins: Joins,
) -> DrawResult<DB> {
    let ((mut x0, mut x1), (mut y0, mut y1)) = ranges(p);
    if p.equal_aspect {
        let (w, h) = area.dim_in_pixel();
        let plot = (
            f64::from(w.saturating_sub(Y_LABEL_PX + 20)).max(1.0),
            f64::from(h.saturating_sub(X_LABEL_PX + 40)).max(1.0),
        );
        ((x0, x1), (y0, y1)) = equalize((x0, x1), (y0, y1), plot);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 16))
        .margin(10)
        .x_label_area_size(X_LABEL_PX)
        .y_label_area_size(Y_LABEL_PX)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    mesh(&mut chart, p, (x1 - x0, y1 - y0))?;
    let mut named = false;
    let bounds = Bounds { x0, x1, y0, y1 };
    for b in &p.bars {
        named |= draw_bars(&mut chart, b, bounds)?;
    }
    for s in &p.series {
        // Only the first piece keeps the series' name, so only it enters the legend.
        for piece in clip_series(s, bounds) {
            named |= draw_series(&mut chart, &piece, joins)?;
        }
    }
    for h in &p.hlines {
        let c = color(h.color);
        let line = [(x0, h.y), (x1, h.y)];
        let drawn = chart.draw_series(DashedLineSeries::new(line, 6, 4, c.stroke_width(2)))?;
        if !h.name.is_empty() {
            named = true;
            drawn.label(h.name.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(2))
            });
        }
    }
    for i in &p.intervals {
        draw_interval(&mut chart, i)?;
    }
    if named {
        legend(&mut chart, p.legend)?;
    }
    Ok(())
}

fn mesh<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    p: &Panel,
    span: (f64, f64),
) -> DrawResult<DB> {
    let categories = p.categories.clone();
    let category = move |x: &f64| {
        let i = x.round();
        if (x - i).abs() < 1e-6 && i >= 0.0 {
            categories.get(i as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    let (x_fmt, y_fmt) = (tick_format(span.0), tick_format(span.1));
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt);
    if !p.categories.is_empty() {
        mesh.x_labels(p.categories.len() * 2 + 1)
            .x_label_formatter(&category)
            .disable_x_mesh();
    }
    mesh.draw()
}

/// Draws one series; returns whether it is in the legend.
fn draw_series<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    s: &Series,
    joins: Joins,
) -> Result<bool, DrawingAreaErrorKind<DB::ErrorType>> {
    let c = color(s.color);
    let style = c.stroke_width(s.width);
    let pts = || s.points.iter().copied();
    let drawn = match s.stroke {
        Stroke::Solid if joins == Joins::Segments && s.width > 1 => chart.draw_series(
            s.points
                .windows(2)
                .map(|w| PathElement::new(vec![w[0], w[1]], style)),
        )?,
        Stroke::Solid => chart.draw_series(LineSeries::new(pts(), style))?,
        Stroke::Dashed => chart.draw_series(DashedLineSeries::new(pts(), 8, 5, style))?,
        Stroke::Dots => chart.draw_series(
            s.points
                .iter()
                .map(|pt| Circle::new(*pt, s.width, c.mix(0.6).filled())),
        )?,
    };
    if s.name.is_empty() {
        return Ok(false);
    }
    let dots = s.stroke == Stroke::Dots;
    drawn.label(s.name.as_str()).legend(move |(x, y)| {
        if dots {
            Circle::new((x + 10, y), 4, c.filled()).into_dyn()
        } else {
            PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(3)).into_dyn()
        }
    });
    Ok(true)
}

/// One series of bars, cut at `b`'s edges; returns whether it is in the legend.
fn draw_bars<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    bars: &Bars,
    b: Bounds,
) -> Result<bool, DrawingAreaErrorKind<DB::ErrorType>> {
    let c = color(bars.color);
    let half = 0.5 * bars.width;
    let y = |v: f64| v.clamp(b.y0, b.y1);
    let drawn = chart.draw_series(
        bars.bars
            .iter()
            .filter(|(_, h)| h.is_finite())
            .map(|&(x, h)| Rectangle::new([(x - half, y(0.0)), (x + half, y(h))], c.filled())),
    )?;
    if bars.name.is_empty() {
        return Ok(false);
    }
    drawn
        .label(bars.name.as_str())
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 16, y + 5)], c.filled()));
    Ok(true)
}

/// A mean (black bar) and its interval (whiskers in the category's color).
fn draw_interval<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    i: &Interval,
) -> DrawResult<DB> {
    let c = color(i.color);
    let half = 0.18;
    if let Some((lo, hi)) = i.lo_hi {
        chart.draw_series([
            PathElement::new(vec![(i.x, lo), (i.x, hi)], c.stroke_width(2)),
            PathElement::new(vec![(i.x - half, lo), (i.x + half, lo)], c.stroke_width(2)),
            PathElement::new(vec![(i.x - half, hi), (i.x + half, hi)], c.stroke_width(2)),
        ])?;
    }
    let mean = vec![(i.x - 1.6 * half, i.mean), (i.x + 1.6 * half, i.mean)];
    chart.draw_series([PathElement::new(mean, BLACK.stroke_width(3))])?;
    Ok(())
}

fn legend<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, at: Corner) -> DrawResult<DB> {
    let at = match at {
        Corner::UpperRight => SeriesLabelPosition::UpperRight,
        Corner::LowerRight => SeriesLabelPosition::LowerRight,
        Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
        Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
    };
    chart
        .configure_series_labels()
        .position(at)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font((FONT, 12))
        .draw()
}
