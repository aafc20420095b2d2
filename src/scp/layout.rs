//! Where each quantity lives in the solver's vectors.
//!
//! The trajectory vector z holds, node by node, `[q; q̇; τ]` (3·nq values), then the N − 1
//! interval durations h, then the CTCS integrator states y (one per group and node).

/// Index arithmetic for one problem size.
#[derive(Clone, Copy, Debug)]
pub struct Layout {
    pub nq: usize,
    pub n_nodes: usize,
    /// CTCS groups (one integrator state each).
    pub n_groups: usize,
}

impl Layout {
    pub fn n_intervals(&self) -> usize {
        self.n_nodes - 1
    }

    /// Length of the trajectory vector z.
    pub fn n_trajectory(&self) -> usize {
        self.n_nodes * 3 * self.nq + self.n_intervals() + self.n_groups * self.n_nodes
    }

    pub fn q(&self, k: usize, j: usize) -> usize {
        k * 3 * self.nq + j
    }

    pub fn qd(&self, k: usize, j: usize) -> usize {
        k * 3 * self.nq + self.nq + j
    }

    pub fn tau(&self, k: usize, j: usize) -> usize {
        k * 3 * self.nq + 2 * self.nq + j
    }

    pub fn h(&self, k: usize) -> usize {
        self.n_nodes * 3 * self.nq + k
    }

    pub fn y(&self, g: usize, k: usize) -> usize {
        self.n_nodes * 3 * self.nq + self.n_intervals() + g * self.n_nodes + k
    }

    /// The slice range of node k's q (then q̇, τ follow).
    pub fn node(&self, k: usize) -> std::ops::Range<usize> {
        k * 3 * self.nq..(k + 1) * 3 * self.nq
    }
}
