//! The size limits: the documented upper bounds on what a single number of the problem file can
//! make the solver allocate or loop over, checked before anything is built.
//!
//! Every subproblem has variables and rows per node, and every SCP iteration evaluates each path
//! constraint at `scan_points` per interval and `quadrature_points` per interval; the dense
//! output has one sample per `output.sample_period` of the duration. A typo (`nodes_per_segment =
//! 20000`, `sample_period = 1e-9`) would otherwise run out of memory or run for hours. The bounds
//! sit one to two orders of magnitude above the largest useful values (docs/problem-format.md,
//! "Size limits"), so that no problem worth solving meets them.

use super::super::ScpSettings;
use super::super::error::ProblemError;
use super::Resolver;
use crate::diagnostic::Num;

/// The most waypoints.
pub const MAX_WAYPOINTS: usize = 1_000;
/// The most nodes per segment between two waypoints.
pub const MAX_NODES_PER_SEGMENT: usize = 1_000;
/// The most nodes of the time grid (nodes_per_segment · segments + 1).
pub const MAX_NODES: usize = 10_000;
/// The most scan points per node interval.
pub const MAX_SCAN_POINTS: usize = 1_000;
/// The most Gauss–Legendre points per node interval.
pub const MAX_QUADRATURE_POINTS: usize = 64;
/// The most path-constraint evaluations per SCP iteration: nodes × (scan + quadrature points).
pub const MAX_EVALUATIONS: usize = 2_000_000;
/// The most SCP iterations.
pub const MAX_ITERATIONS: usize = 100_000;
/// The most step doublings after an accepted step.
pub const MAX_STEP_DOUBLINGS: usize = 50;
/// The most Clarabel iterations per subproblem.
pub const MAX_CONIC_ITERATIONS: u32 = 100_000;
/// The most samples of the dense output trajectory (time.max / output.sample_period).
pub const MAX_SAMPLES: f64 = 1e6;
/// The most obstacles, orientation windows and capsules, each.
pub const MAX_ITEMS: usize = 10_000;

/// `key` = `value` is above `limit`: exit 2, with why and what to write instead.
fn too_large(
    r: &Resolver,
    key: &str,
    value: impl std::fmt::Display,
    limit: impl std::fmt::Display,
    why: &str,
) -> ProblemError {
    r.error(key, format!("{value} is above the limit of {limit}"))
        .with_hint(format!(
            "{why}; the limit keeps a typo from exhausting the memory or running for hours (docs/problem-format.md, \"Size limits\")"
        ))
}

impl Resolver<'_> {
    /// The counts of `[[waypoints]]`, `[[obstacles]]`, `[[orientation_windows]]` and
    /// `[[capsules]]`.
    pub(super) fn check_counts(&self) -> Result<(), ProblemError> {
        let f = &self.file;
        if f.waypoints.len() > MAX_WAYPOINTS {
            return Err(too_large(
                self,
                "waypoints",
                format!("{} waypoints", f.waypoints.len()),
                MAX_WAYPOINTS,
                "each waypoint adds at least one node interval",
            ));
        }
        let lists = [
            ("obstacles", f.obstacles.len()),
            ("orientation_windows", f.orientation_windows.len()),
            ("capsules", f.capsules.len()),
        ];
        for (key, n) in lists {
            if n > MAX_ITEMS {
                return Err(too_large(
                    self,
                    key,
                    format!("{n} entries"),
                    MAX_ITEMS,
                    "each entry adds rows at every node and scan point",
                ));
            }
        }
        Ok(())
    }

    /// `grid.nodes_per_segment` against its limit, and the node count it makes.
    pub(super) fn check_grid(
        &self,
        nodes_per_segment: usize,
        segments: usize,
    ) -> Result<usize, ProblemError> {
        let key = match self.file.grid.nodes_per_segment {
            Some(_) => "grid.nodes_per_segment",
            None => "grid.nodes",
        };
        if nodes_per_segment > MAX_NODES_PER_SEGMENT {
            return Err(too_large(
                self,
                key,
                format!("{nodes_per_segment} nodes per segment"),
                MAX_NODES_PER_SEGMENT,
                "a segment between two waypoints needs a few nodes (2 to 8 are typical)",
            ));
        }
        let nodes = nodes_per_segment
            .checked_mul(segments)
            .and_then(|n| n.checked_add(1))
            .filter(|&n| n <= MAX_NODES);
        nodes.ok_or_else(|| {
            too_large(
                self,
                key,
                format!("{nodes_per_segment} nodes per segment × {segments} segments + 1 nodes"),
                MAX_NODES,
                "every node adds variables and rows to each convex subproblem",
            )
        })
    }

    /// The `[scp]` counts against their limits, and the work per iteration they make with
    /// `n_nodes` nodes.
    pub(super) fn check_scp(&self, s: &ScpSettings, n_nodes: usize) -> Result<(), ProblemError> {
        let counts = [
            (
                "max_iterations",
                s.max_iterations,
                MAX_ITERATIONS,
                "a solve converges in tens to hundreds of iterations",
            ),
            (
                "scan_points",
                s.scan_points,
                MAX_SCAN_POINTS,
                "tens of scan points per interval find the worst point of a path constraint",
            ),
            (
                "quadrature_points",
                s.quadrature_points,
                MAX_QUADRATURE_POINTS,
                "Gauss–Legendre rules of a few points are exact for polynomials of twice their degree",
            ),
            (
                "step_doublings",
                s.step_doublings,
                MAX_STEP_DOUBLINGS,
                "each doubling costs a linearisation, and 2^50 times a step leaves any trust region",
            ),
        ];
        for (key, value, limit, why) in counts {
            if value > limit {
                return Err(too_large(self, &format!("scp.{key}"), value, limit, why));
            }
        }
        if s.conic_max_iterations > MAX_CONIC_ITERATIONS {
            return Err(too_large(
                self,
                "scp.conic_max_iterations",
                s.conic_max_iterations,
                MAX_CONIC_ITERATIONS,
                "an interior-point solve takes tens of iterations",
            ));
        }
        if s.interior_samples >= s.scan_points {
            return Err(self
                .error(
                    "scp.interior_samples",
                    format!(
                        "{} is not below scp.scan_points = {}",
                        s.interior_samples, s.scan_points
                    ),
                )
                .with_hint(format!(
                    "the interior samples are chosen among the scan points: use at most {}",
                    s.scan_points - 1
                )));
        }
        let evaluations = n_nodes.saturating_mul(s.scan_points + s.quadrature_points);
        if evaluations > MAX_EVALUATIONS {
            return Err(too_large(
                self,
                "scp.scan_points",
                format!(
                    "{n_nodes} nodes × ({} scan + {} quadrature points) = {evaluations} evaluations per iteration",
                    s.scan_points, s.quadrature_points
                ),
                MAX_EVALUATIONS,
                "fewer nodes or scan points keep an SCP iteration within seconds",
            ));
        }
        Ok(())
    }

    /// The number of dense output samples, `time.max / output.sample_period`, against its
    /// limit.
    pub(super) fn check_samples(&self, max_duration: f64, period: f64) -> Result<(), ProblemError> {
        let samples = max_duration / period;
        if samples.is_finite() && samples <= MAX_SAMPLES {
            return Ok(());
        }
        Err(self
            .error(
                "output.sample_period",
                format!(
                    "{} s makes up to {samples:.3e} samples of the dense output (time.max = {} s), above the limit of {MAX_SAMPLES:e}",
                    Num(period),
                    Num(max_duration)
                ),
            )
            .with_hint(format!(
                "use a period of at least {:.3e} s (the dense output is a rollout checked and written sample by sample)",
                max_duration / MAX_SAMPLES
            )))
    }
}
