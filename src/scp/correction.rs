//! Second-order correction: with the interval durations held at the candidate's, the dynamics
//! are linear and decouple per joint, so the nearest trajectory (in the trust-region norm) that
//! follows them exactly — with the boundary conditions — is one small least-squares projection
//! per joint. It removes the defects that the linearisation in h leaves, which would otherwise
//! force tiny steps (the "creep" of free-final-time SCP).

use nalgebra::{DMatrix, DVector};

use super::layout::Layout;

/// Projects the joint states and torques of z onto the exact dynamics for z's durations, with
/// `q₀ = start`, `q̇₀ = 0`, `q̇_{N−1} = 0`, minimising Σ ((z − z_in)/scale)². Then clips to the
/// node boxes. Leaves z unchanged if a projection is singular.
pub fn project_onto_dynamics(
    layout: &Layout,
    z: &mut [f64],
    scales: &[f64],
    inv_inertia: &[f64],
    start: &[f64],
    bounds: &NodeBounds,
) {
    let nodes = layout.n_nodes;
    let intervals = layout.n_intervals();
    let vars = 3 * nodes;
    let rows = 2 * intervals + 3;
    for j in 0..layout.nq {
        // Per-joint variables [q_0..q_{N-1}, v_0..v_{N-1}, τ_0..τ_{N-1}].
        let index = |block: usize, k: usize| match block {
            0 => layout.q(k, j),
            1 => layout.qd(k, j),
            _ => layout.tau(k, j),
        };
        let local = |block: usize, k: usize| block * nodes + k;
        let m = inv_inertia[j];
        let mut e = DMatrix::zeros(rows, vars);
        let mut rhs = DVector::zeros(rows);
        for k in 0..intervals {
            let h = z[layout.h(k)];
            let (rq, rv) = (2 * k, 2 * k + 1);
            e[(rq, local(0, k + 1))] = 1.0;
            e[(rq, local(0, k))] = -1.0;
            e[(rq, local(1, k))] = -h;
            e[(rq, local(2, k))] = -h * h * m / 3.0;
            e[(rq, local(2, k + 1))] = -h * h * m / 6.0;
            e[(rv, local(1, k + 1))] = 1.0;
            e[(rv, local(1, k))] = -1.0;
            e[(rv, local(2, k))] = -h * m / 2.0;
            e[(rv, local(2, k + 1))] = -h * m / 2.0;
        }
        e[(2 * intervals, local(0, 0))] = 1.0;
        rhs[2 * intervals] = start[j];
        e[(2 * intervals + 1, local(1, 0))] = 1.0;
        e[(2 * intervals + 2, local(1, nodes - 1))] = 1.0;
        let mut x = DVector::zeros(vars);
        let mut w_inv = DVector::zeros(vars);
        for block in 0..3 {
            for k in 0..nodes {
                let i = index(block, k);
                x[local(block, k)] = z[i];
                w_inv[local(block, k)] = scales[i] * scales[i];
            }
        }
        // x − W⁻¹Eᵀ (E W⁻¹ Eᵀ)⁻¹ (E x − e)
        let ew = &e * DMatrix::from_diagonal(&w_inv);
        let gram = &ew * e.transpose();
        let residual = &e * &x - rhs;
        let Some(lambda) = gram.cholesky().map(|c| c.solve(&residual)) else { continue };
        let corrected = x - ew.transpose() * lambda;
        for block in 0..3 {
            for k in 0..nodes {
                let (lo, hi) = bounds.range(block, j);
                z[index(block, k)] = corrected[local(block, k)].clamp(lo, hi);
            }
        }
    }
}

/// The node boxes of q, q̇ and τ.
pub struct NodeBounds<'a> {
    pub q_min: &'a [f64],
    pub q_max: &'a [f64],
    pub qd_max: &'a [f64],
    pub tau_max: &'a [f64],
}

impl NodeBounds<'_> {
    fn range(&self, block: usize, j: usize) -> (f64, f64) {
        match block {
            0 => (self.q_min[j], self.q_max[j]),
            1 => (-self.qd_max[j], self.qd_max[j]),
            _ => (-self.tau_max[j], self.tau_max[j]),
        }
    }
}
