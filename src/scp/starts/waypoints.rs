//! Configurations that reach each waypoint: IK from several seeds (the problem's `ik_seed`, the
//! previous waypoint's solutions, q = 0 and the middle of the limits, then deterministic
//! pseudo-random restarts), within the joint limits, and only those valid at the waypoint — no
//! self-collision, obstacle or floor contact, inside the orientation windows covering its node
//! ([`Checker`]). Equivalent configurations (whole turns of a joint) are candidates too.
//!
//! When no seed reaches a waypoint's position even with the orientation left free, that is
//! the evidence `infeasible` needs: the waypoint lies outside what IK finds reachable.

use crate::kinematics::ik::{self, IkSettings};
use crate::planning::rng::derive_seed;
use crate::planning::{CheckSettings, Checker, Rng, equivalents};
use crate::problem::Problem;

/// Most distinct valid configurations kept per waypoint (whole-turn equivalents included).
const MAX_CANDIDATES: usize = 12;
/// Whole-turn equivalents tried per IK solution (itself included).
const EQUIVALENTS: usize = 4;
/// Random restarts stop once this many IK branches (configurations that are not whole-turn
/// equivalents of each other) have a valid configuration. Counting equivalents instead would
/// stop at one branch on an arm with ±2π joints, whose equivalents fill the count at once:
/// the sequences would then have no candidate on the other side of a joint wall.
const ENOUGH: usize = 3;
/// Pseudo-random IK restarts per waypoint at most.
const RANDOM_SEEDS: usize = 16;
/// Configurations closer than this in every joint (rad or m) are the same branch.
const SAME_BRANCH: f64 = 0.05;
/// A seed reaches a waypoint when its IK solution is within this fraction of the tolerance,
/// so that the solver starts with slack.
const REACH_FRACTION: f64 = 0.5;
/// Range sampled for a joint without finite limits.
const UNBOUNDED_RANGE: f64 = std::f64::consts::PI;

/// The configurations found for one waypoint.
#[derive(Clone, Debug)]
pub struct Candidates {
    /// Valid configurations that reach the waypoint, in the order found.
    pub valid: Vec<Vec<f64>>,
    /// The configuration that came closest, valid or not (used when `valid` is empty).
    pub closest: Vec<f64>,
    /// Its distance to the waypoint's position (m).
    pub closest_error: f64,
    /// IK seeds tried.
    pub seeds: usize,
}

/// The candidates of every waypoint, in order. A fixed `problem.start` is waypoint 0's only
/// candidate when waypoint 0 sits at node 0. `seed` drives the random restarts.
pub fn candidates(problem: &Problem, seed: u64) -> Vec<Candidates> {
    let mut out: Vec<Candidates> = Vec::with_capacity(problem.waypoints.len());
    for (i, waypoint) in problem.waypoints.iter().enumerate() {
        if let (Some(start), 0) = (&problem.start, waypoint.node) {
            let error = reach(problem, i, start);
            out.push(Candidates {
                valid: vec![start.clone()],
                closest: start.clone(),
                closest_error: error,
                seeds: 0,
            });
            continue;
        }
        let previous = out.last().map(|c| c.valid.clone()).unwrap_or_default();
        let found = search(problem, i, &previous, derive_seed(seed, i as u64));
        out.push(found);
    }
    out
}

/// Distance from the end-effector at q to waypoint `i`'s position.
fn reach(problem: &Problem, i: usize, q: &[f64]) -> f64 {
    let p = crate::kinematics::fk(&problem.chain, q).translation.vector;
    (p - problem.waypoints[i].position).norm()
}

/// Whether q reaches waypoint `i` within [`REACH_FRACTION`] of its tolerance and is valid
/// there.
pub fn valid_at(problem: &Problem, i: usize, q: &[f64]) -> bool {
    let tolerance = problem.waypoints[i].tolerance;
    reach(problem, i, q) <= REACH_FRACTION * tolerance && waypoint_checker(problem, i).valid(q)
}

/// A checker of the constraints at waypoint `i`: everything, with the orientation windows
/// whose node range holds its node.
fn waypoint_checker(problem: &Problem, i: usize) -> Checker<'_> {
    let node = problem.waypoints[i].node;
    let windows = (problem.orientation_windows.iter().enumerate())
        .filter(|(_, w)| w.start <= node && node <= w.end)
        .map(|(k, _)| k)
        .collect();
    Checker::with_windows(problem, windows, CheckSettings::default())
}

/// IK from the structured seeds, then random restarts, for waypoint `i`.
fn search(problem: &Problem, i: usize, previous: &[Vec<f64>], seed: u64) -> Candidates {
    let waypoint = &problem.waypoints[i];
    let limits = &problem.limits;
    let mut checker = waypoint_checker(problem, i);
    let settings = IkSettings {
        max_iterations: 100,
        ..IkSettings::default()
    };
    let target = nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::from(waypoint.position),
        waypoint.orientation,
    );
    let mut structured = vec![problem.ik_seed.clone()];
    structured.extend(previous.iter().cloned());
    structured.push(vec![0.0; problem.nq()]);
    structured.push(
        (0..problem.nq())
            .map(|j| midpoint(limits.q_min[j], limits.q_max[j]))
            .collect(),
    );
    let mut found = Candidates {
        valid: Vec::new(),
        closest: problem.ik_seed.clone(),
        closest_error: f64::INFINITY,
        seeds: 0,
    };
    let mut rng = Rng::new(seed);
    let mut random = 0;
    let mut branches = 0;
    loop {
        let start = if let Some(q) = structured.get(found.seeds) {
            q.clone()
        } else if random < RANDOM_SEEDS && branches < ENOUGH {
            random += 1;
            (0..problem.nq())
                .map(|j| sample(&mut rng, limits.q_min[j], limits.q_max[j]))
                .collect()
        } else {
            break;
        };
        found.seeds += 1;
        let pose = ik::solve(
            &problem.chain,
            &target,
            &start,
            &limits.q_min,
            &limits.q_max,
            &settings,
        );
        let (q, error) = if pose.position_error <= REACH_FRACTION * waypoint.tolerance {
            (pose.q, pose.position_error)
        } else {
            // The orientation is a preference: reach the position with it free.
            ik::solve_position(
                &problem.chain,
                &waypoint.position,
                &pose.q,
                &limits.q_min,
                &limits.q_max,
                &settings,
            )
        };
        if error < found.closest_error {
            found.closest_error = error;
            found.closest = q.clone();
        }
        if error > REACH_FRACTION * waypoint.tolerance {
            continue;
        }
        let equivalent = equivalents(problem, &q, &q, EQUIVALENTS);
        if (equivalent.iter()).any(|e| found.valid.iter().any(|v| same_branch(v, e))) {
            continue; // a branch found before
        }
        let before = found.valid.len();
        for e in equivalent {
            if found.valid.len() < MAX_CANDIDATES && checker.valid(&e) {
                found.valid.push(e);
            }
        }
        if found.valid.len() > before {
            branches += 1;
        }
    }
    found
}

fn same_branch(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < SAME_BRANCH)
}

fn midpoint(lo: f64, hi: f64) -> f64 {
    if lo.is_finite() && hi.is_finite() {
        0.5 * (lo + hi)
    } else {
        0.0_f64.clamp(lo, hi)
    }
}

fn sample(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    let lo_ = if lo.is_finite() { lo } else { -UNBOUNDED_RANGE };
    let hi_ = if hi.is_finite() { hi } else { UNBOUNDED_RANGE };
    rng.range(lo_, hi_.max(lo_))
}
