//! Second-order correction: with the node configurations and the time fractions r held at the
//! candidate's, the (scaled) dynamics are linear, decouple per joint, and fix the node velocities
//! and torques uniquely. Replacing the candidate's w and a by those makes it follow the dynamics
//! exactly without moving any node configuration (so waypoints and node constraints keep what
//! the subproblem gave them). It removes the defects that linearising in r leaves, which would
//! otherwise force tiny steps.

use nalgebra::{DMatrix, DVector};

use super::layout::Layout;

/// Replaces w and a of z by the consistent motion through z's node configurations for z's time
/// fractions. With `torque_boxes` (the diagonal model, whose torque a/T² is the control) the
/// accelerations are clipped to the node boxes |a| ≤ T² τ_max: torques then have no path rows
/// (they are linear between nodes), so their boxes stay exact. The velocities are not clipped,
/// nor are the rigid body's accelerations: a velocity or torque slightly over its limit is a
/// path-constraint violation the merit weighs, whereas clipping it would break the dynamics at
/// two intervals and charge the small overshoot as virtual control, a hundred times dearer — it
/// held the time-optimal descent, which rides the velocity limits, to half its steps. A joint
/// whose system is singular keeps its values.
pub fn make_consistent(
    layout: &Layout,
    z: &mut [f64],
    inv_inertia: &[f64],
    torque_boxes: Option<&[f64]>,
) {
    let t_final = z[layout.t_final()];
    let fractions: Vec<f64> = (0..layout.n_intervals()).map(|k| z[layout.r(k)]).collect();
    for j in 0..layout.nq {
        let q: Vec<f64> = (0..layout.n_nodes).map(|k| z[layout.q(k, j)]).collect();
        let Some((w, a)) = consistent_motion(&q, &fractions, inv_inertia[j]) else {
            continue;
        };
        let a_max = torque_boxes.map_or(f64::INFINITY, |tau_max| tau_max[j] * t_final * t_final);
        for k in 0..layout.n_nodes {
            z[layout.w(k, j)] = w[k];
            z[layout.a(k, j)] = a[k].clamp(-a_max, a_max);
        }
    }
}

/// Slows the whole motion of z down just enough that no interval is shorter than `h_min` and no
/// scaled velocity w(σ) exceeds T q̇_max anywhere, by raising T alone (at most to `t_cap`). In
/// the scaled variables that is exact: h = T r grows, q̇ = w / T and τ = a / T² shrink, and
/// neither the configurations nor the dynamics change.
///
/// A step leaves both a little violated: the subproblem linearises the products h = T r and
/// those of r with w and a, and the consistent motion of [`make_consistent`] overshoots the
/// velocity limits the subproblem kept by a few 1e-4 rad/s. Charged at the buffer weight on
/// every row it touches, that overshoot held ρ near 0.6 and the steps small, where the time it
/// takes to slow down (~1e-4 s) costs next to nothing; an interval left short of h_min would
/// make the next subproblem, where the interval bounds are hard, pay for it first.
pub fn slow_down_to_limits(
    layout: &Layout,
    z: &mut [f64],
    inv_inertia: &[f64],
    qd_max: &[f64],
    h_min: f64,
    t_cap: f64,
) {
    let shortest = (0..layout.n_intervals())
        .map(|k| z[layout.r(k)])
        .fold(f64::INFINITY, f64::min);
    let mut needed = z[layout.t_final()].max(h_min / shortest);
    for k in 0..layout.n_intervals() {
        let r = z[layout.r(k)];
        for j in 0..layout.nq {
            let (w0, a0, a1) = (z[layout.w(k, j)], z[layout.a(k, j)], z[layout.a(k + 1, j)]);
            // w(σ) = w₀ + r m (a₀ σ + (a₁ − a₀) σ²/2), extreme at the ends or where a(σ) = 0.
            let m = inv_inertia[j];
            let w = |sigma: f64| w0 + r * m * (a0 * sigma + (a1 - a0) * sigma * sigma / 2.0);
            let mut peak = w(0.0).abs().max(w(1.0).abs());
            if a0 != a1 {
                let vertex = a0 / (a0 - a1);
                if vertex > 0.0 && vertex < 1.0 {
                    peak = peak.max(w(vertex).abs());
                }
            }
            needed = needed.max(peak / qd_max[j]);
        }
    }
    if needed.is_finite() {
        z[layout.t_final()] = needed.min(t_cap).max(z[layout.t_final()]);
    }
}

/// For one joint with node values q, interval durations h and inverse nominal inertia m: the node
/// velocities (zero at both ends) and first-order-hold controls u = q̈/m (torques, for the
/// diagonal model) that pass exactly through q.
/// There are 2(N − 1) unknowns (v₁…v_{N−2}, τ₀…τ_{N−1}) and 2(N − 1) interval equations:
/// `q_{k+1} − q_k = h_k v_k + h_k² m (τ_k/3 + τ_{k+1}/6)`, `v_{k+1} − v_k = h_k m (τ_k + τ_{k+1})/2`.
/// `None` if the system is singular.
pub fn consistent_motion(q: &[f64], durations: &[f64], m: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let nodes = q.len();
    let intervals = nodes - 1;
    let size = 2 * intervals;
    let velocity = |k: usize| {
        if k == 0 || k == nodes - 1 {
            None
        } else {
            Some(k - 1)
        }
    };
    let torque = |k: usize| (nodes - 2) + k;
    let mut a = DMatrix::zeros(size, size);
    let mut rhs = DVector::zeros(size);
    for k in 0..intervals {
        let h = durations[k];
        let (pos, vel) = (2 * k, 2 * k + 1);
        rhs[pos] = q[k + 1] - q[k];
        if let Some(v) = velocity(k) {
            a[(pos, v)] = h;
            a[(vel, v)] -= 1.0;
        }
        if let Some(v) = velocity(k + 1) {
            a[(vel, v)] += 1.0;
        }
        a[(pos, torque(k))] = h * h * m / 3.0;
        a[(pos, torque(k + 1))] = h * h * m / 6.0;
        a[(vel, torque(k))] = -h * m / 2.0;
        a[(vel, torque(k + 1))] = -h * m / 2.0;
    }
    match a.lu().solve(&rhs) {
        Some(x) if x.iter().all(|v| v.is_finite()) => {
            let qd = (0..nodes)
                .map(|k| velocity(k).map_or(0.0, |v| x[v]))
                .collect();
            let tau = (0..nodes).map(|k| x[torque(k)]).collect();
            Some((qd, tau))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two joints, three intervals. The fastest point is inside interval 1 for joint 0 (its
    /// torque changes sign at σ = 8/9), a little faster than either end.
    fn fixture() -> (Layout, Vec<f64>) {
        let l = Layout {
            nq: 2,
            n_nodes: 4,
            n_groups: 0,
        };
        let mut z = vec![0.0; l.n_trajectory()];
        let (w, a) = (
            [[0.0, 0.0], [1.0, -2.0], [0.0, 0.5], [0.0, 0.0]],
            [[0.5, -1.0], [40.0, 4.0], [-5.0, -3.0], [-45.0, 2.0]],
        );
        for k in 0..4 {
            for j in 0..2 {
                z[l.w(k, j)] = w[k][j];
                z[l.a(k, j)] = a[k][j];
            }
        }
        for (k, r) in [0.1, 0.6, 0.3].into_iter().enumerate() {
            z[l.r(k)] = r;
        }
        z[l.t_final()] = 1.0;
        (l, z)
    }

    /// max over σ of |w(σ)| / q̇_max by dense sampling, over every interval and joint.
    fn sampled_peak(l: &Layout, z: &[f64], m: &[f64], qd_max: &[f64]) -> f64 {
        let mut peak: f64 = 0.0;
        for k in 0..l.n_intervals() {
            for j in 0..l.nq {
                let (w0, a0, a1, r) = (z[l.w(k, j)], z[l.a(k, j)], z[l.a(k + 1, j)], z[l.r(k)]);
                for i in 0..=10_000 {
                    let s = i as f64 / 10_000.0;
                    let w = w0 + r * m[j] * (a0 * s + (a1 - a0) * s * s / 2.0);
                    peak = peak.max(w.abs() / qd_max[j]);
                }
            }
        }
        peak
    }

    #[test]
    fn slowing_down_meets_the_velocity_limits_and_interval_bounds_just_so() {
        let (l, z0) = fixture();
        let (m, qd_max) = ([1.0, 0.5], [2.0, 1.5]);
        let needed_velocity = sampled_peak(&l, &z0, &m, &qd_max);
        assert!(needed_velocity > 5.8, "the peak is inside interval 1");
        // Velocity-bound: T becomes the peak ratio (sampling finds it to ~1e-8).
        let mut z = z0.clone();
        slow_down_to_limits(&l, &mut z, &m, &qd_max, 0.05, 100.0);
        let t = z[l.t_final()];
        assert!(
            (t - needed_velocity).abs() < 1e-6 * t,
            "T = {t}, peak {needed_velocity}"
        );
        assert!(sampled_peak(&l, &z, &m, &qd_max) <= t * (1.0 + 1e-12));
        let untouched = |z: &[f64]| (0..z.len()).all(|i| i == l.t_final() || z[i] == z0[i]);
        assert!(untouched(&z));
        // Interval-bound: the shortest interval (r = 0.1) sets T = h_min / 0.1.
        let mut z = z0.clone();
        slow_down_to_limits(&l, &mut z, &m, &qd_max, 0.7, 100.0);
        assert!((z[l.t_final()] - 7.0).abs() < 1e-12);
        // Capped, and never faster than before.
        let mut z = z0.clone();
        slow_down_to_limits(&l, &mut z, &m, &qd_max, 0.05, 1.2);
        assert_eq!(z[l.t_final()], 1.2);
        let mut z = z0.clone();
        z[l.t_final()] = 50.0;
        slow_down_to_limits(&l, &mut z, &m, &qd_max, 0.05, 100.0);
        assert_eq!(z[l.t_final()], 50.0);
    }

    #[test]
    fn consistent_motion_reproduces_the_nodes_through_the_exact_flow() {
        let q = [0.0, 0.4, 0.3, -0.2, 0.1];
        let m = 1.0 / 0.07;
        let durations = [0.5, 0.3, 0.7, 0.2];
        let (qd, tau) = consistent_motion(&q, &durations, m).expect("regular system");
        assert_eq!((qd[0], qd[4]), (0.0, 0.0));
        for (k, &h) in durations.iter().enumerate() {
            let next_q = q[k] + h * qd[k] + h * h * m * (tau[k] / 3.0 + tau[k + 1] / 6.0);
            let next_v = qd[k] + h * m * (tau[k] + tau[k + 1]) / 2.0;
            assert!((next_q - q[k + 1]).abs() < 1e-12);
            assert!((next_v - qd[k + 1]).abs() < 1e-12);
        }
    }
}
