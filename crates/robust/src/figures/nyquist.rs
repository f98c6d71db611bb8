//! The Nyquist figure: each design's worst loop L_j(e^{jωTs}) near −1, with the disk of the
//! L plane that its disk margin says it avoids, the unit circle and the critical point.

use super::{design_color, loop_label};
use crate::RobustError;
use crate::loops::DesignLoop;
use crate::margins::{DesignMargins, Disk, LoopMargins, SideName, SideReport};
use crate::report::RobustReport;
use controller::Kind;
use lti::StateSpace;
use lti::margins::{self, Side};
use nalgebra::Complex;
use plots::{Corner, Figure, Panel, Rgb, Series, Stroke};

const CRITICAL: Rgb = Rgb(0, 0, 0);
const RE_L: &str = "Re L [-]";
const IM_L: &str = "Im L [-]";
const EXCLUDED: Rgb = Rgb(214, 39, 40);
const UNIT_CIRCLE: Rgb = Rgb(150, 150, 150);
/// Points per interval of the margins' grid: the grid refined this many times, for a smooth curve.
const REFINE: usize = 4;

/// The region of the L plane a loop with disk margin `d` must avoid: L·f = −1 for no gain f of
/// the disk, so L avoids the image −1/f of the disk of gains. With 0 < g_min ≤ g_max < ∞ that is
/// the disk on the real axis from −1/g_min to −1/g_max (for σ = 0, from −g_max to −g_min, as
/// g_min·g_max = 1): (centre, radius). `None` when the disk of gains reaches 0 or ∞ (the
/// region is then a half plane or the outside of a disk).
///
/// ```
/// use robust::figures::exclusion_disk;
/// use robust::margins::Disk;
/// let d = Disk::from(&lti::margins::DiskMargin::from_alpha(0.5, 0.0, 1.0));
/// let (c, r) = exclusion_disk(&d).expect("a disk");
/// // Gains [0.6, 1/0.6]: the L plane's disk spans [−1/0.6, −0.6].
/// assert!((c - r + 1.0 / 0.6).abs() < 1e-12 && (c + r + 0.6).abs() < 1e-12);
/// ```
pub fn exclusion_disk(d: &Disk) -> Option<(f64, f64)> {
    if !(d.gain_min > 0.0 && d.gain_max.is_finite() && d.gain_max >= d.gain_min) {
        return None;
    }
    let (left, right) = (-1.0 / d.gain_min, -1.0 / d.gain_max);
    Some((0.5 * (left + right), 0.5 * (right - left)))
}

/// The loop-at-a-time transfer L_j of loop `channel` at `side` of `lp`, every other loop
/// closed (`lti::margins::loop_transfer`).
///
/// # Errors
/// [`RobustError::Margins`].
pub fn loop_transfer(
    lp: &DesignLoop,
    side: SideName,
    channel: usize,
) -> Result<StateSpace, RobustError> {
    let side = match side {
        SideName::Input => Side::Input,
        SideName::Output => Side::Output,
    };
    margins::loop_transfer(&lp.plant, &lp.controller, side, channel)
        .map_err(|e| RobustError::margins(lp.kind, e))
}

/// `l` (design `kind`'s loop) on the margins' frequency grid refined four times:
/// (ω rad/s, l(e^{jωTs})) for 0 < ω ≤ π/Ts, without the frequencies at a pole on the unit
/// circle.
///
/// # Errors
/// [`RobustError::Margins`].
pub fn nyquist_points(kind: Kind, l: &StateSpace) -> Result<Vec<(f64, Complex<f64>)>, RobustError> {
    let err = |e| RobustError::margins(kind, e);
    let grid = margins::frequency_grid(&[l]).map_err(err)?;
    let mut w = Vec::with_capacity(grid.len() * REFINE);
    for pair in grid.windows(2) {
        let ratio = pair[1] / pair[0];
        w.extend((0..REFINE).map(|i| pair[0] * ratio.powf(i as f64 / REFINE as f64)));
    }
    w.extend(grid.last());
    let mut out = Vec::with_capacity(w.len());
    for w in w {
        match margins::frequency_response(l, w) {
            Ok(g) => out.push((w, g[(0, 0)])),
            Err(lti::LtiError::Singular { .. }) => {}
            Err(e) => return Err(err(e)),
        }
    }
    Ok(out)
}

/// A design's loop with the smallest loop-at-a-time α, at either side.
pub fn worst_loop(m: &DesignMargins) -> Option<(SideName, &LoopMargins)> {
    fn side(s: &SideReport) -> Option<(SideName, &LoopMargins)> {
        s.worst_loop().map(|l| (s.side, l))
    }
    match (side(&m.input), side(&m.output)) {
        (Some(i), Some(o)) => Some(if o.1.disk.alpha < i.1.disk.alpha {
            o
        } else {
            i
        }),
        (i, o) => i.or(o),
    }
}

/// A circle of `n` points.
fn circle(centre: f64, radius: f64, n: usize) -> Vec<(f64, f64)> {
    (0..=n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            (centre + radius * t.cos(), radius * t.sin())
        })
        .collect()
}

fn nyquist_panel(lp: &DesignLoop, m: &DesignMargins) -> Result<Panel, RobustError> {
    let Some((side, l)) = worst_loop(m) else {
        return Ok(Panel::new(m.design.name(), RE_L, IM_L));
    };
    let d = &l.disk;
    let mut p = Panel::new(
        &format!(
            "{}: worst loop {} at the {} (α = {:.3} at ω = {} rad/s)",
            m.design.name(),
            loop_label(side, l),
            side.word(),
            d.alpha,
            if d.frequency_rad_s == 0.0 {
                "0".to_owned()
            } else {
                format!("{:.2}", d.frequency_rad_s)
            }
        ),
        RE_L,
        IM_L,
    );
    let c = design_color(m.design);
    let tf = loop_transfer(lp, side, l.channel)?;
    let curve = nyquist_points(m.design, &tf)?;
    let disk = exclusion_disk(d);
    // The window: ±2 about −1, or the whole disk with a margin.
    let reach = disk.map_or(0.0, |(centre, r)| (centre + 1.0).abs() + r);
    let half = (1.25 * reach).max(2.0);
    p.x_range = Some((-1.0 - half, -1.0 + half));
    p.y_range = Some((-half, half));
    p.equal_aspect = true;
    p.series.push(Series {
        stroke: Stroke::Dashed,
        width: 1,
        ..Series::line("|L| = 1", UNIT_CIRCLE, circle(0.0, 1.0, 360))
    });
    if let Some((centre, r)) = disk {
        p.series.push(Series::line(
            &format!(
                "disk to avoid: gains [{:.2}, {:.2}], ±{:.1}°",
                d.gain_min, d.gain_max, d.phase_margin_deg
            ),
            EXCLUDED,
            circle(centre, r, 360),
        ));
    }
    let upper: Vec<(f64, f64)> = curve.iter().map(|(_, z)| (z.re, z.im)).collect();
    let lower: Vec<(f64, f64)> = upper.iter().rev().map(|(x, y)| (*x, -*y)).collect();
    p.series.push(Series::line("L, 0 < ω ≤ π/Ts", c, upper));
    p.series.push(Series {
        stroke: Stroke::Dashed,
        ..Series::line("L, −π/Ts ≤ ω < 0", c, lower)
    });
    p.series.push(Series {
        stroke: Stroke::Dots,
        width: 5,
        ..Series::line("critical point −1", CRITICAL, vec![(-1.0, 0.0)])
    });
    if let Ok(z) = margins::frequency_response(&tf, d.frequency_rad_s) {
        let z = z[(0, 0)];
        p.series.push(Series {
            stroke: Stroke::Dots,
            width: 5,
            ..Series::line("L at the disk margin's ω", EXCLUDED, vec![(z.re, z.im)])
        });
    }
    p.legend = Corner::LowerRight;
    Ok(p)
}

/// The Nyquist curve of each design's worst loop near −1, with the disk it must avoid.
///
/// # Errors
/// [`RobustError::Margins`].
pub fn nyquist(r: &RobustReport, loops: &[DesignLoop]) -> Result<Figure, RobustError> {
    let mut panels = Vec::new();
    for m in &r.margins {
        if let Some(lp) = loops.iter().find(|lp| lp.kind == m.design) {
            panels.push(nyquist_panel(lp, m)?);
        }
    }
    Ok(Figure {
        title: format!(
            "The worst loop of each design (smallest disk margin α, the other loops closed), \
             model {}: L(z) on z = e^(jωTs) must stay out of the red disk",
            r.model
        ),
        columns: 3,
        panels,
        size_px: (1800, 1150),
    })
}
