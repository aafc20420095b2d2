//! Variable numbering and row assembly: A and b of `A x + s = b`, `s ∈ K`, in a fixed order.
//! Equalities first (dynamics, boundary conditions, Σ r = 1), then the inequalities `A x ≤ b`
//! (carried path and node rows, CTCS budgets, node boxes, interval durations, buffers ≥ 0),
//! then the second-order cones (waypoints, length bounds, velocity limits). The variables are
//! the trajectory z, one buffer per waypoint and per carried row, and the velocity cones' SOS
//! multipliers.

use super::super::discretize::{
    Cone, Discretizer, Linearization, NodeRow, PathRow, RowCoefficients,
};
use super::super::joint_vec::JointVec;
use super::super::layout::Layout;
use super::Subproblem;
use crate::scp::constraints::PathConstraint;

/// Coefficients this small are the rounding noise of exact zeros (a point on a joint's own axis
/// does not move with it): they are left out of A, and a satisfied row with nothing else holds
/// for every step. Over any variable's range (≤ 1e3 in scaled units) they move a row by 1e-11.
pub(super) const NEGLIGIBLE: f64 = 1e-14;

impl Subproblem {
    /// Numbers the variables of the carried rows, then fills A and b.
    pub(super) fn build(&mut self, disc: &Discretizer, z: &[f64], lin: &Linearization) {
        let mut next = self.buffer_base;
        // A budget whose linearisation is constant (no violation on the interval, so neither
        // value nor gradient) holds for every step.
        let ctcs: Vec<bool> = (lin.ctcs.iter())
            .map(|(delta, c)| *delta > self.epsilon || c.any_nonzero())
            .collect();
        self.ctcs_buffer = number(&ctcs, &mut next);
        self.path_buffer = number(&self.screen.path, &mut next);
        self.node_buffer = number(&self.screen.nodes, &mut next);
        self.sos_base = next;
        let cones: Vec<bool> = (self.velocity.iter().zip(&self.screen.path))
            .map(|(v, &carried)| v.is_some() && carried)
            .collect();
        self.sos_variable = number(&cones, &mut next);
        self.n_vars = next;
        self.fill(disc, z, lin);
    }

    fn fill(&mut self, disc: &Discretizer, z: &[f64], lin: &Linearization) {
        self.a.clear();
        self.b.clear();
        self.dynamics_rows(z, lin);
        self.boundary_rows();
        self.n_zero = self.b.len();
        self.path_and_node_rows(disc, z, lin);
        self.ctcs_rows(z, lin);
        for i in 0..self.boxes.len() {
            if self.screen.boxes[i] {
                let (cols, rhs) = self.boxes[i].row(&self.layout, &disc.problem.limits, z);
                self.row(&cols, rhs);
            }
        }
        self.duration_rows(disc, z);
        for v in self.waypoint_base..self.n_vars {
            self.row(&[(v, -1.0)], 0.0);
        }
        self.n_nonneg = self.b.len() - self.n_zero;
        self.waypoint_cones(disc, z, lin);
        self.length_cones(z, lin);
        self.velocity_cones(z);
    }

    /// The linearised flow of every interval, q then q̇ per joint.
    fn dynamics_rows(&mut self, z: &[f64], lin: &Linearization) {
        let l = self.layout;
        let n = l.nq;
        for k in 0..l.n_intervals() {
            let flow = &lin.flows[k];
            for j in 0..n {
                // q_{k+1} − ∇F·z − ν = F(z̄) − ∇F·z̄
                let cols = [
                    (l.q(k, j), 1.0),
                    (l.w(k, j), flow.dq_dqd0),
                    (l.a(k, j), flow.dq_da0[j]),
                    (l.a(k + 1, j), flow.dq_da1[j]),
                    (l.r(k), flow.dq_dh[j]),
                ];
                self.dynamics_row(l.q(k + 1, j), &cols, flow.q[j], z);
            }
            for j in 0..n {
                let cols = [
                    (l.w(k, j), 1.0),
                    (l.a(k, j), flow.dqd_da0[j]),
                    (l.a(k + 1, j), flow.dqd_da1[j]),
                    (l.r(k), flow.dqd_dh[j]),
                ];
                self.dynamics_row(l.w(k + 1, j), &cols, flow.qd[j], z);
            }
        }
    }

    /// q₀ = q_start, q̇₀ = q̇_{N−1} = 0, Σ r = 1.
    fn boundary_rows(&mut self) {
        let l = self.layout;
        for j in 0..l.nq {
            self.row(&[(l.q(0, j), 1.0)], self.start[j]);
        }
        for j in 0..l.nq {
            self.row(&[(l.w(0, j), 1.0)], 0.0);
            self.row(&[(l.w(l.n_nodes - 1, j), 1.0)], 0.0);
        }
        let fractions: Vec<(usize, f64)> = (0..l.n_intervals()).map(|k| (l.r(k), 1.0)).collect();
        self.row(&fractions, 1.0);
    }

    /// `g(z̄) + ∇g (z − z̄) − b ≤ 0` for the carried scalar path and node rows (velocity limits
    /// and length bounds are cones instead).
    fn path_and_node_rows(&mut self, disc: &Discretizer, z: &[f64], lin: &Linearization) {
        for (r, row) in lin.path.iter().enumerate() {
            let Some(buffer) = self.path_buffer[r] else {
                continue;
            };
            if self.velocity[r].is_some() || row.cone.is_some() {
                continue;
            }
            let mut cols = path_row_terms(disc, row);
            let linear_at_reference: f64 = cols.iter().map(|&(c, v)| v * z[c]).sum();
            cols.push((buffer, -1.0));
            self.row(&cols, linear_at_reference - row.value);
        }
        for (r, row) in lin.nodes.iter().enumerate() {
            let Some(buffer) = self.node_buffer[r].filter(|_| row.cone.is_none()) else {
                continue;
            };
            let mut cols = node_row_terms(&self.layout, row);
            let linear_at_reference: f64 = cols.iter().map(|&(c, v)| v * z[c]).sum();
            cols.push((buffer, -1.0));
            self.row(&cols, linear_at_reference - row.value);
        }
    }

    /// `Δ(z̄) + ∇Δ·(z − z̄) − b ≤ ε` for the carried CTCS budgets.
    fn ctcs_rows(&mut self, z: &[f64], lin: &Linearization) {
        let l = self.layout;
        for (index, (delta, coefficients)) in lin.ctcs.iter().enumerate() {
            let Some(buffer) = self.ctcs_buffer[index] else {
                continue;
            };
            let mut cols = Vec::with_capacity(4 * l.nq + 3);
            push_coefficients(&mut cols, &l, index % l.n_intervals(), coefficients);
            let linear: f64 = cols.iter().map(|&(c, v)| v * z[c]).sum();
            cols.push((buffer, -1.0));
            self.row(&cols, self.epsilon - delta + linear);
        }
    }

    /// Interval durations h = T r within bounds, linearised at (T̄, r̄), and T ≤ T_max.
    fn duration_rows(&mut self, disc: &Discretizer, z: &[f64]) {
        let l = self.layout;
        let problem = disc.problem;
        let t_ref = z[l.t_final()];
        let [h_min, h_max] = problem.interval_bounds();
        for k in 0..l.n_intervals() {
            let r_ref = z[l.r(k)];
            let h = [(l.r(k), t_ref), (l.t_final(), r_ref)];
            self.row(&h, h_max + t_ref * r_ref);
            self.row(&h.map(|(c, v)| (c, -v)), -h_min - t_ref * r_ref);
        }
        self.row(&[(l.t_final(), 1.0)], problem.time.max_duration);
    }

    /// Waypoint cones: (tol + b_w, p̄ + J(q − q̄) − p_w) ∈ SOC.
    fn waypoint_cones(&mut self, disc: &Discretizer, z: &[f64], lin: &Linearization) {
        let l = self.layout;
        let waypoints = &disc.problem.waypoints;
        for (w, (waypoint, at)) in waypoints.iter().zip(&lin.waypoints).enumerate() {
            self.row(
                &[(self.waypoint_base + w, -1.0)],
                self.waypoint_target(waypoint.tolerance),
            );
            for axis in 0..3 {
                let cols: Vec<(usize, f64)> = (0..l.nq)
                    .map(|j| (l.q(waypoint.node, j), -at.jacobian[(axis, j)]))
                    .collect();
                let jq: f64 = (0..l.nq)
                    .map(|j| at.jacobian[(axis, j)] * z[l.q(waypoint.node, j)])
                    .sum();
                self.row(&cols, at.position[axis] - jq - waypoint.position[axis]);
            }
        }
    }

    /// Length bounds kept round: (radius + b, ū + J(z − z̄)) ∈ SOC, path rows then node rows.
    fn length_cones(&mut self, z: &[f64], lin: &Linearization) {
        let l = self.layout;
        self.n_length_cones = 0;
        for (r, row) in lin.path.iter().enumerate() {
            if let (Some(cone), Some(buffer)) = (&row.cone, self.path_buffer[r]) {
                self.cone_rows(&path_cone_terms(&l, row.interval, cone), cone, buffer, z);
                self.n_length_cones += 1;
            }
        }
        for (r, row) in lin.nodes.iter().enumerate() {
            if let (Some(cone), Some(buffer)) = (&row.cone, self.node_buffer[r]) {
                self.cone_rows(&node_cone_terms(&l, row.node, cone), cone, buffer, z);
                self.n_length_cones += 1;
            }
        }
    }

    /// The velocity cones of the carried velocity-limit rows.
    fn velocity_cones(&mut self, z: &[f64]) {
        self.n_velocity_cones = 0;
        for r in 0..self.velocity.len() {
            if let (Some(velocity), Some(t), Some(buffer)) =
                (self.velocity[r], self.sos_variable[r], self.path_buffer[r])
            {
                self.velocity_cone(velocity, t, buffer, z);
                self.n_velocity_cones += 1;
            }
        }
    }

    /// The cone `(radius + b, ū + Σ terms·(z − z̄)) ∈ SOC` of a length bound, as s = rhs − A x.
    fn cone_rows<C>(
        &mut self,
        terms: &[Vec<(usize, f64)>; 3],
        cone: &Cone<C>,
        buffer: usize,
        z: &[f64],
    ) {
        self.row(&[(buffer, -1.0)], cone.radius);
        for (i, terms) in terms.iter().enumerate() {
            let linear: f64 = terms.iter().map(|&(c, v)| v * z[c]).sum();
            let cols: Vec<(usize, f64)> = terms.iter().map(|&(c, v)| (c, -v)).collect();
            self.row(&cols, cone.u[i] - linear);
        }
    }

    /// `x_next − Σ cols = flow − Σ cols·z̄`: one state component of one interval's flow.
    fn dynamics_row(&mut self, next: usize, cols: &[(usize, f64)], flow: f64, z: &[f64]) {
        let linear: f64 = cols.iter().map(|&(c, v)| v * z[c]).sum();
        let mut entries: Vec<(usize, f64)> = cols.iter().map(|&(c, v)| (c, -v)).collect();
        entries.push((next, 1.0));
        self.row(&entries, flow - linear);
    }

    /// Appends the row `Σ entries ≤ rhs` (or `=`, by its cone), without its zero entries.
    pub(super) fn row(&mut self, entries: &[(usize, f64)], rhs: f64) {
        let r = self.b.len();
        for &(c, v) in entries {
            if v.abs() > NEGLIGIBLE {
                self.a.push(r, c, v);
            }
        }
        self.b.push(rhs);
    }
}

/// Consecutive variable indices from `next` on for the carried entries.
fn number(carried: &[bool], next: &mut usize) -> Vec<Option<usize>> {
    carried
        .iter()
        .map(|&c| {
            c.then(|| {
                *next += 1;
                *next - 1
            })
        })
        .collect()
}

/// The linearisation `∂g/∂x` of a path row on its interval's variables.
pub(super) fn path_row_terms(disc: &Discretizer, row: &PathRow) -> Vec<(usize, f64)> {
    let l = &disc.layout;
    match disc.constraints[row.constraint].single_joint() {
        Some(j) => single_joint_coefficients(l, row.interval, j, &row.coefficients).to_vec(),
        None => {
            let mut cols = Vec::with_capacity(4 * l.nq + 3);
            push_coefficients(&mut cols, l, row.interval, &row.coefficients);
            cols
        }
    }
}

/// The linearisation of a node row on its node's q, w and the final time.
pub(super) fn node_row_terms(l: &Layout, row: &NodeRow) -> Vec<(usize, f64)> {
    let mut cols = Vec::with_capacity(2 * l.nq + 2);
    for j in 0..l.nq {
        cols.push((l.q(row.node, j), row.grad_q[j]));
        cols.push((l.w(row.node, j), row.grad_w[j]));
    }
    // Only torque limits read the node's control.
    for (j, g) in row.grad_a.iter().enumerate() {
        if *g != 0.0 {
            cols.push((l.a(row.node, j), *g));
        }
    }
    cols.push((l.t_final(), row.grad_t));
    cols
}

/// The linearisation of a path row's cone vector, by component, on interval k's variables.
pub(super) fn path_cone_terms(
    l: &Layout,
    k: usize,
    cone: &Cone<RowCoefficients>,
) -> [Vec<(usize, f64)>; 3] {
    cone.coefficients.each_ref().map(|c| {
        let mut cols = Vec::with_capacity(4 * l.nq + 2);
        push_coefficients(&mut cols, l, k, c);
        cols
    })
}

/// The linearisation of a node row's cone vector, by component, on the node's q.
pub(super) fn node_cone_terms(
    l: &Layout,
    node: usize,
    cone: &Cone<JointVec>,
) -> [Vec<(usize, f64)>; 3] {
    cone.coefficients
        .each_ref()
        .map(|c| (0..l.nq).map(|j| (l.q(node, j), c[j])).collect())
}

/// The entries of a full row on interval k's variables.
fn push_coefficients(cols: &mut Vec<(usize, f64)>, l: &Layout, k: usize, c: &RowCoefficients) {
    for j in 0..l.nq {
        cols.push((l.q(k, j), c.q0[j]));
        cols.push((l.w(k, j), c.w0[j]));
        cols.push((l.a(k, j), c.a0[j]));
        cols.push((l.a(k + 1, j), c.a1[j]));
    }
    cols.push((l.r(k), c.r));
    cols.push((l.t_final(), c.t));
}

/// The entries of a row that involves joint j only (joint and velocity limits).
fn single_joint_coefficients(
    l: &Layout,
    k: usize,
    j: usize,
    c: &RowCoefficients,
) -> [(usize, f64); 6] {
    [
        (l.q(k, j), c.q0[j]),
        (l.w(k, j), c.w0[j]),
        (l.a(k, j), c.a0[j]),
        (l.a(k + 1, j), c.a1[j]),
        (l.r(k), c.r),
        (l.t_final(), c.t),
    ]
}
