//! Discretisation and linearisation at a trajectory z: everything the convex subproblem and the
//! merit function need, computed once per candidate.
//!
//! - Dynamics: the exact interval flow F and its derivatives ([`super::interval`]); defects
//!   `x_{k+1} − F(z)` (multiple shooting).
//! - Path constraints: on each interval, each constraint is scanned at `scan_points` and its
//!   worst point refined ([`scan`]); the row is the constraint's linearisation there ([`rows`]).
//!   By the envelope theorem that is the linearisation of the interval's maximum, so a feasible
//!   step keeps the constraint at every instant, not only at samples.
//! - CTCS: `Δ_{g,k} = ∫ Σ max(0, g)² dt` over each interval by Gauss–Legendre quadrature, with
//!   its gradient ([`ctcs`]); the subproblem bounds each increment.
//! - Waypoints: the end-effector position and its Jacobian at each waypoint's node.
//!
//! Model ≠ data, as in Pinocchio: the [`Discretizer`] is immutable (the problem, the layout, the
//! constraints and which rows they make), and every point is evaluated into a [`Workspace`]
//! passed by the caller.

mod ctcs;
mod rows;
mod scan;

pub use rows::{Cone, NodeRow, PathRow, RowCoefficients, WaypointPoint};
pub use scan::Workspace;

use super::ScpSettings;
use super::constraints::{Constraint, PathConstraint};
use super::interval::{IntervalPoint, IntervalRef};
use super::layout::Layout;
use super::quadrature::gauss_legendre;
use crate::dynamics::DynamicsModel;
use crate::kinematics::{Frames, point_jacobian};
use crate::problem::Problem;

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
    /// (interval, constraint, scan sample) of each path row, in row order (so by interval): the
    /// sample is `None` for the interval's worst point, or a fixed interior scan index.
    pub instances: Vec<(usize, usize, Option<usize>)>,
    /// (node, constraint) pairs that get a node row, in row order (so by node).
    pub node_instances: Vec<(usize, usize)>,
    /// m = 1/s per joint, s the dynamics model's nominal inertia (see [`super::layout`]).
    pub inv_inertia: Vec<f64>,
    scan: usize,
    quadrature: Vec<(f64, f64)>,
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
        Discretizer {
            problem,
            layout,
            constraints,
            instances,
            node_instances,
            inv_inertia: (problem.dynamics.nominal_inertia().iter())
                .map(|i| 1.0 / i)
                .collect(),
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
            a0: &node(k)[2 * n..],
            a1: &node(k + 1)[2 * n..],
            h: z[l.r(k)],
            inv_inertia: &self.inv_inertia,
        }
    }

    /// Linearises everything at z, evaluating its points in `ws`.
    pub fn linearize(&self, ws: &mut Workspace, z: &[f64]) -> Linearization {
        let l = &self.layout;
        let t_final = z[l.t_final()];
        let flows = self.flows(z);
        let mut path = Vec::with_capacity(self.instances.len());
        let mut nodes = Vec::with_capacity(self.node_instances.len());
        let mut ctcs = vec![(0.0, RowCoefficients::zeros(l.nq)); l.n_groups * l.n_intervals()];
        for k in 0..l.n_intervals() {
            let iv = self.interval(z, k);
            self.scan(&mut ws.samples, &iv, t_final);
            // Node k is the first sample: σ = 0 reproduces its q and w exactly.
            self.node_rows(k, &ws.samples[0].at, &mut ws.scratch, t_final, &mut nodes);
            self.path_rows(ws, &iv, k, t_final, &mut path);
            self.ctcs(ws, &iv, k, t_final, &mut ctcs);
        }
        // The last node is no interval's first sample.
        self.last_node(&mut ws.node, z);
        let last = l.n_nodes - 1;
        self.node_rows(last, &ws.node, &mut ws.scratch, t_final, &mut nodes);
        Linearization {
            defects: self.defects(z, &flows),
            flows,
            ctcs,
            path,
            nodes,
            waypoints: self.waypoints(z),
        }
    }

    /// The path-row instances of interval k.
    fn interval_instances(&self, k: usize) -> &[(usize, usize, Option<usize>)] {
        let start = self.instances.partition_point(|&(i, _, _)| i < k);
        let end = self.instances.partition_point(|&(i, _, _)| i <= k);
        &self.instances[start..end]
    }

    /// The node-row instances of node k.
    fn node_instances_of(&self, k: usize) -> &[(usize, usize)] {
        let start = self.node_instances.partition_point(|&(i, _)| i < k);
        let end = self.node_instances.partition_point(|&(i, _)| i <= k);
        &self.node_instances[start..end]
    }

    /// Each interval's flow at σ = 1: its end state and the derivatives.
    fn flows(&self, z: &[f64]) -> Vec<IntervalPoint> {
        (0..self.layout.n_intervals())
            .map(|k| self.interval(z, k).point(1.0))
            .collect()
    }

    /// The multiple-shooting defects `x_{k+1} − F(z)`, interval by interval, q then q̇.
    fn defects(&self, z: &[f64], flows: &[IntervalPoint]) -> Vec<f64> {
        let l = &self.layout;
        let n = l.nq;
        let mut defects = Vec::with_capacity(l.n_intervals() * 2 * n);
        for (k, flow) in flows.iter().enumerate() {
            for j in 0..n {
                defects.push(z[l.q(k + 1, j)] - flow.q[j]);
            }
            for j in 0..n {
                defects.push(z[l.w(k + 1, j)] - flow.qd[j]);
            }
        }
        defects
    }

    /// The kinematics of the last node, with their twists, into `at`.
    fn last_node(&self, at: &mut super::constraints::PointKinematics, z: &[f64]) {
        let l = &self.layout;
        let (n, t_final) = (l.nq, z[l.t_final()]);
        let chain = &self.problem.chain;
        let x = &z[l.node(l.n_nodes - 1)];
        at.update(chain, &x[..n], x[n..2 * n].iter().map(|w| w / t_final), n);
        if at.has_torque() {
            at.set_acceleration(self.acceleration(&x[2 * n..], t_final));
        }
        at.update_twists(chain);
    }

    /// The end-effector position and its Jacobian at each waypoint's node.
    fn waypoints(&self, z: &[f64]) -> Vec<WaypointPoint> {
        let l = &self.layout;
        let n = l.nq;
        let chain = &self.problem.chain;
        self.problem
            .waypoints
            .iter()
            .map(|w| {
                let q = &z[l.node(w.node)][..n];
                let frames = Frames::new(chain, q);
                let position = frames.ee.translation.vector;
                WaypointPoint {
                    position,
                    jacobian: point_jacobian(&frames, n, &position),
                }
            })
            .collect()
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

    use super::super::constraints::PointKinematics;
    use super::scan::Sample;
    use super::*;
    use crate::testing::{self, central, perturbations};
    use nalgebra::Vector3;

    /// The FD step, relative to each entry's size (a = T² τ is in the hundreds, r about 0.1).
    const STEP: f64 = 1e-6;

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

    /// Relative agreement to 1e-5, with an absolute floor for the rounding noise of a central
    /// difference of a quantity of size `size` with step h (≈ 1e-15 · size / h, kept 100×).
    fn assert_close(analytic: f64, fd: f64, size: f64, h: f64, what: impl Fn() -> String) {
        testing::assert_close(analytic, fd, 1e-5, 1e-13 * size.abs().max(1.0) / h, what);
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

        /// The central differences of every output.
        fn central(plus: &Outputs, minus: &Outputs, h: f64) -> Outputs {
            Outputs {
                defects: central(&plus.defects, &minus.defects, h),
                path: central(&plus.path, &minus.path, h),
                nodes: central(&plus.nodes, &minus.nodes, h),
                ctcs: central(&plus.ctcs, &minus.ctcs, h),
                waypoints: central(&plus.waypoints, &minus.waypoints, h),
            }
        }
    }

    /// The worst-point σ of every path row of interval k at z, as `linearize` chooses it.
    fn row_sigmas(disc: &Discretizer, z: &[f64], k: usize) -> Vec<(usize, f64, f64)> {
        let t_final = z[disc.layout.t_final()];
        let iv = disc.interval(z, k);
        let samples: Vec<Sample> = (0..=disc.scan)
            .map(|i| disc.evaluate(&iv, i as f64 / disc.scan as f64, t_final))
            .collect();
        let mut ws = disc.workspace();
        disc.instances
            .iter()
            .enumerate()
            .filter(|(_, (ki, _, _))| *ki == k)
            .map(|(row, &(_, c, sample))| {
                let constraint = &disc.constraints[c];
                let (sigma, value) = match sample {
                    None => {
                        let (worst, v) = disc.worst_point(
                            &iv,
                            constraint,
                            &samples,
                            &mut ws.refined,
                            &mut ws.values,
                            t_final,
                        );
                        (worst.point.sigma, v)
                    }
                    Some(i) => (
                        i as f64 / disc.scan as f64,
                        constraint.value(&samples[i].at),
                    ),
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
            Constraint::Workspace(_) => "workspace",
            Constraint::Orientation(_) => "orientation",
            Constraint::Obstacle(_) => "obstacle",
            Constraint::SelfCollision(_) => "self-collision",
            Constraint::Torque(_) => "torque",
        }
    }

    /// The linearisation at z and one sweep over z: FD of every output with respect to every
    /// entry, and whether each path row's worst point stayed put under both perturbations.
    struct Sweep<'a> {
        disc: &'a Discretizer<'a>,
        z: Vec<f64>,
        lin: Linearization,
        /// `jac[i]`: the central differences of every output along z[i], with step `steps[i]`.
        jac: Vec<Outputs>,
        steps: Vec<f64>,
        /// The worst point σ of each path row at z.
        sigma_of: Vec<f64>,
        /// `sigma_fixed[row][i]`: the row's σ is the same at z ± h e_i.
        sigma_fixed: Vec<Vec<bool>>,
    }

    impl<'a> Sweep<'a> {
        fn new(disc: &'a Discretizer<'a>, z: Vec<f64>) -> Self {
            let l = disc.layout;
            let mut ws = disc.workspace();
            let lin = disc.linearize(&mut ws, &z);
            assert_eq!(lin.path.len(), disc.instances.len());
            assert_eq!(lin.nodes.len(), disc.node_instances.len());
            // Worst points at z, and a check that they reproduce the rows' values exactly.
            let sigmas = |z: &[f64]| -> Vec<(usize, f64, f64)> {
                (0..l.n_intervals())
                    .flat_map(|k| row_sigmas(disc, z, k))
                    .collect()
            };
            let mut sigma_of = vec![f64::NAN; lin.path.len()];
            for (row, sigma, value) in sigmas(&z) {
                assert_eq!(value, lin.path[row].value, "row {row}: worst point");
                sigma_of[row] = sigma;
            }
            let nz = l.n_trajectory();
            let (mut jac, mut steps) = (Vec::with_capacity(nz), Vec::with_capacity(nz));
            let mut sigma_fixed = vec![vec![false; nz]; lin.path.len()];
            for (i, h, zp, zm) in perturbations(&z, STEP) {
                let (op, om) = (
                    Outputs::of(&disc.linearize(&mut ws, &zp)),
                    Outputs::of(&disc.linearize(&mut ws, &zm)),
                );
                jac.push(Outputs::central(&op, &om, h));
                steps.push(h);
                for (&(row, a, _), &(_, b, _)) in sigmas(&zp).iter().zip(&sigmas(&zm)) {
                    sigma_fixed[row][i] = a == sigma_of[row] && b == sigma_of[row];
                }
            }
            Sweep {
                disc,
                z,
                lin,
                jac,
                steps,
                sigma_of,
                sigma_fixed,
            }
        }

        /// One output's FD row over z.
        fn fd_row(&self, get: impl Fn(&Outputs) -> f64) -> Vec<f64> {
            self.jac.iter().map(get).collect()
        }

        /// Asserts an analytic row (dense over z) against an output's FD row.
        fn assert_row(
            &self,
            analytic: &[f64],
            get: impl Fn(&Outputs) -> f64,
            size: f64,
            what: impl Fn(usize) -> String,
        ) {
            let fd = self.fd_row(get);
            for (i, (&a, &f)) in analytic.iter().zip(&fd).enumerate() {
                assert_close(a, f, size, self.steps[i], || what(i));
            }
        }

        /// Central difference of `f` along z[i].
        fn partial(&self, f: impl Fn(&[f64]) -> f64, i: usize) -> f64 {
            testing::partial(f, &self.z, i, STEP)
        }

        /// Dynamics: defect = x_{k+1} − F(q_k, w_k, a_k, a_{k+1}, r_k), so ∂defect = −∂F, +1 on
        /// x_{k+1}, and 0 on everything else (T included).
        fn check_defects(&self) {
            let l = self.disc.layout;
            let (n, nz) = (l.nq, l.n_trajectory());
            for (k, f) in self.lin.flows.iter().enumerate() {
                for j in 0..n {
                    let q_entries = [
                        (l.q(k + 1, j), 1.0),
                        (l.q(k, j), -1.0),
                        (l.w(k, j), -f.dq_dqd0),
                        (l.a(k, j), -f.dq_da0[j]),
                        (l.a(k + 1, j), -f.dq_da1[j]),
                        (l.r(k), -f.dq_dh[j]),
                    ];
                    let w_entries = [
                        (l.w(k + 1, j), 1.0),
                        (l.w(k, j), -1.0),
                        (l.a(k, j), -f.dqd_da0[j]),
                        (l.a(k + 1, j), -f.dqd_da1[j]),
                        (l.r(k), -f.dqd_dh[j]),
                    ];
                    for (component, entries) in [(j, &q_entries[..]), (n + j, &w_entries[..])] {
                        let d = k * 2 * n + component;
                        let size = self.lin.defects[d];
                        self.assert_row(
                            &dense(nz, entries),
                            |o| o.defects[d],
                            size,
                            |i| {
                                format!("defect {d} (interval {k}, component {component}) / z[{i}]")
                            },
                        );
                    }
                }
            }
        }

        /// Path rows: (a) rigorously, against FD of g at the row's own fixed σ, on the interval's
        /// variables and T, and so the cone vector of a length bound; (b) the value depends on
        /// nothing outside the interval and T; (c) the envelope: where the worst point stays
        /// put, FD of the value itself matches.
        fn check_path_rows(&self) {
            let (disc, l) = (self.disc, self.disc.layout);
            let nz = l.n_trajectory();
            let mut covered = std::collections::BTreeMap::new();
            let (mut envelope_checks, mut cones_checked) = (0, 0);
            for (row, r) in self.lin.path.iter().enumerate() {
                let (k, sigma) = (r.interval, self.sigma_of[row]);
                let constraint = &disc.constraints[r.constraint];
                let what = |i: usize| {
                    format!(
                        "path row {row} ({}, interval {k}, σ = {sigma}) / z[{i}]",
                        constraint.describe(disc.problem)
                    )
                };
                let at = |zz: &[f64]| disc.evaluate(&disc.interval(zz, k), sigma, zz[l.t_final()]);
                let entries = coefficient_entries(&l, k, &r.coefficients);
                for &(i, analytic) in &entries {
                    let fd = self.partial(|zz| constraint.value(&at(zz).at), i);
                    assert_close(analytic, fd, r.value, self.steps[i], || what(i));
                }
                if let Some(cone) = &r.cone {
                    let u = |zz: &[f64]| cone_vector(constraint, &at(zz).at);
                    assert_eq!(u(&self.z), cone.u, "{}", what(0));
                    for (component, c) in cone.coefficients.iter().enumerate() {
                        for (i, analytic) in coefficient_entries(&l, k, c) {
                            let fd = self.partial(|zz| u(zz)[component], i);
                            assert_close(analytic, fd, cone.u[component], self.steps[i], || {
                                format!("cone u[{component}] of {}", what(i))
                            });
                        }
                    }
                    cones_checked += 1;
                }
                let analytic = dense(nz, &entries);
                let fd = self.fd_row(|o| o.path[row]);
                for i in 0..nz {
                    if entries.iter().all(|&(e, _)| e != i) {
                        assert_eq!(fd[i], 0.0, "{}", what(i));
                    } else if self.sigma_fixed[row][i] {
                        assert_close(analytic[i], fd[i], r.value, self.steps[i], || what(i));
                        envelope_checks += 1;
                    }
                }
                *covered.entry(kind(constraint)).or_insert(0) += 1;
            }
            for k in [
                "joint",
                "velocity",
                "floor",
                "workspace",
                "orientation",
                "obstacle",
            ] {
                assert!(covered.get(k).copied().unwrap_or(0) > 0, "no {k} rows");
            }
            assert!(
                envelope_checks > 100,
                "only {envelope_checks} envelope checks"
            );
            assert!(cones_checked > 0, "no path row with a cone");
        }

        /// Node rows: the value at node k's (q, w/T); a cone's vector depends on q alone.
        fn check_node_rows(&self) {
            let (disc, l) = (self.disc, self.disc.layout);
            let (n, nz) = (l.nq, l.n_trajectory());
            let mut node_cones_checked = 0;
            for (row, r) in self.lin.nodes.iter().enumerate() {
                let constraint = &disc.constraints[r.constraint];
                if let Some(cone) = &r.cone {
                    let u = |zz: &[f64]| {
                        let x = &zz[l.node(r.node)];
                        let at = PointKinematics::new(&disc.problem.chain, &x[..n], &x[n..2 * n]);
                        cone_vector(constraint, &at)
                    };
                    assert_eq!(u(&self.z), cone.u);
                    for (component, c) in cone.coefficients.iter().enumerate() {
                        for j in 0..n {
                            let i = l.q(r.node, j);
                            let fd = self.partial(|zz| u(zz)[component], i);
                            assert_close(c[j], fd, cone.u[component], self.steps[i], || {
                                format!("node row {row}: cone u[{component}] / q[{j}]")
                            });
                        }
                    }
                    node_cones_checked += 1;
                }
                let mut entries: Vec<(usize, f64)> = (0..n)
                    .flat_map(|j| {
                        [
                            (l.q(r.node, j), r.grad_q[j]),
                            (l.w(r.node, j), r.grad_w[j]),
                            (l.a(r.node, j), r.grad_a[j]),
                        ]
                    })
                    .collect();
                entries.push((l.t_final(), r.grad_t));
                self.assert_row(
                    &dense(nz, &entries),
                    |o| o.nodes[row],
                    r.value,
                    |i| {
                        format!(
                            "node row {row} ({} at node {}) / z[{i}]",
                            constraint.describe(disc.problem),
                            r.node
                        )
                    },
                );
            }
            assert!(node_cones_checked > 0, "no node row with a cone");
        }

        /// CTCS increments where they are nonzero (the guess grazes the obstacle and more).
        fn check_ctcs(&self) {
            let l = self.disc.layout;
            let mut nonzero_group0 = 0;
            for (index, (delta, c)) in self.lin.ctcs.iter().enumerate() {
                if *delta == 0.0 {
                    continue;
                }
                let (g, k) = (index / l.n_intervals(), index % l.n_intervals());
                if g == 0 {
                    nonzero_group0 += 1;
                }
                let analytic = dense(l.n_trajectory(), &coefficient_entries(&l, k, c));
                self.assert_row(
                    &analytic,
                    |o| o.ctcs[index],
                    *delta,
                    |i| format!("CTCS Δ (group {g}, interval {k}) = {delta:e} / z[{i}]"),
                );
            }
            assert!(nonzero_group0 > 0, "no nonzero group-0 CTCS increment");
        }

        /// Waypoints: the EE position at the waypoint's node, its Jacobian in q.
        fn check_waypoints(&self) {
            let l = self.disc.layout;
            let waypoints = self.disc.problem.waypoints.iter().zip(&self.lin.waypoints);
            for (w, (waypoint, point)) in waypoints.enumerate() {
                for axis in 0..3 {
                    let entries: Vec<(usize, f64)> = (0..l.nq)
                        .map(|j| (l.q(waypoint.node, j), point.jacobian[(axis, j)]))
                        .collect();
                    let analytic = dense(l.n_trajectory(), &entries);
                    let size = point.position[axis];
                    self.assert_row(
                        &analytic,
                        |o| o.waypoints[3 * w + axis],
                        size,
                        |i| format!("waypoint {w} ('{}') axis {axis} / z[{i}]", waypoint.name),
                    );
                }
            }
        }
    }

    /// The vector u of a length bound at `at`.
    fn cone_vector(constraint: &Constraint, at: &PointKinematics) -> Vector3<f64> {
        let mut columns = vec![Vector3::zeros(); at.q.len()];
        constraint.cone(at, &mut columns).expect("a cone").0
    }

    #[test]
    fn linearization_matches_finite_differences() {
        let (mut problem, settings) = super::super::reference_problem();
        // A workspace box around the task, so that its faces have rows too.
        problem.workspace = Some(crate::problem::WorkspaceBox {
            min: Vector3::new(-0.2, -0.8, 0.05),
            max: Vector3::new(0.8, 0.8, 0.9),
        });
        let disc = Discretizer::new(&problem, &settings);
        assert!(disc.constraints.iter().any(|c| kind(c) == "workspace"));
        sweep_every_row(&problem, &settings);
    }

    /// The reference task with the FR3 v2's rigid-body dynamics: the torque limits' rows, node
    /// rows (∂g/∂a) and CTCS terms through q̈ = m a / T² as well.
    #[test]
    fn rigid_body_linearization_matches_finite_differences() {
        let (mut problem, settings) = crate::problem::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/problems/fr3v2_pick_place_rigid.toml"
        )))
        .unwrap_or_else(|e| panic!("{e}"));
        problem.workspace = Some(crate::problem::WorkspaceBox {
            min: Vector3::new(-0.2, -0.8, 0.05),
            max: Vector3::new(0.8, 0.8, 0.9),
        });
        let disc = Discretizer::new(&problem, &settings);
        assert!(disc.constraints.iter().any(|c| kind(c) == "torque"));
        sweep_every_row(&problem, &settings);
    }

    fn sweep_every_row(problem: &Problem, settings: &ScpSettings) {
        let disc = Discretizer::new(problem, settings);
        let sweep = Sweep::new(&disc, perturbed_guess(problem, &disc));
        sweep.check_defects();
        sweep.check_path_rows();
        sweep.check_node_rows();
        sweep.check_ctcs();
        sweep.check_waypoints();
    }
}
