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
//!   its gradient; the integrator y_g accumulates it.
//! - Waypoints: the end-effector position and its Jacobian at each waypoint's node.

use nalgebra::{Matrix3xX, Vector3};

use super::ScpSettings;
use super::constraints::{Gradient, PathConstraint, PointKinematics};
use super::interval::{IntervalPoint, IntervalRef};
use super::layout::Layout;
use super::quadrature::gauss_legendre;
use crate::kinematics::point_jacobian;
use crate::problem::Problem;

/// Partial derivatives of a scalar on interval k with respect to that interval's variables
/// (node k's q, w, a, node k+1's a, the fraction r_k) and the final time T.
#[derive(Clone, Debug)]
pub struct RowCoefficients {
    pub q0: Vec<f64>,
    pub w0: Vec<f64>,
    pub a0: Vec<f64>,
    pub a1: Vec<f64>,
    pub r: f64,
    pub t: f64,
}

impl RowCoefficients {
    fn zeros(n: usize) -> Self {
        RowCoefficients {
            q0: vec![0.0; n],
            w0: vec![0.0; n],
            a0: vec![0.0; n],
            a1: vec![0.0; n],
            r: 0.0,
            t: 0.0,
        }
    }

    /// Adds `scale · ∂g/∂(interval variables)` by the chain rule through the scaled flow at
    /// `point` (whose `qd` is w(σ)) and the physical velocity q̇ = w / T.
    fn add_chain(&mut self, point: &IntervalPoint, grad: &Gradient, scale: f64, t_final: f64) {
        for j in 0..self.q0.len() {
            let (gq, gw) = (grad.q[j] * scale, grad.qd[j] * scale / t_final);
            self.q0[j] += gq;
            self.w0[j] += gq * point.dq_dqd0 + gw;
            self.a0[j] += gq * point.dq_dtau0[j] + gw * point.dqd_dtau0[j];
            self.a1[j] += gq * point.dq_dtau1[j] + gw * point.dqd_dtau1[j];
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
    /// The interval's maximum of g (≤ 0 satisfied).
    pub value: f64,
    pub coefficients: RowCoefficients,
}

/// One linearised path constraint at a node: `value + ∂g/∂q δq_k + ∂g/∂w δw_k + ∂g/∂T δT ≤ 0`.
#[derive(Clone, Debug)]
pub struct NodeRow {
    pub node: usize,
    pub constraint: usize,
    pub value: f64,
    pub grad_q: Vec<f64>,
    pub grad_w: Vec<f64>,
    pub grad_t: f64,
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
    /// `x_{k+1} − F(z)` per interval and state component (q, q̇); the CTCS integrators are
    /// exact by construction ([`Discretizer::integrate_ctcs`]).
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
    pub constraints: Vec<PathConstraint>,
    /// (interval, constraint, scan sample) of each path row, in row order: the sample is
    /// `None` for the interval's worst point, or a fixed interior scan index.
    pub instances: Vec<(usize, usize, Option<usize>)>,
    /// (node, constraint) pairs that get a node row, in row order.
    pub node_instances: Vec<(usize, usize)>,
    inv_inertia: Vec<f64>,
    scan: usize,
    quadrature: Vec<(f64, f64)>,
}

impl<'a> Discretizer<'a> {
    pub fn new(problem: &'a Problem, settings: &ScpSettings) -> Self {
        let constraints = PathConstraint::all(problem, settings);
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
        Discretizer {
            problem,
            layout,
            constraints,
            instances,
            node_instances,
            inv_inertia: problem.inertia.iter().map(|i| 1.0 / i).collect(),
            scan: settings.scan_points,
            quadrature: gauss_legendre(settings.quadrature_points),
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
        let mut grad = Gradient::zeros(n);
        let mut instance = self.instances.iter().peekable();
        let t_final = z[l.t_final()];
        for k in 0..l.n_intervals() {
            let iv = self.interval(z, k);
            flows.push(iv.point(1.0));
            // Scan, then refine each constraint's worst point.
            let samples: Vec<(IntervalPoint, PointKinematics)> = (0..=self.scan)
                .map(|i| self.evaluate(&iv, i as f64 / self.scan as f64, t_final))
                .collect();
            while let Some(&&(ki, c, sample)) = instance.peek() {
                if ki != k {
                    break;
                }
                instance.next();
                let constraint = &self.constraints[c];
                let (point, at, value) = match sample {
                    None => self.worst_point(&iv, constraint, &samples, t_final),
                    Some(i) => {
                        let (point, at) = &samples[i];
                        (point.clone(), at.clone(), constraint.value(at))
                    }
                };
                let mut coefficients = RowCoefficients::zeros(n);
                constraint.gradient(&at, &mut grad);
                coefficients.add_chain(&point, &grad, 1.0, t_final);
                path.push(PathRow {
                    interval: k,
                    constraint: c,
                    value,
                    coefficients,
                });
            }
            // CTCS quadrature.
            for &(sigma, weight) in &self.quadrature {
                let (point, at) = self.evaluate(&iv, sigma, t_final);
                for constraint in self
                    .constraints
                    .iter()
                    .filter(|c| c.applies_on(self.problem, k))
                {
                    let g = constraint.value(&at);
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
                    constraint.gradient(&at, &mut grad);
                    coefficients.add_chain(&point, &grad, t_final * r * weight * 2.0 * g, t_final);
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
        let mut nodes = Vec::with_capacity(self.node_instances.len());
        let mut cached: Option<(usize, PointKinematics)> = None;
        for &(k, c) in &self.node_instances {
            if cached.as_ref().is_none_or(|(node, _)| *node != k) {
                let x = &z[l.node(k)];
                let velocity: Vec<f64> = x[n..2 * n].iter().map(|w| w / t_final).collect();
                cached = Some((k, PointKinematics::new(chain, &x[..n], &velocity)));
            }
            if let Some((_, at)) = &cached {
                let constraint = &self.constraints[c];
                constraint.gradient(at, &mut grad);
                nodes.push(NodeRow {
                    node: k,
                    constraint: c,
                    value: constraint.value(at),
                    grad_q: grad.q.clone(),
                    grad_w: grad.qd.iter().map(|g| g / t_final).collect(),
                    grad_t: -grad.qd.iter().zip(&at.qd).map(|(g, v)| g * v).sum::<f64>() / t_final,
                });
            }
        }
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

    /// Sets the CTCS integrators of z to the exact running integrals of its violations.
    pub fn integrate_ctcs(&self, lin: &Linearization, z: &mut [f64]) {
        let l = &self.layout;
        for g in 0..l.n_groups {
            z[l.y(g, 0)] = 0.0;
            for k in 0..l.n_intervals() {
                z[l.y(g, k + 1)] = z[l.y(g, k)] + lin.ctcs[g * l.n_intervals() + k].0;
            }
        }
    }

    /// The scaled interval point at σ and the kinematics of its physical state.
    fn evaluate(
        &self,
        iv: &IntervalRef,
        sigma: f64,
        t_final: f64,
    ) -> (IntervalPoint, PointKinematics) {
        let point = iv.point(sigma);
        let velocity: Vec<f64> = point.qd.iter().map(|w| w / t_final).collect();
        let at = PointKinematics::new(&self.problem.chain, &point.q, &velocity);
        (point, at)
    }

    /// The scan's largest value of `constraint`, refined by the vertex of the parabola through it
    /// and its neighbours when that is larger still. Constraints with node rows are searched
    /// between the nodes only, so that the interval's row holds a third place.
    fn worst_point(
        &self,
        iv: &IntervalRef,
        constraint: &PathConstraint,
        samples: &[(IntervalPoint, PointKinematics)],
        t_final: f64,
    ) -> (IntervalPoint, PointKinematics, f64) {
        let values: Vec<f64> = samples.iter().map(|(_, at)| constraint.value(at)).collect();
        let range = if constraint.single_joint().is_some() {
            0..values.len()
        } else {
            1..values.len() - 1
        };
        let best = range
            .max_by(|&a, &b| values[a].total_cmp(&values[b]))
            .unwrap_or(0);
        let (point, at) = &samples[best];
        if best > 0 && best + 1 < values.len() {
            let (a, b, c) = (values[best - 1], values[best], values[best + 1]);
            let curvature = a - 2.0 * b + c;
            if curvature < 0.0 {
                let offset = 0.5 * (a - c) / curvature;
                let sigma = (best as f64 + offset.clamp(-1.0, 1.0)) / self.scan as f64;
                let (p, k) = self.evaluate(iv, sigma, t_final);
                let v = constraint.value(&k);
                if v > b {
                    return (p, k, v);
                }
            }
        }
        (point.clone(), at.clone(), values[best])
    }
}
