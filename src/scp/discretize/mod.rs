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
    inv_inertia: Vec<f64>,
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
    use nalgebra::Vector3;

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
        let mut ws = disc.workspace();
        let lin = disc.linearize(&mut ws, &z);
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
                Outputs::of(&disc.linearize(&mut ws, &zp)),
                Outputs::of(&disc.linearize(&mut ws, &zm)),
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
                    let Sample { at, .. } =
                        disc.evaluate(&disc.interval(zz, k), sigma, zz[l.t_final()]);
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
                    let Sample { at, .. } =
                        disc.evaluate(&disc.interval(zz, k), sigma, zz[l.t_final()]);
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
