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
    let zeros = || vec![0.0; n];
    let mut replay = Replay {
        problem,
        prop,
        data: problem.dynamics.data(),
        plan: [zeros(), zeros(), zeros()],
        tau: [zeros(), zeros(), zeros()],
        stage_q: zeros(),
        v: [zeros(), zeros(), zeros()],
        a: [zeros(), zeros(), zeros(), zeros()],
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
        replay.torque_at(k, 0.0, 2);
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

/// What one replay reuses from step to step, so that its steps allocate nothing.
struct Replay<'a> {
    problem: &'a Problem,
    prop: &'a Propagation<'a>,
    data: DynamicsData,
    /// The planned (q, q̇, q̈) at the time at hand.
    plan: [Vec<f64>; 3],
    /// The planned torque at a step's start, middle and end (the middle serves two stages; the
    /// end, computed last, is the next step's start).
    tau: [Vec<f64>; 3],
    /// A stage's configuration.
    stage_q: Vec<f64>,
    /// The velocities of stages 2, 3, 4.
    v: [Vec<f64>; 3],
    /// The accelerations of stages 1…4.
    a: [Vec<f64>; 4],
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

    /// The planned torque at `s` seconds into interval k, into `self.tau[slot]`.
    fn torque_at(&mut self, k: usize, s: f64, slot: usize) {
        self.plan_at(k, s);
        let [pq, pqd, pqdd] = &self.plan;
        (self.problem.dynamics).torque(&mut self.data, pq, pqd, pqdd, &mut self.tau[slot]);
    }

    /// `self.a[stage]` = FD(`self.stage_q`, q̇, τ_`slot`), q̇ the start's or stage v's;
    /// `None` if singular or not finite.
    fn acceleration(&mut self, stage: usize, slot: usize, qd: Option<&[f64]>) -> Option<()> {
        let qd = match qd {
            Some(qd) => qd,
            None => &self.v[stage - 1],
        };
        let out = &mut self.a[stage];
        (self.problem.dynamics)
            .acceleration(&mut self.data, &self.stage_q, qd, &self.tau[slot], out)
            .ok()?;
        out.iter().all(|a| a.is_finite()).then_some(())
    }

    /// One RK4 step of dt from `s` seconds into interval k (whose start torque is in
    /// `self.tau[2]`); `None` if it fails.
    fn step(&mut self, k: usize, s: f64, dt: f64, q: &mut [f64], qd: &mut [f64]) -> Option<()> {
        let n = q.len();
        self.tau.swap(0, 2);
        self.torque_at(k, s + dt / 2.0, 1);
        self.torque_at(k, s + dt, 2);
        self.stage_q.copy_from_slice(q);
        self.acceleration(0, 0, Some(qd))?;
        // Stages 2 and 3 at the middle, 4 at the end: x + c·(velocity, acceleration) of the
        // stage before.
        for (stage, c, slot) in [(1, dt / 2.0, 1), (2, dt / 2.0, 1), (3, dt, 2)] {
            for j in 0..n {
                let v_before = if stage == 1 {
                    qd[j]
                } else {
                    self.v[stage - 2][j]
                };
                self.stage_q[j] = q[j] + c * v_before;
                self.v[stage - 1][j] = qd[j] + c * self.a[stage - 1][j];
            }
            self.acceleration(stage, slot, None)?;
        }
        let ([v2, v3, v4], [a1, a2, a3, a4]) = (&self.v, &self.a);
        for j in 0..n {
            q[j] += dt / 6.0 * (qd[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j]);
            qd[j] += dt / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]);
        }
        Some(())
    }
}
