//! Time scaling of a joint path: rest-to-rest cubic blends along each straight piece, each at
//! the shortest duration the velocity and torque limits of the planning dynamics allow.
//!
//! On a piece Δq travelled as `q(t) = q₀ + Δq (3u² − 2u³)`, u = t/T, the velocity peaks at
//! `1.5 |Δq_j| / T` (u = ½) and the acceleration at `6 |Δq_j| / T²` (u = 0, 1). With the
//! diagonal dynamics τ = inertia ∘ q̈, the limits hold exactly when
//!
//! ```text
//! T ≥ max_j max(1.5 |Δq_j| / qd_max_j, √(6 inertia_j |Δq_j| / tau_max_j)).
//! ```
//!
//! The torque is linear in time on each piece (the solver's first-order hold), at rest at every
//! knot, and the path stays on its straight pieces, so the checks of the path hold for the timed
//! motion. Stretching any piece only lowers its velocity and torque.

use crate::problem::Problem;

/// The shortest rest-to-rest cubic duration of the straight piece `qa` → `qb` (s).
pub fn piece_duration(problem: &Problem, qa: &[f64], qb: &[f64]) -> f64 {
    let l = &problem.limits;
    let mut t: f64 = 0.0;
    for j in 0..qa.len() {
        let d = (qb[j] - qa[j]).abs();
        t = t
            .max(1.5 * d / l.qd_max[j])
            .max((6.0 * problem.inertia[j] * d / l.tau_max[j]).sqrt());
    }
    t
}

/// The duration of a whole polyline, at rest at every knot (s).
pub fn path_duration(problem: &Problem, path: &[Vec<f64>]) -> f64 {
    path.windows(2)
        .map(|w| piece_duration(problem, &w[0], &w[1]))
        .sum()
}

/// Position, velocity and torque of the timed piece at time t ∈ [0, T], for tests and
/// samplers: `(q, q̇, τ)`.
pub fn piece_state(
    problem: &Problem,
    qa: &[f64],
    qb: &[f64],
    duration: f64,
    t: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let u = (t / duration).clamp(0.0, 1.0);
    let (s, ds, dds) = (
        3.0 * u * u - 2.0 * u * u * u,
        (6.0 * u - 6.0 * u * u) / duration,
        (6.0 - 12.0 * u) / (duration * duration),
    );
    let mut q = Vec::with_capacity(qa.len());
    let mut qd = Vec::with_capacity(qa.len());
    let mut tau = Vec::with_capacity(qa.len());
    for j in 0..qa.len() {
        let d = qb[j] - qa[j];
        q.push(qa[j] + s * d);
        qd.push(ds * d);
        tau.push(problem.inertia[j] * dds * d);
    }
    (q, qd, tau)
}
