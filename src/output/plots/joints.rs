//! `plots/joints.svg`: one small panel per joint (rows) and quantity (columns q, q̇, τ), each
//! with its own scale (see [`super`]).

use std::io;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{DrawResult, bounds, cap, padded, series_color, short, svg};
use crate::model::JointKind;
use crate::problem::Problem;
use crate::verify::DenseTrajectory;

/// Width of the picture, height of one row of panels and of the title strip (px).
const WIDTH: u32 = 1200;
const ROW_HEIGHT: u32 = 150;
const TITLE_HEIGHT: u32 = 56;
/// A position limit is drawn when it lies within this many times the data's span (at least one
/// unit) of the data: joint limits are what a position panel is for, a limit of 1e308 is not.
const POSITION_REACH: f64 = 10.0;
/// A velocity or torque limit is drawn (and its panel scaled to hold it) once the data's peak
/// reaches this fraction of it; below, the panel is scaled to the data and says the fraction.
const NEAR_LIMIT: f64 = 0.5;

/// What the τ column shows: the torque of the problem's dynamics model (the one model today; a
/// new model names itself here).
pub fn torque_model(_problem: &Problem) -> &'static str {
    "the torque of the problem dynamics model: τ = inertia ∘ q̈ (diagonal inertia, [limits] inertia)"
}

/// One column: quantity, unit of a revolute and of a prismatic joint, the rows, and whether the
/// limits always show.
struct Column {
    name: &'static str,
    symbol: &'static str,
    units: (&'static str, &'static str),
    rows: fn(&DenseTrajectory) -> &Vec<Vec<f64>>,
    limits: fn(&Problem, usize) -> (f64, f64),
    always: bool,
}

const COLUMNS: [Column; 3] = [
    Column {
        name: "position",
        symbol: "q",
        units: ("rad", "m"),
        rows: |d| &d.q,
        limits: |p, j| (p.limits.q_min[j], p.limits.q_max[j]),
        always: true,
    },
    Column {
        name: "velocity",
        symbol: "q̇",
        units: ("rad/s", "m/s"),
        rows: |d| &d.qd,
        limits: |p, j| (-p.limits.qd_max[j], p.limits.qd_max[j]),
        always: false,
    },
    Column {
        name: "torque",
        symbol: "τ",
        units: ("N·m", "N"),
        rows: |d| &d.tau,
        limits: |p, j| (-p.limits.tau_max[j], p.limits.tau_max[j]),
        always: false,
    },
];

/// A panel's plan: its y range, the limit lines it draws, and the words it adds.
struct PanelPlan {
    range: (f64, f64),
    lines: Vec<f64>,
    label: Option<String>,
    note: Option<String>,
}

/// Plans panel (joint `j`, column `c`): scaled to the values, with the limits as the column says.
fn plan(
    column: &Column,
    values: &[f64],
    (lo_limit, hi_limit): (f64, f64),
    joint: &str,
) -> PanelPlan {
    let data = bounds(values.iter().copied());
    let (d_lo, d_hi) = data.unwrap_or((0.0, 0.0));
    let span = (d_hi - d_lo).max(1.0);
    let mut lines = Vec::new();
    let mut note = None;
    let mut label = None;
    if column.always {
        let mut far = Vec::new();
        for l in [lo_limit, hi_limit] {
            if !l.is_finite() {
                continue;
            }
            let reach = POSITION_REACH * span;
            if l < d_lo - reach || l > d_hi + reach {
                far.push(short(l));
            } else {
                lines.push(l);
            }
        }
        if !far.is_empty() {
            note = Some(format!(
                "{joint}: {} limit {} off the scale of its motion, not drawn",
                column.symbol,
                far.join(", ")
            ));
        }
    } else {
        let peak = d_lo.abs().max(d_hi.abs());
        let limit = hi_limit.abs().min(lo_limit.abs());
        if limit.is_finite() && limit > 0.0 {
            let ratio = peak / limit;
            label = Some(format!(
                "peak {} % of the limit {}",
                short(100.0 * ratio),
                short(limit)
            ));
            if ratio >= NEAR_LIMIT {
                lines.extend([lo_limit, hi_limit].map(cap));
            }
        }
    }
    let all = values.iter().copied().chain(lines.iter().copied());
    PanelPlan {
        range: bounds(all).map_or((-1.0, 1.0), padded),
        lines,
        label,
        note,
    }
}

/// `plots/joints.svg`.
pub fn joints_svg(problem: &Problem, dense: &DenseTrajectory) -> io::Result<String> {
    let chain = &problem.chain;
    let nq = chain.dof();
    let t_hi = dense
        .time
        .last()
        .copied()
        .filter(|t| t.is_finite() && *t > 0.0)
        .map(super::cap)
        .unwrap_or(1.0);
    // Plans first: the notes they make go at the foot of the picture.
    let mut plans = Vec::with_capacity(3 * nq);
    let mut notes = Vec::new();
    for (j, joint) in chain.joints().iter().enumerate() {
        for column in &COLUMNS {
            let values: Vec<f64> = (column.rows)(dense)
                .iter()
                .filter_map(|r| r.get(j).copied())
                .collect();
            let p = plan(column, &values, (column.limits)(problem, j), &joint.name);
            notes.extend(p.note.clone());
            plans.push(p);
        }
    }
    let height = TITLE_HEIGHT + ROW_HEIGHT * nq.max(1) as u32;
    svg((WIDTH, height), &notes, |root| {
        let (title, grid) = root.split_vertically(TITLE_HEIGHT);
        title.draw(&Text::new(
            "joint positions q, velocities q̇ and torques τ against time (s); dashed: limits",
            (12, 8),
            ("sans-serif", 18).into_font(),
        ))?;
        title.draw(&Text::new(
            format!("τ is {}", torque_model(problem)),
            (12, 32),
            ("sans-serif", 14).into_font(),
        ))?;
        let panels = grid.split_evenly((nq.max(1), COLUMNS.len()));
        for (k, (area, plan)) in panels.iter().zip(&plans).enumerate() {
            let (j, c) = (k / COLUMNS.len(), k % COLUMNS.len());
            let joint = &chain.joints()[j];
            panel(area, &COLUMNS[c], plan, joint, j, dense, t_hi)?;
        }
        Ok(())
    })
}

/// One panel: joint `j`'s values of `column` against time.
fn panel(
    area: &DrawingArea<SVGBackend, Shift>,
    column: &Column,
    plan: &PanelPlan,
    joint: &crate::kinematics::ChainJoint,
    j: usize,
    dense: &DenseTrajectory,
    t_hi: f64,
) -> DrawResult {
    let unit = if joint.kind == JointKind::Prismatic {
        column.units.1
    } else {
        column.units.0
    };
    let (y_lo, y_hi) = plan.range;
    let mut caption = format!(
        "{} — {} {} ({unit})",
        joint.name, column.name, column.symbol
    );
    if let Some(label) = &plan.label {
        caption.push_str(&format!(", {label}"));
    }
    // Decimals from the tick step (about a fifth of the range); −0 written 0.
    let step = (y_hi - y_lo) / 5.0;
    let decimals = (-step.log10().floor()).clamp(0.0, 6.0) as usize;
    let tick = move |v: &f64| {
        let text = format!("{v:.decimals$}");
        if text.parse::<f64>() == Ok(0.0) {
            "0".to_string()
        } else {
            text
        }
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 13))
        .margin(6)
        .x_label_area_size(22)
        .y_label_area_size(52)
        .build_cartesian_2d(0.0..t_hi, y_lo..y_hi)?;
    chart
        .configure_mesh()
        .max_light_lines(0)
        .x_labels(6)
        .y_labels(5)
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 11))
        .draw()?;
    let c = series_color(j);
    chart.draw_series(LineSeries::new(
        dense
            .time
            .iter()
            .zip((column.rows)(dense))
            .filter_map(|(&t, r)| r.get(j).map(|&v| (t, v)))
            .filter(|(t, v)| t.is_finite() && v.is_finite())
            .map(|(t, v)| (t, v.clamp(y_lo, y_hi))),
        c.stroke_width(2),
    ))?;
    let red = RGBColor(214, 39, 40);
    for &l in &plan.lines {
        chart.draw_series(DashedLineSeries::new(
            [(0.0, l), (t_hi, l)],
            8,
            5,
            red.mix(0.8).stroke_width(1),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verify::{rollout, test_problem};

    #[test]
    fn every_joint_has_its_panels_and_huge_limits_are_left_out_with_a_note() {
        let (mut problem, nodes) = test_problem::passing_case();
        let dense = rollout(&problem, &nodes);
        let s = joints_svg(&problem, &dense).unwrap();
        for j in problem.chain.joints() {
            for what in ["position q", "velocity q̇", "torque τ"] {
                assert!(
                    s.contains(&format!("{} — {what} (", j.name)),
                    "{} {what}",
                    j.name
                );
            }
        }
        assert!(s.contains("the torque of the problem dynamics model"));
        assert!(s.contains("% of the limit"));
        assert!(!s.contains("note:"));

        problem.limits.qd_max = vec![1e308; problem.chain.dof()];
        problem.limits.q_max[0] = 1e308;
        let t = std::time::Instant::now();
        let s = joints_svg(&problem, &dense).unwrap();
        assert!(t.elapsed().as_secs_f64() < 5.0, "bounded time");
        assert!(s.contains("off the scale of its motion, not drawn"), "{s}");
        assert!(!s.contains("NaN"));
    }

    #[test]
    fn velocity_and_torque_panels_are_scaled_to_the_data() {
        let column = &COLUMNS[2];
        let far = plan(column, &[-4.0, 4.1], (-87.0, 87.0), "j");
        assert!(far.lines.is_empty() && far.range.1 < 5.0);
        assert_eq!(far.label.unwrap(), "peak 4.713 % of the limit 87");
        let near = plan(column, &[-50.0, 60.0], (-87.0, 87.0), "j");
        assert_eq!(near.lines, vec![-87.0, 87.0]);
        assert!(near.range.0 < -87.0 && near.range.1 > 87.0);
        let position = plan(&COLUMNS[0], &[0.1, 0.4], (-2.9, 2.9), "j");
        assert_eq!(position.lines, vec![-2.9, 2.9]);
        assert!(position.note.is_none());
    }
}
