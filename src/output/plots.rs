//! SVG plots (plotters, SVG backend only: no fonts, no C):
//!
//! - `plots/convergence.svg`: final time (cost), virtual-control and trust-step norms per SCP
//!   iteration on a log-scale y axis (non-positive values are clamped to the smallest positive
//!   value plotted);
//! - `plots/joints.svg`: q, q̇ and τ against time for every joint, three panels, with the limits
//!   as dashed lines in the joint's colour (grey, and drawn once, where joints share a limit);
//! - `plots/ee_path.svg`: the end-effector path from the top (x–y) and the side (x–z), with the
//!   waypoints, their tolerance circles, the obstacles (true-size outlines of their projections,
//!   equal axis scales; half-spaces as their boundary line where it is seen edge-on) and the floor.
//!
//! Every plot is a pure function of its data, so the same run gives the same bytes.

use std::error::Error;
use std::io;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::geometry::{Capsule, Cuboid, HalfSpace, Shape, Sphere};
use crate::problem::Problem;
use crate::scp::IterationRecord;
use crate::verify::DenseTrajectory;

type DrawResult = Result<(), Box<dyn Error>>;

/// Renders one SVG image of `size` by `draw` into a string.
fn svg(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> DrawResult,
) -> io::Result<String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        let result = root
            .fill(&WHITE)
            .map_err(Box::<dyn Error>::from)
            .and_then(|()| draw(&root))
            .and_then(|()| root.present().map_err(Box::<dyn Error>::from));
        result.map_err(|e| io::Error::other(format!("cannot draw a plot: {e}")))?;
    }
    Ok(out)
}

/// Colour of series `i`.
fn series_color(i: usize) -> RGBColor {
    const COLORS: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    COLORS[i % COLORS.len()]
}

/// A padded range covering the finite `values`; (0, 1) when there are none.
fn range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// `plots/convergence.svg`.
pub fn convergence_svg(iterations: &[IterationRecord]) -> io::Result<String> {
    type Get = fn(&IterationRecord) -> f64;
    let series: [(&str, Get); 3] = [
        ("final time (s)", |r| r.cost),
        ("virtual control ‖ν‖₁", |r| r.virtual_control),
        ("trust step ‖δz‖₂", |r| r.trust_step),
    ];
    let positive = |v: f64| v.is_finite() && v > 0.0;
    let values: Vec<f64> = iterations
        .iter()
        .flat_map(|r| series.iter().map(move |(_, f)| f(r)))
        .filter(|&v| positive(v))
        .collect();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(0.0, f64::max);
    let (lo, hi) = if lo.is_finite() && hi > 0.0 {
        (lo, hi)
    } else {
        (1e-3, 1.0)
    };
    // Headroom above the largest value for the legend.
    let (y_lo, y_hi) = if hi > lo {
        (lo / 2.0, hi * 50.0)
    } else {
        (lo / 10.0, lo * 10.0)
    };
    let clamp = |v: f64| if positive(v) { v } else { lo };
    let x_hi = iterations
        .iter()
        .map(|r| r.iteration)
        .max()
        .unwrap_or(1)
        .max(1) as f64;
    let x_lo = iterations.iter().map(|r| r.iteration).min().unwrap_or(0) as f64;
    svg((900, 560), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption("SCP convergence", ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x_lo..x_hi, (y_lo..y_hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("iteration")
            .y_desc("value (log scale)")
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        for (i, (name, f)) in series.iter().enumerate() {
            let c = series_color(i);
            chart
                .draw_series(LineSeries::new(
                    iterations.iter().map(|r| (r.iteration as f64, clamp(f(r)))),
                    c.stroke_width(2),
                ))?
                .label(*name)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2)));
            chart.draw_series(PointSeries::of_element(
                iterations.iter().map(|r| (r.iteration as f64, clamp(f(r)))),
                3,
                c.filled(),
                &|coord, size, style| EmptyElement::at(coord) + Circle::new((0, 0), size, style),
            ))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}

/// Which rows of the dense trajectory a panel shows.
type Rows = fn(&DenseTrajectory) -> &Vec<Vec<f64>>;

/// A panel of `plots/joints.svg`: title, y-axis name, rows, (lower, upper) limit per joint.
struct Panel(&'static str, &'static str, Rows, Vec<(f64, f64)>);

/// A view of `plots/ee_path.svg`: title, axis names, the world axes (indices) shown.
struct View(&'static str, (&'static str, &'static str), (usize, usize));

/// `plots/joints.svg`.
pub fn joints_svg(problem: &Problem, dense: &DenseTrajectory) -> io::Result<String> {
    let chain = &problem.chain;
    let lim = &problem.limits;
    let nq = chain.dof();
    let t_hi = dense
        .time
        .last()
        .copied()
        .filter(|t| *t > 0.0)
        .unwrap_or(1.0);
    let panels: [Panel; 3] = [
        Panel(
            "joint positions",
            "q (rad | m)",
            |d| &d.q,
            (0..nq).map(|j| (lim.q_min[j], lim.q_max[j])).collect(),
        ),
        Panel(
            "joint velocities",
            "q̇ (rad/s | m/s)",
            |d| &d.qd,
            (0..nq).map(|j| (-lim.qd_max[j], lim.qd_max[j])).collect(),
        ),
        Panel(
            "joint torques",
            "τ (N·m | N)",
            |d| &d.tau,
            (0..nq).map(|j| (-lim.tau_max[j], lim.tau_max[j])).collect(),
        ),
    ];
    svg((1000, 1350), |root| {
        let areas = root.split_evenly((3, 1));
        for (area, Panel(title, y_desc, rows, limits)) in areas.iter().zip(&panels) {
            let rows = rows(dense);
            let (y_lo, y_hi) = range(
                rows.iter()
                    .flatten()
                    .copied()
                    .chain(limits.iter().flat_map(|&(a, b)| [a, b])),
            );
            let mut chart = ChartBuilder::on(area)
                .caption(*title, ("sans-serif", 20))
                .margin(10)
                .x_label_area_size(36)
                .y_label_area_size(64)
                .build_cartesian_2d(0.0..t_hi, y_lo..y_hi)?;
            chart
                .configure_mesh()
                .x_desc("time (s)")
                .y_desc(*y_desc)
                .draw()?;
            for (j, joint) in chain.joints().iter().enumerate() {
                let c = series_color(j);
                chart
                    .draw_series(LineSeries::new(
                        dense
                            .time
                            .iter()
                            .zip(rows)
                            .filter_map(|(&t, r)| r.get(j).map(|&v| (t, v)))
                            .filter(|(_, v)| v.is_finite()),
                        c.stroke_width(2),
                    ))?
                    .label(joint.name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2))
                    });
            }
            // Each distinct limit once: a dash is an SVG element, and joints often share limits.
            let mut bounds: Vec<(f64, Option<usize>)> = Vec::new();
            for (j, &(a, b)) in limits.iter().enumerate() {
                for bound in [a, b].into_iter().filter(|v| v.is_finite()) {
                    match bounds.iter_mut().find(|(v, _)| *v == bound) {
                        Some(shared) => shared.1 = None,
                        None => bounds.push((bound, Some(j))),
                    }
                }
            }
            for (bound, owner) in bounds {
                let style = match owner {
                    Some(j) => series_color(j).mix(0.7).stroke_width(1),
                    None => BLACK.mix(0.5).stroke_width(1),
                };
                chart.draw_series(DashedLineSeries::new(
                    [(0.0, bound), (t_hi, bound)],
                    10,
                    6,
                    style,
                ))?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()?;
        }
        Ok(())
    })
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
        Shape::Sphere(Sphere { center, radius }) => Some(circle(center[a], center[b], *radius)),
        Shape::Capsule(Capsule { a: p, b: q, radius }) => {
            let mut points = circle(p[a], p[b], *radius);
            points.extend(circle(q[a], q[b], *radius));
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
                        sign(0) * half_extents.x,
                        sign(1) * half_extents.y,
                        sign(2) * half_extents.z,
                    );
                    let w = center + rotation * local;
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

/// Square ranges (equal scale) covering the (x, y) points.
fn square_ranges(points: &[(f64, f64)]) -> ((f64, f64), (f64, f64)) {
    let (x0, x1) = range(points.iter().map(|p| p.0));
    let (y0, y1) = range(points.iter().map(|p| p.1));
    let half = (x1 - x0).max(y1 - y0) / 2.0;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    ((cx - half, cx + half), (cy - half, cy + half))
}

/// A chart of `plots/ee_path.svg`: metres on both axes.
type PathChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// `plots/ee_path.svg`.
pub fn ee_path_svg(problem: &Problem, dense: &DenseTrajectory) -> io::Result<String> {
    let path: Vec<[f64; 3]> = dense
        .ee
        .iter()
        .map(|p| {
            let v = p.translation.vector;
            [v.x, v.y, v.z]
        })
        .collect();
    let views = [
        View("top view (x–y)", ("x (m)", "y (m)"), (0, 1)),
        View("side view (x–z)", ("x (m)", "z (m)"), (0, 2)),
    ];
    svg((1200, 620), |root| {
        let areas = root.split_evenly((1, 2));
        for (area, view) in areas.iter().zip(&views) {
            path_view(area, view, problem, &path)?;
        }
        Ok(())
    })
}

/// One view of `plots/ee_path.svg`: the floor, the obstacles, the waypoints, the path and the
/// legend, in that order.
fn path_view(
    area: &DrawingArea<SVGBackend, Shift>,
    View(title, (x_desc, y_desc), (a, b)): &View,
    problem: &Problem,
    path: &[[f64; 3]],
) -> DrawResult {
    let (a, b) = (*a, *b);
    let outlines: Vec<Vec<(f64, f64)>> = problem
        .obstacles
        .iter()
        .filter_map(|o| outline(&o.shape, a, b))
        .collect();
    let ((x0, x1), (y0, y1)) = path_view_ranges(problem, path, &outlines, (a, b));
    let mut chart = ChartBuilder::on(area)
        .caption(*title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(*x_desc)
        .y_desc(*y_desc)
        .draw()?;
    if let (Some(z), 2) = (problem.floor, b) {
        chart
            .draw_series(DashedLineSeries::new(
                [(x0, z), (x1, z)],
                8,
                5,
                BLACK.mix(0.6).stroke_width(1),
            ))?
            .label("floor")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.mix(0.6)));
    }
    draw_obstacles(&mut chart, problem, &outlines, (a, b), (x0, x1, y0, y1))?;
    draw_waypoints(&mut chart, problem, (a, b))?;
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

/// Square ranges of a view covering everything it draws: the path, the waypoints' tolerance
/// circles, the obstacle outlines and, seen from the side, the floor.
fn path_view_ranges(
    problem: &Problem,
    path: &[[f64; 3]],
    outlines: &[Vec<(f64, f64)>],
    (a, b): (usize, usize),
) -> ((f64, f64), (f64, f64)) {
    let mut extent: Vec<(f64, f64)> = path.iter().map(|p| (p[a], p[b])).collect();
    for w in &problem.waypoints {
        let (x, y) = (w.position[a], w.position[b]);
        extent.extend([
            (x - w.tolerance, y - w.tolerance),
            (x + w.tolerance, y + w.tolerance),
        ]);
    }
    extent.extend(outlines.iter().flatten().copied());
    if let (Some(z), 2) = (problem.floor, b) {
        extent.push((path.first().map_or(0.0, |p| p[a]), z));
    }
    square_ranges(&extent)
}

/// The obstacles' outlines, filled, and the boundary lines of the half-spaces seen edge-on in
/// the view's rectangle `rect`.
fn draw_obstacles(
    chart: &mut PathChart,
    problem: &Problem,
    outlines: &[Vec<(f64, f64)>],
    (a, b): (usize, usize),
    rect: (f64, f64, f64, f64),
) -> DrawResult {
    let red = RGBColor(214, 39, 40);
    for (k, points) in outlines.iter().enumerate() {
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
    for o in &problem.obstacles {
        if let Shape::HalfSpace(HalfSpace { point, normal }) = &o.shape {
            let n = (normal[a], normal[b]);
            if let Some(ends) = boundary_in_rect((point[a], point[b]), n, normal.norm(), rect) {
                chart.draw_series(LineSeries::new(ends, red.stroke_width(3)))?;
            }
        }
    }
    Ok(())
}

/// The waypoints: tolerance circles, markers, and one label `k: name` per distinct projected
/// position (`1,3: pre_grasp`).
fn draw_waypoints(chart: &mut PathChart, problem: &Problem, (a, b): (usize, usize)) -> DrawResult {
    let green = RGBColor(44, 160, 44);
    for (k, w) in problem.waypoints.iter().enumerate() {
        let s = chart.draw_series(LineSeries::new(
            circle(w.position[a], w.position[b], w.tolerance),
            green.stroke_width(1),
        ))?;
        if k == 0 {
            s.label("waypoint tolerance").legend(move |(x, y)| {
                PathElement::new([(x, y), (x + 20, y)], green.stroke_width(1))
            });
        }
    }
    chart.draw_series(PointSeries::of_element(
        problem
            .waypoints
            .iter()
            .map(|w| (w.position[a], w.position[b])),
        4,
        green.filled(),
        &|coord, size, style| EmptyElement::at(coord) + Circle::new((0, 0), size, style),
    ))?;
    let mut labels: Vec<((f64, f64), Vec<String>)> = Vec::new();
    for (k, w) in problem.waypoints.iter().enumerate() {
        let p = (w.position[a], w.position[b]);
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
    use crate::verify::{rollout, test_problem};

    fn record(
        iteration: usize,
        cost: f64,
        virtual_control: f64,
        trust_step: f64,
    ) -> IterationRecord {
        IterationRecord {
            iteration,
            cost,
            virtual_control,
            trust_step,
            ..IterationRecord::default()
        }
    }

    #[test]
    fn convergence_clamps_non_positive_values_and_draws_every_series() {
        let its = [
            record(1, 2.0, 1e-3, 0.5),
            record(2, 1.5, 0.0, 0.1),
            record(3, 1.4, -1.0, f64::NAN),
        ];
        let s = convergence_svg(&its).unwrap();
        assert!(s.contains("<svg") && s.contains("iteration"));
        // Three series lines, plus the three legend samples.
        assert!(s.matches("<polyline").count() >= 3, "{s}");
        assert!(!s.contains("NaN"));
        // No iterations at all: still an (empty) chart.
        let empty = convergence_svg(&[]).unwrap();
        assert!(empty.contains("<svg") && empty.contains("SCP convergence"));
    }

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
    fn joint_and_path_plots_draw_every_joint_and_view() {
        let (problem, nodes) = test_problem::passing_case();
        let dense = rollout(&problem, &nodes);
        let s = joints_svg(&problem, &dense).unwrap();
        for j in problem.chain.joints() {
            // plotters writes a text element's content on a line of its own.
            let text = format!("\n{}\n</text>", j.name);
            assert_eq!(s.matches(&text).count(), 3, "{}", j.name);
        }
        let s = ee_path_svg(&problem, &dense).unwrap();
        assert!(s.contains("top view") && s.contains("side view"));
        assert!(s.contains("end-effector path"));
        for w in &problem.waypoints {
            assert!(s.contains(&w.name), "{}", w.name);
        }
    }
}
