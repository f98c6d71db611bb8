//! Cutting what is drawn at a panel's edges: plotters maps every point to pixels, inside the
//! plotted area or not, so a series that leaves a fixed range is cut here first.

use crate::{Series, Stroke};

/// The plotted area in data units. Plotters does not clip: what lies outside is cut here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bounds {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

impl Bounds {
    pub fn contains(self, (x, y): (f64, f64)) -> bool {
        (self.x0..=self.x1).contains(&x) && (self.y0..=self.y1).contains(&y)
    }

    /// The part of the segment p → q inside, as the parameters t0 ≤ t1 of p + t (q − p)
    /// (Liang & Barsky 1984).
    pub fn clip(self, p: (f64, f64), q: (f64, f64)) -> Option<(f64, f64)> {
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        let sides = [
            (-dx, p.0 - self.x0),
            (dx, self.x1 - p.0),
            (-dy, p.1 - self.y0),
            (dy, self.y1 - p.1),
        ];
        for (pk, qk) in sides {
            if pk == 0.0 {
                if qk < 0.0 {
                    return None;
                }
            } else {
                let r = qk / pk;
                if pk < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        (t0 <= t1).then_some((t0, t1))
    }
}

/// `s` cut at `b`'s edges: the pieces of a line inside (the first keeps the legend entry), or
/// the dots inside. Non-finite points break a line.
pub(crate) fn clip_series(s: &Series, b: Bounds) -> Vec<Series> {
    let piece = |points: Vec<(f64, f64)>, first: bool| Series {
        name: if first { s.name.clone() } else { String::new() },
        points,
        ..s.clone()
    };
    if s.stroke == Stroke::Dots {
        let inside = s.points.iter().copied().filter(|pt| b.contains(*pt));
        return vec![piece(inside.collect(), true)];
    }
    let mut pieces: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    let finite = |(x, y): (f64, f64)| x.is_finite() && y.is_finite();
    for w in s.points.windows(2) {
        let (p, q) = (w[0], w[1]);
        let clipped = if finite(p) && finite(q) {
            b.clip(p, q)
        } else {
            None
        };
        let Some((t0, t1)) = clipped else {
            if pieces.last().is_some_and(|v| !v.is_empty()) {
                pieces.push(Vec::new());
            }
            continue;
        };
        let at = |t: f64| (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1));
        let current = pieces.last_mut().filter(|v| !v.is_empty() && t0 == 0.0);
        match current {
            Some(v) => v.push(at(t1)),
            None => {
                if pieces.last().is_some_and(|v| !v.is_empty()) {
                    pieces.push(Vec::new());
                }
                if let Some(v) = pieces.last_mut() {
                    v.extend([at(t0), at(t1)]);
                }
            }
        }
        if t1 < 1.0 {
            pieces.push(Vec::new());
        }
    }
    if s.points.len() == 1 && b.contains(s.points[0]) {
        pieces = vec![s.points.clone()];
    }
    pieces.retain(|v| !v.is_empty());
    if pieces.is_empty() {
        pieces.push(Vec::new());
    }
    pieces
        .into_iter()
        .enumerate()
        .map(|(i, v)| piece(v, i == 0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Rgb;

    const UNIT: Bounds = Bounds {
        x0: 0.0,
        x1: 1.0,
        y0: 0.0,
        y1: 1.0,
    };

    fn line(points: Vec<(f64, f64)>) -> Series {
        Series::line("l", Rgb(0, 0, 0), points)
    }

    #[test]
    fn a_line_through_the_box_is_cut_at_its_edges() {
        let cut = clip_series(&line(vec![(-1.0, 0.5), (0.5, 0.5), (2.0, 0.5)]), UNIT);
        assert_eq!(cut.len(), 1);
        assert_eq!(cut[0].points, vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)]);
        assert_eq!(cut[0].name, "l");
    }

    #[test]
    fn a_line_that_leaves_and_comes_back_is_two_pieces_one_named() {
        let pts = vec![(0.5, 0.5), (0.5, 3.0), (0.25, 3.0), (0.25, 0.5)];
        let cut = clip_series(&line(pts), UNIT);
        assert_eq!(cut.len(), 2);
        assert_eq!(cut[0].points, vec![(0.5, 0.5), (0.5, 1.0)]);
        assert_eq!(cut[1].points, vec![(0.25, 1.0), (0.25, 0.5)]);
        assert_eq!((cut[0].name.as_str(), cut[1].name.as_str()), ("l", ""));
    }

    #[test]
    fn outside_and_non_finite_points_draw_nothing_but_keep_the_legend() {
        let cut = clip_series(&line(vec![(2.0, 2.0), (3.0, f64::NAN), (4.0, 2.0)]), UNIT);
        assert_eq!(cut.len(), 1);
        assert!(cut[0].points.is_empty());
        assert_eq!(cut[0].name, "l");
    }
}
