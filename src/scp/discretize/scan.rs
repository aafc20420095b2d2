//! The scan of an interval: its points evaluated in place into a [`Workspace`], and each
//! constraint's worst point among them, refined between samples.

use nalgebra::Vector3;

use super::super::constraints::{Constraint, Gradient, PathConstraint, PointKinematics};
use super::super::interval::{IntervalPoint, IntervalRef};
use super::Discretizer;
use crate::geometry::Aabb;

/// One evaluated point of an interval: the scaled flow at σ and the kinematics of its physical
/// state.
#[derive(Clone)]
pub struct Sample {
    pub point: IntervalPoint,
    pub at: PointKinematics,
}

/// The gradient and a cone's Jacobian columns of the row at hand.
pub(super) struct Scratch {
    pub grad: Gradient,
    /// A cone constraint's Jacobian columns ∂u/∂qⱼ.
    pub columns: Vec<Vector3<f64>>,
}

/// The storage a linearisation evaluates its points in, interval after interval (the data of
/// [`Discretizer::linearize`], which holds none itself): with one workspace per thread, one
/// discretizer linearises several trajectories at once.
pub struct Workspace {
    /// The scan of the interval at hand, σ = i / `scan_points`.
    pub(super) samples: Vec<Sample>,
    /// The refined worst point of the row at hand (rows are made one at a time).
    pub(super) refined: Sample,
    /// The scan values of the row at hand.
    pub(super) values: Vec<f64>,
    pub(super) gauss_point: Sample,
    /// The capsules' bounding boxes at the quadrature point.
    pub(super) boxes: Vec<Aabb>,
    /// The last node.
    pub(super) node: PointKinematics,
    pub(super) scratch: Scratch,
}

impl Discretizer<'_> {
    /// Storage for [`Self::linearize`].
    pub fn workspace(&self) -> Workspace {
        let problem = self.problem;
        let n = problem.nq();
        Workspace {
            samples: (0..=self.scan).map(|_| self.sample()).collect(),
            refined: self.sample(),
            values: Vec::with_capacity(self.scan + 1),
            gauss_point: self.sample(),
            boxes: Vec::with_capacity(problem.capsules.len()),
            node: PointKinematics::unevaluated_with(&problem.chain, &problem.dynamics),
            scratch: Scratch {
                grad: Gradient::zeros(n),
                columns: vec![Vector3::zeros(); n],
            },
        }
    }

    /// Storage for [`Self::evaluate_into`].
    fn sample(&self) -> Sample {
        Sample {
            point: IntervalPoint::zeros(self.problem.nq()),
            at: PointKinematics::unevaluated_with(&self.problem.chain, &self.problem.dynamics),
        }
    }

    /// Evaluates the scan samples of interval `iv`, with their twists.
    pub(super) fn scan(&self, samples: &mut [Sample], iv: &IntervalRef, t_final: f64) {
        let n = self.layout.nq;
        for (i, sample) in samples.iter_mut().enumerate() {
            self.evaluate_into(iv, i as f64 / self.scan as f64, t_final, n, sample);
            sample.at.update_twists(&self.problem.chain);
        }
    }

    /// The scaled interval point at σ and the kinematics of its physical state (the tests'
    /// reference; the solver evaluates in place).
    #[cfg(test)]
    pub(super) fn evaluate(&self, iv: &IntervalRef, sigma: f64, t_final: f64) -> Sample {
        let mut out = self.sample();
        self.evaluate_into(iv, sigma, t_final, self.layout.nq, &mut out);
        out.at.update_twists(&self.problem.chain);
        out
    }

    /// The scaled interval point at σ and the kinematics of its physical state, into `out`: of
    /// the first `joints` joints only, without their twists (see
    /// [`PointKinematics::update_twists`]).
    pub(super) fn evaluate_into(
        &self,
        iv: &IntervalRef,
        sigma: f64,
        t_final: f64,
        joints: usize,
        out: &mut Sample,
    ) {
        let Sample { point, at } = out;
        iv.point_into(sigma, point);
        let velocity = point.qd.iter().map(|w| w / t_final);
        at.update(&self.problem.chain, &point.q, velocity, joints);
        if at.has_torque() && joints == self.layout.nq {
            at.set_acceleration(self.acceleration(&point.a, t_final));
        }
    }

    /// The physical acceleration q̈ = a / (T² s) of scaled controls `a` (see
    /// [`super::super::layout`]).
    pub(super) fn acceleration<'s>(
        &'s self,
        a: &'s [f64],
        t_final: f64,
    ) -> impl Iterator<Item = f64> + 's {
        let t2 = t_final * t_final;
        a.iter()
            .zip(&self.inv_inertia)
            .map(move |(a, m)| a * m / t2)
    }

    /// The scan's largest value of `constraint`, refined by the vertex of the parabola through it
    /// and its neighbours when that is larger still. Constraints with node rows are searched
    /// between the nodes only, so that the interval's row holds a third place. A refined point
    /// is evaluated for `constraint` alone (see [`PathConstraint::joints`]) into `refined`;
    /// `values` holds the scan's values.
    pub(super) fn worst_point<'s>(
        &self,
        iv: &IntervalRef,
        constraint: &Constraint,
        samples: &'s [Sample],
        refined: &'s mut Sample,
        values: &mut Vec<f64>,
        t_final: f64,
    ) -> (&'s Sample, f64) {
        // The best sample in range, its value and its neighbours'.
        values.clear();
        values.extend(samples.iter().map(|s| constraint.value(&s.at)));
        let range = if constraint.single_joint().is_some() {
            0..values.len()
        } else {
            1..values.len() - 1
        };
        let best = range
            .max_by(|&a, &b| values[a].total_cmp(&values[b]))
            .unwrap_or(0);
        let b = values[best];
        if best > 0 && best + 1 < values.len() {
            let (a, c) = (values[best - 1], values[best + 1]);
            let curvature = a - 2.0 * b + c;
            if curvature < 0.0 {
                let offset = 0.5 * (a - c) / curvature;
                let sigma = (best as f64 + offset.clamp(-1.0, 1.0)) / self.scan as f64;
                let joints = constraint.joints(self.layout.nq);
                self.evaluate_into(iv, sigma, t_final, joints, refined);
                let v = constraint.value(&refined.at);
                if v > b {
                    refined.at.update_twists(&self.problem.chain);
                    return (refined, v);
                }
            }
        }
        (&samples[best], b)
    }
}
