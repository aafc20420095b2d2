//! The convex solver behind a neutral interface. A conic problem is
//!
//! ```text
//! minimise  ½ xᵀ P x + qᵀ x   subject to   A x + s = b,  s ∈ K = K₁ × K₂ × …
//! ```
//!
//! with P symmetric positive semidefinite (its upper triangle given), A and P in compressed
//! columns, and K the cones in row order ([`Cone`]); a backend ([`ConicSolver`]) returns a
//! [`ConicSolution`] with a neutral [`ConicStatus`]. The subproblem builds [`ConicProblem`]s and
//! knows no backend; [`clarabel`] (Clarabel's interior-point method) is the only file that
//! names one, and a second backend is one more file here and one more line in [`solver`].

mod clarabel;

use std::fmt;

use super::ScpSettings;

/// A sparse matrix in compressed-column form: column j's entries are
/// `nzval[colptr[j]..colptr[j + 1]]`, in rows `rowval[…]` (increasing within a column).
#[derive(Clone, Debug, PartialEq)]
pub struct CscMatrix {
    pub n_rows: usize,
    pub n_cols: usize,
    pub colptr: Vec<usize>,
    pub rowval: Vec<usize>,
    pub nzval: Vec<f64>,
}

impl CscMatrix {
    /// An `n_rows` × `n_cols` matrix without entries.
    pub fn zeros(n_rows: usize, n_cols: usize) -> Self {
        CscMatrix {
            n_rows,
            n_cols,
            colptr: vec![0; n_cols + 1],
            rowval: Vec::new(),
            nzval: Vec::new(),
        }
    }

    /// The square diagonal matrix of `values` (explicit zeros kept).
    pub fn diagonal(values: &[f64]) -> Self {
        let n = values.len();
        CscMatrix {
            n_rows: n,
            n_cols: n,
            colptr: (0..=n).collect(),
            rowval: (0..n).collect(),
            nzval: values.to_vec(),
        }
    }
}

/// One cone of K, by its dimension (the number of rows of A it covers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cone {
    /// s = 0: equalities.
    Zero(usize),
    /// s ≥ 0: inequalities `a x ≤ b`.
    Nonnegative(usize),
    /// `s₀ ≥ ‖(s₁, …)‖`.
    SecondOrder(usize),
}

/// A whole problem, handed over to the backend.
#[derive(Clone, Debug)]
pub struct ConicProblem {
    /// The upper triangle of P.
    pub p: CscMatrix,
    pub q: Vec<f64>,
    pub a: CscMatrix,
    pub b: Vec<f64>,
    /// In row order; their dimensions add up to the rows of A.
    pub cones: Vec<Cone>,
}

/// What the backend is asked to achieve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConicSettings {
    pub max_iterations: u32,
    /// Duality gap (absolute and relative) and feasibility tolerance.
    pub tolerance: f64,
}

impl ConicSettings {
    pub fn from_scp(settings: &ScpSettings) -> Self {
        ConicSettings {
            max_iterations: settings.conic_max_iterations,
            tolerance: settings.conic_tolerance,
        }
    }
}

/// How a solve ended, in any backend's terms. Written to iterations.csv by name.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ConicStatus {
    /// Not solved (yet).
    #[default]
    Unsolved,
    Solved,
    /// Solved to a reduced accuracy.
    AlmostSolved,
    PrimalInfeasible,
    DualInfeasible,
    AlmostPrimalInfeasible,
    AlmostDualInfeasible,
    MaxIterations,
    MaxTime,
    NumericalError,
    InsufficientProgress,
    /// Stopped by a callback.
    Interrupted,
    /// The backend refused the settings.
    InvalidSettings,
    /// The backend refused the problem data (dimensions, values).
    InvalidData,
}

impl ConicStatus {
    /// Whether the solution is one (to full or reduced accuracy).
    pub fn is_solved(self) -> bool {
        matches!(self, ConicStatus::Solved | ConicStatus::AlmostSolved)
    }
}

impl fmt::Display for ConicStatus {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// A backend's answer.
#[derive(Clone, Debug)]
pub struct ConicSolution {
    pub status: ConicStatus,
    /// The primal solution, when [`ConicStatus::is_solved`].
    pub x: Option<Vec<f64>>,
    /// The backend's iterations.
    pub iterations: u32,
}

/// A convex conic solver.
pub trait ConicSolver: Send + Sync {
    fn solve(&self, problem: ConicProblem) -> ConicSolution;
}

/// The backend for `settings`.
pub fn solver(settings: &ScpSettings) -> Box<dyn ConicSolver> {
    Box::new(clarabel::Clarabel::new(ConicSettings::from_scp(settings)))
}
