//! The exact flow of one node interval and its derivatives: the discretisation of the motion.
//!
//! The control is the joint acceleration, on a first-order hold: each joint is a double
//! integrator `s q̈ = u` with u linear between the node values u₀, u₁ over the interval duration
//! h, s the dynamics model's nominal inertia (a fixed per-joint scale that puts u in torque
//! units; for the diagonal model u is the torque itself). At σ = t/h ∈ [0, 1], with m = 1/s:
//!
//! ```text
//! q(σ) = q₀ + σh q̇₀ + h² m (c₀(σ) u₀ + c₁(σ) u₁),   c₀ = σ²/2 − σ³/6,  c₁ = σ³/6
//! q̇(σ) = q̇₀ + h m (d₀(σ) u₀ + d₁(σ) u₁),           d₀ = σ − σ²/2,    d₁ = σ²/2
//! u(σ) = (1 − σ) u₀ + σ u₁
//! ```
//!
//! so q is a cubic, states between nodes are affine in (q₀, q̇₀, u₀, u₁) for fixed h, and
//! polynomial in h: the derivatives below are exact, no ODE solver is needed, whatever the
//! dynamics model (the torque is read off the motion, see `constraints/torque.rs`). In the
//! solver's scaled variables (see [`super::layout`]) q̇ is w, u is a and h is r.

/// The reference values of one interval: node k's state and control, node k+1's control,
/// duration.
#[derive(Clone, Copy, Debug)]
pub struct IntervalRef<'a> {
    pub q0: &'a [f64],
    pub qd0: &'a [f64],
    pub a0: &'a [f64],
    pub a1: &'a [f64],
    pub h: f64,
    /// Inverse nominal inertia m = 1/s.
    pub inv_inertia: &'a [f64],
}

/// The state and control at σ and the state's derivatives, per joint j:
/// `∂q_j/∂(q₀_j, q̇₀_j, u₀_j, u₁_j) = (1, dq_dqd0, dq_da0[j], dq_da1[j])`, `∂q_j/∂h = dq_dh[j]`,
/// `∂q̇_j/∂(q̇₀_j, u₀_j, u₁_j) = (1, dqd_da0[j], dqd_da1[j])`, `∂q̇_j/∂h = dqd_dh[j]`
/// (and `∂u_j/∂(u₀_j, u₁_j) = (1 − σ, σ)`).
#[derive(Clone, Debug)]
pub struct IntervalPoint {
    pub sigma: f64,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    /// The control u(σ).
    pub a: Vec<f64>,
    pub dq_dqd0: f64,
    pub dq_da0: Vec<f64>,
    pub dq_da1: Vec<f64>,
    pub dq_dh: Vec<f64>,
    pub dqd_da0: Vec<f64>,
    pub dqd_da1: Vec<f64>,
    pub dqd_dh: Vec<f64>,
}

impl IntervalPoint {
    /// A point of an `n`-joint interval, to be filled by [`IntervalRef::point_into`].
    pub fn zeros(n: usize) -> Self {
        let zeros = || vec![0.0; n];
        IntervalPoint {
            sigma: 0.0,
            q: zeros(),
            qd: zeros(),
            a: zeros(),
            dq_dqd0: 0.0,
            dq_da0: zeros(),
            dq_da1: zeros(),
            dq_dh: zeros(),
            dqd_da0: zeros(),
            dqd_da1: zeros(),
            dqd_dh: zeros(),
        }
    }
}

impl IntervalRef<'_> {
    /// The state at σ ∈ [0, 1] with its derivatives.
    pub fn point(&self, sigma: f64) -> IntervalPoint {
        let mut p = IntervalPoint::zeros(self.q0.len());
        self.point_into(sigma, &mut p);
        p
    }

    /// [`Self::point`] into `p` (of the same joint count), without allocating.
    pub fn point_into(&self, sigma: f64, p: &mut IntervalPoint) {
        let h = self.h;
        p.sigma = sigma;
        p.dq_dqd0 = sigma * h;
        let (s2, s3) = (sigma * sigma, sigma * sigma * sigma);
        let (c0, c1) = (s2 / 2.0 - s3 / 6.0, s3 / 6.0);
        let (d0, d1) = (sigma - s2 / 2.0, s2 / 2.0);
        for j in 0..self.q0.len() {
            let m = self.inv_inertia[j];
            let push = c0 * self.a0[j] + c1 * self.a1[j];
            let kick = d0 * self.a0[j] + d1 * self.a1[j];
            p.q[j] = self.q0[j] + sigma * h * self.qd0[j] + h * h * m * push;
            p.qd[j] = self.qd0[j] + h * m * kick;
            p.a[j] = (1.0 - sigma) * self.a0[j] + sigma * self.a1[j];
            p.dq_da0[j] = h * h * m * c0;
            p.dq_da1[j] = h * h * m * c1;
            p.dq_dh[j] = sigma * self.qd0[j] + 2.0 * h * m * push;
            p.dqd_da0[j] = h * m * d0;
            p.dqd_da1[j] = h * m * d1;
            p.dqd_dh[j] = m * kick;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing;
    use nalgebra::DMatrix;

    /// q₀, q̇₀, u₀, u₁, m of a two-joint interval.
    fn reference() -> [Vec<f64>; 5] {
        [
            vec![0.3, -1.0],
            vec![0.5, -0.2],
            vec![2.0, -1.0],
            vec![-3.0, 0.5],
            vec![10.0, 4.0],
        ]
    }

    #[test]
    fn flow_matches_a_fine_numerical_integration() {
        let [q0, qd0, t0, t1, minv] = reference();
        let h = 0.37;
        let iv = IntervalRef {
            q0: &q0,
            qd0: &qd0,
            a0: &t0,
            a1: &t1,
            h,
            inv_inertia: &minv,
        };
        // RK4 on x = (q, q̇), ẍ = m u(t) with linear u.
        let steps = 10_000;
        let dt = h / steps as f64;
        for j in 0..2 {
            let acc = |t: f64| minv[j] * (t0[j] + (t1[j] - t0[j]) * t / h);
            let (mut q, mut v) = (q0[j], qd0[j]);
            for i in 0..steps {
                let t = i as f64 * dt;
                let (k1q, k1v) = (v, acc(t));
                let (k2q, k2v) = (v + 0.5 * dt * k1v, acc(t + 0.5 * dt));
                let (k3q, k3v) = (v + 0.5 * dt * k2v, acc(t + 0.5 * dt));
                let (k4q, k4v) = (v + dt * k3v, acc(t + dt));
                q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
                v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            }
            let p = iv.point(1.0);
            assert!((p.q[j] - q).abs() < 1e-12, "q {j}: {} vs {q}", p.q[j]);
            assert!((p.qd[j] - v).abs() < 1e-12);
        }
    }

    /// The full Jacobian of (q(σ), q̇(σ)) with respect to (q₀, q̇₀, u₀, u₁, h), by central
    /// differences: the entries the point names, and exact zeros between joints.
    #[test]
    fn derivatives_match_finite_differences() {
        let [q0, qd0, t0, t1, minv] = reference();
        let (n, h, sigma) = (2, 0.37, 0.63);
        // x = (q₀, q̇₀, u₀, u₁, h).
        let x: Vec<f64> = [&q0[..], &qd0, &t0, &t1, &[h]].concat();
        let state = |x: &[f64]| {
            let p = IntervalRef {
                q0: &x[..n],
                qd0: &x[n..2 * n],
                a0: &x[2 * n..3 * n],
                a1: &x[3 * n..4 * n],
                h: x[4 * n],
                inv_inertia: &minv,
            }
            .point(sigma);
            [p.q, p.qd].concat()
        };
        let fd = testing::jacobian(state, &x, 1e-6);
        let p = IntervalRef {
            q0: &q0,
            qd0: &qd0,
            a0: &t0,
            a1: &t1,
            h,
            inv_inertia: &minv,
        }
        .point(sigma);
        let mut analytic = DMatrix::zeros(2 * n, 4 * n + 1);
        for j in 0..n {
            let (q, qd) = (j, n + j);
            analytic[(q, j)] = 1.0;
            analytic[(q, n + j)] = p.dq_dqd0;
            analytic[(q, 2 * n + j)] = p.dq_da0[j];
            analytic[(q, 3 * n + j)] = p.dq_da1[j];
            analytic[(q, 4 * n)] = p.dq_dh[j];
            analytic[(qd, n + j)] = 1.0;
            analytic[(qd, 2 * n + j)] = p.dqd_da0[j];
            analytic[(qd, 3 * n + j)] = p.dqd_da1[j];
            analytic[(qd, 4 * n)] = p.dqd_dh[j];
        }
        testing::assert_matrix_close(
            &analytic,
            &fd,
            1e-7,
            1e-8,
            "∂(q, q̇)(σ)/∂(q₀, q̇₀, u₀, u₁, h)",
        );
    }
}
