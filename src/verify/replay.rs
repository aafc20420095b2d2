//! The plan's torques replayed through the dynamics model's *forward* dynamics: does applying
//! τ(t) to the robot make the planned motion?
//!
//! An independent path from the rollout and the solver (which only ever evaluate the inverse
//! dynamics τ = ID(q, q̇, q̈)): from the plan's start state x₀ = (q₀, q̇₀), classic RK4 integrates
//! ẋ = (q̇, FD(q, q̇, τ(t))) — the articulated-body algorithm for the rigid body — with the
//! torque τ(t) = ID of the planned motion evaluated exactly at every stage time, in substeps of
//! at most [`REPLAY_STEP`] that end on every node time (where the plan's jerk jumps). The drift
//! is the largest difference between the replayed and the planned state at the substep ends.
//!
//! It measures the integration error (RK4 is exact for the diagonal model's cubics), grown by
//! whatever instability the open-loop arm has (a few per second for an arm under gravity), and
//! any disagreement between the model's inverse and forward dynamics.

use super::checks::worse;
use super::rollout::Propagation;
use crate::dynamics::{DynamicsData, DynamicsModel};
use crate::problem::Problem;

/// Longest RK4 substep of the replay (s).
pub const REPLAY_STEP: f64 = 1e-3;

/// Cap on the substeps of the whole replay (the step grows past it).
const MAX_STEPS: usize = 100_000;

/// Max over the replay's substep ends of |q − q_plan| and |q̇ − q̇_plan| (rad, m, rad/s, m/s);
/// NaN when the plan or the replay is not finite, or the forward dynamics are singular.
pub(crate) fn replay_drift(problem: &Problem, prop: &Propagation) -> f64 {
    let n = problem.nq();
    let Some(x0) = prop.node_q.first().zip(prop.node_qd.first()) else {
        return f64::NAN;
    };
    let total = prop.final_time();
    let step = if total.is_finite() && total / REPLAY_STEP > MAX_STEPS as f64 {
        total / MAX_STEPS as f64
    } else {
        REPLAY_STEP
    };
    let mut replay = Replay {
        problem,
        prop,
        data: problem.dynamics.data(),
        plan: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
        tau: vec![0.0; n],
    };
    let (mut q, mut qd) = (x0.0.clone(), x0.1.clone());
    let mut worst: f64 = 0.0;
    for k in 0..prop.intervals() {
        let h = prop.durations[k];
        if !(h.is_finite() && h >= 0.0) {
            return f64::NAN;
        }
        let steps = ((h / step).ceil() as usize).clamp(1, MAX_STEPS);
        let dt = h / steps as f64;
        for i in 0..steps {
            let s = i as f64 * dt;
            if replay.step(k, s, dt, &mut q, &mut qd).is_none() {
                return f64::NAN;
            }
            replay.plan_at(k, s + dt);
            for j in 0..n {
                worst = worse(worst, (q[j] - replay.plan[0][j]).abs());
                worst = worse(worst, (qd[j] - replay.plan[1][j]).abs());
            }
        }
    }
    worst
}

/// What one replay reuses from step to step.
struct Replay<'a> {
    problem: &'a Problem,
    prop: &'a Propagation<'a>,
    data: DynamicsData,
    /// The planned (q, q̇, q̈) at the time at hand.
    plan: [Vec<f64>; 3],
    tau: Vec<f64>,
}

impl Replay<'_> {
    /// The planned state at `s` seconds into interval k, into `self.plan`.
    fn plan_at(&mut self, k: usize, s: f64) {
        for j in 0..self.problem.nq() {
            let f = self.prop.flow(k, j);
            self.plan[0][j] = f.q_at(s);
            self.plan[1][j] = f.qd_at(s);
            self.plan[2][j] = f.qdd_at(s);
        }
    }

    /// The replay's acceleration at state (q, q̇), `s` seconds into interval k: the forward
    /// dynamics under the planned torque there.
    fn acceleration(&mut self, k: usize, s: f64, q: &[f64], qd: &[f64]) -> Option<Vec<f64>> {
        self.plan_at(k, s);
        let dynamics = &self.problem.dynamics;
        let [pq, pqd, pqdd] = &self.plan;
        dynamics.torque(&mut self.data, pq, pqd, pqdd, &mut self.tau);
        let mut qdd = vec![0.0; q.len()];
        dynamics
            .acceleration(&mut self.data, q, qd, &self.tau, &mut qdd)
            .ok()?;
        qdd.iter().all(|a| a.is_finite()).then_some(qdd)
    }

    /// One RK4 step of dt from `s` seconds into interval k; `None` if it fails.
    fn step(&mut self, k: usize, s: f64, dt: f64, q: &mut [f64], qd: &mut [f64]) -> Option<()> {
        let along = |x: &[f64], dx: &[f64], c: f64| -> Vec<f64> {
            x.iter().zip(dx).map(|(x, d)| x + c * d).collect()
        };
        let (k1q, k1v) = (qd.to_vec(), self.acceleration(k, s, q, qd)?);
        let (q2, v2) = (along(q, &k1q, dt / 2.0), along(qd, &k1v, dt / 2.0));
        let k2v = self.acceleration(k, s + dt / 2.0, &q2, &v2)?;
        let (q3, v3) = (along(q, &v2, dt / 2.0), along(qd, &k2v, dt / 2.0));
        let k3v = self.acceleration(k, s + dt / 2.0, &q3, &v3)?;
        let (q4, v4) = (along(q, &v3, dt), along(qd, &k3v, dt));
        let k4v = self.acceleration(k, s + dt, &q4, &v4)?;
        for j in 0..q.len() {
            q[j] += dt / 6.0 * (k1q[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j]);
            qd[j] += dt / 6.0 * (k1v[j] + 2.0 * k2v[j] + 2.0 * k3v[j] + k4v[j]);
        }
        Some(())
    }
}
