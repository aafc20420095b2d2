//! The [`ConicSolver`] on Clarabel's interior-point method: the only file that imports the
//! `clarabel` crate.

use ::clarabel::algebra;
use ::clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::{
    Cone, ConicProblem, ConicSettings, ConicSolution, ConicSolver, ConicStatus, CscMatrix,
};

/// Clarabel with the subproblem's settings.
pub struct Clarabel {
    settings: ConicSettings,
}

impl Clarabel {
    pub fn new(settings: ConicSettings) -> Self {
        Clarabel { settings }
    }
}

impl ConicSolver for Clarabel {
    fn solve(&self, problem: ConicProblem) -> ConicSolution {
        let tolerance = self.settings.tolerance;
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(self.settings.max_iterations)
            .presolve_enable(false)
            .tol_gap_abs(tolerance)
            .tol_gap_rel(tolerance)
            .tol_feas(tolerance)
            // Refinement doubled the time per solve without changing a single SCP step here.
            .iterative_refinement_enable(false)
            .build();
        let failed = |status| ConicSolution {
            status,
            x: None,
            iterations: 0,
        };
        let Ok(settings) = settings else {
            return failed(ConicStatus::InvalidSettings);
        };
        let cones: Vec<SupportedConeT<f64>> = problem.cones.iter().map(|&c| cone(c)).collect();
        let (p, a) = (matrix(problem.p), matrix(problem.a));
        let Ok(mut solver) = DefaultSolver::new(&p, &problem.q, &a, &problem.b, &cones, settings)
        else {
            return failed(ConicStatus::InvalidData);
        };
        solver.solve();
        let solution = &solver.solution;
        let status = status(solution.status);
        ConicSolution {
            status,
            x: status.is_solved().then(|| solution.x.clone()),
            iterations: solution.iterations,
        }
    }
}

fn matrix(m: CscMatrix) -> algebra::CscMatrix<f64> {
    algebra::CscMatrix::new(m.n_rows, m.n_cols, m.colptr, m.rowval, m.nzval)
}

fn cone(c: Cone) -> SupportedConeT<f64> {
    match c {
        Cone::Zero(n) => SupportedConeT::ZeroConeT(n),
        Cone::Nonnegative(n) => SupportedConeT::NonnegativeConeT(n),
        Cone::SecondOrder(n) => SupportedConeT::SecondOrderConeT(n),
    }
}

fn status(s: SolverStatus) -> ConicStatus {
    match s {
        SolverStatus::Unsolved => ConicStatus::Unsolved,
        SolverStatus::Solved => ConicStatus::Solved,
        SolverStatus::AlmostSolved => ConicStatus::AlmostSolved,
        SolverStatus::PrimalInfeasible => ConicStatus::PrimalInfeasible,
        SolverStatus::DualInfeasible => ConicStatus::DualInfeasible,
        SolverStatus::AlmostPrimalInfeasible => ConicStatus::AlmostPrimalInfeasible,
        SolverStatus::AlmostDualInfeasible => ConicStatus::AlmostDualInfeasible,
        SolverStatus::MaxIterations => ConicStatus::MaxIterations,
        SolverStatus::MaxTime => ConicStatus::MaxTime,
        SolverStatus::NumericalError => ConicStatus::NumericalError,
        SolverStatus::InsufficientProgress => ConicStatus::InsufficientProgress,
        SolverStatus::CallbackTerminated => ConicStatus::Interrupted,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// min ½(x₀² + x₁²) − x₀ − x₁ s.t. x₀ + x₁ ≤ 1, ‖(x₀, x₁)‖ ≤ 2: x = (½, ½) by symmetry, the
    /// linear bound active.
    #[test]
    fn solves_a_small_problem_with_every_cone_kind() {
        let problem = ConicProblem {
            p: CscMatrix::diagonal(&[1.0, 1.0]),
            q: vec![-1.0, -1.0],
            // Rows: x₀ − x₁ = 0; x₀ + x₁ ≤ 1; (2, x₀, x₁) ∈ SOC as s = b − A x.
            a: CscMatrix {
                n_rows: 5,
                n_cols: 2,
                colptr: vec![0, 3, 6],
                rowval: vec![0, 1, 3, 0, 1, 4],
                nzval: vec![1.0, 1.0, -1.0, -1.0, 1.0, -1.0],
            },
            b: vec![0.0, 1.0, 2.0, 0.0, 0.0],
            cones: vec![Cone::Zero(1), Cone::Nonnegative(1), Cone::SecondOrder(3)],
        };
        let solved = Clarabel::new(ConicSettings {
            max_iterations: 50,
            tolerance: 1e-9,
        })
        .solve(problem);
        assert_eq!(solved.status, ConicStatus::Solved);
        let x = solved.x.expect("a solution");
        assert!(
            (x[0] - 0.5).abs() < 1e-7 && (x[1] - 0.5).abs() < 1e-7,
            "{x:?}"
        );
        assert!(solved.iterations > 0);
    }

    #[test]
    fn refused_data_is_a_status() {
        let problem = ConicProblem {
            p: CscMatrix::diagonal(&[1.0]),
            q: vec![0.0, 0.0],
            a: CscMatrix::zeros(1, 1),
            b: vec![0.0],
            cones: vec![Cone::Nonnegative(1)],
        };
        let solved = Clarabel::new(ConicSettings {
            max_iterations: 50,
            tolerance: 1e-8,
        })
        .solve(problem);
        assert_eq!(solved.status, ConicStatus::InvalidData);
        assert!(solved.x.is_none());
    }
}
