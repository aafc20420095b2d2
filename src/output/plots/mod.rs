//! SVG plots (plotters, SVG backend only: no fonts, no C):
//!
//! - `plots/convergence.svg` ([`convergence`]): per SCP iteration, the candidate's final time on
//!   its own linear axis (accepted iterates joined, rejected candidates marked ×), and below it
//!   the virtual control ‖ν‖₁, the virtual buffers ‖·‖₁, the predicted reduction and the trust
//!   step ‖δz‖₂ on a log axis, with the tolerances the loop stops on as dashed lines
//!   (`scp.tol_constraint`, the stationarity threshold of `scp.tol_reduction`) and the rejected
//!   iterations shaded; integer iteration ticks;
//! - `plots/joints.svg` ([`joints`]): one small panel per joint and quantity — q with the joint's
//!   limits, q̇ and τ scaled to the data with their peak as a fraction of the limit (the limit
//!   drawn once the data comes near it) — τ being the torque of the problem's dynamics model;
//! - `plots/ee_path.svg` ([`ee_path`]): the end-effector path from the top (x–y) and the side
//!   (x–z), with the waypoints, their tolerance circles, the obstacles (true-size outlines of their
//!   projections, equal axis scales; half-spaces as their boundary line where it is seen edge-on)
//!   and the floor.
//!
//! # What cannot be drawn
//!
//! A plot draws any finite input in bounded time and never hands plotters a range it cannot
//! draw: ranges come from the data that matters (the path and waypoints, the joint values), so a
//! value far off that scale — an obstacle at 1e308 m, a tolerance or a box half-extent of 1e308
//! m, a velocity limit of 1e308 — is clipped to the view or left out, and a note at the foot of
//! the picture says what and why. Magnitudes are first capped at [`MAX_MAGNITUDE`]; non-finite
//! values are skipped.
//!
//! Every plot is a pure function of its data, so the same run gives the same bytes.

mod clip;
pub mod convergence;
pub mod ee_path;
pub mod joints;

use std::error::Error;
use std::io;

use plotters::coord::Shift;
use plotters::prelude::*;

pub use convergence::convergence_svg;
pub use ee_path::ee_path_svg;
pub use joints::joints_svg;

type DrawResult = Result<(), Box<dyn Error>>;

/// Largest magnitude of a coordinate, size or value a plot computes with; larger values are
/// capped to it first (then clipped or left out, with a note), so no sum or difference overflows.
pub const MAX_MAGNITUDE: f64 = 1e12;

/// Notes shown at the foot of a picture, at most; the rest are counted.
const MAX_NOTES: usize = 6;
const NOTE_HEIGHT: u32 = 16;

/// `v` capped to ±[`MAX_MAGNITUDE`] (NaN stays NaN).
fn cap(v: f64) -> f64 {
    v.clamp(-MAX_MAGNITUDE, MAX_MAGNITUDE)
}

/// Renders one SVG image of `size` by `draw` into a string, with `notes` in a strip at its foot.
fn svg(
    size: (u32, u32),
    notes: &[String],
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> DrawResult,
) -> io::Result<String> {
    let shown = notes.len().min(MAX_NOTES);
    let mut lines: Vec<String> = notes[..shown]
        .iter()
        .map(|n| format!("note: {n}"))
        .collect();
    if notes.len() > shown {
        lines.push(format!("… and {} more notes", notes.len() - shown));
    }
    let strip = if lines.is_empty() {
        0
    } else {
        8 + NOTE_HEIGHT * lines.len() as u32
    };
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (size.0, size.1 + strip)).into_drawing_area();
        let result = root
            .fill(&WHITE)
            .map_err(Box::<dyn Error>::from)
            .and_then(|()| {
                let (chart, foot) = root.split_vertically(size.1);
                draw(&chart)?;
                for (k, line) in lines.iter().enumerate() {
                    foot.draw(&Text::new(
                        line.as_str(),
                        (12, 4 + (NOTE_HEIGHT * k as u32) as i32),
                        ("sans-serif", 13).into_font().color(&RGBColor(120, 40, 0)),
                    ))?;
                }
                Ok(())
            })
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

/// The smallest and largest finite `values` (capped), or `None` when there are none.
fn bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .map(cap)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    (lo <= hi).then_some((lo, hi))
}

/// (lo, hi) padded by 5 % of its span (or, when it has none, by half its magnitude, at least
/// 0.5): a range plotters can draw.
fn padded((lo, hi): (f64, f64)) -> (f64, f64) {
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// A number for a label: four significant digits (trailing zeros dropped), in exponent form
/// when large or small.
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if !(1e-4..1e5).contains(&v.abs()) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_ignore_what_is_not_finite_and_cap_the_rest() {
        let range = |v: &[f64]| bounds(v.iter().copied()).map_or((0.0, 1.0), padded);
        assert_eq!(range(&[f64::NAN, f64::INFINITY]), (0.0, 1.0));
        let (lo, hi) = range(&[0.0, 1.0]);
        assert!((lo + 0.05).abs() < 1e-12 && (hi - 1.05).abs() < 1e-12);
        let (lo, hi) = range(&[1e308, -1e308]);
        assert!(lo.is_finite() && hi.is_finite() && hi - lo < 3.0 * MAX_MAGNITUDE);
        assert_eq!(range(&[2.0]), (1.0, 3.0));
        assert_eq!(short(1e308), "1.000e308");
        assert_eq!(short(0.123456), "0.1235");
        assert_eq!(short(4.1 / 87.0 * 100.0), "4.713");
        assert_eq!(short(87.0), "87");
        assert_eq!(short(5e-4), "0.0005");
        assert_eq!(short(-2.5), "-2.5");
    }

    #[test]
    fn notes_go_to_the_foot_of_the_picture() {
        let notes: Vec<String> = (0..8).map(|k| format!("thing {k} left out")).collect();
        let s = svg((200, 100), &notes, |_| Ok(())).unwrap();
        assert!(s.contains("note: thing 0 left out") && s.contains("note: thing 5 left out"));
        assert!(!s.contains("thing 6") && s.contains("and 2 more notes"));
        assert!(s.contains("height=\"220\""), "{s}");
        let plain = svg((200, 100), &[], |_| Ok(())).unwrap();
        assert!(!plain.contains("note:") && plain.contains("height=\"100\""));
    }
}
