//! Clipping to a view rectangle, so that a shape far larger than the view (a tolerance circle of
//! 1e12 m) is drawn as the part of it inside: Sutherland–Hodgman for convex outlines,
//! Liang–Barsky for polylines.

/// A view rectangle: x from `x0` to `x1`, y from `y0` to `y1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

type Point = (f64, f64);

impl Rect {
    pub fn contains(&self, (x, y): Point) -> bool {
        (self.x0..=self.x1).contains(&x) && (self.y0..=self.y1).contains(&y)
    }

    /// Whether every point lies inside.
    pub fn holds(&self, points: &[Point]) -> bool {
        points.iter().all(|&p| self.contains(p))
    }
}

/// The part of the closed polygon `points` (convex, first point repeated last or not) inside
/// `r`, closed; empty when nothing of it is inside.
pub fn clip_polygon(points: &[Point], r: &Rect) -> Vec<Point> {
    let mut poly: Vec<Point> = points.to_vec();
    if poly.len() > 1 && poly.first() == poly.last() {
        poly.pop();
    }
    // Each edge of the rectangle as (inside test, intersection with the edge's line).
    type Inside = fn(Point, &Rect) -> bool;
    type Cross = fn(Point, Point, &Rect) -> Point;
    let edges: [(Inside, Cross); 4] = [
        (
            |p, r| p.0 >= r.x0,
            |a, b, r| (r.x0, a.1 + (b.1 - a.1) * (r.x0 - a.0) / (b.0 - a.0)),
        ),
        (
            |p, r| p.0 <= r.x1,
            |a, b, r| (r.x1, a.1 + (b.1 - a.1) * (r.x1 - a.0) / (b.0 - a.0)),
        ),
        (
            |p, r| p.1 >= r.y0,
            |a, b, r| (a.0 + (b.0 - a.0) * (r.y0 - a.1) / (b.1 - a.1), r.y0),
        ),
        (
            |p, r| p.1 <= r.y1,
            |a, b, r| (a.0 + (b.0 - a.0) * (r.y1 - a.1) / (b.1 - a.1), r.y1),
        ),
    ];
    for (inside, cross) in edges {
        let input = std::mem::take(&mut poly);
        for (k, &b) in input.iter().enumerate() {
            let a = input[(k + input.len() - 1) % input.len()];
            match (inside(a, r), inside(b, r)) {
                (true, true) => poly.push(b),
                (true, false) => poly.push(cross(a, b, r)),
                (false, true) => {
                    poly.push(cross(a, b, r));
                    poly.push(b);
                }
                (false, false) => {}
            }
        }
    }
    if poly.len() < 3 {
        return Vec::new();
    }
    poly.push(poly[0]);
    poly
}

/// The parameters t₀ ≤ t₁ in [0, 1] of the part of segment a → b inside `r` (Liang–Barsky).
fn clip_segment(a: Point, b: Point, r: &Rect) -> Option<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let s = q / p;
            if p < 0.0 {
                t.0 = t.0.max(s);
            } else {
                t.1 = t.1.min(s);
            }
        }
    }
    (t.0 <= t.1).then_some(t)
}

/// The runs of the polyline `points` inside `r`, each at least two points long.
pub fn clip_polyline(points: &[Point], r: &Rect) -> Vec<Vec<Point>> {
    let mut runs: Vec<Vec<Point>> = Vec::new();
    let mut open = false;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let Some((t0, t1)) = clip_segment(a, b, r) else {
            open = false;
            continue;
        };
        // The ends themselves where they are inside, exactly.
        let at = |t: f64| {
            if t == 0.0 {
                a
            } else if t == 1.0 {
                b
            } else {
                (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t)
            }
        };
        if !(open && t0 == 0.0) {
            runs.push(vec![at(t0)]);
        }
        if let Some(run) = runs.last_mut() {
            run.push(at(t1));
        }
        open = t1 == 1.0;
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNIT: Rect = Rect {
        x0: 0.0,
        x1: 1.0,
        y0: 0.0,
        y1: 1.0,
    };

    #[test]
    fn a_huge_square_clips_to_the_view_and_a_far_one_to_nothing() {
        let big = [
            (-1e12, -1e12),
            (1e12, -1e12),
            (1e12, 1e12),
            (-1e12, 1e12),
            (-1e12, -1e12),
        ];
        let clipped = clip_polygon(&big, &UNIT);
        assert_eq!(clipped.len(), 5);
        assert!(UNIT.holds(&clipped));
        for corner in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            assert!(clipped.contains(&corner), "{clipped:?}");
        }
        let far = [(5.0, 5.0), (6.0, 5.0), (6.0, 6.0)];
        assert!(clip_polygon(&far, &UNIT).is_empty());
        // A triangle across one edge keeps its inside part.
        let tri = clip_polygon(&[(0.5, 0.5), (1.5, 0.5), (0.5, 0.9)], &UNIT);
        assert!(UNIT.holds(&tri) && tri.contains(&(1.0, 0.5)), "{tri:?}");
    }

    #[test]
    fn polylines_split_into_their_runs_inside() {
        let line = [(-1.0, 0.5), (0.5, 0.5), (0.5, 2.0), (0.7, 2.0), (0.7, 0.2)];
        let runs = clip_polyline(&line, &UNIT);
        assert_eq!(
            runs,
            vec![
                vec![(0.0, 0.5), (0.5, 0.5), (0.5, 1.0)],
                vec![(0.7, 1.0), (0.7, 0.2)]
            ]
        );
        // A circle far larger than the view, around it: nothing inside.
        let circle: Vec<Point> = (0..=64)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 64.0;
                (1e12 * a.cos(), 1e12 * a.sin())
            })
            .collect();
        assert!(clip_polyline(&circle, &UNIT).is_empty());
    }
}
