//! Velocity limits over whole intervals, exactly: with first-order-hold torque the scaled
//! velocity is a quadratic in σ, and a quadratic is nonnegative on [0, 1] iff it has Lukács'
//! form, one 3-dimensional second-order cone per limit and interval.

use super::Subproblem;

/// An affine expression `constant + Σ coefficient · variable`, as (constant, [(variable, coefficient)]).
type AffineTerm = (f64, Vec<(usize, f64)>);

/// A velocity limit over one interval, enforced exactly by a cone (see
/// [`Subproblem::velocity_polynomial`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct VelocityRow {
    pub(super) interval: usize,
    pub(super) joint: usize,
    /// q̇_max (> 0).
    pub(super) limit: f64,
    /// +1 for the upper limit, −1 for the lower.
    pub(super) side: f64,
}

impl Subproblem {
    /// Velocity limit over a whole interval, exactly. With first-order-hold torque the scaled
    /// velocity w(σ) = w₀ + r I⁻¹ (a₀ σ + (a₁ − a₀) σ²/2) is a quadratic, so
    /// `p(σ) = T q̇_max − s·w(σ) = α + βσ + γσ²` (s = ±1 the side) must be ≥ 0 on [0, 1];
    /// returns α, β, γ, with the products r·a linearised at the reference.
    pub(super) fn velocity_polynomial(&self, v: VelocityRow, z: &[f64]) -> [AffineTerm; 3] {
        let l = self.layout;
        let (k, j, side) = (v.interval, v.joint, v.side);
        let m = self.inv_inertia[j];
        let (w0, a0, a1, r) = (l.w(k, j), l.a(k, j), l.a(k + 1, j), l.r(k));
        let (r_ref, a0_ref, a1_ref) = (z[r], z[a0], z[a1]);
        let alpha = (0.0, vec![(l.t_final(), v.limit), (w0, -side)]);
        // β = −s m (r̄ a₀ + ā₀ (r − r̄))
        let beta = (
            side * m * a0_ref * r_ref,
            vec![(a0, -side * m * r_ref), (r, -side * m * a0_ref)],
        );
        // γ = −s m/2 (r̄ (a₁ − a₀) + (ā₁ − ā₀)(r − r̄))
        let da = a1_ref - a0_ref;
        let gamma = (
            side * 0.5 * m * da * r_ref,
            vec![
                (a1, -side * 0.5 * m * r_ref),
                (a0, side * 0.5 * m * r_ref),
                (r, -side * 0.5 * m * da),
            ],
        );
        [alpha, beta, gamma]
    }

    /// By Lukács' theorem p ≥ 0 on [0, 1] iff `p = [1 σ] X [1 σ]ᵀ + t σ(1 − σ)` with X ⪰ 0 and
    /// t ≥ 0, i.e. X₁₁ = α, 2X₁₂ = β − t, X₂₂ = γ + t: one 3-dimensional second-order cone
    /// `‖(2X₁₂, X₁₁ − X₂₂)‖ ≤ X₁₁ + X₂₂`. The buffer b relaxes α (in units of w, so a violation
    /// of q̇ costs T times as much).
    pub(super) fn velocity_cone(&mut self, v: VelocityRow, t: usize, buffer: usize, z: &[f64]) {
        let [mut alpha, beta, gamma] = self.velocity_polynomial(v, z);
        alpha.1.push((buffer, 1.0));
        // s₀ = α + γ + t, s₁ = β − t, s₂ = α − γ − t; the rows are s = rhs − A x.
        let combine = |parts: &[(&AffineTerm, f64)], t_coef: f64| {
            let constant: f64 = parts.iter().map(|(p, w)| p.0 * w).sum();
            let mut cols: Vec<(usize, f64)> = vec![(t, -t_coef)];
            for (p, w) in parts {
                cols.extend(p.1.iter().map(|&(v, coef)| (v, -coef * w)));
            }
            (cols, constant)
        };
        for (cols, constant) in [
            combine(&[(&alpha, 1.0), (&gamma, 1.0)], 1.0),
            combine(&[(&beta, 1.0)], -1.0),
            combine(&[(&alpha, 1.0), (&gamma, -1.0)], -1.0),
        ] {
            self.row(&cols, constant);
        }
    }
}

/// min over σ ∈ [0, 1] of α + βσ + γσ².
pub(super) fn minimum_on_unit_interval(alpha: f64, beta: f64, gamma: f64) -> f64 {
    let ends = alpha.min(alpha + beta + gamma);
    let vertex = -beta / (2.0 * gamma);
    if gamma > 0.0 && vertex > 0.0 && vertex < 1.0 {
        ends.min(alpha + 0.5 * beta * vertex)
    } else {
        ends
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_velocity_polynomial_minimum_is_found_inside_and_at_the_ends() {
        assert_eq!(minimum_on_unit_interval(1.0, -4.0, 4.0), 0.0);
        assert_eq!(minimum_on_unit_interval(1.0, 1.0, 1.0), 1.0);
        assert_eq!(minimum_on_unit_interval(1.0, -3.0, 1.0), -1.0);
        assert_eq!(minimum_on_unit_interval(2.0, 1.0, -4.0), -1.0);
    }
}
