//! Collision-free joint-space paths for a [`Problem`]: a checker of its constraints on
//! configurations and straight segments, RRT-Connect, shortcutting, and a rest-to-rest time
//! scaling within the velocity and torque limits.
//!
//! [`connect`] takes a problem, the waypoint segment whose constraints apply (its orientation
//! windows) and two configurations, and returns a valid polyline between them: the straight
//! segment when it is valid, else a shortcut RRT-Connect path. Everything is deterministic from
//! [`PlannerSettings::seed`]; nothing depends on the clock or on threads.
//!
//! The benchmark's feasibility certificates ([`crate::tasks`]) are built from it; it is meant to
//! seed the solver's initial guess as well.

mod checker;
mod density;
pub mod project;
pub mod rng;
mod rrt;
mod shortcut;
pub mod timing;
mod turns;

pub use checker::{CheckSettings, Checker, Clearance, window_angle};
pub use density::{MAX_INTERVALS, MotionBound};
pub use rng::Rng;
pub use rrt::{RrtReport, RrtSettings, rrt_connect};
pub use shortcut::{path_length, shortcut};
pub use turns::{centered, equivalents};

use crate::problem::Problem;

/// Settings of [`connect`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerSettings {
    pub check: CheckSettings,
    pub rrt: RrtSettings,
    /// Random shortcut attempts on an RRT path. Default 100.
    pub shortcut_attempts: usize,
    /// Seed of the sampler (with [`rng::derive_seed`] for one stream per use). Default 0.
    pub seed: u64,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            check: CheckSettings::default(),
            rrt: RrtSettings::default(),
            shortcut_attempts: 100,
            seed: 0,
        }
    }
}

/// How a path was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The straight joint segment is valid.
    Straight,
    /// RRT-Connect, then shortcutting.
    Rrt,
}

impl Method {
    pub fn name(&self) -> &'static str {
        match self {
            Method::Straight => "straight",
            Method::Rrt => "rrt",
        }
    }
}

/// A valid joint path.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Knots, first = start, last = goal; consecutive knots are joined by valid straight pieces.
    pub path: Vec<Vec<f64>>,
    pub method: Method,
    /// RRT samples drawn (0 for a straight path).
    pub samples: usize,
    /// Configurations checked in all.
    pub checks: u64,
}

/// Why no path was found.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanError {
    /// The start configuration itself violates a constraint.
    InvalidStart(Clearance),
    /// The goal configuration itself violates a constraint.
    InvalidGoal(Clearance),
    /// RRT-Connect used its whole sample budget; `straight` holds the least slacks along the
    /// straight segment (what blocks it).
    NotFound {
        samples: usize,
        nodes: usize,
        straight: Option<Clearance>,
        settings: CheckSettings,
    },
}

impl std::fmt::Display for PlanError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let slack = |c: &Clearance| {
            format!(
                "limits {:.4}, obstacles {:.4} m, self-collision {:.4} m, floor {:.4} m, windows {:.4} rad",
                c.limits, c.obstacle, c.self_gap, c.floor, c.window
            )
        };
        match self {
            PlanError::InvalidStart(c) => write!(f, "the start is not valid ({})", slack(c)),
            PlanError::InvalidGoal(c) => write!(f, "the goal is not valid ({})", slack(c)),
            PlanError::NotFound {
                samples,
                nodes,
                straight,
                settings,
            } => {
                write!(
                    f,
                    "RRT-Connect found no path in {samples} samples ({nodes} tree nodes)"
                )?;
                if let Some(c) = straight {
                    write!(
                        f,
                        "; the straight path misses: {}",
                        c.shortfalls(settings).join(", ")
                    )?;
                }
                Ok(())
            }
        }
    }
}

/// A valid path from `start` to `goal` under the constraints of waypoint segment `segment`
/// (from waypoint `segment` to `segment + 1`: every constraint and the orientation windows
/// that cover it).
pub fn connect(
    problem: &Problem,
    segment: usize,
    start: &[f64],
    goal: &[f64],
    settings: &PlannerSettings,
) -> Result<Plan, PlanError> {
    let mut checker = Checker::for_segment(problem, segment, settings.check);
    connect_with(&mut checker, start, goal, settings)
}

/// [`connect`] with a checker of the caller's choice of constraints.
pub fn connect_with(
    checker: &mut Checker,
    start: &[f64],
    goal: &[f64],
    settings: &PlannerSettings,
) -> Result<Plan, PlanError> {
    let first = checker.checks();
    let s = *checker.settings();
    let at_start = checker.clearance(start);
    if !at_start.valid(&s) {
        return Err(PlanError::InvalidStart(at_start));
    }
    let at_goal = checker.clearance(goal);
    if !at_goal.valid(&s) {
        return Err(PlanError::InvalidGoal(at_goal));
    }
    if checker.segment_valid(start, goal) {
        return Ok(Plan {
            path: vec![start.to_vec(), goal.to_vec()],
            method: Method::Straight,
            samples: 0,
            checks: checker.checks() - first,
        });
    }
    let mut rng = Rng::new(settings.seed);
    let report = rrt_connect(checker, start, goal, &settings.rrt, &mut rng);
    let Some(path) = report.path else {
        return Err(PlanError::NotFound {
            samples: report.samples,
            nodes: report.nodes,
            straight: checker.segment_clearance(start, goal),
            settings: s,
        });
    };
    let path = shortcut(checker, path, settings.shortcut_attempts, &mut rng);
    Ok(Plan {
        path,
        method: Method::Rrt,
        samples: report.samples,
        checks: checker.checks() - first,
    })
}

#[cfg(test)]
mod tests;
