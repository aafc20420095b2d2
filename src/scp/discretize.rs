//! Discretisation and linearisation at a trajectory z: everything the convex subproblem and the
//! merit function need, computed once per candidate.
//!
//! - Dynamics: the exact interval flow F and its derivatives ([`super::interval`]); defects
//!   `x_{k+1} − F(z)` (multiple shooting).
//! - Path constraints: on each interval, each constraint is scanned at `scan_points` and its
//!   worst point refined; the row is the constraint's linearisation there. By the envelope
//!   theorem that is the linearisation of the interval's maximum, so a feasible step keeps the
//!   constraint at every instant, not only at samples.
//! - CTCS: `Δ_{g,k} = ∫ Σ max(0, g)² dt` over each interval by Gauss–Legendre quadrature, with
//!   its gradient; the subproblem bounds each increment (the integrator state y_g would be
//!   their running sum).
//! - Waypoints: the end-effector position and its Jacobian at each waypoint's node.

use std::cell::{Ref, RefCell};
use std::fmt;
use std::ops::{Deref, DerefMut};

use nalgebra::{Matrix3xX, Vector3};

use super::ScpSettings;
use super::constraints::{Constraint, Gradient, PathConstraint, PointKinematics, capsule_boxes};
use super::interval::{IntervalPoint, IntervalRef};
use super::layout::Layout;
use super::quadrature::gauss_legendre;
use crate::kinematics::geometry::Aabb;
use crate::kinematics::point_jacobian;
use crate::problem::Problem;

/// One value per joint, read as a slice. Stored inline for chains of up to
/// [`PerJoint::INLINE`] joints, on the heap beyond: a linearisation makes thousands of rows,
/// and four of these per row were most of its allocations.
#[derive(Clone)]
pub enum PerJoint {
    Inline {
        len: usize,
        values: [f64; PerJoint::INLINE],
    },
    Heap(Vec<f64>),
}

impl PerJoint {
    pub const INLINE: usize = 8;

    fn zeros(n: usize) -> Self {
        if n <= Self::INLINE {
            PerJoint::Inline {
                len: n,
                values: [0.0; Self::INLINE],
            }
        } else {
            PerJoint::Heap(vec![0.0; n])
        }
    }

    fn from_slice(values: &[f64]) -> Self {
        let mut out = PerJoint::zeros(values.len());
        out.copy_from_slice(values);
        out
    }
}

impl Deref for PerJoint {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        match self {
            PerJoint::Inline { len, values } => &values[..*len],
            PerJoint::Heap(values) => values,
        }
    }
}

impl DerefMut for PerJoint {
    fn deref_mut(&mut self) -> &mut [f64] {
        match self {
            PerJoint::Inline { len, values } => &mut values[..*len],
            PerJoint::Heap(values) => values,
        }
    }
}

impl fmt::Debug for PerJoint {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        self.deref().fmt(f)
    }
}

/// Partial derivatives of a scalar on interval k with respect to that interval's variables
/// (node k's q, w, a, node k+1's a, the fraction r_k) and the final time T.
#[derive(Clone, Debug)]
pub struct RowCoefficients {
    pub q0: PerJoint,
    pub w0: PerJoint,
    pub a0: PerJoint,
    pub a1: PerJoint,
    pub r: f64,
    pub t: f64,
}

impl RowCoefficients {
    fn zeros(n: usize) -> Self {
        RowCoefficients {
            q0: PerJoint::zeros(n),
            w0: PerJoint::zeros(n),
            a0: PerJoint::zeros(n),
            a1: PerJoint::zeros(n),
            r: 0.0,
            t: 0.0,
        }
    }

    /// Whether any partial derivative is nonzero.
    pub fn any_nonzero(&self) -> bool {
        let nonzero = |v: &PerJoint| v.iter().any(|&x| x != 0.0);
        nonzero(&self.q0)
            || nonzero(&self.w0)
            || nonzero(&self.a0)
            || nonzero(&self.a1)
            || self.r != 0.0
            || self.t != 0.0
    }

    /// Adds `scale · ∂g/∂(interval variables)` by the chain rule through the scaled flow at
    /// `point` (whose `qd` is w(σ)) and the physical velocity q̇ = w / T.
    fn add_chain(&mut self, point: &IntervalPoint, grad: &Gradient, scale: f64, t_final: f64) {
        let (q0, w0, a0, a1) = (&mut *self.q0, &mut *self.w0, &mut *self.a0, &mut *self.a1);
        for j in 0..q0.len() {
            // Most entries are zero (every joint but one for a limit, the joints after a
            // keypoint's for a clearance) and would add exact zeros.
            if grad.q[j] == 0.0 && grad.qd[j] == 0.0 {
                continue;
            }
            let (gq, gw) = (grad.q[j] * scale, grad.qd[j] * scale / t_final);
            q0[j] += gq;
            w0[j] += gq * point.dq_dqd0 + gw;
            a0[j] += gq * point.dq_dtau0[j] + gw * point.dqd_dtau0[j];
            a1[j] += gq * point.dq_dtau1[j] + gw * point.dqd_dtau1[j];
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

/// One linearised path constraint at a node: `value + ∂g/∂q δq_k + ∂g/∂w δw_k + ∂g/∂T δT ≤ 0`.
#[derive(Clone, Debug)]
pub struct NodeRow {
    pub node: usize,
    pub constraint: usize,
    pub value: f64,
    pub grad_q: PerJoint,
    pub grad_w: PerJoint,
    pub grad_t: f64,
    /// For a bound on a vector's length (a function of q alone), ∂u/∂q at the node.
    pub cone: Option<Box<Cone<PerJoint>>>,
}

/// End-effector position at a waypoint's node and its Jacobian.
#[derive(Clone, Debug)]
pub struct WaypointPoint {
    pub position: Vector3<f64>,
    pub jacobian: Matrix3xX<f64>,
}

/// The linearisation at one trajectory.
#[derive(Clone, Debug)]
pub struct Linearization {
    /// Interval flows at σ = 1 (end state and its derivatives), one per interval.
    pub flows: Vec<IntervalPoint>,
    /// `x_{k+1} − F(z)` per interval and state component (q, q̇).
    pub defects: Vec<f64>,
    /// CTCS increments Δ_{g,k} (index g·(N−1) + k) and their gradients.
    pub ctcs: Vec<(f64, RowCoefficients)>,
    pub path: Vec<PathRow>,
    /// Kinematic constraints at the nodes: an interval's worst point can only hold one place,
    /// and constraints often bind at both ends of an interval at once.
    pub nodes: Vec<NodeRow>,
    pub waypoints: Vec<WaypointPoint>,
}

impl Linearization {
    /// Σ max(0, g) over every path and node row: the violation the merit penalises.
    pub fn path_violation(&self) -> f64 {
        self.path.iter().map(|r| r.value.max(0.0)).sum::<f64>()
            + self.nodes.iter().map(|r| r.value.max(0.0)).sum::<f64>()
    }
}

/// Discretises and linearises trajectories of one problem.
pub struct Discretizer<'a> {
    pub problem: &'a Problem,
    pub layout: Layout,
    pub constraints: Vec<Constraint>,
    /// (interval, constraint, scan sample) of each path row, in row order: the sample is
    /// `None` for the interval's worst point, or a fixed interior scan index.
    pub instances: Vec<(usize, usize, Option<usize>)>,
    /// (node, constraint) pairs that get a node row, in row order.
    pub node_instances: Vec<(usize, usize)>,
    inv_inertia: Vec<f64>,
    scan: usize,
    quadrature: Vec<(f64, f64)>,
    /// Storage every linearisation reuses, so that evaluating points allocates nothing.
    workspace: RefCell<Workspace>,
    /// The refined worst point of the row at hand, evaluated in place by [`Self::worst_point`]
    /// (rows are made one at a time).
    refined: RefCell<(IntervalPoint, PointKinematics)>,
    /// The scan values of the row at hand.
    values: RefCell<Vec<f64>>,
}

/// The points [`Discretizer::linearize`] evaluates in place, interval after interval.
struct Workspace {
    samples: Vec<(IntervalPoint, PointKinematics)>,
    gauss_point: (IntervalPoint, PointKinematics),
    /// The capsules' bounding boxes at the quadrature point.
    boxes: Vec<Aabb>,
    node: PointKinematics,
    /// A cone constraint's Jacobian columns ∂u/∂qⱼ.
    columns: Vec<Vector3<f64>>,
}

/// Storage for [`Discretizer::evaluate_into`].
fn unevaluated(problem: &Problem) -> (IntervalPoint, PointKinematics) {
    (
        IntervalPoint::zeros(problem.nq()),
        PointKinematics::unevaluated(&problem.chain),
    )
}

/// A worst point: one of the scan samples, or the refined point the discretizer holds.
enum Worst<'a, T> {
    Sample(&'a T),
    Refined(Ref<'a, T>),
}

impl<T> Deref for Worst<'_, T> {
    type Target = T;

    fn deref(&self) -> &T {
        match self {
            Worst::Sample(t) => t,
            Worst::Refined(t) => t,
        }
    }
}

impl<'a> Discretizer<'a> {
    pub fn new(problem: &'a Problem, settings: &ScpSettings) -> Self {
        let constraints = Constraint::all(problem, settings);
        let n_groups = 1 + problem.orientation_windows.len();
        let layout = Layout {
            nq: problem.nq(),
            n_nodes: problem.n_nodes,
            n_groups,
        };
        // Kinematic constraints are often active along whole stretches (an orientation window
        // held at its bound), which one worst point per interval cannot hold: they also get rows
        // at fixed interior samples.
        let fixed: Vec<usize> = (1..=settings.interior_samples)
            .map(|i| i * settings.scan_points / (settings.interior_samples + 1))
            .filter(|&i| i > 0 && i < settings.scan_points)
            .collect();
        let mut instances = Vec::new();
        for k in 0..layout.n_intervals() {
            for (c, constraint) in constraints.iter().enumerate() {
                if constraint.applies_on(problem, k) {
                    instances.push((k, c, None));
                    if constraint.single_joint().is_none() {
                        instances.extend(fixed.iter().map(|&i| (k, c, Some(i))));
                    }
                }
            }
        }
        let mut node_instances = Vec::new();
        for k in 0..layout.n_nodes {
            for (c, constraint) in constraints.iter().enumerate() {
                if constraint.applies_at_node(problem, k) {
                    node_instances.push((k, c));
                }
            }
        }
        let workspace = Workspace {
            samples: (0..=settings.scan_points)
                .map(|_| unevaluated(problem))
                .collect(),
            gauss_point: unevaluated(problem),
            boxes: Vec::with_capacity(problem.capsules.len()),
            node: PointKinematics::unevaluated(&problem.chain),
            columns: vec![Vector3::zeros(); problem.nq()],
        };
        Discretizer {
            problem,
            layout,
            constraints,
            instances,
            node_instances,
            inv_inertia: problem.inertia.iter().map(|i| 1.0 / i).collect(),
            scan: settings.scan_points,
            quadrature: gauss_legendre(settings.quadrature_points),
            workspace: RefCell::new(workspace),
            refined: RefCell::new(unevaluated(problem)),
            values: RefCell::new(Vec::with_capacity(settings.scan_points + 1)),
        }
    }

    /// The interval k of trajectory z, in scaled variables: the flow of (q, w) under a with
    /// duration r (see [`super::layout`]).
    pub fn interval<'z>(&'z self, z: &'z [f64], k: usize) -> IntervalRef<'z> {
        let l = &self.layout;
        let n = l.nq;
        let node = |k: usize| &z[l.node(k)];
        IntervalRef {
            q0: &node(k)[..n],
            qd0: &node(k)[n..2 * n],
            tau0: &node(k)[2 * n..],
            tau1: &node(k + 1)[2 * n..],
            h: z[l.r(k)],
            inv_inertia: &self.inv_inertia,
        }
    }

    /// Linearises everything at z.
    pub fn linearize(&self, z: &[f64]) -> Linearization {
        let l = &self.layout;
        let n = l.nq;
        let chain = &self.problem.chain;
        let mut flows = Vec::with_capacity(l.n_intervals());
        let mut ctcs = vec![(0.0, RowCoefficients::zeros(n)); l.n_groups * l.n_intervals()];
        let mut path = Vec::with_capacity(self.instances.len());
        let mut nodes = Vec::with_capacity(self.node_instances.len());
        let mut node_instances = &self.node_instances[..];
        let mut grad = Gradient::zeros(n);
        let mut instance = self.instances.iter().peekable();
        let t_final = z[l.t_final()];
        let mut workspace = self.workspace.borrow_mut();
        let Workspace {
            samples,
            gauss_point,
            boxes,
            node: at,
            columns,
        } = &mut *workspace;
        for k in 0..l.n_intervals() {
            let iv = self.interval(z, k);
            flows.push(iv.point(1.0));
            // Scan, then refine each constraint's worst point.
            for (i, sample) in samples.iter_mut().enumerate() {
                self.evaluate_into(&iv, i as f64 / self.scan as f64, t_final, n, sample);
                sample.1.update_twists(chain);
            }
            // Node k is the first sample: σ = 0 reproduces its q and w exactly.
            let node = &samples[0].1;
            node_instances = self.push_node_rows(
                k,
                node,
                node_instances,
                t_final,
                (&mut grad, columns),
                &mut nodes,
            );
            while let Some(&&(ki, c, sample)) = instance.peek() {
                if ki != k {
                    break;
                }
                instance.next();
                let constraint = &self.constraints[c];
                let (point, at, value) = match sample {
                    None => self.worst_point(&iv, constraint, samples, t_final),
                    Some(i) => {
                        let (point, at) = &samples[i];
                        (
                            Worst::Sample(point),
                            Worst::Sample(at),
                            constraint.value(at),
                        )
                    }
                };
                let mut coefficients = RowCoefficients::zeros(n);
                constraint.gradient(&at, &mut grad);
                coefficients.add_chain(&point, &grad, 1.0, t_final);
                let cone = constraint.cone(&at, columns).map(|(u, radius)| {
                    let mut component = |i: usize| {
                        let mut c = RowCoefficients::zeros(n);
                        grad.qd.iter_mut().for_each(|v| *v = 0.0);
                        for (g, column) in grad.q.iter_mut().zip(columns.iter()) {
                            *g = column[i];
                        }
                        c.add_chain(&point, &grad, 1.0, t_final);
                        c
                    };
                    let coefficients = [component(0), component(1), component(2)];
                    Box::new(Cone {
                        u,
                        radius,
                        coefficients,
                    })
                });
                path.push(PathRow {
                    interval: k,
                    constraint: c,
                    sigma: point.sigma,
                    value,
                    coefficients,
                    cone,
                });
            }
            // CTCS quadrature.
            for &(sigma, weight) in &self.quadrature {
                self.evaluate_into(&iv, sigma, t_final, n, gauss_point);
                let (point, at) = &mut *gauss_point;
                capsule_boxes(&self.problem.capsules, at, boxes);
                for constraint in self
                    .constraints
                    .iter()
                    .filter(|c| c.applies_on(self.problem, k))
                {
                    // Only violations count: most capsules are clear by their boxes alone.
                    if constraint.clearly_satisfied(boxes) {
                        continue;
                    }
                    let g = constraint.value(at);
                    if g <= 0.0 {
                        continue;
                    }
                    let (delta, coefficients) =
                        &mut ctcs[constraint.ctcs_group() * l.n_intervals() + k];
                    // Δ = T r Σ wᵢ max(0, gᵢ)² (dt = T r dσ).
                    let r = iv.h;
                    *delta += t_final * r * weight * g * g;
                    coefficients.r += t_final * weight * g * g;
                    coefficients.t += r * weight * g * g;
                    at.update_twists(chain);
                    constraint.gradient(at, &mut grad);
                    coefficients.add_chain(point, &grad, t_final * r * weight * 2.0 * g, t_final);
                }
            }
        }
        let mut defects = Vec::with_capacity(l.n_intervals() * 2 * n);
        for (k, flow) in flows.iter().enumerate() {
            for j in 0..n {
                defects.push(z[l.q(k + 1, j)] - flow.q[j]);
            }
            for j in 0..n {
                defects.push(z[l.w(k + 1, j)] - flow.qd[j]);
            }
        }
        // The last node is no interval's first sample.
        let last = l.n_nodes - 1;
        let x = &z[l.node(last)];
        at.update(chain, &x[..n], x[n..2 * n].iter().map(|w| w / t_final), n);
        at.update_twists(chain);
        self.push_node_rows(
            last,
            at,
            node_instances,
            t_final,
            (&mut grad, columns),
            &mut nodes,
        );
        let waypoints = self
            .problem
            .waypoints
            .iter()
            .map(|w| {
                let q = &z[l.node(w.node)][..n];
                let frames = crate::kinematics::Frames::new(chain, q);
                let position = frames.ee.translation.vector;
                WaypointPoint {
                    position,
                    jacobian: point_jacobian(&frames, n, &position),
                }
            })
            .collect();
        Linearization {
            flows,
            defects,
            ctcs,
            path,
            nodes,
            waypoints,
        }
    }

    /// Appends the rows of node k, whose kinematics are `at`, from the leading entries of
    /// `instances` (node k's); returns the rest.
    fn push_node_rows<'i>(
        &self,
        k: usize,
        at: &PointKinematics,
        instances: &'i [(usize, usize)],
        t_final: f64,
        (grad, columns): (&mut Gradient, &mut [Vector3<f64>]),
        rows: &mut Vec<NodeRow>,
    ) -> &'i [(usize, usize)] {
        let count = instances.iter().take_while(|&&(node, _)| node == k).count();
        for &(_, c) in &instances[..count] {
            let constraint = &self.constraints[c];
            let value = constraint.value_and_gradient(at, grad);
            let cone = constraint.cone(at, columns).map(|(u, radius)| {
                let component = |i: usize| {
                    let mut c = PerJoint::zeros(columns.len());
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
            let mut grad_w = PerJoint::from_slice(&grad.qd);
            grad_w.iter_mut().for_each(|g| *g /= t_final);
            rows.push(NodeRow {
                node: k,
                constraint: c,
                value,
                grad_q: PerJoint::from_slice(&grad.q),
                grad_w,
                grad_t: -grad.qd.iter().zip(&at.qd).map(|(g, v)| g * v).sum::<f64>() / t_final,
                cone,
            });
        }
        &instances[count..]
    }

    /// The scaled interval point at σ and the kinematics of its physical state (the tests'
    /// reference; the solver evaluates in place).
    #[cfg(test)]
    fn evaluate(
        &self,
        iv: &IntervalRef,
        sigma: f64,
        t_final: f64,
    ) -> (IntervalPoint, PointKinematics) {
        let mut out = unevaluated(self.problem);
        self.evaluate_into(iv, sigma, t_final, self.layout.nq, &mut out);
        out.1.update_twists(&self.problem.chain);
        out
    }

    /// [`Self::evaluate`] into `out`, with the kinematics of the first `joints` joints only and
    /// without their twists (see [`PointKinematics::update_twists`]).
    fn evaluate_into(
        &self,
        iv: &IntervalRef,
        sigma: f64,
        t_final: f64,
        joints: usize,
        out: &mut (IntervalPoint, PointKinematics),
    ) {
        let (point, at) = out;
        iv.point_into(sigma, point);
        let velocity = point.qd.iter().map(|w| w / t_final);
        at.update(&self.problem.chain, &point.q, velocity, joints);
    }

    /// The scan's largest value of `constraint`, refined by the vertex of the parabola through it
    /// and its neighbours when that is larger still. Constraints with node rows are searched
    /// between the nodes only, so that the interval's row holds a third place. A refined point
    /// is evaluated for `constraint` alone (see [`PathConstraint::joints`]) into storage of the
    /// discretizer: drop it before the next call.
    fn worst_point<'s>(
        &'s self,
        iv: &IntervalRef,
        constraint: &Constraint,
        samples: &'s [(IntervalPoint, PointKinematics)],
        t_final: f64,
    ) -> (Worst<'s, IntervalPoint>, Worst<'s, PointKinematics>, f64) {
        // The best sample in range, its value and its neighbours' (into a reused buffer).
        let (best, b, neighbours) = {
            let mut values = self.values.borrow_mut();
            values.clear();
            values.extend(samples.iter().map(|(_, at)| constraint.value(at)));
            let range = if constraint.single_joint().is_some() {
                0..values.len()
            } else {
                1..values.len() - 1
            };
            let best = range
                .max_by(|&a, &b| values[a].total_cmp(&values[b]))
                .unwrap_or(0);
            let neighbours =
                (best > 0 && best + 1 < values.len()).then(|| (values[best - 1], values[best + 1]));
            (best, values[best], neighbours)
        };
        if let Some((a, c)) = neighbours {
            let curvature = a - 2.0 * b + c;
            if curvature < 0.0 {
                let offset = 0.5 * (a - c) / curvature;
                let sigma = (best as f64 + offset.clamp(-1.0, 1.0)) / self.scan as f64;
                let joints = constraint.joints(self.layout.nq);
                let v = {
                    let mut refined = self.refined.borrow_mut();
                    self.evaluate_into(iv, sigma, t_final, joints, &mut refined);
                    let v = constraint.value(&refined.1);
                    if v > b {
                        refined.1.update_twists(&self.problem.chain);
                    }
                    v
                };
                if v > b {
                    let (p, k) = Ref::map_split(self.refined.borrow(), |(p, k)| (p, k));
                    return (Worst::Refined(p), Worst::Refined(k), v);
                }
            }
        }
        let (point, at) = &samples[best];
        (Worst::Sample(point), Worst::Sample(at), b)
    }
}

#[cfg(test)]
mod tests {
    //! Finite-difference checks of [`Discretizer::linearize`] on the reference problem, at a
    //! deterministically perturbed initial guess.
    //!
    //! One sweep perturbs every entry of z by ±h (central differences) and records every scalar
    //! the linearisation produces (defects, path and node row values, CTCS increments, waypoint
    //! positions). Each analytic derivative is then compared against its full FD row: the
    //! entries it names, and exact zeros everywhere else (sparsity).
    //!
    //! Path rows are the one subtle case: a row's `value` is the maximum of g over the interval,
    //! taken at a worst point σ that is itself a function of z (the scan's best sample, or the
    //! vertex of the parabola through it and its neighbours, whose σ moves continuously with z).
    //! FD of `value` is therefore not the derivative at a fixed σ wherever σ moves, and the
    //! coefficients are, by design, the derivative at fixed σ (envelope theorem). So the
    //! rigorous comparison is against FD of g evaluated at the row's own σ — recomputed here
    //! with the same `worst_point`, and checked to reproduce `value` exactly — for every path
    //! row. In addition, where the worst point does not move under a perturbation (a scan
    //! sample staying the argmax), FD of `value` itself must match too, which checks the
    //! envelope property on the real output.

    use super::*;

    /// The initial guess, perturbed by a fixed pseudo-random pattern of a few per cent of each
    /// quantity's scale, so that no derivative is special (no zero velocities, no symmetric
    /// torques) while staying near a realistic trajectory.
    fn perturbed_guess(problem: &Problem, disc: &Discretizer) -> Vec<f64> {
        let l = &disc.layout;
        let mut z = super::super::init::initial_guess(problem, l).z;
        let t = z[l.t_final()];
        let wiggle = |i: usize| (0.7 + 1.3 * i as f64).sin();
        for k in 0..l.n_nodes {
            for j in 0..l.nq {
                z[l.q(k, j)] += 0.03 * wiggle(l.q(k, j));
                z[l.w(k, j)] += 0.1 * t * wiggle(l.w(k, j));
                z[l.a(k, j)] += 0.5 * t * t * wiggle(l.a(k, j));
            }
        }
        for k in 0..l.n_intervals() {
            z[l.r(k)] *= 1.0 + 0.1 * wiggle(l.r(k));
        }
        z[l.t_final()] *= 1.05;
        z
    }

    /// FD step of entry i: relative to its size (a = T² τ is in the hundreds, r about 0.1).
    fn step(z: &[f64], i: usize) -> f64 {
        1e-6 * z[i].abs().max(1.0)
    }

    /// Relative agreement to 1e-5, with an absolute floor for the rounding noise of a central
    /// difference of a quantity of size `size` with step h (≈ 1e-15 · size / h, kept 100×).
    fn assert_close(analytic: f64, fd: f64, size: f64, h: f64, what: &dyn Fn() -> String) {
        let tol = 1e-5 * analytic.abs().max(fd.abs()) + 1e-13 * size.abs().max(1.0) / h;
        assert!(
            (analytic - fd).abs() <= tol,
            "{}: analytic {analytic:e} vs fd {fd:e} (tol {tol:e})",
            what()
        );
    }

    /// Every scalar of a linearisation that has an analytic derivative, flattened.
    struct Outputs {
        defects: Vec<f64>,
        path: Vec<f64>,
        nodes: Vec<f64>,
        ctcs: Vec<f64>,
        waypoints: Vec<f64>,
    }

    impl Outputs {
        fn of(lin: &Linearization) -> Self {
            Outputs {
                defects: lin.defects.clone(),
                path: lin.path.iter().map(|r| r.value).collect(),
                nodes: lin.nodes.iter().map(|r| r.value).collect(),
                ctcs: lin.ctcs.iter().map(|(d, _)| *d).collect(),
                waypoints: lin
                    .waypoints
                    .iter()
                    .flat_map(|w| w.position.iter().copied().collect::<Vec<_>>())
                    .collect(),
            }
        }

        fn central(plus: &Outputs, minus: &Outputs, h: f64) -> Outputs {
            let d = |a: &[f64], b: &[f64]| -> Vec<f64> {
                a.iter().zip(b).map(|(a, b)| (a - b) / (2.0 * h)).collect()
            };
            Outputs {
                defects: d(&plus.defects, &minus.defects),
                path: d(&plus.path, &minus.path),
                nodes: d(&plus.nodes, &minus.nodes),
                ctcs: d(&plus.ctcs, &minus.ctcs),
                waypoints: d(&plus.waypoints, &minus.waypoints),
            }
        }
    }

    /// The worst-point σ of every path row of interval k at z, as `linearize` chooses it.
    fn row_sigmas(disc: &Discretizer, z: &[f64], k: usize) -> Vec<(usize, f64, f64)> {
        let t_final = z[disc.layout.t_final()];
        let iv = disc.interval(z, k);
        let samples: Vec<(IntervalPoint, PointKinematics)> = (0..=disc.scan)
            .map(|i| disc.evaluate(&iv, i as f64 / disc.scan as f64, t_final))
            .collect();
        disc.instances
            .iter()
            .enumerate()
            .filter(|(_, (ki, _, _))| *ki == k)
            .map(|(row, &(_, c, sample))| {
                let constraint = &disc.constraints[c];
                let (sigma, value) = match sample {
                    None => {
                        let (p, _, v) = disc.worst_point(&iv, constraint, &samples, t_final);
                        (p.sigma, v)
                    }
                    Some(i) => (i as f64 / disc.scan as f64, constraint.value(&samples[i].1)),
                };
                (row, sigma, value)
            })
            .collect()
    }

    /// (z index, analytic ∂/∂z) of a row's coefficients on interval k.
    fn coefficient_entries(l: &Layout, k: usize, c: &RowCoefficients) -> Vec<(usize, f64)> {
        let mut out = Vec::new();
        for j in 0..l.nq {
            out.push((l.q(k, j), c.q0[j]));
            out.push((l.w(k, j), c.w0[j]));
            out.push((l.a(k, j), c.a0[j]));
            out.push((l.a(k + 1, j), c.a1[j]));
        }
        out.push((l.r(k), c.r));
        out.push((l.t_final(), c.t));
        out
    }

    /// A full analytic row (dense over z) from its nonzero entries; entries may repeat.
    fn dense(n: usize, entries: &[(usize, f64)]) -> Vec<f64> {
        let mut row = vec![0.0; n];
        for &(i, v) in entries {
            row[i] += v;
        }
        row
    }

    fn kind(c: &Constraint) -> &'static str {
        match c {
            Constraint::Joint(_) => "joint",
            Constraint::Velocity(_) => "velocity",
            Constraint::Floor(_) => "floor",
            Constraint::Orientation(_) => "orientation",
            Constraint::Obstacle(_) => "obstacle",
            Constraint::SelfCollision(_) => "self-collision",
        }
    }

    #[test]
    fn linearization_matches_finite_differences() {
        let (problem, settings) = super::super::reference_problem();
        let disc = Discretizer::new(&problem, &settings);
        let l = disc.layout;
        let nz = l.n_trajectory();
        let n = l.nq;
        let z = perturbed_guess(&problem, &disc);
        let lin = disc.linearize(&z);
        let at_z = Outputs::of(&lin);
        assert_eq!(lin.path.len(), disc.instances.len());
        assert_eq!(lin.nodes.len(), disc.node_instances.len());

        // Worst points at z, and a check that they reproduce the rows' values exactly.
        let sigmas: Vec<(usize, f64, f64)> = (0..l.n_intervals())
            .flat_map(|k| row_sigmas(&disc, &z, k))
            .collect();
        for &(row, _, value) in &sigmas {
            assert_eq!(value, lin.path[row].value, "row {row}: worst point");
        }
        let sigma_of: Vec<f64> = {
            let mut s = vec![f64::NAN; lin.path.len()];
            for &(row, sigma, _) in &sigmas {
                s[row] = sigma;
            }
            s
        };

        // The sweep: FD of every output with respect to every z entry (jac[i] = column i), and
        // whether each path row's worst point stayed put under both perturbations of entry i.
        let mut jac = Vec::with_capacity(nz);
        let mut steps = Vec::with_capacity(nz);
        let mut sigma_fixed = vec![vec![false; nz]; lin.path.len()];
        for i in 0..nz {
            let h = step(&z, i);
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[i] += h;
            zm[i] -= h;
            let (op, om) = (
                Outputs::of(&disc.linearize(&zp)),
                Outputs::of(&disc.linearize(&zm)),
            );
            jac.push(Outputs::central(&op, &om, h));
            steps.push(h);
            for k in 0..l.n_intervals() {
                let (sp, sm) = (row_sigmas(&disc, &zp, k), row_sigmas(&disc, &zm, k));
                for (&(row, a, _), &(_, b, _)) in sp.iter().zip(&sm) {
                    sigma_fixed[row][i] = a == sigma_of[row] && b == sigma_of[row];
                }
            }
        }
        let fd_row = |get: &dyn Fn(&Outputs) -> f64| -> Vec<f64> { jac.iter().map(get).collect() };

        // Dynamics: defect = x_{k+1} − F(q_k, w_k, a_k, a_{k+1}, r_k), so ∂defect = −∂F, +1 on
        // x_{k+1}, and 0 on everything else (T and the CTCS states included).
        for (k, f) in lin.flows.iter().enumerate() {
            for j in 0..n {
                let q_entries = [
                    (l.q(k + 1, j), 1.0),
                    (l.q(k, j), -1.0),
                    (l.w(k, j), -f.dq_dqd0),
                    (l.a(k, j), -f.dq_dtau0[j]),
                    (l.a(k + 1, j), -f.dq_dtau1[j]),
                    (l.r(k), -f.dq_dh[j]),
                ];
                let w_entries = [
                    (l.w(k + 1, j), 1.0),
                    (l.w(k, j), -1.0),
                    (l.a(k, j), -f.dqd_dtau0[j]),
                    (l.a(k + 1, j), -f.dqd_dtau1[j]),
                    (l.r(k), -f.dqd_dh[j]),
                ];
                for (component, entries) in [(j, &q_entries[..]), (n + j, &w_entries[..])] {
                    let d = k * 2 * n + component;
                    let analytic = dense(nz, entries);
                    let fd = fd_row(&|o| o.defects[d]);
                    for i in 0..nz {
                        assert_close(analytic[i], fd[i], at_z.defects[d], steps[i], &|| {
                            format!("defect {d} (interval {k}, component {component}) / z[{i}]")
                        });
                    }
                }
            }
        }

        // Path rows.
        let mut covered = std::collections::BTreeMap::new();
        let mut envelope_checks = 0;
        let mut cones_checked = 0;
        for (row, r) in lin.path.iter().enumerate() {
            let k = r.interval;
            let constraint = &disc.constraints[r.constraint];
            let sigma = sigma_of[row];
            let what = |i: usize| {
                format!(
                    "path row {row} ({}, interval {k}, σ = {sigma}) / z[{i}]",
                    constraint.describe(&problem)
                )
            };
            let entries = coefficient_entries(&l, k, &r.coefficients);
            // (a) Rigorous: FD of g at the row's own fixed σ, on the interval's variables and T.
            for &(i, analytic) in &entries {
                let h = steps[i];
                let g_at = |zz: &[f64]| {
                    let (_, at) = disc.evaluate(&disc.interval(zz, k), sigma, zz[l.t_final()]);
                    constraint.value(&at)
                };
                let (mut zp, mut zm) = (z.clone(), z.clone());
                zp[i] += h;
                zm[i] -= h;
                let fd = (g_at(&zp) - g_at(&zm)) / (2.0 * h);
                assert_close(analytic, fd, r.value, h, &|| what(i));
            }
            // The cone vector of a length bound, component by component, at the same σ.
            if let Some(cone) = &r.cone {
                let u_at = |zz: &[f64]| {
                    let (_, at) = disc.evaluate(&disc.interval(zz, k), sigma, zz[l.t_final()]);
                    let mut columns = vec![Vector3::zeros(); n];
                    constraint.cone(&at, &mut columns).expect("a cone").0
                };
                assert_eq!(u_at(&z), cone.u, "{}", what(0));
                for (component, c) in cone.coefficients.iter().enumerate() {
                    for (i, analytic) in coefficient_entries(&l, k, c) {
                        let h = steps[i];
                        let (mut zp, mut zm) = (z.clone(), z.clone());
                        zp[i] += h;
                        zm[i] -= h;
                        let fd = (u_at(&zp)[component] - u_at(&zm)[component]) / (2.0 * h);
                        assert_close(analytic, fd, cone.u[component], h, &|| {
                            format!("cone u[{component}] of {}", what(i))
                        });
                    }
                }
                cones_checked += 1;
            }
            // (b) The row's value depends on nothing outside the interval and T.
            let analytic = dense(nz, &entries);
            let fd = fd_row(&|o| o.path[row]);
            for i in 0..nz {
                if entries.iter().all(|&(e, _)| e != i) {
                    assert_eq!(fd[i], 0.0, "{}", what(i));
                } else if sigma_fixed[row][i] {
                    // (c) Envelope: where the worst point stays put, FD of the value matches.
                    assert_close(analytic[i], fd[i], r.value, steps[i], &|| what(i));
                    envelope_checks += 1;
                }
            }
            *covered.entry(kind(constraint)).or_insert(0) += 1;
        }
        for k in ["joint", "velocity", "floor", "orientation", "obstacle"] {
            assert!(covered.get(k).copied().unwrap_or(0) > 0, "no {k} rows");
        }
        assert!(
            envelope_checks > 100,
            "only {envelope_checks} envelope checks"
        );
        assert!(cones_checked > 0, "no path row with a cone");

        // Node rows: value at node k's (q, w/T); a cone's vector depends on q alone.
        let mut node_cones_checked = 0;
        for (row, r) in lin.nodes.iter().enumerate() {
            if let Some(cone) = &r.cone {
                let u_at = |zz: &[f64]| {
                    let x = &zz[l.node(r.node)];
                    let at = PointKinematics::new(&problem.chain, &x[..n], &x[n..2 * n]);
                    let mut columns = vec![Vector3::zeros(); n];
                    disc.constraints[r.constraint]
                        .cone(&at, &mut columns)
                        .expect("a cone")
                        .0
                };
                assert_eq!(u_at(&z), cone.u);
                for (component, c) in cone.coefficients.iter().enumerate() {
                    for j in 0..n {
                        let i = l.q(r.node, j);
                        let h = steps[i];
                        let (mut zp, mut zm) = (z.clone(), z.clone());
                        zp[i] += h;
                        zm[i] -= h;
                        let fd = (u_at(&zp)[component] - u_at(&zm)[component]) / (2.0 * h);
                        assert_close(c[j], fd, cone.u[component], h, &|| {
                            format!("node row {row}: cone u[{component}] / q[{j}]")
                        });
                    }
                }
                node_cones_checked += 1;
            }
            let mut entries: Vec<(usize, f64)> = (0..n)
                .flat_map(|j| [(l.q(r.node, j), r.grad_q[j]), (l.w(r.node, j), r.grad_w[j])])
                .collect();
            entries.push((l.t_final(), r.grad_t));
            let analytic = dense(nz, &entries);
            let fd = fd_row(&|o| o.nodes[row]);
            for i in 0..nz {
                assert_close(analytic[i], fd[i], r.value, steps[i], &|| {
                    format!(
                        "node row {row} ({} at node {}) / z[{i}]",
                        disc.constraints[r.constraint].describe(&problem),
                        r.node
                    )
                });
            }
        }

        assert!(node_cones_checked > 0, "no node row with a cone");

        // CTCS increments where they are nonzero (the guess grazes the obstacle and more).
        let mut nonzero_group0 = 0;
        for (index, (delta, c)) in lin.ctcs.iter().enumerate() {
            if *delta == 0.0 {
                continue;
            }
            let (g, k) = (index / l.n_intervals(), index % l.n_intervals());
            if g == 0 {
                nonzero_group0 += 1;
            }
            let analytic = dense(nz, &coefficient_entries(&l, k, c));
            let fd = fd_row(&|o| o.ctcs[index]);
            for i in 0..nz {
                assert_close(analytic[i], fd[i], *delta, steps[i], &|| {
                    format!("CTCS Δ (group {g}, interval {k}) = {delta:e} / z[{i}]")
                });
            }
        }
        assert!(nonzero_group0 > 0, "no nonzero group-0 CTCS increment");

        // Waypoints: EE position at the waypoint's node, Jacobian in q.
        for (w, (waypoint, point)) in problem.waypoints.iter().zip(&lin.waypoints).enumerate() {
            for axis in 0..3 {
                let entries: Vec<(usize, f64)> = (0..n)
                    .map(|j| (l.q(waypoint.node, j), point.jacobian[(axis, j)]))
                    .collect();
                let analytic = dense(nz, &entries);
                let fd = fd_row(&|o| o.waypoints[3 * w + axis]);
                for i in 0..nz {
                    assert_close(analytic[i], fd[i], point.position[axis], steps[i], &|| {
                        format!("waypoint {w} ('{}') axis {axis} / z[{i}]", waypoint.name)
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod per_joint_tests {
    use super::PerJoint;

    #[test]
    fn reads_and_writes_like_a_slice_inline_and_on_the_heap() {
        for n in [0, 3, PerJoint::INLINE, PerJoint::INLINE + 1, 20] {
            let values: Vec<f64> = (0..n).map(|j| j as f64 - 0.5).collect();
            let mut v = PerJoint::from_slice(&values);
            assert_eq!(v.len(), n);
            assert_eq!(matches!(v, PerJoint::Heap(_)), n > PerJoint::INLINE);
            assert_eq!(&v[..], &values[..]);
            v.iter_mut().for_each(|x| *x *= 2.0);
            assert_eq!(v.iter().sum::<f64>(), 2.0 * values.iter().sum::<f64>());
            assert_eq!(
                format!("{v:?}"),
                format!("{:?}", values.iter().map(|x| 2.0 * x).collect::<Vec<_>>())
            );
        }
    }
}
