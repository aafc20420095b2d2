//! `plots/convergence.svg`: how the SCP iterations went (see [`super`]).
//!
//! The log panel's dashed lines are the tests the loop ends on, where the record holds the
//! quantity tested: the virtual buffers against `scp.tol_constraint` (an L1 norm below the
//! per-row tolerance holds every row to it), and the predicted reduction against the
//! stationarity threshold `scp.tol_reduction · max(λ_cost · t_f, 1)` (the merit of a feasible
//! iterate is λ_cost · t_f). `scp.tol_defect` applies to the candidate's defects after the
//! second-order correction, which the record does not hold, so it has no line: ‖ν‖₁ is the
//! step's defect before that correction.

use std::io;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{DrawResult, bounds, padded, series_color, short, svg};
use crate::scp::{IterationRecord, ScpSettings};

/// Smallest and largest magnitude drawn on the log axis, and the most decades it spans below
/// its largest value (smaller values sit on the axis floor).
const LOG_FLOOR: f64 = 1e-300;
const LOG_CEILING: f64 = 1e300;
const LOG_DECADES: f64 = 1e-16;

type Get = fn(&IterationRecord) -> f64;

/// The tolerance a series is held to: its legend text and its value at an iteration.
#[derive(Clone, Copy)]
enum Tolerance {
    None,
    /// The same at every iteration.
    Constant(&'static str, f64),
    /// `tol_reduction · max(λ_cost · t_f, 1)`, with t_f the iteration's.
    Stationarity(f64, f64),
}

impl Tolerance {
    fn at(&self, r: &IterationRecord) -> Option<f64> {
        match *self {
            Tolerance::None => None,
            Tolerance::Constant(_, v) => Some(v),
            Tolerance::Stationarity(tol, lam) => Some(tol * (lam * r.cost).abs().max(1.0)),
        }
    }

    fn label(&self) -> String {
        match *self {
            Tolerance::None => String::new(),
            Tolerance::Constant(name, v) => format!("scp.{name} = {}", short(v)),
            Tolerance::Stationarity(tol, _) => {
                format!(
                    "stationary below scp.tol_reduction · max(λ_cost·t_f, 1), {}",
                    short(tol)
                )
            }
        }
    }
}

/// A series of the log panel: name, value, and the tolerance it is held to.
type LogSeries = (&'static str, Get, Tolerance);

/// The series of the log panel.
fn log_series(settings: &ScpSettings) -> [LogSeries; 4] {
    [
        (
            "virtual control ‖ν‖₁ (the step's dynamics defects)",
            |r| r.virtual_control,
            Tolerance::None,
        ),
        (
            "virtual buffers ‖·‖₁ (constraint violations)",
            |r| r.buffer,
            Tolerance::Constant("tol_constraint", settings.tol_constraint),
        ),
        (
            "predicted reduction |Δ|",
            |r| r.predicted_reduction.abs(),
            Tolerance::Stationarity(settings.tol_reduction, settings.lam_cost),
        ),
        ("trust step ‖δz‖₂", |r| r.trust_step, Tolerance::None),
    ]
}

/// The x range: integer iterations with a step of room on either side.
fn iteration_range(iterations: &[IterationRecord]) -> (i32, i32) {
    let it = |r: &IterationRecord| i32::try_from(r.iteration).unwrap_or(i32::MAX - 1);
    let lo = iterations.iter().map(it).min().unwrap_or(1);
    let hi = iterations.iter().map(it).max().unwrap_or(1);
    (lo.saturating_sub(1), hi.saturating_add(1))
}

/// `plots/convergence.svg`.
pub fn convergence_svg(
    iterations: &[IterationRecord],
    settings: &ScpSettings,
) -> io::Result<String> {
    svg((900, 720), &[], |root| {
        let root = root.titled("SCP convergence", ("sans-serif", 22))?;
        let (top, bottom) = root.split_vertically(280);
        final_time_panel(&top, iterations)?;
        log_panel(&bottom, iterations, settings)
    })
}

/// The candidates' final time, linear: accepted iterates joined by a line, rejected ones ×.
fn final_time_panel(area: &DrawingArea<SVGBackend, Shift>, its: &[IterationRecord]) -> DrawResult {
    let (x_lo, x_hi) = iteration_range(its);
    let (y_lo, y_hi) = bounds(its.iter().map(|r| r.cost)).map_or((0.0, 1.0), padded);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(70)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?;
    chart
        .configure_mesh()
        .max_light_lines(0)
        .x_labels(((x_hi - x_lo) as usize + 1).min(16))
        .y_desc("final time t_f (s)")
        .draw()?;
    let blue = series_color(0);
    let accepted = its
        .iter()
        .filter(|r| r.accepted && r.cost.is_finite())
        .map(|r| (r.iteration as i32, r.cost.clamp(y_lo, y_hi)));
    chart
        .draw_series(LineSeries::new(accepted.clone(), blue.stroke_width(2)))?
        .label("final time of the accepted iterate")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], blue.stroke_width(2)));
    chart.draw_series(accepted.map(|p| Circle::new(p, 3, blue.filled())))?;
    let red = RGBColor(214, 39, 40);
    let rejected: Vec<(i32, f64)> = its
        .iter()
        .filter(|r| !r.accepted && r.cost.is_finite())
        .map(|r| (r.iteration as i32, r.cost.clamp(y_lo, y_hi)))
        .collect();
    if !rejected.is_empty() {
        chart
            .draw_series(
                rejected
                    .iter()
                    .map(|&p| Cross::new(p, 5, red.stroke_width(2))),
            )?
            .label("rejected candidate")
            .legend(move |(x, y)| Cross::new((x + 10, y), 5, red.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// The log range of the panel: its positive values and tolerances, within [`LOG_FLOOR`],
/// [`LOG_CEILING`] and [`LOG_DECADES`] of the largest, with headroom for the legend.
fn log_range(its: &[IterationRecord], settings: &ScpSettings) -> (f64, f64) {
    let series = log_series(settings);
    let values = its
        .iter()
        .flat_map(|r| {
            series
                .iter()
                .flat_map(move |(_, f, tol)| [Some(f(r)), tol.at(r)])
                .flatten()
        })
        .filter(|v| v.is_finite() && *v > 0.0)
        .map(|v| v.clamp(LOG_FLOOR, LOG_CEILING));
    let Some((lo, hi)) = bounds(values) else {
        return (1e-3, 1.0);
    };
    let lo = lo.max(hi * LOG_DECADES);
    if hi > lo {
        (lo / 2.0, hi * 3000.0)
    } else {
        (lo / 10.0, lo * 3000.0)
    }
}

/// Defects, buffers and the trust step on a log axis, with their tolerances and the rejected
/// iterations shaded.
fn log_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    its: &[IterationRecord],
    settings: &ScpSettings,
) -> DrawResult {
    let (x_lo, x_hi) = iteration_range(its);
    let (y_lo, y_hi) = log_range(its, settings);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x_lo..x_hi, (y_lo..y_hi).log_scale())?;
    chart
        .configure_mesh()
        .max_light_lines(0)
        .x_labels(((x_hi - x_lo) as usize + 1).min(16))
        .x_desc("iteration")
        .y_desc("scaled units (log)")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    let shade = RGBColor(214, 39, 40).mix(0.12);
    let mut shaded = false;
    for r in its.iter().filter(|r| !r.accepted) {
        let x = r.iteration as i32;
        let s = chart.draw_series(std::iter::once(Rectangle::new(
            [(x, y_lo), (x.saturating_add(1), y_hi)],
            shade.filled(),
        )))?;
        if !shaded {
            s.label("rejected step").legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 20, y + 5)], shade.filled())
            });
            shaded = true;
        }
    }
    let clamp = |v: f64| {
        if v.is_finite() && v > 0.0 {
            v.clamp(y_lo, y_hi)
        } else {
            y_lo
        }
    };
    for (i, (name, f, tol)) in log_series(settings).into_iter().enumerate() {
        let c = series_color(i + 1);
        let points: Vec<(i32, f64)> = its
            .iter()
            .map(|r| (r.iteration as i32, clamp(f(r))))
            .collect();
        chart
            .draw_series(LineSeries::new(points.clone(), c.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(2)));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
        let line: Vec<(i32, f64)> = match tol {
            Tolerance::None => vec![],
            Tolerance::Constant(_, v) => vec![(x_lo, clamp(v)), (x_hi, clamp(v))],
            // Through each iteration's threshold: it moves with t_f.
            Tolerance::Stationarity(..) => its
                .iter()
                .filter_map(|r| tol.at(r).map(|v| (r.iteration as i32, clamp(v))))
                .collect(),
        };
        if !line.is_empty() {
            chart
                .draw_series(DashedLineSeries::new(line, 8, 5, c.stroke_width(1)))?
                .label(tol.label())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(1)));
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(it: usize, cost: f64, vc: f64, step: f64, accepted: bool) -> IterationRecord {
        IterationRecord {
            iteration: it,
            cost,
            virtual_control: vc,
            trust_step: step,
            buffer: vc / 10.0,
            accepted,
            ..IterationRecord::default()
        }
    }

    #[test]
    fn final_time_is_linear_iterations_are_integers_and_rejections_are_marked() {
        let its = [
            record(1, 2.23, 1e-1, 0.5, true),
            record(2, 1.9, 1e-3, 0.3, false),
            record(3, 1.7, 0.0, 0.1, true),
            record(4, 1.53, -1.0, f64::NAN, true),
        ];
        let s = convergence_svg(&its, &ScpSettings::default()).unwrap();
        assert!(!s.contains("NaN"));
        for label in [
            "final time t_f (s)",
            "rejected candidate",
            "rejected step",
            "scp.tol_constraint = 0.0005",
            "stationary below scp.tol_reduction",
            "iteration",
        ] {
            assert!(s.contains(label), "{label}");
        }
        // Integer ticks only on the iteration axes.
        for k in 0..=5 {
            assert!(s.contains(&format!("\n{k}\n</text>")), "tick {k}");
        }
        // Nothing at all: still a picture.
        let empty = convergence_svg(&[], &ScpSettings::default()).unwrap();
        assert!(empty.contains("SCP convergence"));
        // Huge and tiny values: drawn in bounded ranges.
        let wild = [
            record(1, 1e308, 1e308, 1e-320, true),
            record(2, -1e308, f64::MIN_POSITIVE, 1e300, false),
        ];
        let s = convergence_svg(&wild, &ScpSettings::default()).unwrap();
        assert!(s.contains("</svg>") && !s.contains("NaN") && !s.contains("inf"));
    }
}
