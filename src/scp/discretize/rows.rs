//! The linearised rows: a path constraint at an interval's worst point ([`PathRow`], with the
//! chain rule through the interval flow), at a node ([`NodeRow`]), a length bound's cone
//! ([`Cone`]), and the end-effector at a waypoint ([`WaypointPoint`]).

use nalgebra::{Matrix3xX, Vector3};

use super::super::constraints::{Gradient, PathConstraint, PointKinematics};
use super::super::interval::{IntervalPoint, IntervalRef};
use super::super::joint_vec::JointVec;
use super::Discretizer;
use super::scan::{Sample, Scratch, Workspace};

/// Partial derivatives of a scalar on interval k with respect to that interval's variables
/// (node k's q, w, a, node k+1's a, the fraction r_k) and the final time T.
#[derive(Clone, Debug)]
pub struct RowCoefficients {
    pub q0: JointVec,
    pub w0: JointVec,
    pub a0: JointVec,
    pub a1: JointVec,
    pub r: f64,
    pub t: f64,
}

impl RowCoefficients {
    pub(super) fn zeros(n: usize) -> Self {
        RowCoefficients {
            q0: JointVec::zeros(n),
            w0: JointVec::zeros(n),
            a0: JointVec::zeros(n),
            a1: JointVec::zeros(n),
            r: 0.0,
            t: 0.0,
        }
    }

    /// Whether any partial derivative is nonzero.
    pub fn any_nonzero(&self) -> bool {
        let nonzero = |v: &JointVec| v.iter().any(|&x| x != 0.0);
        nonzero(&self.q0)
            || nonzero(&self.w0)
            || nonzero(&self.a0)
            || nonzero(&self.a1)
            || self.r != 0.0
            || self.t != 0.0
    }

    /// Adds `scale · ∂g/∂(interval variables)` by the chain rule through the scaled flow at
    /// `point` (whose `qd` is w(σ) and `a` the control u(σ) = (1 − σ) a₀ + σ a₁), the physical
    /// velocity q̇ = w / T and the physical acceleration q̈ = m u / T² (m = 1/s per joint).
    pub(super) fn add_chain(
        &mut self,
        point: &IntervalPoint,
        grad: &Gradient,
        scale: f64,
        t_final: f64,
        inv_inertia: &[f64],
    ) {
        let (q0, w0, a0, a1) = (&mut *self.q0, &mut *self.w0, &mut *self.a0, &mut *self.a1);
        for j in 0..q0.len() {
            if grad.qdd[j] != 0.0 {
                let t2 = t_final * t_final;
                let ga = grad.qdd[j] * scale * inv_inertia[j] / t2;
                a0[j] += ga * (1.0 - point.sigma);
                a1[j] += ga * point.sigma;
                self.t -= 2.0 * ga * point.a[j] / t_final;
            }
            // Most entries are zero (every joint but one for a limit, the joints after a
            // keypoint's for a clearance) and would add exact zeros.
            if grad.q[j] == 0.0 && grad.qd[j] == 0.0 {
                continue;
            }
            let (gq, gw) = (grad.q[j] * scale, grad.qd[j] * scale / t_final);
            q0[j] += gq;
            w0[j] += gq * point.dq_dqd0 + gw;
            a0[j] += gq * point.dq_da0[j] + gw * point.dqd_da0[j];
            a1[j] += gq * point.dq_da1[j] + gw * point.dqd_da1[j];
            self.r += gq * point.dq_dh[j] + gw * point.dqd_dh[j];
            self.t -= gw * point.qd[j] / t_final;
        }
    }
}

/// One linearised path constraint: constraint `constraint` on interval `interval` at its worst
/// point σ.
#[derive(Clone, Debug)]
pub struct PathRow {
    pub interval: usize,
    pub constraint: usize,
    /// Where in the interval the row sits (σ = t/h ∈ [0, 1]).
    pub sigma: f64,
    /// The interval's maximum of g (≤ 0 satisfied).
    pub value: f64,
    pub coefficients: RowCoefficients,
    /// For a bound on a vector's length, the vector's linearisation at the same point.
    pub cone: Option<Box<Cone<RowCoefficients>>>,
}

/// The linearisation of `|u| ≤ radius` at a point ([`PathConstraint::cone`]): u and, per
/// component, its partial derivatives (`C` as for the scalar row of the same point).
#[derive(Clone, Debug)]
pub struct Cone<C> {
    pub u: Vector3<f64>,
    pub radius: f64,
    pub coefficients: [C; 3],
}

/// One linearised path constraint at a node:
/// `value + ∂g/∂q δq_k + ∂g/∂w δw_k + ∂g/∂a δa_k + ∂g/∂T δT ≤ 0` (∂g/∂a is zero but for
/// torque limits).
#[derive(Clone, Debug)]
pub struct NodeRow {
    pub node: usize,
    pub constraint: usize,
    pub value: f64,
    pub grad_q: JointVec,
    pub grad_w: JointVec,
    pub grad_a: JointVec,
    pub grad_t: f64,
    /// For a bound on a vector's length (a function of q alone), ∂u/∂q at the node.
    pub cone: Option<Box<Cone<JointVec>>>,
}

/// End-effector position at a waypoint's node and its Jacobian.
#[derive(Clone, Debug)]
pub struct WaypointPoint {
    pub position: Vector3<f64>,
    pub jacobian: Matrix3xX<f64>,
}

impl Discretizer<'_> {
    /// Appends the path rows of interval k (scanned into `ws`): each at its instance's worst
    /// point or fixed sample.
    pub(super) fn path_rows(
        &self,
        ws: &mut Workspace,
        iv: &IntervalRef,
        k: usize,
        t_final: f64,
        rows: &mut Vec<PathRow>,
    ) {
        let n = self.layout.nq;
        let Workspace {
            samples,
            refined,
            values,
            scratch: Scratch { grad, columns },
            ..
        } = ws;
        for &(_, c, sample) in self.interval_instances(k) {
            let constraint = &self.constraints[c];
            let (Sample { point, at }, value) = match sample {
                None => self.worst_point(iv, constraint, samples, refined, values, t_final),
                Some(i) => (&samples[i], constraint.value(&samples[i].at)),
            };
            let mut coefficients = RowCoefficients::zeros(n);
            constraint.gradient(at, grad);
            coefficients.add_chain(point, grad, 1.0, t_final, &self.inv_inertia);
            let cone = constraint.cone(at, columns).map(|(u, radius)| {
                let mut component = |i: usize| {
                    let mut c = RowCoefficients::zeros(n);
                    grad.qd.iter_mut().for_each(|v| *v = 0.0);
                    grad.qdd.iter_mut().for_each(|v| *v = 0.0);
                    for (g, column) in grad.q.iter_mut().zip(columns.iter()) {
                        *g = column[i];
                    }
                    c.add_chain(point, grad, 1.0, t_final, &self.inv_inertia);
                    c
                };
                let coefficients = [component(0), component(1), component(2)];
                Box::new(Cone {
                    u,
                    radius,
                    coefficients,
                })
            });
            rows.push(PathRow {
                interval: k,
                constraint: c,
                sigma: point.sigma,
                value,
                coefficients,
                cone,
            });
        }
    }

    /// Appends the rows of node k, whose kinematics are `at`.
    pub(super) fn node_rows(
        &self,
        k: usize,
        at: &PointKinematics,
        Scratch { grad, columns }: &mut Scratch,
        t_final: f64,
        rows: &mut Vec<NodeRow>,
    ) {
        for &(_, c) in self.node_instances_of(k) {
            let constraint = &self.constraints[c];
            let value = constraint.value_and_gradient(at, grad);
            let cone = constraint.cone(at, columns).map(|(u, radius)| {
                let component = |i: usize| {
                    let mut c = JointVec::zeros(columns.len());
                    for (v, column) in c.iter_mut().zip(columns.iter()) {
                        *v = column[i];
                    }
                    c
                };
                Box::new(Cone {
                    u,
                    radius,
                    coefficients: [component(0), component(1), component(2)],
                })
            });
            let mut grad_w = JointVec::from_slice(&grad.qd);
            grad_w.iter_mut().for_each(|g| *g /= t_final);
            let mut grad_t = -grad.qd.iter().zip(&at.qd).map(|(g, v)| g * v).sum::<f64>() / t_final;
            // q̈ = m a / T²: ∂/∂a = m / T², ∂/∂T = −2 q̈ / T.
            let mut grad_a = JointVec::zeros(grad.qdd.len());
            if grad.qdd.iter().any(|g| *g != 0.0) {
                let t2 = t_final * t_final;
                for (j, g) in grad.qdd.iter().enumerate() {
                    grad_a[j] = g * self.inv_inertia[j] / t2;
                    grad_t -= 2.0 * g * at.qdd[j] / t_final;
                }
            }
            rows.push(NodeRow {
                node: k,
                constraint: c,
                value,
                grad_q: JointVec::from_slice(&grad.q),
                grad_w,
                grad_a,
                grad_t,
                cone,
            });
        }
    }
}
