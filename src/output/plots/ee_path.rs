//! `plots/ee_path.svg`: the end-effector path from the top (x–y) and the side (x–z), with the
//! waypoints, their tolerance circles, the obstacles and the floor (see [`super`]).
//!
//! Each view is square (equal scales) around what matters: the path and the waypoints. Tolerance
//! circles, obstacle outlines and the floor widen it when they lie within [`REACH`] of that;
//! anything further (a sphere of radius 1e308, an obstacle a kilometre away) is clipped to the
//! view or left out, with a note.

use std::io;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::clip::{Rect, clip_polygon, clip_polyline};
use super::{DrawResult, bounds, cap, padded, series_color, short, svg};
use crate::geometry::{Capsule, Cuboid, HalfSpace, Shape, Sphere};
use crate::problem::Problem;
use crate::verify::DenseTrajectory;

/// How far beyond the path and waypoints (in multiples of their extent, at least
/// [`MIN_REACH`]) the view may grow to hold a tolerance circle, an obstacle or the floor.
const REACH: f64 = 3.0;
const MIN_REACH: f64 = 2.0;

/// A view: title, axis names, the world axes (indices) shown.
struct View(&'static str, (&'static str, &'static str), (usize, usize));

/// A chart of `plots/ee_path.svg`: metres on both axes.
type PathChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A shape of the scene projected on a view, before clipping.
struct Item {
    /// What it is, for a note: `obstacle 'ball'`, `waypoint 0 'grasp' tolerance`.
    what: String,
    points: Vec<(f64, f64)>,
    /// A filled outline (obstacles) or a line (tolerance circles).
    filled: bool,
}

/// Points of a circle of `radius` around (cx, cy), closed.
fn circle(cx: f64, cy: f64, radius: f64) -> Vec<(f64, f64)> {
    const N: usize = 64;
    (0..=N)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / N as f64;
            (cx + radius * a.cos(), cy + radius * a.sin())
        })
        .collect()
}

/// Convex hull of `points` (Andrew's monotone chain), closed (first point repeated).
fn convex_hull(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.retain(|p| p.0.is_finite() && p.1.is_finite());
    points.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * points.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull.push(hull[0]);
    hull
}

/// The outline of a shape projected on world axes (a, b), closed; `None` for a half-space
/// (unbounded: see [`boundary_in_rect`]).
fn outline(shape: &Shape, a: usize, b: usize) -> Option<Vec<(f64, f64)>> {
    match shape {
        Shape::Sphere(Sphere { center, radius }) => {
            Some(circle(cap(center[a]), cap(center[b]), cap(*radius)))
        }
        Shape::Capsule(Capsule { a: p, b: q, radius }) => {
            let mut points = circle(cap(p[a]), cap(p[b]), cap(*radius));
            points.extend(circle(cap(q[a]), cap(q[b]), cap(*radius)));
            Some(convex_hull(points))
        }
        Shape::Box(Cuboid {
            center,
            half_extents,
            rotation,
        }) => {
            let corners = (0..8)
                .map(|i| {
                    let sign = |bit: usize| if i & (1 << bit) == 0 { -1.0 } else { 1.0 };
                    let local = nalgebra::Vector3::new(
                        sign(0) * cap(half_extents.x),
                        sign(1) * cap(half_extents.y),
                        sign(2) * cap(half_extents.z),
                    );
                    let w = center.map(cap) + rotation * local;
                    (w[a], w[b])
                })
                .collect();
            Some(convex_hull(corners))
        }
        Shape::HalfSpace(HalfSpace { .. }) => None,
    }
}

/// The part inside the rectangle (x0, x1, y0, y1) of the line n · (x − p) = 0, when the
/// half-space's normal lies in the view plane (|n| ≈ `full`, the 3-D normal's length), so that
/// its boundary is seen edge-on.
fn boundary_in_rect(
    p: (f64, f64),
    n: (f64, f64),
    full: f64,
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Option<Vec<(f64, f64)>> {
    let len = n.0.hypot(n.1);
    if !(len > 0.0 && (len - full).abs() <= 1e-9 * full.max(1.0)) {
        return None;
    }
    let mut ends: Vec<(f64, f64)> = Vec::new();
    let inside = |v: f64, lo: f64, hi: f64| v >= lo - 1e-12 && v <= hi + 1e-12;
    if n.1 != 0.0 {
        for x in [x0, x1] {
            let y = p.1 - n.0 * (x - p.0) / n.1;
            if inside(y, y0, y1) {
                ends.push((x, y));
            }
        }
    }
    if n.0 != 0.0 {
        for y in [y0, y1] {
            let x = p.0 - n.1 * (y - p.1) / n.0;
            if inside(x, x0, x1) {
                ends.push((x, y));
            }
        }
    }
    ends.sort_by(|u, v| u.0.total_cmp(&v.0).then(u.1.total_cmp(&v.1)));
    ends.dedup_by(|u, v| (u.0 - v.0).abs() < 1e-12 && (u.1 - v.1).abs() < 1e-12);
    (ends.len() >= 2).then(|| vec![ends[0], ends[ends.len() - 1]])
}

/// `plots/ee_path.svg`.
pub fn ee_path_svg(problem: &Problem, dense: &DenseTrajectory) -> io::Result<String> {
    let path: Vec<[f64; 3]> = dense
        .ee
        .iter()
        .map(|p| p.translation.vector)
        .filter(|v| v.iter().all(|x| x.is_finite()))
        .map(|v| [cap(v.x), cap(v.y), cap(v.z)])
        .collect();
    let views = [
        View("top view (x–y)", ("x (m)", "y (m)"), (0, 1)),
        View("side view (x–z)", ("x (m)", "z (m)"), (0, 2)),
    ];
    let plans: Vec<ViewPlan> = views
        .iter()
        .map(|v| plan_view(problem, &path, v.2))
        .collect();
    let mut notes: Vec<String> = Vec::new();
    for (view, plan) in views.iter().zip(&plans) {
        for n in &plan.notes {
            notes.push(format!("{}: {n}", view.0));
        }
    }
    svg((1200, 620), &notes, |root| {
        let areas = root.split_evenly((1, 2));
        for ((area, view), plan) in areas.iter().zip(&views).zip(&plans) {
            path_view(area, view, problem, &path, plan)?;
        }
        Ok(())
    })
}

/// What one view shows: its rectangle, the clipped items, and notes on what was clipped.
struct ViewPlan {
    rect: Rect,
    /// Clipped obstacle outlines (filled) and tolerance circles (lines), with whether filled.
    shapes: Vec<(Vec<(f64, f64)>, bool)>,
    notes: Vec<String>,
}

/// The obstacle outlines and tolerance circles of a view, unclipped (sizes capped).
fn items(problem: &Problem, (a, b): (usize, usize)) -> Vec<Item> {
    let mut items: Vec<Item> = problem
        .obstacles
        .iter()
        .filter_map(|o| {
            outline(&o.shape, a, b).map(|points| Item {
                what: format!("obstacle '{}'", o.name),
                points,
                filled: true,
            })
        })
        .collect();
    for (k, w) in problem.waypoints.iter().enumerate() {
        items.push(Item {
            what: format!(
                "waypoint {k} '{}' tolerance circle (r = {} m)",
                w.name,
                short(w.tolerance)
            ),
            points: circle(cap(w.position[a]), cap(w.position[b]), cap(w.tolerance)),
            filled: false,
        });
    }
    items
}

/// Plans a view: square around the path and the waypoints, grown to hold the items within
/// [`REACH`]; the items clipped to it, and a note for each one that had to be.
fn plan_view(problem: &Problem, path: &[[f64; 3]], (a, b): (usize, usize)) -> ViewPlan {
    let mut focus: Vec<(f64, f64)> = path.iter().map(|p| (p[a], p[b])).collect();
    focus.extend(
        problem
            .waypoints
            .iter()
            .map(|w| (cap(w.position[a]), cap(w.position[b]))),
    );
    if let (Some(z), 2) = (problem.floor, b) {
        focus.push((path.first().map_or(0.0, |p| p[a]), cap(z)));
    }
    let fx = bounds(focus.iter().map(|p| p.0)).unwrap_or((0.0, 0.0));
    let fy = bounds(focus.iter().map(|p| p.1)).unwrap_or((0.0, 0.0));
    let reach = (REACH * (fx.1 - fx.0).max(fy.1 - fy.0)).max(MIN_REACH);
    let within = Rect {
        x0: fx.0 - reach,
        x1: fx.1 + reach,
        y0: fy.0 - reach,
        y1: fy.1 + reach,
    };
    let items = items(problem, (a, b));
    let mut extent = focus;
    for item in items.iter().filter(|i| within.holds(&i.points)) {
        extent.extend(item.points.iter().copied());
    }
    let rect = square(&extent);
    let mut shapes = Vec::new();
    let mut notes = Vec::new();
    for item in &items {
        if rect.holds(&item.points) {
            shapes.push((item.points.clone(), item.filled));
            continue;
        }
        let parts: Vec<Vec<(f64, f64)>> = if item.filled {
            let p = clip_polygon(&item.points, &rect);
            if p.is_empty() { vec![] } else { vec![p] }
        } else {
            clip_polyline(&item.points, &rect)
        };
        notes.push(if parts.is_empty() {
            format!("{} lies outside the view, not drawn", item.what)
        } else {
            format!("{} reaches beyond the view, clipped", item.what)
        });
        shapes.extend(parts.into_iter().map(|p| (p, item.filled)));
    }
    ViewPlan {
        rect,
        shapes,
        notes,
    }
}

/// A square rectangle (equal scales) covering the points, padded.
fn square(points: &[(f64, f64)]) -> Rect {
    let (x0, x1) = bounds(points.iter().map(|p| p.0)).map_or((0.0, 1.0), padded);
    let (y0, y1) = bounds(points.iter().map(|p| p.1)).map_or((0.0, 1.0), padded);
    let half = (x1 - x0).max(y1 - y0) / 2.0;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    Rect {
        x0: cx - half,
        x1: cx + half,
        y0: cy - half,
        y1: cy + half,
    }
}

/// One view of `plots/ee_path.svg`: the floor, the obstacles, the waypoints, the path and the
/// legend, in that order.
fn path_view(
    area: &DrawingArea<SVGBackend, Shift>,
    View(title, (x_desc, y_desc), (a, b)): &View,
    problem: &Problem,
    path: &[[f64; 3]],
    plan: &ViewPlan,
) -> DrawResult {
    let (a, b) = (*a, *b);
    let r = plan.rect;
    let mut chart = ChartBuilder::on(area)
        .caption(*title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(r.x0..r.x1, r.y0..r.y1)?;
    chart
        .configure_mesh()
        .x_desc(*x_desc)
        .y_desc(*y_desc)
        .draw()?;
    if let (Some(z), 2) = (problem.floor, b)
        && (r.y0..=r.y1).contains(&z)
    {
        chart
            .draw_series(DashedLineSeries::new(
                [(r.x0, z), (r.x1, z)],
                8,
                5,
                BLACK.mix(0.6).stroke_width(1),
            ))?
            .label("floor")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.mix(0.6)));
    }
    draw_obstacles(&mut chart, problem, plan, (a, b))?;
    draw_waypoints(&mut chart, problem, plan, (a, b))?;
    let blue = series_color(0);
    chart
        .draw_series(LineSeries::new(
            path.iter().map(|p| (p[a], p[b])),
            blue.stroke_width(2),
        ))?
        .label("end-effector path")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], blue.stroke_width(2)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// The obstacles' (clipped) outlines, filled, and the boundary lines of the half-spaces seen
/// edge-on in the view.
fn draw_obstacles(
    chart: &mut PathChart,
    problem: &Problem,
    plan: &ViewPlan,
    (a, b): (usize, usize),
) -> DrawResult {
    let red = RGBColor(214, 39, 40);
    for (k, (points, _)) in plan.shapes.iter().filter(|s| s.1).enumerate() {
        let s = chart.draw_series(std::iter::once(Polygon::new(
            points.clone(),
            red.mix(0.25).filled(),
        )))?;
        if k == 0 {
            s.label("obstacle")
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, red.mix(0.5).filled()));
        }
        chart.draw_series(LineSeries::new(points.clone(), red.stroke_width(1)))?;
    }
    let r = plan.rect;
    for o in &problem.obstacles {
        if let Shape::HalfSpace(HalfSpace { point, normal }) = &o.shape {
            let n = (normal[a], normal[b]);
            let p = (cap(point[a]), cap(point[b]));
            if let Some(ends) = boundary_in_rect(p, n, normal.norm(), (r.x0, r.x1, r.y0, r.y1)) {
                chart.draw_series(LineSeries::new(ends, red.stroke_width(3)))?;
            }
        }
    }
    Ok(())
}

/// The waypoints: (clipped) tolerance circles, markers, and one label `k: name` per distinct
/// projected position (`1,3: pre_grasp`).
fn draw_waypoints(
    chart: &mut PathChart,
    problem: &Problem,
    plan: &ViewPlan,
    (a, b): (usize, usize),
) -> DrawResult {
    let green = RGBColor(44, 160, 44);
    for (k, (points, _)) in plan.shapes.iter().filter(|s| !s.1).enumerate() {
        let s = chart.draw_series(LineSeries::new(points.clone(), green.stroke_width(1)))?;
        if k == 0 {
            s.label("waypoint tolerance").legend(move |(x, y)| {
                PathElement::new([(x, y), (x + 20, y)], green.stroke_width(1))
            });
        }
    }
    let at = |w: &crate::problem::Waypoint| (cap(w.position[a]), cap(w.position[b]));
    chart.draw_series(PointSeries::of_element(
        problem.waypoints.iter().map(at),
        4,
        green.filled(),
        &|coord, size, style| EmptyElement::at(coord) + Circle::new((0, 0), size, style),
    ))?;
    let mut labels: Vec<((f64, f64), Vec<String>)> = Vec::new();
    for (k, w) in problem.waypoints.iter().enumerate() {
        let p = at(w);
        let same = |q: &(f64, f64)| (q.0 - p.0).abs() < 1e-9 && (q.1 - p.1).abs() < 1e-9;
        match labels.iter_mut().find(|(q, _)| same(q)) {
            Some((_, names)) => names.push(format!("{k}: {}", w.name)),
            None => labels.push((p, vec![format!("{k}: {}", w.name)])),
        }
    }
    chart.draw_series(labels.iter().map(|(p, names)| {
        EmptyElement::at(*p) + Text::new(names.join(", "), (8, -14), ("sans-serif", 13).into_font())
    }))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Obstacle;
    use crate::verify::{rollout, test_problem};

    #[test]
    fn obstacle_outlines_are_the_hulls_of_their_projections() {
        let hull = convex_hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.2),
            (1.0, 1.0),
            (0.0, 1.0),
        ]);
        assert_eq!(hull.len(), 5, "{hull:?}");
        assert!(!hull.contains(&(0.5, 0.2)));
        // A box turned 90° about z: its x–y outline swaps the extents.
        let shape = Shape::Box(Cuboid {
            center: nalgebra::Vector3::new(1.0, 2.0, 3.0),
            half_extents: nalgebra::Vector3::new(0.3, 0.1, 0.2),
            rotation: nalgebra::Rotation3::from_axis_angle(
                &nalgebra::Vector3::z_axis(),
                std::f64::consts::FRAC_PI_2,
            ),
        });
        let top = outline(&shape, 0, 1).unwrap();
        let (xs, ys): (Vec<f64>, Vec<f64>) = top.iter().copied().unzip();
        let span = |v: &[f64]| {
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - v.iter().copied().fold(f64::INFINITY, f64::min)
        };
        assert!((span(&xs) - 0.2).abs() < 1e-12 && (span(&ys) - 0.6).abs() < 1e-12);
        // A capsule along x: as long as the segment plus both radii.
        let shape = Shape::Capsule(Capsule {
            a: nalgebra::Vector3::zeros(),
            b: nalgebra::Vector3::new(1.0, 0.0, 0.0),
            radius: 0.1,
        });
        let side = outline(&shape, 0, 2).unwrap();
        let xs: Vec<f64> = side.iter().map(|p| p.0).collect();
        assert!((span(&xs) - 1.2).abs() < 1e-9);
        // A table top z ≤ 0 is a line in the side view and nothing from the top.
        let rect = (-1.0, 1.0, -1.0, 1.0);
        assert_eq!(
            boundary_in_rect((0.0, 0.0), (0.0, 1.0), 1.0, rect),
            Some(vec![(-1.0, 0.0), (1.0, 0.0)])
        );
        assert_eq!(boundary_in_rect((0.0, 0.0), (0.0, 0.0), 1.0, rect), None);
        assert_eq!(boundary_in_rect((0.0, 5.0), (0.0, 1.0), 1.0, rect), None);
    }

    #[test]
    fn both_views_draw_the_path_and_name_every_waypoint() {
        let (problem, nodes) = test_problem::passing_case();
        let dense = rollout(&problem, &nodes);
        let s = ee_path_svg(&problem, &dense).unwrap();
        assert!(s.contains("top view") && s.contains("side view"));
        assert!(s.contains("end-effector path"));
        for w in &problem.waypoints {
            assert!(s.contains(&w.name), "{}", w.name);
        }
        assert!(!s.contains("note:"));
    }

    /// The SVG's text as written (plotters escapes quotes and ampersands).
    fn unescape(s: &str) -> String {
        s.replace("&apos;", "'")
            .replace("&quot;", "\"")
            .replace("&amp;", "&")
    }

    #[test]
    fn huge_shapes_are_clipped_or_left_out_with_a_note_in_bounded_time() {
        let (mut problem, nodes) = test_problem::passing_case();
        let dense = rollout(&problem, &nodes);
        problem.waypoints[0].tolerance = 1e308;
        problem.obstacles.push(Obstacle {
            name: "far".into(),
            shape: Shape::Sphere(Sphere {
                center: nalgebra::Vector3::new(1e308, 0.0, 0.0),
                radius: 0.1,
            }),
            margin: 0.0,
        });
        problem.obstacles.push(Obstacle {
            name: "huge".into(),
            shape: Shape::Box(Cuboid {
                center: nalgebra::Vector3::zeros(),
                half_extents: nalgebra::Vector3::new(1.7e308, 1.7e308, 0.1),
                rotation: nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), 0.3),
            }),
            margin: 0.0,
        });
        let t = std::time::Instant::now();
        let s = unescape(&ee_path_svg(&problem, &dense).unwrap());
        assert!(t.elapsed().as_secs_f64() < 5.0);
        assert!(!s.contains("NaN") && !s.contains("inf"));
        assert!(
            s.contains("obstacle 'far' lies outside the view, not drawn"),
            "{s}"
        );
        assert!(s.contains("obstacle 'huge' reaches beyond the view, clipped"));
        assert!(s.contains("tolerance circle (r = 1.000e308 m) lies outside the view"));
        for w in &problem.waypoints {
            assert!(s.contains(&w.name));
        }
    }
}
