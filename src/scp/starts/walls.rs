//! Joint walls: values of one joint at which a checked self-collision pair collides whatever
//! the other joints are, so that no collision-free motion takes that joint across them.
//!
//! The UR5e's elbow is the example: at q_elbow = ±π the forearm folds onto the upper arm, and
//! the wrist's first anchor (the end of capsule `wrist_1`) lies on the upper arm's axis for
//! every value of the other joints. Two valid waypoint configurations with the elbow on
//! either side of π (one of them a whole-turn equivalent, say −2.1 + 2π = 4.2 next to 2.7) are
//! then joined by no valid path — the planner fails, the guess is the straight joint segment,
//! which passes the links through each other, and the solver cannot undo a whole turn.
//!
//! Found geometrically: for a pair (a, b) and a sphere of capsule b at one of its ends k (part
//! of capsule b), the distance from segment a to k, as a function of q, is tested for
//! depending on joint j alone (the same at random configurations sharing q_j, and not the same
//! for two values of q_j); then q_j is swept over its limits and every value with that distance
//! below rₐ + r_b + margin is a wall value. A straight joint segment whose q_j passes strictly
//! over a wall value meets every path between its ends' components in a collision, by the
//! intermediate value theorem: the test has no false positives (it may miss a wall narrower
//! than the sweep step, which only costs a failed guess, as before).

use crate::kinematics::Frames;
use crate::planning::Rng;
use crate::problem::{Keypoint, Problem};

use crate::geometry::{closest_parameter, point_at};

/// Sweep step over a joint's range (rad or m).
const STEP: f64 = 2e-3;
/// Random configurations of the dependence test.
const DRAWS: usize = 3;
/// Distance changes below this (m) are rounding: the distance does not depend on the joint.
const SAME: f64 = 1e-9;
/// A range longer than this (rad or m) is not swept (sizes are bounded before allocating).
const MAX_RANGE: f64 = 100.0;

/// Wall values per joint, sorted.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Walls {
    per_joint: Vec<Vec<f64>>,
}

impl Walls {
    /// The walls of `problem`'s checked self-collision pairs (deterministic).
    pub fn find(problem: &Problem) -> Walls {
        let n = problem.nq();
        let mut per_joint = vec![Vec::new(); n];
        if problem.self_collision.is_empty() {
            return Walls { per_joint };
        }
        let limits = &problem.limits;
        let mut rng = Rng::new(0x3A11_5EED);
        let draws: Vec<Vec<f64>> = (0..DRAWS)
            .map(|_| {
                (0..n)
                    .map(|j| rng.range(limits.q_min[j], limits.q_max[j]))
                    .collect()
            })
            .collect();
        let tests = point_tests(problem);
        for (j, walls) in per_joint.iter_mut().enumerate() {
            let (lo, hi) = (limits.q_min[j], limits.q_max[j]);
            if !(hi - lo).is_finite() || hi - lo > MAX_RANGE || hi <= lo {
                continue;
            }
            let alone: Vec<&PointTest> = (tests.iter())
                .filter(|t| depends_on_alone(problem, t, j, &draws, lo, hi))
                .collect();
            if alone.is_empty() {
                continue;
            }
            let steps = ((hi - lo) / STEP).ceil() as usize;
            let mut q = draws[0].clone();
            for i in 0..=steps {
                q[j] = (lo + STEP * i as f64).min(hi);
                let frames = Frames::new(&problem.chain, &q);
                if alone.iter().any(|t| t.distance(&frames) < t.reach) {
                    walls.push(q[j]);
                }
            }
        }
        Walls { per_joint }
    }

    /// The joints whose straight motion from `a` to `b` passes strictly over a wall value.
    pub fn crossings(&self, a: &[f64], b: &[f64]) -> usize {
        (self.per_joint.iter().zip(a.iter().zip(b)))
            .filter(|(walls, (x, y))| {
                let (lo, hi) = (x.min(**y), x.max(**y));
                // The first wall value above lo.
                let i = walls.partition_point(|w| *w <= lo);
                walls.get(i).is_some_and(|w| *w < hi)
            })
            .count()
    }
}

/// Segment `segment`'s capsule against the end sphere of another capsule at `point`.
struct PointTest {
    segment: [Keypoint; 2],
    point: Keypoint,
    /// Both radii + the self-collision margin (m).
    reach: f64,
}

impl PointTest {
    fn distance(&self, frames: &Frames) -> f64 {
        let [a, b] = self.segment.map(|k| k.position(frames));
        let p = self.point.position(frames);
        (point_at(&a, &b, closest_parameter(&a, &b, &p)) - p).norm()
    }
}

/// Both ways round, both ends, for every checked pair.
fn point_tests(problem: &Problem) -> Vec<PointTest> {
    let mut tests = Vec::new();
    for &[a, b] in &problem.self_collision {
        let (Some(ca), Some(cb)) = (problem.capsules.get(a), problem.capsules.get(b)) else {
            continue;
        };
        let reach = ca.radius + cb.radius + problem.self_collision_margin;
        for (s, other) in [(ca, cb), (cb, ca)] {
            for point in [other.from, other.to] {
                tests.push(PointTest {
                    segment: [s.from, s.to],
                    point,
                    reach,
                });
            }
        }
    }
    tests
}

/// Whether the test's distance depends on joint `j` alone: the same at every draw with q_j
/// set to each of two values, and different between the two.
fn depends_on_alone(
    problem: &Problem,
    test: &PointTest,
    j: usize,
    draws: &[Vec<f64>],
    lo: f64,
    hi: f64,
) -> bool {
    let values = [lo + 0.31 * (hi - lo), lo + 0.73 * (hi - lo)];
    let mut at_values = [0.0; 2];
    for (v, out) in values.iter().zip(&mut at_values) {
        let distances: Vec<f64> = (draws.iter())
            .map(|q| {
                let mut q = q.clone();
                q[j] = *v;
                test.distance(&Frames::new(&problem.chain, &q))
            })
            .collect();
        let first = distances[0];
        if distances
            .iter()
            .any(|d| (d - first).abs() > SAME || !d.is_finite())
        {
            return false;
        }
        *out = first;
    }
    (at_values[0] - at_values[1]).abs() > SAME
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::problem::load_for_test as load;

    /// The UR5e's elbow has walls at ±π (the forearm folded onto the upper arm) and only
    /// there; the shoulder lift has some (the elbow inside the base column, which lies on the
    /// pan axis); the wrist joints and the pan none; the FR3 v2, whose joints cannot fold,
    /// has none within its limits.
    #[test]
    fn the_ur5e_elbow_folds_are_walls() {
        let problem = load("problems/ur5e_pick_place.toml");
        let walls = Walls::find(&problem);
        let pi = std::f64::consts::PI;
        for (j, w) in walls.per_joint.iter().enumerate() {
            if j == 2 {
                assert!(!w.is_empty());
                // Every wall value is near a fold: |q − (±π)| small (the capsules' reach
                // over the 0.39–0.425 m links is ≲ 0.3 rad).
                assert!(w.iter().all(|q| (q.abs() - pi).abs() < 0.35), "{w:?}");
                assert!(w.iter().any(|q| (q - pi).abs() < STEP));
                assert!(w.iter().any(|q| (q + pi).abs() < STEP));
            } else if j != 1 {
                assert!(w.is_empty(), "joint {j}: {w:?}");
            }
        }
        let mut a = vec![0.0, -1.5, 2.7, 0.0, 0.0, 0.0];
        let mut b = a.clone();
        b[2] = -2.1 + 2.0 * pi;
        assert_eq!(walls.crossings(&a, &b), 1);
        b[2] = -2.1;
        assert_eq!(walls.crossings(&a, &b), 0);
        a[2] = 3.5;
        b[2] = 5.0;
        assert_eq!(walls.crossings(&a, &b), 0);
        let fr3 = Walls::find(&load("problems/fr3v2_pick_place.toml"));
        assert!(fr3.per_joint.iter().all(Vec::is_empty), "{fr3:?}");
    }
}
