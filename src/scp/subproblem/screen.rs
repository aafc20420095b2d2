//! Screening: most linearised path rows and node boxes belong to constraints far from their
//! bounds. A row is carried only while its constraint is within `screen_threshold` of its bound
//! (or would be after the step expected next), and a solution that violates the linearisation of
//! a row left out is solved again with it ([`Subproblem::carry_violated`]): a relaxation whose
//! optimum satisfies every dropped row is optimal for the full subproblem.

use nalgebra::Vector3;

use super::super::discretize::{Discretizer, Linearization};
use super::super::layout::Layout;
use super::Subproblem;
use super::rows::{NEGLIGIBLE, node_cone_terms, node_row_terms, path_cone_terms, path_row_terms};
use super::velocity_cone::minimum_on_unit_interval;
use crate::problem::JointLimits;

/// How far (in the row's own units) a solution may violate the linearisation of a screened-out
/// row before the row is brought back: well below every feasibility tolerance of the SCP loop.
const SCREEN_TOLERANCE: f64 = 1e-7;

/// Which path rows, node rows and node boxes the subproblem carries (true) or leaves out.
#[derive(Clone, Debug, Default)]
pub(super) struct Screen {
    pub(super) path: Vec<bool>,
    pub(super) nodes: Vec<bool>,
    /// In [`NodeBox::all`] order.
    pub(super) boxes: Vec<bool>,
}

/// One side of a node's bound on q, q̇ or τ of one joint.
#[derive(Clone, Copy, Debug)]
pub(super) struct NodeBox {
    node: usize,
    joint: usize,
    quantity: BoxedQuantity,
    /// +1 for the upper bound, −1 for the lower.
    side: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum BoxedQuantity {
    Position,
    Velocity,
    Torque,
}

impl NodeBox {
    /// Every node box, node by node, joint by joint; torque boxes only when the torque is the
    /// control (`torques`: the diagonal model), else the torque is a path constraint.
    pub(super) fn all(l: &Layout, torques: bool) -> Vec<NodeBox> {
        let mut out = Vec::with_capacity(6 * l.n_nodes * l.nq);
        let quantities: &[BoxedQuantity] = if torques {
            &[
                BoxedQuantity::Position,
                BoxedQuantity::Velocity,
                BoxedQuantity::Torque,
            ]
        } else {
            &[BoxedQuantity::Position, BoxedQuantity::Velocity]
        };
        for node in 0..l.n_nodes {
            for joint in 0..l.nq {
                for &quantity in quantities {
                    for side in [1.0, -1.0] {
                        out.push(NodeBox {
                            node,
                            joint,
                            quantity,
                            side,
                        });
                    }
                }
            }
        }
        out
    }

    /// The row `Σ cols ≤ rhs` at the reference z̄. |q̇| ≤ q̇_max is |w| ≤ T q̇_max (linear);
    /// |τ| ≤ τ_max is |a| ≤ T² τ_max, kept convex by the tangent T² ≥ 2T̄T − T̄² (exact at
    /// T = T̄, inside otherwise).
    pub(super) fn row(
        &self,
        l: &Layout,
        limits: &JointLimits,
        z: &[f64],
    ) -> ([(usize, f64); 2], f64) {
        let (k, j, side) = (self.node, self.joint, self.side);
        let t_ref = z[l.t_final()];
        match self.quantity {
            BoxedQuantity::Position => {
                let bound = if side > 0.0 {
                    limits.q_max[j]
                } else {
                    -limits.q_min[j]
                };
                ([(l.q(k, j), side), (l.t_final(), 0.0)], bound)
            }
            BoxedQuantity::Velocity => ([(l.w(k, j), side), (l.t_final(), -limits.qd_max[j])], 0.0),
            BoxedQuantity::Torque => {
                let tau = limits.tau_max[j];
                (
                    [(l.a(k, j), side), (l.t_final(), -2.0 * t_ref * tau)],
                    -t_ref * t_ref * tau,
                )
            }
        }
    }

    /// How far inside its bound z̄ is, in the bound's own units (rad, rad/s, N·m).
    fn value(&self, l: &Layout, limits: &JointLimits, z: &[f64]) -> f64 {
        let (cols, rhs) = self.row(l, limits, z);
        let excess = cols.iter().map(|&(c, v)| v * z[c]).sum::<f64>() - rhs;
        let t_ref = z[l.t_final()];
        match self.quantity {
            BoxedQuantity::Position => excess,
            BoxedQuantity::Velocity => excess / t_ref,
            BoxedQuantity::Torque => excess / (t_ref * t_ref),
        }
    }
}

impl Screen {
    /// Carries every row whose constraint is within `threshold` of its bound at z̄, or would
    /// be after the step `trend` (the last one taken: descents go on in much the same
    /// direction, and a row they would reach costs a second solve if it was left out).
    pub(super) fn near_bounds(
        disc: &Discretizer,
        lin: &Linearization,
        boxes: &[NodeBox],
        z: &[f64],
        trend: Option<&[f64]>,
        threshold: f64,
    ) -> Self {
        let l = &disc.layout;
        let limits = &disc.problem.limits;
        let ahead = |terms: &[(usize, f64)]| -> f64 {
            trend.map_or(0.0, |dz| {
                terms.iter().map(|&(c, v)| v * dz[c]).sum::<f64>().max(0.0)
            })
        };
        let moved: Option<Vec<f64>> =
            trend.map(|dz| z.iter().zip(dz).map(|(a, d)| a + d).collect());
        Screen {
            path: (lin.path.iter())
                .map(|r| {
                    let terms = path_row_terms(disc, r);
                    r.value + ahead(&terms) > -threshold && !constant_and_held(r.value, &terms)
                })
                .collect(),
            nodes: (lin.nodes.iter())
                .map(|r| {
                    let terms = node_row_terms(l, r);
                    r.value + ahead(&terms) > -threshold && !constant_and_held(r.value, &terms)
                })
                .collect(),
            boxes: boxes
                .iter()
                .map(|b| {
                    let after = moved
                        .as_deref()
                        .map_or(f64::NEG_INFINITY, |m| b.value(l, limits, m));
                    b.value(l, limits, z).max(after) > -threshold
                })
                .collect(),
        }
    }
}

impl Subproblem {
    /// Brings back every screened-out row whose linearisation `x` violates; true if any.
    pub(super) fn carry_violated(
        &mut self,
        disc: &Discretizer,
        z: &[f64],
        lin: &Linearization,
        x: &[f64],
    ) -> bool {
        let change =
            |terms: &[(usize, f64)]| -> f64 { terms.iter().map(|&(c, v)| v * (x[c] - z[c])).sum() };
        let cone_excess = |terms: [Vec<(usize, f64)>; 3], u: &Vector3<f64>, radius: f64| {
            Vector3::from_fn(|i, _| u[i] + change(&terms[i])).norm() - radius
        };
        let mut added = false;
        for (r, row) in lin.path.iter().enumerate() {
            if self.screen.path[r] {
                continue;
            }
            let violated = match self.velocity[r] {
                Some(v) => {
                    let [alpha, beta, gamma] =
                        self.velocity_polynomial(v, z).map(|(constant, terms)| {
                            constant + terms.iter().map(|&(c, v)| v * x[c]).sum::<f64>()
                        });
                    minimum_on_unit_interval(alpha, beta, gamma) < -SCREEN_TOLERANCE
                }
                None => match &row.cone {
                    Some(cone) => {
                        let terms = path_cone_terms(&self.layout, row.interval, cone);
                        cone_excess(terms, &cone.u, cone.radius) > SCREEN_TOLERANCE
                    }
                    None => row.value + change(&path_row_terms(disc, row)) > SCREEN_TOLERANCE,
                },
            };
            if violated {
                self.screen.path[r] = true;
                added = true;
            }
        }
        for (r, row) in lin.nodes.iter().enumerate() {
            if self.screen.nodes[r] {
                continue;
            }
            let excess = match &row.cone {
                Some(cone) => {
                    let terms = node_cone_terms(&self.layout, row.node, cone);
                    cone_excess(terms, &cone.u, cone.radius)
                }
                None => row.value + change(&node_row_terms(&self.layout, row)),
            };
            if excess > SCREEN_TOLERANCE {
                self.screen.nodes[r] = true;
                added = true;
            }
        }
        for (i, node_box) in self.boxes.iter().enumerate() {
            let (cols, rhs) = node_box.row(&self.layout, &disc.problem.limits, z);
            if !self.screen.boxes[i]
                && cols.iter().map(|&(c, v)| v * x[c]).sum::<f64>() - rhs > SCREEN_TOLERANCE
            {
                self.screen.boxes[i] = true;
                added = true;
            }
        }
        added
    }
}

/// Whether a row's linearisation `value + Σ terms·δz` is satisfied whatever the step.
fn constant_and_held(value: f64, terms: &[(usize, f64)]) -> bool {
    value <= 0.0 && terms.iter().all(|&(_, v)| v.abs() <= NEGLIGIBLE)
}
