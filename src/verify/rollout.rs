//! Single-shooting rollout of a node trajectory: the planned motion, q̈ a first-order hold
//! between the node accelerations, integrated in closed form (q a cubic per interval), with the
//! dynamics model's torque τ = ID(q, q̇, q̈) at every sample.
//!
//! The rollout starts from the node-0 state and propagates each interval from the *previous
//! interval's end state*, using only the node accelerations and interval durations: node states
//! other than node 0 are never used, so a solver answer whose node states do not follow its
//! accelerations shows up as a difference between the nodes and the rollout. Whether the
//! torques make that motion is the replay's question (`replay.rs`).

use nalgebra::Isometry3;

use crate::dynamics::{Dynamics, DynamicsData, DynamicsModel};
use crate::kinematics::Frames;
use crate::problem::{NodeTrajectory, Problem};

/// Two sample times closer than this (s) are the same instant (no duplicate final sample).
pub const TIME_EPS: f64 = 1e-9;

/// The rolled-out trajectory sampled at the output period, plus the states it reaches at the
/// node times.
#[derive(Clone, Debug)]
pub struct DenseTrajectory {
    /// Sample times (s): 0, dt, 2dt, … and the final time t_f exactly (no duplicate when t_f is a
    /// multiple of dt within [`TIME_EPS`]).
    pub time: Vec<f64>,
    /// Joint values per sample, chain order.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities per sample.
    pub qd: Vec<Vec<f64>>,
    /// Joint accelerations per sample (the first-order hold of the node accelerations).
    pub qdd: Vec<Vec<f64>>,
    /// Joint torques per sample: the dynamics model's τ = ID(q, q̇, q̈).
    pub tau: Vec<Vec<f64>>,
    /// End-effector pose per sample.
    pub ee: Vec<Isometry3<f64>>,
    /// Node times of the rollout: `node_time[0] = 0`, `node_time[k + 1] = node_time[k] +
    /// durations[k]` (the solver's `time` is not used).
    pub node_time: Vec<f64>,
    /// Joint values reached by the rollout at the node times.
    pub node_q: Vec<Vec<f64>>,
    /// Joint velocities reached by the rollout at the node times.
    pub node_qd: Vec<Vec<f64>>,
}

impl DenseTrajectory {
    /// Final time t_f = Σ durations (s).
    pub fn final_time(&self) -> f64 {
        self.node_time.last().copied().unwrap_or(0.0)
    }
}

/// The propagated trajectory between nodes: start states of every interval (the rollout, not
/// the solver's nodes), accelerations and durations. Evaluates the state at any time in closed
/// form.
#[derive(Clone, Debug)]
pub(crate) struct Propagation<'a> {
    /// The node values of the first-order hold: q̈ = hold / scale between nodes (see
    /// [`Propagation::new`]).
    pub hold: &'a [Vec<f64>],
    /// Per joint, the scale of `hold`.
    pub scale: Vec<f64>,
    /// Whether `hold` is the torque (so the torque between nodes is its interpolation).
    pub holds_torque: bool,
    pub durations: &'a [f64],
    /// Rollout node times, N of them.
    pub node_time: Vec<f64>,
    /// Rollout states at the node times, N of them.
    pub node_q: Vec<Vec<f64>>,
    pub node_qd: Vec<Vec<f64>>,
}

/// One joint of one interval: the closed-form flow from (q, q̇) at the interval start.
#[derive(Clone, Copy, Debug)]
pub(crate) struct JointFlow {
    pub q: f64,
    pub qd: f64,
    /// q̈ at the interval start, u₀ / s.
    pub a: f64,
    /// (u₁ − u₀) / (s h), the jerk; 0 for a zero-length interval.
    pub b: f64,
    /// The held values u₀, u₁ at the interval ends.
    pub u0: f64,
    pub u1: f64,
    /// Interval duration h.
    pub h: f64,
}

impl JointFlow {
    /// The flow from (q, q̇) with q̈ = u / s, u linear from u₀ to u₁ over h.
    pub fn new(q: f64, qd: f64, u0: f64, u1: f64, s: f64, h: f64) -> JointFlow {
        let b = if h > 0.0 { (u1 - u0) / (s * h) } else { 0.0 };
        JointFlow {
            q,
            qd,
            a: u0 / s,
            b,
            u0,
            u1,
            h,
        }
    }

    /// The held value u at `s` seconds into the interval.
    pub fn u_at(&self, s: f64) -> f64 {
        if self.h > 0.0 {
            self.u0 + (self.u1 - self.u0) * (s / self.h)
        } else {
            self.u0
        }
    }

    /// Joint value at `s` seconds into the interval.
    pub fn q_at(&self, s: f64) -> f64 {
        self.q + s * (self.qd + s * (self.a / 2.0 + s * self.b / 6.0))
    }

    /// Joint velocity at `s` seconds into the interval.
    pub fn qd_at(&self, s: f64) -> f64 {
        self.qd + s * (self.a + s * self.b / 2.0)
    }

    /// Joint acceleration at `s` seconds into the interval.
    pub fn qdd_at(&self, s: f64) -> f64 {
        self.a + s * self.b
    }
}

impl<'a> Propagation<'a> {
    /// Propagates from the node-0 state interval by interval. The first-order hold is on the
    /// node accelerations, except for a model whose torque is `inertia ∘ q̈` (the diagonal one):
    /// there the node torques over the inertia are the same motion, and holding the torques makes
    /// the torque between nodes their interpolation, exactly, as the model has it.
    pub fn new(problem: &'a Problem, nodes: &'a NodeTrajectory) -> Propagation<'a> {
        let nq = problem.nq();
        let (hold, scale, holds_torque) = match problem.dynamics.diagonal() {
            Some(inertia) => (&nodes.tau, inertia.to_vec(), true),
            None => (&nodes.qdd, vec![1.0; nq], false),
        };
        let n = nodes.q.len().min(nodes.qd.len()).min(hold.len());
        let intervals = nodes.durations.len().min(n.saturating_sub(1));
        let mut node_time = Vec::with_capacity(intervals + 1);
        let mut node_q = Vec::with_capacity(intervals + 1);
        let mut node_qd = Vec::with_capacity(intervals + 1);
        // A malformed row (wrong length) is padded with NaN so every check on it fails.
        let row = |rows: &[Vec<f64>]| -> Vec<f64> {
            (0..nq)
                .map(|j| {
                    rows.first()
                        .and_then(|r| r.get(j))
                        .copied()
                        .unwrap_or(f64::NAN)
                })
                .collect()
        };
        let (q0, qd0) = (row(&nodes.q), row(&nodes.qd));
        node_time.push(0.0);
        node_q.push(q0);
        node_qd.push(qd0);
        let mut prop = Propagation {
            hold,
            scale,
            holds_torque,
            durations: &nodes.durations[..intervals],
            node_time,
            node_q,
            node_qd,
        };
        for k in 0..intervals {
            let h = prop.durations[k];
            let (q, qd): (Vec<f64>, Vec<f64>) = (0..nq)
                .map(|j| {
                    let f = prop.flow(k, j);
                    (f.q_at(h), f.qd_at(h))
                })
                .unzip();
            let t = prop.node_time[k] + h;
            prop.node_time.push(t);
            prop.node_q.push(q);
            prop.node_qd.push(qd);
        }
        prop
    }

    /// Number of intervals.
    pub fn intervals(&self) -> usize {
        self.durations.len()
    }

    /// Final time (s).
    pub fn final_time(&self) -> f64 {
        *self.node_time.last().unwrap_or(&0.0)
    }

    /// Flow of joint `j` on interval `k`, from the rollout's state at node k.
    pub fn flow(&self, k: usize, j: usize) -> JointFlow {
        let u = |i: usize| self.hold[i].get(j).copied().unwrap_or(f64::NAN);
        JointFlow::new(
            self.node_q[k][j],
            self.node_qd[k][j],
            u(k),
            u(k + 1),
            self.scale.get(j).copied().unwrap_or(f64::NAN),
            self.durations[k],
        )
    }

    /// The interval containing `t` and the offset into it: the last interval whose start is
    /// ≤ t (times past t_f fall in the last interval).
    pub fn locate(&self, t: f64) -> (usize, f64) {
        let m = self.intervals();
        if m == 0 {
            return (0, 0.0);
        }
        // node_time is non-decreasing for non-negative durations; partition_point finds the
        // first node strictly after t.
        let after = self.node_time[..m].partition_point(|&tk| tk <= t);
        let k = after.saturating_sub(1).min(m - 1);
        (k, t - self.node_time[k])
    }

    /// Joint values at time `t` into `q`, as [`Self::state_at`] finds them, without allocating.
    pub fn q_into(&self, t: f64, q: &mut Vec<f64>) {
        q.clear();
        if self.intervals() == 0 {
            q.extend_from_slice(&self.node_q[0]);
            return;
        }
        let (k, s) = self.locate(t);
        q.extend((0..self.node_q[0].len()).map(|j| self.flow(k, j).q_at(s)));
    }

    /// (q, q̇, q̈) at time `t` into `state`, without allocating.
    pub fn state_into(&self, t: f64, [q, qd, qdd]: &mut [Vec<f64>; 3]) {
        let nq = self.node_q[0].len();
        for v in [&mut *q, &mut *qd, &mut *qdd] {
            v.clear();
        }
        if self.intervals() == 0 {
            q.extend_from_slice(&self.node_q[0]);
            qd.extend_from_slice(&self.node_qd[0]);
            let first = self.hold.first();
            qdd.extend((0..nq).map(|j| {
                let u = first.and_then(|r| r.get(j)).copied().unwrap_or(f64::NAN);
                u / self.scale.get(j).copied().unwrap_or(f64::NAN)
            }));
            return;
        }
        let (k, s) = self.locate(t);
        for j in 0..nq {
            let f = self.flow(k, j);
            q.push(f.q_at(s));
            qd.push(f.qd_at(s));
            qdd.push(f.qdd_at(s));
        }
    }

    /// The model's torque τ = ID(q, q̇, q̈) at time `t`, given the state there, into `tau`: the
    /// held torque's interpolation when the hold is on the torque, else the model's.
    pub fn torque_into(
        &self,
        dynamics: &Dynamics,
        data: &mut DynamicsData,
        t: f64,
        [q, qd, qdd]: &[Vec<f64>; 3],
        tau: &mut [f64],
    ) {
        let nq = tau.len();
        if [q, qd, qdd].iter().any(|v| v.len() != nq) {
            tau.fill(f64::NAN);
        } else if self.holds_torque {
            if self.intervals() == 0 {
                for (j, t) in tau.iter_mut().enumerate() {
                    *t = self
                        .hold
                        .first()
                        .and_then(|r| r.get(j))
                        .copied()
                        .unwrap_or(f64::NAN);
                }
                return;
            }
            let (k, s) = self.locate(t);
            for (j, t) in tau.iter_mut().enumerate() {
                *t = self.flow(k, j).u_at(s);
            }
        } else {
            dynamics.torque(data, q, qd, qdd, tau);
        }
    }

    /// (q, q̇, q̈) at time `t`.
    pub fn state_at(&self, t: f64) -> [Vec<f64>; 3] {
        let mut state = [Vec::new(), Vec::new(), Vec::new()];
        self.state_into(t, &mut state);
        state
    }
}

/// The output sample times 0, dt, 2dt, … up to `t_final`, plus `t_final` itself exactly unless
/// the last multiple of dt is within [`TIME_EPS`] of it (then that sample *is* t_final).
pub fn sample_times(t_final: f64, dt: f64) -> Vec<f64> {
    if !(t_final.is_finite() && t_final > 0.0) {
        return vec![0.0];
    }
    let mut times = Vec::new();
    let dt = if dt.is_finite() && dt > 0.0 {
        dt
    } else {
        t_final
    };
    let mut i = 0usize;
    loop {
        let t = i as f64 * dt;
        if t >= t_final - TIME_EPS {
            break;
        }
        times.push(t);
        i += 1;
    }
    times.push(t_final);
    times
}

/// Rolls the node trajectory out by single shooting from its node-0 state and samples it at
/// `problem.output_period`, plus the final instant, with the model's torques.
pub fn rollout(problem: &Problem, nodes: &NodeTrajectory) -> DenseTrajectory {
    let prop = Propagation::new(problem, nodes);
    let times = sample_times(prop.final_time(), problem.output_period);
    let samples = times.len();
    let (mut q, mut qd, mut qdd) = (
        Vec::with_capacity(samples),
        Vec::with_capacity(samples),
        Vec::with_capacity(samples),
    );
    let mut tau = Vec::with_capacity(samples);
    let mut ee = Vec::with_capacity(samples);
    let dynamics = &problem.dynamics;
    let mut data = dynamics.data();
    for &t in &times {
        let state = prop.state_at(t);
        let mut taui = vec![f64::NAN; problem.nq()];
        prop.torque_into(dynamics, &mut data, t, &state, &mut taui);
        let [qi, qdi, qddi] = state;
        ee.push(Frames::new(&problem.chain, &qi).ee);
        q.push(qi);
        qd.push(qdi);
        qdd.push(qddi);
        tau.push(taui);
    }
    DenseTrajectory {
        time: times,
        q,
        qd,
        qdd,
        tau,
        ee,
        node_time: prop.node_time,
        node_q: prop.node_q,
        node_qd: prop.node_qd,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verify::test_problem;

    /// Classic RK4 of x = (q, q̇), ẋ = (q̇, τ(t)/I), with steps that stop at every node time
    /// so the torque kinks never fall inside a step.
    fn rk4_state_at(
        problem: &Problem,
        nodes: &NodeTrajectory,
        t_end: f64,
        steps_per_interval: usize,
    ) -> (Vec<f64>, Vec<f64>) {
        let nq = problem.nq();
        let mut q = nodes.q[0].clone();
        let mut qd = nodes.qd[0].clone();
        let mut t0 = 0.0;
        for (k, &h) in nodes.durations.iter().enumerate() {
            if t0 >= t_end {
                break;
            }
            let t1 = (t0 + h).min(t_end);
            let torque = |t: f64, j: usize| {
                nodes.tau[k][j] + (nodes.tau[k + 1][j] - nodes.tau[k][j]) * (t - t0) / h
            };
            let dt = (t1 - t0) / steps_per_interval as f64;
            for step in 0..steps_per_interval {
                let t = t0 + step as f64 * dt;
                for j in 0..nq {
                    let acc = |tt: f64| torque(tt, j) / problem.dynamics.nominal_inertia()[j];
                    let (x, v) = (q[j], qd[j]);
                    let k1 = (v, acc(t));
                    let k2 = (v + 0.5 * dt * k1.1, acc(t + 0.5 * dt));
                    let k3 = (v + 0.5 * dt * k2.1, acc(t + 0.5 * dt));
                    let k4 = (v + dt * k3.1, acc(t + dt));
                    q[j] = x + dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                    qd[j] = v + dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
                }
            }
            t0 += h;
        }
        (q, qd)
    }

    fn wiggly_nodes(problem: &Problem) -> NodeTrajectory {
        let durations = vec![0.13, 0.29, 0.07, 0.21, 0.17];
        let tau = vec![
            vec![1.5, -0.7, 3.0],
            vec![-2.0, 0.4, -1.0],
            vec![0.3, 2.2, 0.0],
            vec![4.0, -1.1, 2.5],
            vec![-0.5, 0.0, -3.0],
            vec![1.0, 1.0, 1.0],
        ];
        let mut nodes = test_problem::nodes_from(problem, vec![0.2, -0.4, 0.05], tau, durations);
        nodes.qd[0] = vec![0.3, -0.2, 0.1];
        // Re-make the nodes consistent with the new initial velocity.
        test_problem::make_consistent(problem, &mut nodes);
        nodes
    }

    #[test]
    fn rollout_matches_a_fine_rk4_integration() {
        let problem = test_problem::problem();
        let nodes = wiggly_nodes(&problem);
        let dense = rollout(&problem, &nodes);
        let mut worst: f64 = 0.0;
        for (i, &t) in dense.time.iter().enumerate() {
            let (q, qd) = rk4_state_at(&problem, &nodes, t, 200);
            for j in 0..problem.nq() {
                worst = worst.max((q[j] - dense.q[i][j]).abs());
                worst = worst.max((qd[j] - dense.qd[i][j]).abs());
            }
        }
        assert!(worst < 1e-10, "rollout vs RK4: {worst}");
        // Node states too.
        for (k, &t) in dense.node_time.iter().enumerate() {
            let (q, qd) = rk4_state_at(&problem, &nodes, t, 200);
            for j in 0..problem.nq() {
                assert!((q[j] - dense.node_q[k][j]).abs() < 1e-10);
                assert!((qd[j] - dense.node_qd[k][j]).abs() < 1e-10);
            }
        }
    }

    #[test]
    fn rollout_ignores_node_states_after_node_zero() {
        let problem = test_problem::problem();
        let nodes = wiggly_nodes(&problem);
        let mut tampered = nodes.clone();
        tampered.q[3][1] += 0.5;
        tampered.qd[4][0] -= 1.0;
        let a = rollout(&problem, &nodes);
        let b = rollout(&problem, &tampered);
        assert_eq!(a.q, b.q);
        assert_eq!(a.qd, b.qd);
    }

    #[test]
    fn analytic_rest_to_rest_ramp() {
        // τ linear from T to −T over [0, t_f] in several intervals: q(t_f) = T t_f²/(6 I),
        // q̇(t_f) = 0, q̇(t_f/2) = T t_f/(4 I).
        let problem = test_problem::problem();
        let nodes = test_problem::ramp_nodes(&problem, 9, 1.2, [2.0, -1.0, 0.5]);
        let dense = rollout(&problem, &nodes);
        let tf = dense.final_time();
        assert!((tf - 1.2).abs() < 1e-12);
        for j in 0..3 {
            let t = [2.0, -1.0, 0.5][j];
            let i = problem.dynamics.nominal_inertia()[j];
            let last = dense.q.len() - 1;
            let expected = nodes.q[0][j] + t * tf * tf / (6.0 * i);
            assert!((dense.q[last][j] - expected).abs() < 1e-12);
            assert!(dense.qd[last][j].abs() < 1e-12);
            let mid = dense.node_qd[4][j];
            assert!((mid - t * tf / (4.0 * i)).abs() < 1e-12);
        }
    }

    #[test]
    fn sample_times_end_exactly_at_the_final_time_without_duplicates() {
        let t = sample_times(1.0, 0.25);
        assert_eq!(t, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        let t = sample_times(1.0 + 1e-12, 0.25);
        assert_eq!(t.len(), 5);
        assert_eq!(*t.last().unwrap(), 1.0 + 1e-12);
        let t = sample_times(1.1, 0.25);
        assert_eq!(t, vec![0.0, 0.25, 0.5, 0.75, 1.0, 1.1]);
        // 0.1 is not exact in binary: 0.3 = 3 × 0.1 within 1e-9 still ends once.
        let t = sample_times(0.3, 0.1);
        assert_eq!(t.len(), 4);
        assert_eq!(*t.last().unwrap(), 0.3);
        assert_eq!(sample_times(0.0, 0.1), vec![0.0]);
    }

    #[test]
    fn dense_torque_is_the_first_order_hold() {
        let problem = test_problem::problem();
        let nodes = wiggly_nodes(&problem);
        let dense = rollout(&problem, &nodes);
        for (i, &t) in dense.time.iter().enumerate() {
            let k = (0..nodes.durations.len())
                .rev()
                .find(|&k| dense.node_time[k] <= t)
                .unwrap();
            let frac = (t - dense.node_time[k]) / nodes.durations[k];
            for j in 0..3 {
                let expected = nodes.tau[k][j] + (nodes.tau[k + 1][j] - nodes.tau[k][j]) * frac;
                assert!((dense.tau[i][j] - expected).abs() < 1e-12);
            }
        }
        let last = dense.tau.last().unwrap();
        assert!((last[0] - 1.0).abs() < 1e-12);
    }
}
