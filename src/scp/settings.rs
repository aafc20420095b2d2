//! Solver settings, each with its unit and default beside it.

/// Settings of the penalised-trust-region SCP loop.
#[derive(Clone, Debug, PartialEq)]
pub struct ScpSettings {
    /// Iteration limit. Default 200.
    pub max_iterations: usize,
    /// Weight of the final time (per second) in the cost. Default 1.
    pub lam_cost: f64,
    /// Initial weight of the virtual control in the merit: the L1 norm of a candidate's
    /// dynamics defects, per unit of scaled state (the subproblem holds the linearised dynamics
    /// exactly, see `subproblem`). Default 100.
    pub lam_vc: f64,
    /// Initial weight of the L1 virtual buffers (path and waypoint constraint violations, per
    /// metre / radian / rad·s⁻¹). Default 3. Grown ×10 while the iterate is stationary but
    /// infeasible (an exact penalty needs it above the constraints' multipliers).
    pub lam_vb: f64,
    /// Initial trust-region weight (quadratic penalty on scaled steps). Default 30.
    pub trust_weight: f64,
    /// Bounds of the trust-region weight. Default [1e-3, 1e6].
    pub trust_weight_bounds: [f64; 2],
    /// Acceptance thresholds of ρ = actual / predicted reduction: reject below `rho[0]`, grow the
    /// trust weight below `rho[1]`, shrink it above `rho[2]`. Default [0.0, 0.1, 0.9].
    pub rho: [f64; 3],
    /// Converged when feasible and the predicted reduction is below this fraction of the merit.
    /// Default 1e-3.
    pub tol_reduction: f64,
    /// Feasibility tolerance on dynamics defects, scaled units. Default 1e-6.
    pub tol_defect: f64,
    /// Feasibility tolerance on path and waypoint constraints (m, rad, rad/s), measured against
    /// the solver's margined bounds (so inside the problem's own: half the default margins).
    /// Default 5e-4.
    pub tol_constraint: f64,
    /// CTCS budget: each interval's ∫ Σ max(0, g)² dt may be at most this (units²·s). Default 1e-10.
    pub ctcs_epsilon: f64,
    /// Safety margin the solver keeps from distance bounds (obstacle clearance, floor), so that the
    /// dense check between evaluation points passes (m). Default 1e-3.
    pub margin_distance: f64,
    /// Safety margin the solver keeps from angle bounds (orientation windows, rad). Default 1e-3.
    pub margin_angle: f64,
    /// Points per node interval at which path constraints are scanned for their worst value.
    /// Default 16.
    pub scan_points: usize,
    /// Fixed interior scan samples per interval that also get rows, for kinematic constraints
    /// (besides both nodes and the worst point). Default 0.
    pub interior_samples: usize,
    /// Gauss–Legendre points per node interval of the CTCS quadrature. Default 8.
    pub quadrature_points: usize,
    /// Replace each candidate's velocities and torques by the motion that follows the dynamics
    /// exactly through its node configurations before judging it (second-order correction).
    /// Default true.
    pub second_order_correction: bool,
    /// After an accepted step whose ρ exceeds `rho[1]`, the step is doubled up to this many
    /// times while the merit keeps falling (each try costs one linearisation, no subproblem).
    /// Default 2.
    pub step_doublings: usize,
    /// Path and node rows whose constraint is further than this inside its bound (m, rad, rad/s;
    /// 2 sin(θ/2) for orientation windows, ≈ rad) are left out of the subproblem, and brought
    /// back as soon as a solution would violate their linearisation: it changes the size of
    /// the subproblem, not its solution. Rows the last step, taken again, would bring within
    /// the threshold are carried too. Default 0.05.
    pub screen_threshold: f64,
    /// Clarabel iteration limit per subproblem. Default 100.
    pub clarabel_max_iterations: u32,
    /// Clarabel's duality-gap (absolute and relative) and feasibility tolerance per subproblem.
    /// Default 1e-5: two orders below what the SCP loop's own tests can see (its steps are
    /// judged on the nonlinear problem), and ~30 % fewer interior-point iterations than
    /// Clarabel's 1e-8 at the same SCP iterations.
    pub clarabel_tolerance: f64,
}

impl Default for ScpSettings {
    fn default() -> Self {
        ScpSettings {
            max_iterations: 200,
            lam_cost: 1.0,
            lam_vc: 100.0,
            lam_vb: 3.0,
            trust_weight: 30.0,
            trust_weight_bounds: [1e-3, 1e6],
            rho: [0.0, 0.1, 0.9],
            tol_reduction: 1e-3,
            tol_defect: 1e-6,
            tol_constraint: 5e-4,
            ctcs_epsilon: 1e-10,
            margin_distance: 1e-3,
            margin_angle: 1e-3,
            scan_points: 16,
            interior_samples: 0,
            quadrature_points: 8,
            second_order_correction: true,
            step_doublings: 2,
            screen_threshold: 0.05,
            clarabel_max_iterations: 100,
            clarabel_tolerance: 1e-5,
        }
    }
}

impl ScpSettings {
    /// Checks every value; the error names the setting (as `scp.<field>`) and the fix.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("lam_cost", self.lam_cost),
            ("lam_vc", self.lam_vc),
            ("lam_vb", self.lam_vb),
            ("trust_weight", self.trust_weight),
            ("tol_reduction", self.tol_reduction),
            ("tol_defect", self.tol_defect),
            ("tol_constraint", self.tol_constraint),
            ("ctcs_epsilon", self.ctcs_epsilon),
            ("clarabel_tolerance", self.clarabel_tolerance),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!("scp.{name} = {value}: must be a finite number > 0"));
            }
        }
        for (name, value) in [
            ("margin_distance", self.margin_distance),
            ("margin_angle", self.margin_angle),
            ("screen_threshold", self.screen_threshold),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(format!("scp.{name} = {value}: must be a finite number ≥ 0"));
            }
        }
        let [lo, hi] = self.trust_weight_bounds;
        if !(lo > 0.0 && lo <= hi && hi.is_finite()) {
            return Err(format!(
                "scp.trust_weight_bounds = [{lo}, {hi}]: need 0 < lower ≤ upper < ∞"
            ));
        }
        let [r0, r1, r2] = self.rho;
        if !(r0 <= r1 && r1 <= r2 && r2 < 1.0 && r0 >= 0.0) {
            return Err(format!(
                "scp.rho = [{r0}, {r1}, {r2}]: need 0 ≤ reject ≤ grow ≤ shrink < 1"
            ));
        }
        if self.max_iterations == 0 {
            return Err("scp.max_iterations = 0: give at least 1".into());
        }
        if self.scan_points < 2 || self.quadrature_points < 1 {
            return Err("scp.scan_points must be ≥ 2 and scp.quadrature_points ≥ 1".into());
        }
        Ok(())
    }
}
