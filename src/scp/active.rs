//! The constraints active at a solution: what sets its final time. A bound is active where the
//! solution's node value lies within [`ACTIVE`] (relative) of it: joint position, velocity
//! and torque limits per joint (counted over nodes), the interval-duration bounds of the time
//! dilation (counted over intervals), and `time.max`.

use crate::problem::{NodeTrajectory, Problem};

/// Relative closeness to a bound that counts as active (0.1 %).
pub const ACTIVE: f64 = 1e-3;

/// One line per active bound, e.g. "velocity limit joint 4 (fr3v2_joint4) on 6 of 31 nodes",
/// "interval lower bound on 30 of 30 intervals"; limits by joint, then the time bounds.
pub fn active_constraints(problem: &Problem, nodes: &NodeTrajectory) -> Vec<String> {
    let mut out = Vec::new();
    let limits = &problem.limits;
    let n_nodes = nodes.q.len();
    let near = |value: f64, bound: f64| (value - bound).abs() <= ACTIVE * bound.abs().max(1e-3);
    for j in 0..problem.nq() {
        let name = problem
            .chain
            .joints()
            .get(j)
            .map_or("", |c| c.name.as_str());
        let count = |rows: &[Vec<f64>], active: &dyn Fn(f64) -> bool| {
            rows.iter()
                .filter(|r| r.get(j).is_some_and(|&v| active(v)))
                .count()
        };
        let position = count(&nodes.q, &|v| {
            near(v, limits.q_max[j]) || near(v, limits.q_min[j])
        });
        let velocity = count(&nodes.qd, &|v| near(v.abs(), limits.qd_max[j]));
        let torque = count(&nodes.tau, &|v| near(v.abs(), limits.tau_max[j]));
        for (what, k) in [
            ("position limit", position),
            ("velocity limit", velocity),
            ("torque limit", torque),
        ] {
            if k > 0 {
                out.push(format!(
                    "{what} joint {} ({name}) on {k} of {n_nodes} nodes",
                    j + 1
                ));
            }
        }
    }
    let [h_min, h_max] = problem.interval_bounds();
    let intervals = nodes.durations.len();
    let lower = nodes.durations.iter().filter(|&&h| near(h, h_min)).count();
    let upper = nodes.durations.iter().filter(|&&h| near(h, h_max)).count();
    if lower > 0 {
        out.push(format!(
            "interval lower bound on {lower} of {intervals} intervals"
        ));
    }
    if upper > 0 {
        out.push(format!(
            "interval upper bound on {upper} of {intervals} intervals"
        ));
    }
    let total: f64 = nodes.durations.iter().sum();
    if near(total, problem.time.max_duration) {
        out.push("time.max".into());
    }
    out
}
