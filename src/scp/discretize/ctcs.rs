//! Continuous-time constraint satisfaction: each interval's `Δ_{g,k} = ∫ Σ max(0, g)² dt`, per
//! CTCS group, by Gauss–Legendre quadrature, with its gradient. With dt = T r dσ,
//!
//! ```text
//! Δ = T r Σᵢ wᵢ max(0, gᵢ)²,   ∂Δ/∂r = T Σᵢ wᵢ gᵢ²,   ∂Δ/∂T = r Σᵢ wᵢ gᵢ²   (gᵢ > 0),
//! ```
//!
//! plus `2 T r wᵢ gᵢ ∂gᵢ` through the flow at each point where gᵢ > 0. The subproblem bounds
//! each increment (the integrator state y_g would be their running sum).

use super::super::constraints::{PathConstraint, capsule_boxes};
use super::super::interval::IntervalRef;
use super::Discretizer;
use super::rows::RowCoefficients;
use super::scan::{Sample, Workspace};

impl Discretizer<'_> {
    /// Adds interval k's quadrature to `ctcs` (index group · (N − 1) + k).
    pub(super) fn ctcs(
        &self,
        ws: &mut Workspace,
        iv: &IntervalRef,
        k: usize,
        t_final: f64,
        ctcs: &mut [(f64, RowCoefficients)],
    ) {
        let chain = &self.problem.chain;
        let n_intervals = self.layout.n_intervals();
        let Workspace {
            gauss_point,
            boxes,
            scratch,
            ..
        } = ws;
        let grad = &mut scratch.grad;
        for &(sigma, weight) in &self.quadrature {
            self.evaluate_into(iv, sigma, t_final, self.layout.nq, gauss_point);
            let Sample { point, at } = &mut *gauss_point;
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
                let (delta, coefficients) = &mut ctcs[constraint.ctcs_group() * n_intervals + k];
                let r = iv.h;
                *delta += t_final * r * weight * g * g;
                coefficients.r += t_final * weight * g * g;
                coefficients.t += r * weight * g * g;
                at.update_twists(chain);
                constraint.gradient(at, grad);
                let scale = t_final * r * weight * 2.0 * g;
                coefficients.add_chain(point, grad, scale, t_final, &self.inv_inertia);
            }
        }
    }
}
