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
//!
//! Any other dynamics model (the rigid body) splits the piece's torque by time scaling,
//! τ(α) = A/α² + B/α + G ([`TimeScaling`]), at [`TORQUE_SAMPLES`] points of the unit-duration
//! piece, and takes the least slowdown that keeps every sample within its limits: sampled, not
//! exact between the samples, and infinite when gravity alone exceeds a limit somewhere on the
//! piece.

use crate::dynamics::{DynamicsModel, TimeScaling};
use crate::problem::Problem;

/// Points (u = t/T) of a piece at which a non-diagonal model's torque is bounded.
const TORQUE_SAMPLES: usize = 16;

/// The shortest rest-to-rest cubic duration of the straight piece `qa` → `qb` (s).
pub fn piece_duration(problem: &Problem, qa: &[f64], qb: &[f64]) -> f64 {
    let l = &problem.limits;
    let mut t: f64 = 0.0;
    let Some(inertia) = problem.dynamics.diagonal() else {
        for j in 0..qa.len() {
            t = t.max(1.5 * (qb[j] - qa[j]).abs() / l.qd_max[j]);
        }
        return t.max(torque_duration(problem, qa, qb));
    };
    for j in 0..qa.len() {
        let d = (qb[j] - qa[j]).abs();
        t = t
            .max(1.5 * d / l.qd_max[j])
            .max((6.0 * inertia[j] * d / l.tau_max[j]).sqrt());
    }
    t
}

/// The shortest duration of the piece whose model torques stay within the limits at
/// [`TORQUE_SAMPLES`] + 1 points (∞ where gravity alone exceeds one).
fn torque_duration(problem: &Problem, qa: &[f64], qb: &[f64]) -> f64 {
    let dynamics = &problem.dynamics;
    let mut data = dynamics.data();
    let mut split = TimeScaling::zeros(qa.len());
    let mut t: f64 = 0.0;
    for i in 0..=TORQUE_SAMPLES {
        let (q, qd, qdd) = piece_motion(qa, qb, 1.0, i as f64 / TORQUE_SAMPLES as f64);
        dynamics.time_scaling(&mut data, &q, &qd, &qdd, &mut split);
        match split.least_slowdown(&problem.limits.tau_max) {
            Ok(alpha) => t = t.max(alpha),
            Err(_) => return f64::INFINITY,
        }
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
    let (q, qd, qdd) = piece_motion(qa, qb, duration, (t / duration).clamp(0.0, 1.0));
    let mut tau = vec![0.0; qa.len()];
    (problem.dynamics).torque(&mut problem.dynamics.data(), &q, &qd, &qdd, &mut tau);
    (q, qd, tau)
}

/// (q, q̇, q̈) of the piece of duration `duration` at u = t/T.
fn piece_motion(qa: &[f64], qb: &[f64], duration: f64, u: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (s, ds, dds) = (
        3.0 * u * u - 2.0 * u * u * u,
        (6.0 * u - 6.0 * u * u) / duration,
        (6.0 - 12.0 * u) / (duration * duration),
    );
    let d = |j: usize| qb[j] - qa[j];
    (
        (0..qa.len()).map(|j| qa[j] + s * d(j)).collect(),
        (0..qa.len()).map(|j| ds * d(j)).collect(),
        (0..qa.len()).map(|j| dds * d(j)).collect(),
    )
}
