//! The convex subproblem at a reference trajectory z̄, as a sparse SOCP (solved by a
//! [`super::conic`] backend):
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
//! screened out ([`screen`]): a row is carried only while its constraint is within
//! `screen_threshold` of its bound, and a solution that would violate the linearisation of a
//! row left out is solved again with that row. The subproblem's solution is therefore the one of the full subproblem (a relaxation
//! whose optimum satisfies every dropped row is optimal for the full one), from a KKT system a
//! fraction of the size. Exact zeros are left out of A as well (a constraint on a link does not
//! involve the joints beyond it; where a CTCS integrand is zero, so is its gradient), so the
//! sparsity pattern follows the trajectory, in a deterministic row and column order.

mod rows;
mod screen;
mod velocity_cone;

use super::ScpSettings;
use super::conic::{self, Cone, ConicProblem, ConicSolution, ConicSolver, ConicStatus, CscMatrix};
use super::constraints::PathConstraint;
use super::discretize::{Discretizer, Linearization};
use super::layout::Layout;
use super::sparse::{Pattern, Triplets};
use crate::dynamics::DynamicsModel;
use screen::{NodeBox, Screen};
use velocity_cone::VelocityRow;

/// Penalty and trust-region weights of one iteration.
#[derive(Clone, Copy, Debug)]
pub struct Weights {
    pub cost: f64,
    pub virtual_control: f64,
    pub buffer: f64,
    pub trust: f64,
}

impl Weights {
    /// The weights of the first iteration.
    pub fn initial(settings: &ScpSettings) -> Self {
        Weights {
            cost: settings.lam_cost,
            virtual_control: settings.lam_vc,
            buffer: settings.lam_vb,
            trust: settings.trust_weight,
        }
    }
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
    /// The conic solver's status of the last solve.
    pub status: ConicStatus,
    /// The conic solver's iterations, summed over the solves the screening needed.
    pub iterations: u32,
}

impl Step {
    /// Whether the subproblem was solved (else `z` is the reference, unchanged).
    pub fn solved(&self) -> bool {
        self.status.is_solved()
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
    solver: Box<dyn ConicSolver>,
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
            boxes: NodeBox::all(&layout, disc.problem.dynamics.diagonal().is_some()),
            inv_inertia: disc.inv_inertia.clone(),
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
            solver: conic::solver(settings),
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

    /// One solve of the rows carried now.
    fn solve_carried(&mut self, z: &[f64], scales: &Scales, weights: &Weights) -> ConicSolution {
        let problem = self.conic_problem(z, scales, weights);
        self.solver.solve(problem)
    }

    /// The carried rows as a conic problem: the objective ½xᵀPx + cᵀx (the trust region
    /// w Σ ((z − z̄)/S)² and the linear costs), A and b, and their cones.
    fn conic_problem(&mut self, z: &[f64], scales: &Scales, weights: &Weights) -> ConicProblem {
        let l = self.layout;
        let n_rows = self.b.len();
        if self.a_pattern.as_ref().is_none_or(|p| !p.matches(&self.a)) {
            self.a_pattern = Some(Pattern::new(n_rows, self.n_vars, &self.a));
        }
        let a = match &self.a_pattern {
            Some(p) => p.matrix(&self.a),
            None => CscMatrix::zeros(n_rows, self.n_vars),
        };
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
        let mut cones = vec![Cone::Zero(self.n_zero), Cone::Nonnegative(self.n_nonneg)];
        let waypoints = self.buffer_base - self.waypoint_base;
        cones.extend(std::iter::repeat_n(Cone::SecondOrder(4), waypoints));
        cones.extend(std::iter::repeat_n(
            Cone::SecondOrder(4),
            self.n_length_cones,
        ));
        cones.extend(std::iter::repeat_n(
            Cone::SecondOrder(3),
            self.n_velocity_cones,
        ));
        ConicProblem {
            p: CscMatrix::diagonal(&p_diag),
            q: c,
            a,
            b: self.b.clone(),
            cones,
        }
    }

    /// The step to the solution `x` of the subproblem around `z`.
    fn step(
        &self,
        z: &[f64],
        x: &[f64],
        scales: &Scales,
        weights: &Weights,
        status: ConicStatus,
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
            iterations,
        }
    }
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
        // The conic solver's own tolerance, so that screened and full solves agree far below the
        // differences a wrongly screened row makes.
        let settings = ScpSettings {
            screen_threshold: threshold,
            conic_tolerance: 1e-8,
            ..settings.clone()
        };
        let disc = Discretizer::new(problem, &settings);
        let lin = disc.linearize(&mut disc.workspace(), z);
        let start: Vec<f64> = z[disc.layout.node(0)][..disc.layout.nq].to_vec();
        let mut sub = Subproblem::new(&disc, &settings, &start);
        let scales = super::super::merit::scales(problem, &disc.layout, z);
        let weights = Weights::initial(&settings);
        sub.assemble(&disc, z, trend, &lin);
        let step = sub.solve(&disc, z, &lin, &scales, &weights);
        assert!(step.solved(), "{}", step.status);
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
                // In the trust region's units (a = T² τ is in the hundreds). The solver's 1e-8 gap
                // leaves directions the trust term barely curves known to ~1e-5; a binding row
                // left out moves the step by 1e-2 and more (by 1 for the weak motors).
                let scales = super::super::merit::scales(problem, &disc.layout, &z);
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
        assert!(step.solved(), "{}", step.status);
    }
}
