//! The merit function the PTR loop judges steps by, the scales it measures them in, and the
//! feasibility test that ends it.
//!
//! Φ(z) = λ_cost T + λ_vc Σ |defect|/S + λ_vb (Σ max(0, g) + Σ max(0, Δ − ε) + Σ waypoint
//! excess): an exact penalty, evaluated on the nonlinear problem (the linearisation at z).

use super::ScpSettings;
use super::constraints::PathConstraint;
use super::discretize::{Discretizer, Linearization};
use super::layout::Layout;
use super::subproblem::{Scales, Subproblem, Weights};
use super::total_time;
use crate::problem::Problem;

/// Scales of the trust region and of the dynamics defects at the reference z: half the joint
/// range, the velocity and torque limits in scaled units (T̄ q̇_max, T̄² τ_max), and the
/// reference's own time fractions and final time (relative trust region: the linearisation
/// error in r grows with δr/r).
pub(super) fn scales(problem: &Problem, layout: &Layout, z: &[f64]) -> Scales {
    let n = layout.nq;
    let limits = &problem.limits;
    let t_final = z[layout.t_final()];
    let range = |j: usize| (0.5 * (limits.q_max[j] - limits.q_min[j])).max(1e-3);
    let mut trajectory = vec![0.0; layout.n_trajectory()];
    for k in 0..layout.n_nodes {
        for j in 0..n {
            trajectory[layout.q(k, j)] = range(j);
            trajectory[layout.w(k, j)] = limits.qd_max[j] * t_final;
            trajectory[layout.a(k, j)] = limits.tau_max[j] * t_final * t_final;
        }
    }
    for k in 0..layout.n_intervals() {
        trajectory[layout.r(k)] = z[layout.r(k)];
    }
    trajectory[layout.t_final()] = t_final;
    let mut state: Vec<f64> = (0..n).map(range).collect();
    state.extend(limits.qd_max.iter().map(|v| v * t_final));
    Scales { trajectory, state }
}

/// The virtual control the subproblem's step would need: the L1 norm of its scaled defects on
/// the exact dynamics (the subproblem holds only their linearisation in r).
pub(super) fn step_defect(disc: &Discretizer, z: &[f64], scales: &Scales) -> f64 {
    let layout = &disc.layout;
    let n = layout.nq;
    let mut total = 0.0;
    for k in 0..layout.n_intervals() {
        let end = disc.interval(z, k).point(1.0);
        for j in 0..n {
            total += (z[layout.q(k + 1, j)] - end.q[j]).abs() / scales.state[j]
                + (z[layout.w(k + 1, j)] - end.qd[j]).abs() / scales.state[n + j];
        }
    }
    total
}

/// The exact-penalty merit Φ = λ_cost t_f + λ_vc Σ |defect|/S + λ_vb Σ max(0, g).
pub(super) fn merit(
    disc: &Discretizer,
    sub: &Subproblem,
    lin: &Linearization,
    z: &[f64],
    scales: &Scales,
    w: &Weights,
) -> f64 {
    let ns = 2 * disc.layout.nq;
    let defects: f64 = lin
        .defects
        .iter()
        .enumerate()
        .map(|(i, d)| d.abs() / scales.state[i % ns])
        .sum();
    let path: f64 = lin.path_violation()
        + lin
            .ctcs
            .iter()
            .map(|(delta, _)| (delta - sub.ctcs_epsilon()).max(0.0))
            .sum::<f64>();
    let waypoints: f64 = waypoint_excess(disc, sub, lin)
        .iter()
        .map(|e| e.max(0.0))
        .sum();
    w.cost * total_time(&disc.layout, z)
        + w.virtual_control * defects
        + w.buffer * (path + waypoints)
}

/// Distance beyond the solver's target radius, per waypoint (≤ 0 inside).
fn waypoint_excess(disc: &Discretizer, sub: &Subproblem, lin: &Linearization) -> Vec<f64> {
    disc.problem
        .waypoints
        .iter()
        .zip(&lin.waypoints)
        .map(|(w, at)| (at.position - w.position).norm() - sub.waypoint_target(w.tolerance))
        .collect()
}

/// `None` if z is feasible to tolerance, else a description of the worst violation.
pub(super) fn violations(
    disc: &Discretizer,
    sub: &Subproblem,
    lin: &Linearization,
    z: &[f64],
    s: &ScpSettings,
) -> Option<String> {
    let layout = &disc.layout;
    let mut worst: Option<(f64, String)> = None;
    let mut note = |amount: f64, what: String| {
        if worst.as_ref().is_none_or(|(a, _)| amount > *a) {
            worst = Some((amount, what));
        }
    };
    let ns = 2 * layout.nq;
    for (i, d) in lin.defects.iter().enumerate() {
        let component = i % ns;
        let scale = if component < layout.nq {
            0.5 * (disc.problem.limits.q_max[component] - disc.problem.limits.q_min[component])
        } else {
            disc.problem.limits.qd_max[component - layout.nq] * z[layout.t_final()]
        };
        if d.abs() / scale > s.tol_defect {
            note(
                d.abs() / scale / s.tol_defect,
                format!("dynamics on interval {} (defect {:.2e})", i / ns, d.abs()),
            );
        }
    }
    for row in &lin.path {
        if row.value > s.tol_constraint {
            let what = disc.constraints[row.constraint].describe(disc.problem);
            note(
                row.value / s.tol_constraint,
                format!(
                    "{what} at t = {:.3} s (by {:.3e})",
                    z[layout.t_final()]
                        * ((0..row.interval).map(|k| z[layout.r(k)]).sum::<f64>()
                            + row.sigma * z[layout.r(row.interval)]),
                    row.value
                ),
            );
        }
    }
    for row in &lin.nodes {
        if row.value > s.tol_constraint {
            let what = disc.constraints[row.constraint].describe(disc.problem);
            note(
                row.value / s.tol_constraint,
                format!("{what} at node {} (by {:.3e})", row.node, row.value),
            );
        }
    }
    for (w, excess) in disc
        .problem
        .waypoints
        .iter()
        .zip(waypoint_excess(disc, sub, lin))
    {
        if excess > s.tol_constraint {
            note(
                excess / s.tol_constraint,
                format!(
                    "waypoint '{}' at node {} (missed by {:.3e} m)",
                    w.name, w.node, excess
                ),
            );
        }
    }
    worst.map(|(_, what)| what)
}

#[cfg(test)]
mod tests {
    use super::super::init;
    use super::*;

    /// The step's virtual control (iterations.csv) is the L1 norm of the defects the
    /// linearisation reports, each in its state component's scale.
    #[test]
    fn step_defect_is_the_scaled_l1_norm_of_the_defects() {
        let (problem, settings) = super::super::reference_problem();
        let disc = Discretizer::new(&problem, &settings);
        let l = disc.layout;
        let mut z = init::initial_guess(&problem, &l).z;
        // Break the dynamics everywhere: shift every node's w and a by different amounts.
        for k in 0..l.n_nodes {
            for j in 0..l.nq {
                z[l.w(k, j)] += 0.01 * (k + j) as f64;
                z[l.a(k, j)] -= 0.3 * (k * j) as f64;
            }
        }
        let scales = scales(&problem, &l, &z);
        let lin = disc.linearize(&mut disc.workspace(), &z);
        let ns = 2 * l.nq;
        let from_flow: f64 = (lin.defects.iter().enumerate())
            .map(|(i, d)| d.abs() / scales.state[i % ns])
            .sum();
        let reported = step_defect(&disc, &z, &scales);
        assert!(from_flow > 1e-2, "the fixture must break the dynamics");
        assert!(
            (reported - from_flow).abs() < 1e-12 * from_flow,
            "{reported} vs {from_flow}"
        );
    }
}
