//! The convex subproblem at a reference trajectory z̄, as a sparse SOCP for Clarabel:
//!
//! ```text
//! minimise  λ_cost T + λ_vb Σ b + w Σ ((z − z̄)/S)²
//! subject to  x_{k+1} = F(z̄) + ∇F (z − z̄)                dynamics (multiple shooting)
//!             g(z̄) + ∇g (z − z̄) ≤ b_r, b_r ≥ 0           path constraints at their worst points
//!             Δ_{g,k}(z̄) + ∇Δ (z − z̄) ≤ ε + b_{g,k}       CTCS budget per group and interval
//!             ‖p(q̄) + J (q − q̄) − p_w‖ ≤ tol_w + b_w       waypoints (second-order cones)
//!             ‖u(z̄) + ∇u (z − z̄)‖ ≤ 2 sin(θ/2) + b          orientation windows (cones), u the
//!                                                           error quaternion's vector, ×2
//!             q₀ = q_start, q̇₀ = 0, q̇_{N−1} = 0            boundary conditions
//!             box bounds on q, q̇, τ at nodes; h_min ≤ h ≤ h_max; Σ h ≤ T_max
//! ```
//!
//! The linearised dynamics need no virtual control to stay feasible: for fixed fractions r the
//! scaled dynamics are linear in (q, w, a), so their linearisation is exact there, and standing
//! still (q ≡ q_start, w = a = 0 at z̄'s r and T) satisfies them and every hard row (boxes,
//! boundary conditions, interval bounds) whatever z̄ is; every other row has a buffer. Only the
//! r-products are linearised, and the merit still charges λ_vc per unit of the defect they leave.
//! Virtual controls would be 280 variables and 280 rows on the reference problem that the
//! solution never uses.
//!
//! Most linearised path rows and node boxes belong to constraints far from their bounds (link
//! pairs tens of centimetres apart, joints and torques far from their limits). They are
//! screened out ([`Screen`]): a row is carried only while its constraint is within `screen_threshold` of its bound, and a
//! solution that would violate the linearisation of a row left out is solved again with that
//! row. The subproblem's solution is therefore the one of the full subproblem (a relaxation
//! whose optimum satisfies every dropped row is optimal for the full one), from a KKT system a
//! fraction of the size. Exact zeros are left out of A as well (a constraint on a link does not
//! involve the joints beyond it; where a CTCS integrand is zero, so is its gradient), so the
//! sparsity pattern follows the trajectory, in a deterministic row and column order.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::Vector3;

use super::ScpSettings;
use super::constraints::PathConstraint;
use super::discretize::{Cone, Discretizer, Linearization, NodeRow, PathRow, RowCoefficients};
use super::joint_vec::JointVec;
use super::layout::Layout;
use super::sparse::{Pattern, Triplets};
use crate::problem::JointLimits;

/// How far (in the row's own units) a solution may violate the linearisation of a screened-out
/// row before the row is brought back: well below every feasibility tolerance of the SCP loop.
const SCREEN_TOLERANCE: f64 = 1e-7;

/// Coefficients this small are the rounding noise of exact zeros (a point on a joint's own axis
/// does not move with it): they are left out of A, and a satisfied row with nothing else holds
/// for every step. Over any variable's range (≤ 1e3 in scaled units) they move a row by 1e-11.
const NEGLIGIBLE: f64 = 1e-14;

/// An affine expression `constant + Σ coefficient · variable`, as (constant, [(variable, coefficient)]).
type AffineTerm = (f64, Vec<(usize, f64)>);

/// Penalty and trust-region weights of one iteration.
#[derive(Clone, Copy, Debug)]
pub struct Weights {
    pub cost: f64,
    pub virtual_control: f64,
    pub buffer: f64,
    pub trust: f64,
}

/// Scales that make the solver's quantities comparable: trust-region steps and dynamics defects
/// are measured in units of these.
#[derive(Clone, Debug)]
pub struct Scales {
    /// One per entry of the trajectory vector z (0 ⇒ not in the trust region).
    pub trajectory: Vec<f64>,
    /// One per state component (q, q̇) for the dynamics defects.
    pub state: Vec<f64>,
}

/// What a subproblem solve returns.
#[derive(Clone, Debug)]
pub struct Step {
    /// The candidate trajectory.
    pub z: Vec<f64>,
    /// The linearised model's merit at the candidate (cost + penalties, no trust term).
    pub model_merit: f64,
    pub buffer: f64,
    /// ‖(z − z̄)/S‖₂.
    pub trust_step: f64,
    pub status: String,
    pub solved: bool,
    /// Clarabel iterations, summed over the solves the screening needed.
    pub iterations: u32,
}

/// A velocity limit over one interval, enforced exactly by a cone (see
/// [`Subproblem::velocity_polynomial`]).
#[derive(Clone, Copy, Debug)]
struct VelocityRow {
    interval: usize,
    joint: usize,
    /// q̇_max (> 0).
    limit: f64,
    /// +1 for the upper limit, −1 for the lower.
    side: f64,
}

/// Which path rows, node rows and node boxes the subproblem carries (true) or leaves out.
#[derive(Clone, Debug, Default)]
struct Screen {
    path: Vec<bool>,
    nodes: Vec<bool>,
    /// In [`NodeBox::all`] order.
    boxes: Vec<bool>,
}

/// One side of a node's bound on q, q̇ or τ of one joint.
#[derive(Clone, Copy, Debug)]
struct NodeBox {
    node: usize,
    joint: usize,
    quantity: BoxedQuantity,
    /// +1 for the upper bound, −1 for the lower.
    side: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum BoxedQuantity {
    Position,
    Velocity,
    Torque,
}

impl NodeBox {
    /// Every node box, node by node, joint by joint.
    fn all(l: &Layout) -> Vec<NodeBox> {
        let mut out = Vec::with_capacity(6 * l.n_nodes * l.nq);
        for node in 0..l.n_nodes {
            for joint in 0..l.nq {
                for quantity in [
                    BoxedQuantity::Position,
                    BoxedQuantity::Velocity,
                    BoxedQuantity::Torque,
                ] {
                    for side in [1.0, -1.0] {
                        out.push(NodeBox {
                            node,
                            joint,
                            quantity,
                            side,
                        });
                    }
                }
            }
        }
        out
    }

    /// The row `Σ cols ≤ rhs` at the reference z̄. |q̇| ≤ q̇_max is |w| ≤ T q̇_max (linear);
    /// |τ| ≤ τ_max is |a| ≤ T² τ_max, kept convex by the tangent T² ≥ 2T̄T − T̄² (exact at
    /// T = T̄, inside otherwise).
    fn row(&self, l: &Layout, limits: &JointLimits, z: &[f64]) -> ([(usize, f64); 2], f64) {
        let (k, j, side) = (self.node, self.joint, self.side);
        let t_ref = z[l.t_final()];
        match self.quantity {
            BoxedQuantity::Position => {
                let bound = if side > 0.0 {
                    limits.q_max[j]
                } else {
                    -limits.q_min[j]
                };
                ([(l.q(k, j), side), (l.t_final(), 0.0)], bound)
            }
            BoxedQuantity::Velocity => ([(l.w(k, j), side), (l.t_final(), -limits.qd_max[j])], 0.0),
            BoxedQuantity::Torque => {
                let tau = limits.tau_max[j];
                (
                    [(l.a(k, j), side), (l.t_final(), -2.0 * t_ref * tau)],
                    -t_ref * t_ref * tau,
                )
            }
        }
    }

    /// How far inside its bound z̄ is, in the bound's own units (rad, rad/s, N·m).
    fn value(&self, l: &Layout, limits: &JointLimits, z: &[f64]) -> f64 {
        let (cols, rhs) = self.row(l, limits, z);
        let excess = cols.iter().map(|&(c, v)| v * z[c]).sum::<f64>() - rhs;
        let t_ref = z[l.t_final()];
        match self.quantity {
            BoxedQuantity::Position => excess,
            BoxedQuantity::Velocity => excess / t_ref,
            BoxedQuantity::Torque => excess / (t_ref * t_ref),
        }
    }
}

impl Screen {
    /// Carries every row whose constraint is within `threshold` of its bound at z̄, or would
    /// be after the step `trend` (the last one taken: descents go on in much the same
    /// direction, and a row they would reach costs a second solve if it was left out).
    fn near_bounds(
        disc: &Discretizer,
        lin: &Linearization,
        boxes: &[NodeBox],
        z: &[f64],
        trend: Option<&[f64]>,
        threshold: f64,
    ) -> Self {
        let l = &disc.layout;
        let limits = &disc.problem.limits;
        let ahead = |terms: &[(usize, f64)]| -> f64 {
            trend.map_or(0.0, |dz| {
                terms.iter().map(|&(c, v)| v * dz[c]).sum::<f64>().max(0.0)
            })
        };
        let moved: Option<Vec<f64>> =
            trend.map(|dz| z.iter().zip(dz).map(|(a, d)| a + d).collect());
        Screen {
            path: (lin.path.iter())
                .map(|r| {
                    let terms = path_row_terms(disc, r);
                    r.value + ahead(&terms) > -threshold && !constant_and_held(r.value, &terms)
                })
                .collect(),
            nodes: (lin.nodes.iter())
                .map(|r| {
                    let terms = node_row_terms(l, r);
                    r.value + ahead(&terms) > -threshold && !constant_and_held(r.value, &terms)
                })
                .collect(),
            boxes: boxes
                .iter()
                .map(|b| {
                    let after = moved
                        .as_deref()
                        .map_or(f64::NEG_INFINITY, |m| b.value(l, limits, m));
                    b.value(l, limits, z).max(after) > -threshold
                })
                .collect(),
        }
    }
}

/// Builds and solves subproblems of one problem.
pub struct Subproblem {
    layout: Layout,
    /// Waypoint buffers, one per waypoint, after the trajectory.
    waypoint_base: usize,
    /// Buffers of the carried CTCS budgets, path rows and node rows, after the waypoints'.
    buffer_base: usize,
    /// The SOS multipliers t ≥ 0 of the carried velocity cones, after the buffers.
    sos_base: usize,
    n_vars: usize,
    /// Per path row: the velocity limit it stands for, if it is one.
    velocity: Vec<Option<VelocityRow>>,
    boxes: Vec<NodeBox>,
    inv_inertia: Vec<f64>,
    screen_threshold: f64,
    screen: Screen,
    /// Buffer variable of each carried CTCS budget (g·(N−1) + k) / path row / node row.
    ctcs_buffer: Vec<Option<usize>>,
    path_buffer: Vec<Option<usize>>,
    node_buffer: Vec<Option<usize>>,
    /// SOS multiplier of each carried velocity row, by path row.
    sos_variable: Vec<Option<usize>>,
    a: Triplets,
    a_pattern: Option<Pattern>,
    b: Vec<f64>,
    n_zero: usize,
    n_nonneg: usize,
    /// Cones of the carried length-bound rows (orientation windows), path rows then node rows.
    n_length_cones: usize,
    n_velocity_cones: usize,
    max_iterations: u32,
    tolerance: f64,
    epsilon: f64,
    margin: f64,
    /// The fixed starting configuration.
    start: Vec<f64>,
}

impl Subproblem {
    pub fn new(disc: &Discretizer, settings: &ScpSettings, start: &[f64]) -> Self {
        let layout = disc.layout;
        let waypoint_base = layout.n_trajectory();
        let buffer_base = waypoint_base + disc.problem.waypoints.len();
        // Velocity limits get an exact cone instead of a worst-point row (see `velocity_cone`).
        let velocity = disc
            .instances
            .iter()
            .map(|&(interval, c, _)| {
                disc.constraints[c].velocity_limit().map(|v| VelocityRow {
                    interval,
                    joint: v.joint,
                    limit: v.max,
                    side: v.side.sign(),
                })
            })
            .collect();
        Subproblem {
            layout,
            waypoint_base,
            buffer_base,
            sos_base: buffer_base,
            n_vars: buffer_base,
            velocity,
            boxes: NodeBox::all(&layout),
            inv_inertia: disc.problem.inertia.iter().map(|i| 1.0 / i).collect(),
            screen_threshold: settings.screen_threshold,
            screen: Screen::default(),
            ctcs_buffer: Vec::new(),
            path_buffer: Vec::new(),
            node_buffer: Vec::new(),
            sos_variable: Vec::new(),
            a: Triplets::default(),
            a_pattern: None,
            b: Vec::new(),
            n_zero: 0,
            n_nonneg: 0,
            n_length_cones: 0,
            n_velocity_cones: 0,
            max_iterations: settings.clarabel_max_iterations,
            tolerance: settings.clarabel_tolerance,
            epsilon: settings.ctcs_epsilon,
            margin: settings.margin_distance,
            start: start.to_vec(),
        }
    }

    /// The CTCS budget ε per interval.
    pub fn ctcs_epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The waypoint tolerance the solver aims for: a little inside the problem's.
    pub fn waypoint_target(&self, tolerance: f64) -> f64 {
        tolerance - self.margin.min(0.1 * tolerance)
    }

    /// Screens the rows at the reference z̄ and fills A and b from its linearisation.
    pub fn assemble(
        &mut self,
        disc: &Discretizer,
        z: &[f64],
        trend: Option<&[f64]>,
        lin: &Linearization,
    ) {
        self.screen = Screen::near_bounds(disc, lin, &self.boxes, z, trend, self.screen_threshold);
        self.build(disc, z, lin);
    }

    /// Numbers the variables of the carried rows, then fills A and b.
    fn build(&mut self, disc: &Discretizer, z: &[f64], lin: &Linearization) {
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
        let l = self.layout;
        let n = l.nq;
        let problem = disc.problem;
        self.a.clear();
        self.b.clear();
        // Equalities: dynamics, boundary conditions, CTCS initial values.
        for k in 0..l.n_intervals() {
            let flow = &lin.flows[k];
            for j in 0..n {
                // q_{k+1} − ∇F·z − ν = F(z̄) − ∇F·z̄
                let cols = [
                    (l.q(k, j), 1.0),
                    (l.w(k, j), flow.dq_dqd0),
                    (l.a(k, j), flow.dq_dtau0[j]),
                    (l.a(k + 1, j), flow.dq_dtau1[j]),
                    (l.r(k), flow.dq_dh[j]),
                ];
                self.dynamics_row(l.q(k + 1, j), &cols, flow.q[j], z);
            }
            for j in 0..n {
                let cols = [
                    (l.w(k, j), 1.0),
                    (l.a(k, j), flow.dqd_dtau0[j]),
                    (l.a(k + 1, j), flow.dqd_dtau1[j]),
                    (l.r(k), flow.dqd_dh[j]),
                ];
                self.dynamics_row(l.w(k + 1, j), &cols, flow.qd[j], z);
            }
        }
        for j in 0..n {
            self.row(&[(l.q(0, j), 1.0)], self.start[j]);
        }
        for j in 0..n {
            self.row(&[(l.w(0, j), 1.0)], 0.0);
            self.row(&[(l.w(l.n_nodes - 1, j), 1.0)], 0.0);
        }
        let fractions: Vec<(usize, f64)> = (0..l.n_intervals()).map(|k| (l.r(k), 1.0)).collect();
        self.row(&fractions, 1.0);
        self.n_zero = self.b.len();
        // Inequalities Ax ≤ b: carried path and node rows, CTCS increments, boxes, slacks ≥ 0.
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
            let mut cols = node_row_terms(&l, row);
            let linear_at_reference: f64 = cols.iter().map(|&(c, v)| v * z[c]).sum();
            cols.push((buffer, -1.0));
            self.row(&cols, linear_at_reference - row.value);
        }
        for (index, (delta, coefficients)) in lin.ctcs.iter().enumerate() {
            let Some(buffer) = self.ctcs_buffer[index] else {
                continue;
            };
            // Δ(z̄) + ∇Δ·(z − z̄) − b ≤ ε
            let mut cols = Vec::with_capacity(4 * n + 3);
            push_coefficients(&mut cols, &l, index % l.n_intervals(), coefficients);
            let linear: f64 = cols.iter().map(|&(c, v)| v * z[c]).sum();
            cols.push((buffer, -1.0));
            self.row(&cols, self.epsilon - delta + linear);
        }
        for i in 0..self.boxes.len() {
            if self.screen.boxes[i] {
                let (cols, rhs) = self.boxes[i].row(&l, &problem.limits, z);
                self.row(&cols, rhs);
            }
        }
        let t_ref = z[l.t_final()];
        // Interval durations h = T r within bounds, linearised at (T̄, r̄).
        let [h_min, h_max] = problem.interval_bounds();
        for k in 0..l.n_intervals() {
            let r_ref = z[l.r(k)];
            let h = [(l.r(k), t_ref), (l.t_final(), r_ref)];
            self.row(&h, h_max + t_ref * r_ref);
            self.row(&h.map(|(c, v)| (c, -v)), -h_min - t_ref * r_ref);
        }
        self.row(&[(l.t_final(), 1.0)], problem.time.max_duration);
        for v in self.waypoint_base..self.n_vars {
            self.row(&[(v, -1.0)], 0.0);
        }
        self.n_nonneg = self.b.len() - self.n_zero;
        // Waypoint cones: (tol + b_w, p̄ + J(q − q̄) − p_w) ∈ SOC.
        for (w, (waypoint, at)) in problem.waypoints.iter().zip(&lin.waypoints).enumerate() {
            self.row(
                &[(self.waypoint_base + w, -1.0)],
                self.waypoint_target(waypoint.tolerance),
            );
            for axis in 0..3 {
                let cols: Vec<(usize, f64)> = (0..n)
                    .map(|j| (l.q(waypoint.node, j), -at.jacobian[(axis, j)]))
                    .collect();
                let jq: f64 = (0..n)
                    .map(|j| at.jacobian[(axis, j)] * z[l.q(waypoint.node, j)])
                    .sum();
                self.row(&cols, at.position[axis] - jq - waypoint.position[axis]);
            }
        }
        // Length bounds kept round: (radius + b, ū + J(z − z̄)) ∈ SOC.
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

    /// The cone `(radius + b, ū + Σ terms·(z − z̄)) ∈ SOC` of a length bound; Clarabel wants
    /// s = rhs − A x.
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

    /// Velocity limit over a whole interval, exactly. With first-order-hold torque the scaled
    /// velocity w(σ) = w₀ + r I⁻¹ (a₀ σ + (a₁ − a₀) σ²/2) is a quadratic, so
    /// `p(σ) = T q̇_max − s·w(σ) = α + βσ + γσ²` (s = ±1 the side) must be ≥ 0 on [0, 1];
    /// returns α, β, γ, with the products r·a linearised at the reference.
    fn velocity_polynomial(&self, v: VelocityRow, z: &[f64]) -> [AffineTerm; 3] {
        let l = self.layout;
        let (k, j, side) = (v.interval, v.joint, v.side);
        let m = self.inv_inertia[j];
        let (w0, a0, a1, r) = (l.w(k, j), l.a(k, j), l.a(k + 1, j), l.r(k));
        let (r_ref, a0_ref, a1_ref) = (z[r], z[a0], z[a1]);
        let alpha = (0.0, vec![(l.t_final(), v.limit), (w0, -side)]);
        // β = −s m (r̄ a₀ + ā₀ (r − r̄))
        let beta = (
            side * m * a0_ref * r_ref,
            vec![(a0, -side * m * r_ref), (r, -side * m * a0_ref)],
        );
        // γ = −s m/2 (r̄ (a₁ − a₀) + (ā₁ − ā₀)(r − r̄))
        let da = a1_ref - a0_ref;
        let gamma = (
            side * 0.5 * m * da * r_ref,
            vec![
                (a1, -side * 0.5 * m * r_ref),
                (a0, side * 0.5 * m * r_ref),
                (r, -side * 0.5 * m * da),
            ],
        );
        [alpha, beta, gamma]
    }

    /// By Lukács' theorem p ≥ 0 on [0, 1] iff `p = [1 σ] X [1 σ]ᵀ + t σ(1 − σ)` with X ⪰ 0 and
    /// t ≥ 0, i.e. X₁₁ = α, 2X₁₂ = β − t, X₂₂ = γ + t: one 3-dimensional second-order cone
    /// `‖(2X₁₂, X₁₁ − X₂₂)‖ ≤ X₁₁ + X₂₂`. The buffer b relaxes α (in units of w, so a violation
    /// of q̇ costs T times as much).
    fn velocity_cone(&mut self, v: VelocityRow, t: usize, buffer: usize, z: &[f64]) {
        let [mut alpha, beta, gamma] = self.velocity_polynomial(v, z);
        alpha.1.push((buffer, 1.0));
        // s₀ = α + γ + t, s₁ = β − t, s₂ = α − γ − t; Clarabel wants s = rhs − A x.
        let combine = |parts: &[(&AffineTerm, f64)], t_coef: f64| {
            let constant: f64 = parts.iter().map(|(p, w)| p.0 * w).sum();
            let mut cols: Vec<(usize, f64)> = vec![(t, -t_coef)];
            for (p, w) in parts {
                cols.extend(p.1.iter().map(|&(v, coef)| (v, -coef * w)));
            }
            (cols, constant)
        };
        for (cols, constant) in [
            combine(&[(&alpha, 1.0), (&gamma, 1.0)], 1.0),
            combine(&[(&beta, 1.0)], -1.0),
            combine(&[(&alpha, 1.0), (&gamma, -1.0)], -1.0),
        ] {
            self.row(&cols, constant);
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
    fn row(&mut self, entries: &[(usize, f64)], rhs: f64) {
        let r = self.b.len();
        for &(c, v) in entries {
            if v.abs() > NEGLIGIBLE {
                self.a.push(r, c, v);
            }
        }
        self.b.push(rhs);
    }

    /// Brings back every screened-out row whose linearisation `x` violates; true if any.
    fn carry_violated(
        &mut self,
        disc: &Discretizer,
        z: &[f64],
        lin: &Linearization,
        x: &[f64],
    ) -> bool {
        let change =
            |terms: &[(usize, f64)]| -> f64 { terms.iter().map(|&(c, v)| v * (x[c] - z[c])).sum() };
        let cone_excess = |terms: [Vec<(usize, f64)>; 3], u: &Vector3<f64>, radius: f64| {
            Vector3::from_fn(|i, _| u[i] + change(&terms[i])).norm() - radius
        };
        let mut added = false;
        for (r, row) in lin.path.iter().enumerate() {
            if self.screen.path[r] {
                continue;
            }
            let violated = match self.velocity[r] {
                Some(v) => {
                    let [alpha, beta, gamma] =
                        self.velocity_polynomial(v, z).map(|(constant, terms)| {
                            constant + terms.iter().map(|&(c, v)| v * x[c]).sum::<f64>()
                        });
                    minimum_on_unit_interval(alpha, beta, gamma) < -SCREEN_TOLERANCE
                }
                None => match &row.cone {
                    Some(cone) => {
                        let terms = path_cone_terms(&self.layout, row.interval, cone);
                        cone_excess(terms, &cone.u, cone.radius) > SCREEN_TOLERANCE
                    }
                    None => row.value + change(&path_row_terms(disc, row)) > SCREEN_TOLERANCE,
                },
            };
            if violated {
                self.screen.path[r] = true;
                added = true;
            }
        }
        for (r, row) in lin.nodes.iter().enumerate() {
            if self.screen.nodes[r] {
                continue;
            }
            let excess = match &row.cone {
                Some(cone) => {
                    let terms = node_cone_terms(&self.layout, row.node, cone);
                    cone_excess(terms, &cone.u, cone.radius)
                }
                None => row.value + change(&node_row_terms(&self.layout, row)),
            };
            if excess > SCREEN_TOLERANCE {
                self.screen.nodes[r] = true;
                added = true;
            }
        }
        for (i, node_box) in self.boxes.iter().enumerate() {
            let (cols, rhs) = node_box.row(&self.layout, &disc.problem.limits, z);
            if !self.screen.boxes[i]
                && cols.iter().map(|&(c, v)| v * x[c]).sum::<f64>() - rhs > SCREEN_TOLERANCE
            {
                self.screen.boxes[i] = true;
                added = true;
            }
        }
        added
    }

    /// Solves the assembled subproblem around z̄, bringing back screened-out rows the solution
    /// violates until it violates none.
    pub fn solve(
        &mut self,
        disc: &Discretizer,
        z: &[f64],
        lin: &Linearization,
        scales: &Scales,
        weights: &Weights,
    ) -> Step {
        let mut iterations = 0;
        loop {
            let solved = self.solve_carried(z, scales, weights);
            iterations += solved.iterations;
            let Some(x) = solved.x else {
                return Step {
                    z: z.to_vec(),
                    model_merit: f64::INFINITY,
                    buffer: 0.0,
                    trust_step: 0.0,
                    status: solved.status,
                    solved: false,
                    iterations,
                };
            };
            if self.carry_violated(disc, z, lin, &x) {
                self.build(disc, z, lin);
                continue;
            }
            return self.step(z, &x, scales, weights, solved.status, iterations);
        }
    }

    /// One Clarabel solve of the rows carried now.
    fn solve_carried(&mut self, z: &[f64], scales: &Scales, weights: &Weights) -> Solved {
        let l = self.layout;
        let n_rows = self.b.len();
        if self.a_pattern.as_ref().is_none_or(|p| !p.matches(&self.a)) {
            self.a_pattern = Some(Pattern::new(n_rows, self.n_vars, &self.a));
        }
        let a = match &self.a_pattern {
            Some(p) => p.matrix(&self.a),
            None => CscMatrix::zeros((n_rows, self.n_vars)),
        };
        // Objective ½xᵀPx + cᵀx: trust region w Σ ((z − z̄)/S)² and the linear costs.
        let mut p_diag = vec![0.0; self.n_vars];
        let mut c = vec![0.0; self.n_vars];
        for (i, &s) in scales.trajectory.iter().enumerate() {
            if s > 0.0 {
                let w = weights.trust / (s * s);
                p_diag[i] = 2.0 * w;
                c[i] = -2.0 * w * z[i];
            }
        }
        c[l.t_final()] += weights.cost;
        for v in c.iter_mut().take(self.sos_base).skip(self.waypoint_base) {
            *v = weights.buffer;
        }
        let p = diagonal(&p_diag);
        let mut cones = vec![
            SupportedConeT::ZeroConeT(self.n_zero),
            SupportedConeT::NonnegativeConeT(self.n_nonneg),
        ];
        cones.extend(std::iter::repeat_n(
            SupportedConeT::SecondOrderConeT(4),
            self.buffer_base - self.waypoint_base,
        ));
        cones.extend(std::iter::repeat_n(
            SupportedConeT::SecondOrderConeT(4),
            self.n_length_cones,
        ));
        cones.extend(std::iter::repeat_n(
            SupportedConeT::SecondOrderConeT(3),
            self.n_velocity_cones,
        ));
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(self.max_iterations)
            .presolve_enable(false)
            .tol_gap_abs(self.tolerance)
            .tol_gap_rel(self.tolerance)
            .tol_feas(self.tolerance)
            // Refinement doubled the time per solve without changing a single SCP step here.
            .iterative_refinement_enable(false)
            .build();
        let failed = |status: &str| Solved {
            x: None,
            status: status.to_string(),
            iterations: 0,
        };
        let Ok(settings) = settings else {
            return failed("bad settings");
        };
        let Ok(mut solver) = DefaultSolver::new(&p, &c, &a, &self.b, &cones, settings) else {
            return failed("rejected data");
        };
        solver.solve();
        let solution = &solver.solution;
        let solved = matches!(
            solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        );
        Solved {
            x: solved.then(|| solution.x.clone()),
            status: format!("{:?}", solution.status),
            iterations: solution.iterations,
        }
    }

    /// The step to the solution `x` of the subproblem around `z`.
    fn step(
        &self,
        z: &[f64],
        x: &[f64],
        scales: &Scales,
        weights: &Weights,
        status: String,
        iterations: u32,
    ) -> Step {
        let l = self.layout;
        let candidate = x[..l.n_trajectory()].to_vec();
        let buffer: f64 = x[self.waypoint_base..self.sos_base]
            .iter()
            .map(|b| b.max(0.0))
            .sum();
        let cost = candidate[l.t_final()];
        let trust_step = scales
            .trajectory
            .iter()
            .enumerate()
            .filter(|(_, s)| **s > 0.0)
            .map(|(i, s)| ((candidate[i] - z[i]) / s).powi(2))
            .sum::<f64>()
            .sqrt();
        Step {
            model_merit: weights.cost * cost + weights.buffer * buffer,
            z: candidate,
            buffer,
            trust_step,
            status,
            solved: true,
            iterations,
        }
    }
}

/// One Clarabel solve: the primal solution if it solved.
struct Solved {
    x: Option<Vec<f64>>,
    status: String,
    iterations: u32,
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

/// Whether a row's linearisation `value + Σ terms·δz` is satisfied whatever the step.
fn constant_and_held(value: f64, terms: &[(usize, f64)]) -> bool {
    value <= 0.0 && terms.iter().all(|&(_, v)| v.abs() <= NEGLIGIBLE)
}

/// min over σ ∈ [0, 1] of α + βσ + γσ².
fn minimum_on_unit_interval(alpha: f64, beta: f64, gamma: f64) -> f64 {
    let ends = alpha.min(alpha + beta + gamma);
    let vertex = -beta / (2.0 * gamma);
    if gamma > 0.0 && vertex > 0.0 && vertex < 1.0 {
        ends.min(alpha + 0.5 * beta * vertex)
    } else {
        ends
    }
}

/// The linearisation `∂g/∂x` of a path row on its interval's variables.
fn path_row_terms(disc: &Discretizer, row: &PathRow) -> Vec<(usize, f64)> {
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
fn node_row_terms(l: &Layout, row: &NodeRow) -> Vec<(usize, f64)> {
    let mut cols = Vec::with_capacity(2 * l.nq + 2);
    for j in 0..l.nq {
        cols.push((l.q(row.node, j), row.grad_q[j]));
        cols.push((l.w(row.node, j), row.grad_w[j]));
    }
    cols.push((l.t_final(), row.grad_t));
    cols
}

/// The linearisation of a path row's cone vector, by component, on interval k's variables.
fn path_cone_terms(l: &Layout, k: usize, cone: &Cone<RowCoefficients>) -> [Vec<(usize, f64)>; 3] {
    cone.coefficients.each_ref().map(|c| {
        let mut cols = Vec::with_capacity(4 * l.nq + 2);
        push_coefficients(&mut cols, l, k, c);
        cols
    })
}

/// The linearisation of a node row's cone vector, by component, on the node's q.
fn node_cone_terms(l: &Layout, node: usize, cone: &Cone<JointVec>) -> [Vec<(usize, f64)>; 3] {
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

/// The diagonal P as an upper-triangular CSC matrix.
fn diagonal(values: &[f64]) -> CscMatrix<f64> {
    let n = values.len();
    CscMatrix::new(n, n, (0..=n).collect(), (0..n).collect(), values.to_vec())
}

#[cfg(test)]
mod tests {
    //! The screened subproblem against the full one, on the reference problem at its initial
    //! guess (where many rows are violated or close), after one step, and for weak motors.

    use super::*;
    use crate::problem::Problem;

    /// The step from z with rows screened at `threshold`, and the rows of its last solve.
    fn step_at(
        problem: &Problem,
        settings: &ScpSettings,
        z: &[f64],
        trend: Option<&[f64]>,
        threshold: f64,
    ) -> (Step, usize) {
        // Clarabel's own tolerance, so that screened and full solves agree far below the
        // differences a wrongly screened row makes.
        let settings = ScpSettings {
            screen_threshold: threshold,
            clarabel_tolerance: 1e-8,
            ..settings.clone()
        };
        let disc = Discretizer::new(problem, &settings);
        let lin = disc.linearize(&mut disc.workspace(), z);
        let start: Vec<f64> = z[disc.layout.node(0)][..disc.layout.nq].to_vec();
        let mut sub = Subproblem::new(&disc, &settings, &start);
        let scales = super::super::scales(problem, &disc.layout, z);
        let weights = Weights {
            cost: settings.lam_cost,
            virtual_control: settings.lam_vc,
            buffer: settings.lam_vb,
            trust: settings.trust_weight,
        };
        sub.assemble(&disc, z, trend, &lin);
        let step = sub.solve(&disc, z, &lin, &scales, &weights);
        assert!(step.solved, "{}", step.status);
        (step, sub.b.len())
    }

    #[test]
    fn screening_changes_the_size_not_the_solution() {
        let (problem, settings) = super::super::reference_problem();
        let disc = Discretizer::new(&problem, &settings);
        let guess = super::super::init::initial_guess(&problem, &disc.layout);
        let (stepped, _) = step_at(
            &problem,
            &settings,
            &guess.z,
            None,
            settings.screen_threshold,
        );
        let trend: Vec<f64> = stepped.z.iter().zip(&guess.z).map(|(a, b)| a - b).collect();
        // The same guess for motors a hundredth as strong: its torques are then past their limits,
        // so the torque boxes bind.
        let mut weak = problem.clone();
        weak.limits.tau_max.iter_mut().for_each(|t| *t *= 0.01);
        // From the guess, from its first step (other rows near; with and without looking ahead
        // along that step), and the weak motors.
        for (problem, z, trend) in [
            (&problem, guess.z.clone(), None),
            (&problem, stepped.z.clone(), None),
            (&problem, stepped.z.clone(), Some(&trend[..])),
            (&weak, guess.z.clone(), None),
        ] {
            let (full, full_rows) = step_at(problem, &settings, &z, None, 1e9);
            // The default screen, only the violated rows, and none at first: then every row that
            // binds has to be brought back by the check.
            for threshold in [settings.screen_threshold, 0.0, -1e9] {
                let (screened, rows) = step_at(problem, &settings, &z, trend, threshold);
                assert!(rows < full_rows / 2, "{rows} of {full_rows} rows carried");
                // In the trust region's units (a = T² τ is in the hundreds). Clarabel's 1e-8 gap
                // leaves directions the trust term barely curves known to ~1e-5; a binding row
                // left out moves the step by 1e-2 and more (by 1 for the weak motors).
                let scales = super::super::scales(problem, &disc.layout, &z);
                let worst = (screened.z.iter().zip(&full.z).zip(&scales.trajectory))
                    .map(|((a, b), s)| (a - b).abs() / s.max(1.0))
                    .fold(0.0, f64::max);
                assert!(
                    worst < 1e-4,
                    "threshold {threshold}: z differs by {worst:.2e}"
                );
                // The full problem's hundreds of extra buffers each sit a solver tolerance above 0.
                let merit = (screened.model_merit - full.model_merit).abs();
                assert!(
                    merit < 1e-4 * full.model_merit,
                    "model merit differs by {merit:.2e}"
                );
            }
        }
    }

    /// Without virtual controls the linearised dynamics are hard rows: the subproblem must still
    /// solve from a reference that follows no dynamics at all, with torques past their boxes.
    #[test]
    fn the_subproblem_is_feasible_from_any_reference() {
        let (problem, settings) = super::super::reference_problem();
        let disc = Discretizer::new(&problem, &settings);
        let l = disc.layout;
        let mut z = super::super::init::initial_guess(&problem, &l).z;
        // A fixed pseudo-random scramble of every node's q, w and a (node 0's q is the start).
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut noise = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let t = z[l.t_final()];
        for k in 0..l.n_nodes {
            for j in 0..l.nq {
                if k > 0 {
                    z[l.q(k, j)] += 0.5 * noise();
                }
                z[l.w(k, j)] += 4.0 * t * noise();
                z[l.a(k, j)] += 300.0 * t * t * noise();
            }
        }
        let lin = disc.linearize(&mut disc.workspace(), &z);
        let defect = lin.defects.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
        assert!(
            defect > 0.1,
            "the scramble left defects of only {defect:.2e}"
        );
        let (step, _) = step_at(&problem, &settings, &z, None, settings.screen_threshold);
        assert!(step.solved, "{}", step.status);
    }

    #[test]
    fn the_velocity_polynomial_minimum_is_found_inside_and_at_the_ends() {
        assert_eq!(minimum_on_unit_interval(1.0, -4.0, 4.0), 0.0);
        assert_eq!(minimum_on_unit_interval(1.0, 1.0, 1.0), 1.0);
        assert_eq!(minimum_on_unit_interval(1.0, -3.0, 1.0), -1.0);
        assert_eq!(minimum_on_unit_interval(2.0, 1.0, -4.0), -1.0);
    }
}
