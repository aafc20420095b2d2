//! Where each quantity lives in the solver's vectors, and the time-scaled variables.
//!
//! The solver plans the joint acceleration (the control, on a first-order hold between nodes,
//! see [`super::interval`]) and reads the torque off the dynamics model. It does not work in
//! physical velocities, accelerations and interval durations: with T the final time, r_k = h_k / T
//! the fraction of it spent on interval k and s the model's nominal inertia (per joint, see
//! [`crate::dynamics::DynamicsModel::nominal_inertia`]), it uses
//!
//! ```text
//! w = T q̇,   a = T² s ∘ q̈,   r_k = h_k / T      (so s_k = (N − 1) T r_k is the time dilation)
//! ```
//!
//! in which the motion `q_{k+1} = q_k + r_k w_k + r_k² s⁻¹ (a_k/3 + a_{k+1}/6)`,
//! `w_{k+1} = w_k + r_k s⁻¹ (a_k + a_{k+1})/2` does not involve T at all: scaling the whole
//! trajectory in time is exact and linear (only the bounds |w| ≤ T q̇_max and the torques see T),
//! so the time-optimal descent is not throttled by the linearisation error of h·q̇ products.
//! s only scales a into torque units: for the diagonal model τ = s ∘ q̈, so a = T² τ exactly and
//! its torque bound |a| ≤ T² τ_max is a box; for the rigid body,
//! T² τ = M(q) s⁻¹a + C(q, w) w + T d ∘ w + T² g(q) is a path constraint
//! (`constraints/torque.rs`).
//!
//! z holds, node by node, `[q; w; a]` (3·nq values), then the N − 1 fractions r, then T. The
//! CTCS integrator states are not in z: each interval's increment is an exact integral of z's
//! own motion, so the subproblem bounds the increments directly and the states would only be
//! their running sums.

/// Index arithmetic for one problem size.
#[derive(Clone, Copy, Debug)]
pub struct Layout {
    pub nq: usize,
    pub n_nodes: usize,
    /// CTCS groups (one integral per group and interval).
    pub n_groups: usize,
}

impl Layout {
    pub fn n_intervals(&self) -> usize {
        self.n_nodes - 1
    }

    /// Length of the trajectory vector z.
    pub fn n_trajectory(&self) -> usize {
        self.n_nodes * 3 * self.nq + self.n_intervals() + 1
    }

    pub fn q(&self, k: usize, j: usize) -> usize {
        k * 3 * self.nq + j
    }

    /// Scaled velocity w = T q̇.
    pub fn w(&self, k: usize, j: usize) -> usize {
        k * 3 * self.nq + self.nq + j
    }

    /// Scaled acceleration a = T² s ∘ q̈ (T² τ for the diagonal model).
    pub fn a(&self, k: usize, j: usize) -> usize {
        k * 3 * self.nq + 2 * self.nq + j
    }

    /// Fraction r_k of the final time spent on interval k.
    pub fn r(&self, k: usize) -> usize {
        self.n_nodes * 3 * self.nq + k
    }

    /// The final time T.
    pub fn t_final(&self) -> usize {
        self.n_nodes * 3 * self.nq + self.n_intervals()
    }

    /// The slice range of node k's q (then w, a follow).
    pub fn node(&self, k: usize) -> std::ops::Range<usize> {
        k * 3 * self.nq..(k + 1) * 3 * self.nq
    }
}
