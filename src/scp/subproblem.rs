//! The convex subproblem at a reference trajectory z̄, as a sparse SOCP for Clarabel:
//!
//! ```text
//! minimise  λ_cost Σ h_k + λ_vc Σ |ν|/S + λ_vb Σ b + w Σ ((z − z̄)/S)²
//! subject to  x_{k+1} = F(z̄) + ∇F (z − z̄) + ν           dynamics (multiple shooting), ν = ν⁺ − ν⁻
//!             g(z̄) + ∇g (z − z̄) ≤ b_r, b_r ≥ 0           path constraints at their worst points
//!             y_{g,k+1} = y_{g,k} + Δ(z̄) + ∇Δ (z − z̄)      CTCS integrators, y_{g,0} = 0
//!             y_{g,k+1} − y_{g,k} ≤ ε + b_{g,k}, b ≥ 0      CTCS budget per interval
//!             ‖p(q̄) + J (q − q̄) − p_w‖ ≤ tol_w + b_w       waypoints (second-order cones)
//!             q₀ = q_start, q̇₀ = 0, q̇_{N−1} = 0            boundary conditions
//!             box bounds on q, q̇, τ at nodes; h_min ≤ h ≤ h_max; Σ h ≤ T_max
//! ```
//!
//! Rows and columns come in the same order every iteration, so the sparsity pattern is fixed.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::ScpSettings;
use super::constraints::PathConstraint;
use super::discretize::{Discretizer, Linearization, RowCoefficients};
use super::layout::Layout;
use super::sparse::{Pattern, Triplets};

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
    pub virtual_control: f64,
    pub buffer: f64,
    /// ‖(z − z̄)/S‖₂.
    pub trust_step: f64,
    pub status: String,
    pub solved: bool,
    pub iterations: u32,
}

/// Builds and solves subproblems of one problem; keeps the fixed sparsity pattern.
pub struct Subproblem {
    layout: Layout,
    n_vars: usize,
    vc_base: usize,
    buffer_base: usize,
    ctcs_base: usize,
    waypoint_base: usize,
    /// First of the SOS multipliers t ≥ 0, one per velocity row.
    sos_base: usize,
    /// Velocity rows: (path row index, interval, joint, limit, side +1 upper / −1 lower).
    velocity_rows: Vec<(usize, usize, usize, f64, f64)>,
    inv_inertia: Vec<f64>,
    a: Triplets,
    a_pattern: Option<Pattern>,
    b: Vec<f64>,
    n_zero: usize,
    n_nonneg: usize,
    max_iterations: u32,
    epsilon: f64,
    margin: f64,
    /// The fixed starting configuration.
    start: Vec<f64>,
}

impl Subproblem {
    pub fn new(disc: &Discretizer, settings: &ScpSettings, start: &[f64]) -> Self {
        let layout = disc.layout;
        let vc_base = layout.n_trajectory();
        let buffer_base = vc_base + 2 * layout.n_intervals() * 2 * layout.nq;
        let ctcs_base = buffer_base + disc.instances.len() + disc.node_instances.len();
        let waypoint_base = ctcs_base + layout.n_groups * layout.n_intervals();
        let sos_base = waypoint_base + disc.problem.waypoints.len();
        // Velocity limits get an exact cone instead of a worst-point row (see `velocity_cone`).
        let velocity_rows: Vec<(usize, usize, usize, f64, f64)> = disc
            .instances
            .iter()
            .enumerate()
            .filter_map(|(r, &(k, c, _))| match disc.constraints[c] {
                PathConstraint::VelocityUpper { joint, bound } => Some((r, k, joint, bound, 1.0)),
                PathConstraint::VelocityLower { joint, bound } => Some((r, k, joint, -bound, -1.0)),
                _ => None,
            })
            .collect();
        Subproblem {
            layout,
            n_vars: sos_base + velocity_rows.len(),
            sos_base,
            velocity_rows,
            vc_base,
            buffer_base,
            ctcs_base,
            waypoint_base,
            a: Triplets::default(),
            a_pattern: None,
            b: Vec::new(),
            n_zero: 0,
            n_nonneg: 0,
            max_iterations: settings.clarabel_max_iterations,
            epsilon: settings.ctcs_epsilon,
            margin: settings.margin_distance,
            start: start.to_vec(),
            inv_inertia: disc.problem.inertia.iter().map(|i| 1.0 / i).collect(),
        }
    }

    fn layout_waypoints(&self) -> usize {
        self.sos_base - self.waypoint_base
    }

    /// The CTCS budget ε per interval.
    pub fn ctcs_epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The waypoint tolerance the solver aims for: a little inside the problem's.
    pub fn waypoint_target(&self, tolerance: f64) -> f64 {
        tolerance - self.margin.min(0.1 * tolerance)
    }

    /// Fills A and b for the reference z̄ and its linearisation.
    pub fn assemble(&mut self, disc: &Discretizer, z: &[f64], lin: &Linearization) {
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
                self.dynamics_row(k, j, l.q(k + 1, j), &cols, flow.q[j], z);
            }
            for j in 0..n {
                let cols = [
                    (l.w(k, j), 1.0),
                    (l.a(k, j), flow.dqd_dtau0[j]),
                    (l.a(k + 1, j), flow.dqd_dtau1[j]),
                    (l.r(k), flow.dqd_dh[j]),
                ];
                self.dynamics_row(k, n + j, l.w(k + 1, j), &cols, flow.qd[j], z);
            }
            for g in 0..l.n_groups {
                let (delta, coefficients) = &lin.ctcs[g * l.n_intervals() + k];
                // y_{k+1} − y_k − ∇Δ·z = Δ(z̄) − ∇Δ·z̄ (exact integral: no virtual control)
                let mut cols = Vec::with_capacity(4 * n + 3);
                push_coefficients(&mut cols, &l, k, coefficients);
                let linear: f64 = cols.iter().map(|&(c, v)| v * z[c]).sum();
                for entry in &mut cols {
                    entry.1 = -entry.1;
                }
                cols.push((l.y(g, k + 1), 1.0));
                cols.push((l.y(g, k), -1.0));
                self.row(&cols, delta - linear);
            }
        }
        for j in 0..n {
            self.row(&[(l.q(0, j), 1.0)], self.start[j]);
        }
        for j in 0..n {
            self.row(&[(l.w(0, j), 1.0)], 0.0);
            self.row(&[(l.w(l.n_nodes - 1, j), 1.0)], 0.0);
        }
        for g in 0..l.n_groups {
            self.row(&[(l.y(g, 0), 1.0)], 0.0);
        }
        let fractions: Vec<(usize, f64)> = (0..l.n_intervals()).map(|k| (l.r(k), 1.0)).collect();
        self.row(&fractions, 1.0);
        self.n_zero = self.b.len();
        // Inequalities Ax ≤ b: path rows, CTCS increments, boxes, non-negative slacks.
        for (r, row) in lin.path.iter().enumerate() {
            if matches!(
                disc.constraints[row.constraint],
                PathConstraint::VelocityUpper { .. } | PathConstraint::VelocityLower { .. }
            ) {
                continue;
            }
            let mut cols = Vec::with_capacity(4 * n + 2);
            match disc.constraints[row.constraint].single_joint() {
                Some(j) => cols.extend(single_joint_coefficients(
                    &l,
                    row.interval,
                    j,
                    &row.coefficients,
                )),
                None => push_coefficients(&mut cols, &l, row.interval, &row.coefficients),
            }
            let linear_at_reference: f64 = cols.iter().map(|&(c, v)| v * z[c]).sum();
            cols.push((self.buffer_base + r, -1.0));
            self.row(&cols, linear_at_reference - row.value);
        }
        for (r, row) in lin.nodes.iter().enumerate() {
            let mut cols = Vec::with_capacity(2 * n + 1);
            for j in 0..n {
                cols.push((l.q(row.node, j), row.grad_q[j]));
                cols.push((l.w(row.node, j), row.grad_w[j]));
            }
            cols.push((l.t_final(), row.grad_t));
            let linear_at_reference: f64 = cols.iter().map(|&(c, v)| v * z[c]).sum();
            cols.push((self.buffer_base + lin.path.len() + r, -1.0));
            self.row(&cols, linear_at_reference - row.value);
        }
        for g in 0..l.n_groups {
            for k in 0..l.n_intervals() {
                let buffer = self.ctcs_base + g * l.n_intervals() + k;
                self.row(
                    &[(l.y(g, k + 1), 1.0), (l.y(g, k), -1.0), (buffer, -1.0)],
                    self.epsilon,
                );
            }
        }
        // Node boxes. |q̇| ≤ q̇_max is |w| ≤ T q̇_max (linear); |τ| ≤ τ_max is |a| ≤ T² τ_max,
        // kept convex by the tangent T² ≥ 2T̄T − T̄² (exact at T = T̄, inside otherwise).
        let limits = &problem.limits;
        let t_ref = z[l.t_final()];
        for k in 0..l.n_nodes {
            for j in 0..n {
                self.row(&[(l.q(k, j), 1.0)], limits.q_max[j]);
                self.row(&[(l.q(k, j), -1.0)], -limits.q_min[j]);
                for side in [1.0, -1.0] {
                    self.row(&[(l.w(k, j), side), (l.t_final(), -limits.qd_max[j])], 0.0);
                    let tau = limits.tau_max[j];
                    self.row(
                        &[(l.a(k, j), side), (l.t_final(), -2.0 * t_ref * tau)],
                        -t_ref * t_ref * tau,
                    );
                }
            }
        }
        // Interval durations h = T r within bounds, linearised at (T̄, r̄).
        let [h_min, h_max] = problem.interval_bounds();
        for k in 0..l.n_intervals() {
            let r_ref = z[l.r(k)];
            let h = [(l.r(k), t_ref), (l.t_final(), r_ref)];
            self.row(&h, h_max + t_ref * r_ref);
            self.row(&h.map(|(c, v)| (c, -v)), -h_min - t_ref * r_ref);
        }
        self.row(&[(l.t_final(), 1.0)], problem.time.max_duration);
        for v in self.vc_base..self.n_vars {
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
        for i in 0..self.velocity_rows.len() {
            self.velocity_cone(i, z);
        }
    }

    /// Velocity limit over a whole interval, exactly. With first-order-hold torque the scaled
    /// velocity w(σ) = w₀ + r I⁻¹ (a₀ σ + (a₁ − a₀) σ²/2) is a quadratic, so
    /// `p(σ) = T q̇_max − s·w(σ) = α + βσ + γσ²` (s = ±1 the side) must be ≥ 0 on [0, 1]. By
    /// Lukács' theorem that holds iff `p = [1 σ] X [1 σ]ᵀ + t σ(1 − σ)` with X ⪰ 0 and t ≥ 0,
    /// i.e. X₁₁ = α, 2X₁₂ = β − t, X₂₂ = γ + t: one 3-dimensional second-order cone
    /// `‖(2X₁₂, X₁₁ − X₂₂)‖ ≤ X₁₁ + X₂₂`. The buffer b relaxes α (in units of w, so a violation
    /// of q̇ costs T times as much), and the products r·a are linearised at the reference.
    fn velocity_cone(&mut self, i: usize, z: &[f64]) {
        let l = self.layout;
        let (row, k, j, limit, side) = self.velocity_rows[i];
        let m = self.inv_inertia[j];
        let (w0, a0, a1, r, t_final) = (l.w(k, j), l.a(k, j), l.a(k + 1, j), l.r(k), l.t_final());
        let (r_ref, a0_ref, a1_ref) = (z[r], z[a0], z[a1]);
        let (buffer, t) = (self.buffer_base + row, self.sos_base + i);
        // Each cone entry as (constant, [(variable, coefficient)]).
        let alpha = (0.0, vec![(t_final, limit), (w0, -side), (buffer, 1.0)]);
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

    /// `x_next − Σ cols − ν⁺ + ν⁻ = flow − Σ cols·z̄` for state component i (q then q̇) of
    /// interval k.
    fn dynamics_row(
        &mut self,
        k: usize,
        i: usize,
        next: usize,
        cols: &[(usize, f64)],
        flow: f64,
        z: &[f64],
    ) {
        let linear: f64 = cols.iter().map(|&(c, v)| v * z[c]).sum();
        let vc = self.vc_base + 2 * (k * 2 * self.layout.nq + i);
        let mut entries: Vec<(usize, f64)> = cols.iter().map(|&(c, v)| (c, -v)).collect();
        entries.push((next, 1.0));
        entries.push((vc, -1.0));
        entries.push((vc + 1, 1.0));
        self.row(&entries, flow - linear);
    }

    fn row(&mut self, entries: &[(usize, f64)], rhs: f64) {
        let r = self.b.len();
        for &(c, v) in entries {
            self.a.push(r, c, v);
        }
        self.b.push(rhs);
    }

    /// Solves the assembled subproblem around z̄.
    pub fn solve(&mut self, z: &[f64], scales: &Scales, weights: &Weights) -> Step {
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
        for k in 0..l.n_intervals() {
            for i in 0..2 * l.nq {
                let vc = self.vc_base + 2 * (k * 2 * l.nq + i);
                c[vc] = weights.virtual_control / scales.state[i];
                c[vc + 1] = weights.virtual_control / scales.state[i];
            }
        }
        for v in c.iter_mut().take(self.sos_base).skip(self.buffer_base) {
            *v = weights.buffer;
        }
        let p = diagonal(&p_diag);
        let mut cones = vec![
            SupportedConeT::ZeroConeT(self.n_zero),
            SupportedConeT::NonnegativeConeT(self.n_nonneg),
        ];
        let n_soc = self.layout_waypoints();
        cones.extend(std::iter::repeat_n(
            SupportedConeT::SecondOrderConeT(4),
            n_soc,
        ));
        cones.extend(std::iter::repeat_n(
            SupportedConeT::SecondOrderConeT(3),
            self.velocity_rows.len(),
        ));
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(self.max_iterations)
            .presolve_enable(false)
            // Refinement doubled the time per solve without changing a single SCP step here.
            .iterative_refinement_enable(false)
            .build();
        let failed = |status: &str| Step {
            z: z.to_vec(),
            model_merit: f64::INFINITY,
            virtual_control: 0.0,
            buffer: 0.0,
            trust_step: 0.0,
            status: status.to_string(),
            solved: false,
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
        let status = format!("{:?}", solution.status);
        let solved = matches!(
            solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        );
        if !solved {
            let mut step = failed(&status);
            step.iterations = solution.iterations;
            return step;
        }
        let x = &solution.x;
        let candidate = x[..l.n_trajectory()].to_vec();
        let mut virtual_control = 0.0;
        for k in 0..l.n_intervals() {
            for i in 0..2 * l.nq {
                let vc = self.vc_base + 2 * (k * 2 * l.nq + i);
                virtual_control += (x[vc].max(0.0) + x[vc + 1].max(0.0)) / scales.state[i];
            }
        }
        let buffer: f64 = x[self.buffer_base..self.sos_base]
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
            model_merit: weights.cost * cost
                + weights.virtual_control * virtual_control
                + weights.buffer * buffer,
            z: candidate,
            virtual_control,
            buffer,
            trust_step,
            status,
            solved: true,
            iterations: solution.iterations,
        }
    }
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

/// An upper-triangular (diagonal) CSC matrix; zero entries are kept so the pattern is fixed.
fn diagonal(values: &[f64]) -> CscMatrix<f64> {
    let n = values.len();
    CscMatrix::new(n, n, (0..=n).collect(), (0..n).collect(), values.to_vec())
}
