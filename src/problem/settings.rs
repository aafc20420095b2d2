//! Solver settings: the `[scp]` table of a problem file, each field with its unit beside its
//! doc and its default beside its type (`= …`), as in Clarabel's `DefaultSettings`.
//!
//! The table deserialises straight into [`ScpSettings`]: a key it omits keeps its default, a key
//! the struct does not name is an error. `docs/problem-format.md` lists the same keys with their
//! defaults and ranges, and a test below holds the two together. [`ScpSettings::validate`]
//! checks the ranges and names the key at fault.

use serde::{Deserialize, Serialize};

/// Declares a settings struct and its `Default` from one list of `field: Type = default`.
macro_rules! settings {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $($(#[$field_meta:meta])* pub $field:ident: $ty:ty = $default:expr,)*
        }
    ) => {
        $(#[$meta])*
        pub struct $name {
            $($(#[$field_meta])* pub $field: $ty,)*
        }

        impl Default for $name {
            fn default() -> Self {
                $name {
                    $($field: $default,)*
                }
            }
        }
    };
}

settings! {
    /// Settings of the penalised-trust-region SCP loop.
    #[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
    #[serde(default, deny_unknown_fields)]
    pub struct ScpSettings {
        /// Iteration limit.
        pub max_iterations: usize = 200,
        /// Wall-clock limit of the whole solve, over every start (s); 0 = none. Checked after
        /// each SCP iteration and before each further batch of starts: a start that reaches it
        /// ends `time_limit`, no further start begins, and the best start so far is returned.
        /// With a limit the outcome can depend on the machine's speed; without one (the
        /// default) it never does.
        pub time_limit: f64 = 0.0,
        /// Weight of the final time (per second) in the cost.
        pub lam_cost: f64 = 1.0,
        /// Initial weight of the virtual control in the merit: the L1 norm of a candidate's
        /// dynamics defects, per unit of scaled state (the subproblem holds the linearised
        /// dynamics exactly, see `subproblem`).
        pub lam_vc: f64 = 100.0,
        /// Initial weight of the L1 virtual buffers (path and waypoint constraint violations, per
        /// metre / radian / rad·s⁻¹). Grown ×10 while the iterate is stationary but infeasible
        /// (an exact penalty needs it above the constraints' multipliers).
        pub lam_vb: f64 = 3.0,
        /// Initial trust-region weight (quadratic penalty on scaled steps).
        pub trust_weight: f64 = 30.0,
        /// Bounds of the trust-region weight.
        pub trust_weight_bounds: [f64; 2] = [1e-3, 1e6],
        /// Acceptance thresholds of ρ = actual / predicted reduction: reject below `rho[0]`, grow
        /// the trust weight below `rho[1]`, shrink it above `rho[2]`.
        pub rho: [f64; 3] = [0.0, 0.1, 0.9],
        /// Converged when feasible and the predicted reduction is below this fraction of the
        /// merit.
        pub tol_reduction: f64 = 1e-3,
        /// Feasibility tolerance on dynamics defects, scaled units.
        pub tol_defect: f64 = 1e-6,
        /// Feasibility tolerance on path and waypoint constraints (m, rad, rad/s), measured
        /// against the solver's margined bounds (so inside the problem's own: half the default
        /// margins).
        pub tol_constraint: f64 = 5e-4,
        /// CTCS budget: each interval's ∫ Σ max(0, g)² dt may be at most this (units²·s).
        pub ctcs_epsilon: f64 = 1e-10,
        /// Safety margin the solver keeps from distance bounds (obstacle clearance, floor), so
        /// that the dense check between evaluation points passes (m).
        pub margin_distance: f64 = 1e-3,
        /// Safety margin the solver keeps from angle bounds (orientation windows, rad).
        pub margin_angle: f64 = 1e-3,
        /// Points per node interval at which path constraints are scanned for their worst value.
        pub scan_points: usize = 16,
        /// Fixed interior scan samples per interval that also get rows, for kinematic
        /// constraints (besides both nodes and the worst point).
        pub interior_samples: usize = 0,
        /// Gauss–Legendre points per node interval of the CTCS quadrature.
        pub quadrature_points: usize = 8,
        /// Replace each candidate's velocities and torques by the motion that follows the
        /// dynamics exactly through its node configurations before judging it (second-order
        /// correction).
        pub second_order_correction: bool = true,
        /// After an accepted step whose ρ exceeds `rho[1]`, the step is doubled up to this many
        /// times while the merit keeps falling (each try costs one linearisation, no
        /// subproblem).
        pub step_doublings: usize = 2,
        /// Path and node rows whose constraint is further than this inside its bound (m, rad,
        /// rad/s; 2 sin(θ/2) for orientation windows, ≈ rad) are left out of the subproblem, and
        /// brought back as soon as a solution would violate their linearisation: it changes the
        /// size of the subproblem, not its solution. Rows the last step, taken again, would
        /// bring within the threshold are carried too.
        pub screen_threshold: f64 = 0.05,
        /// Iteration limit of the conic solver per subproblem (`clarabel_max_iterations`
        /// in 0.1, still accepted).
        #[serde(alias = "clarabel_max_iterations")]
        pub conic_max_iterations: u32 = 100,
        /// The conic solver's duality-gap (absolute and relative) and feasibility tolerance
        /// per subproblem: two orders below what the SCP loop's own tests can see (its steps
        /// are judged on the nonlinear problem), with fewer interior-point iterations than an
        /// interior-point solver's usual 1e-8 at the same SCP iterations
        /// (`clarabel_tolerance` in 0.1, still accepted).
        #[serde(alias = "clarabel_tolerance")]
        pub conic_tolerance: f64 = 1e-5,
    }
}

/// Former names of settings, still accepted (serde aliases above) but no longer advertised: the
/// "valid keys" of an error message leave them out.
pub(crate) const FORMER_NAMES: &[&str] = &["clarabel_max_iterations", "clarabel_tolerance"];

/// A setting outside its range: the key (as written in `[scp]`), what is wrong, and the fix.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("scp.{key}: {message}")]
pub struct SettingsError {
    /// The field at fault, e.g. `rho`.
    pub key: &'static str,
    /// What is wrong, with the value given.
    pub message: String,
    /// What would fix it.
    pub hint: String,
}

impl SettingsError {
    fn new(key: &'static str, message: String, hint: String) -> Self {
        SettingsError { key, message, hint }
    }
}

impl ScpSettings {
    /// The moment a solve that began at `start` must stop, if `time_limit` sets one.
    pub fn deadline(&self, start: std::time::Instant) -> Option<std::time::Instant> {
        (self.time_limit > 0.0)
            .then(|| start.checked_add(std::time::Duration::from_secs_f64(self.time_limit)))
            .flatten()
    }

    /// Checks every value; the error names the setting and its range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let d = ScpSettings::default();
        let positive = [
            ("lam_cost", self.lam_cost, d.lam_cost),
            ("lam_vc", self.lam_vc, d.lam_vc),
            ("lam_vb", self.lam_vb, d.lam_vb),
            ("trust_weight", self.trust_weight, d.trust_weight),
            ("tol_reduction", self.tol_reduction, d.tol_reduction),
            ("tol_defect", self.tol_defect, d.tol_defect),
            ("tol_constraint", self.tol_constraint, d.tol_constraint),
            ("ctcs_epsilon", self.ctcs_epsilon, d.ctcs_epsilon),
            ("conic_tolerance", self.conic_tolerance, d.conic_tolerance),
        ];
        for (key, value, default) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(SettingsError::new(
                    key,
                    format!("must be a finite number > 0 (got {value})"),
                    format!("the default is {default:?}"),
                ));
            }
        }
        let non_negative = [
            ("margin_distance", self.margin_distance, d.margin_distance),
            ("time_limit", self.time_limit, d.time_limit),
            ("margin_angle", self.margin_angle, d.margin_angle),
            (
                "screen_threshold",
                self.screen_threshold,
                d.screen_threshold,
            ),
        ];
        for (key, value, default) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SettingsError::new(
                    key,
                    format!("must be a finite number ≥ 0 (got {value})"),
                    format!("the default is {default:?}"),
                ));
            }
        }
        let [lo, hi] = self.trust_weight_bounds;
        if !(lo > 0.0 && lo <= hi && hi.is_finite()) {
            return Err(SettingsError::new(
                "trust_weight_bounds",
                format!("need 0 < lower ≤ upper < ∞ (got [{lo}, {hi}])"),
                format!("the default is {:?}", d.trust_weight_bounds),
            ));
        }
        let [r0, r1, r2] = self.rho;
        if !(r0 <= r1 && r1 <= r2 && r2 < 1.0 && r0 >= 0.0) {
            return Err(SettingsError::new(
                "rho",
                format!("need 0 ≤ reject ≤ grow ≤ shrink < 1 (got [{r0}, {r1}, {r2}])"),
                format!(
                    "the thresholds [reject, grow, shrink]; the default is {:?}",
                    d.rho
                ),
            ));
        }
        let counts = [
            ("max_iterations", self.max_iterations, 1, d.max_iterations),
            ("scan_points", self.scan_points, 2, d.scan_points),
            (
                "quadrature_points",
                self.quadrature_points,
                1,
                d.quadrature_points,
            ),
        ];
        for (key, value, least, default) in counts {
            if value < least {
                return Err(SettingsError::new(
                    key,
                    format!("must be ≥ {least} (got {value})"),
                    format!("the default is {default}"),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_limit_zero_is_none_and_positive_is_a_deadline() {
        let start = std::time::Instant::now();
        assert_eq!(ScpSettings::default().deadline(start), None);
        let limited = ScpSettings {
            time_limit: 2.5,
            ..ScpSettings::default()
        };
        assert_eq!(
            limited.deadline(start),
            Some(start + std::time::Duration::from_millis(2500))
        );
        let negative = ScpSettings {
            time_limit: -1.0,
            ..ScpSettings::default()
        };
        assert_eq!(negative.validate().map_err(|e| e.key), Err("time_limit"));
    }

    /// The `[scp]` table of docs/problem-format.md: (key, default) per row.
    fn docs_table() -> Vec<(String, String)> {
        let docs = include_str!("../../docs/problem-format.md");
        let section = docs
            .split("\n## `[scp]`")
            .nth(1)
            .and_then(|rest| rest.split("\n## ").next())
            .expect("docs/problem-format.md has an [scp] section");
        section
            .lines()
            .filter(|line| line.starts_with("| `"))
            .map(|line| {
                let cells: Vec<&str> = line.split('|').map(str::trim).collect();
                (cells[1].trim_matches('`').to_string(), cells[4].to_string())
            })
            .collect()
    }

    /// A default as the docs write it, read as TOML.
    fn toml_value(text: &str) -> toml::Value {
        let table: toml::Table = format!("value = {text}").parse().expect("a TOML value");
        table["value"].clone()
    }

    /// Equal values, integers and floats compared as numbers.
    fn same(a: &toml::Value, b: &toml::Value) -> bool {
        use toml::Value::{Array, Float, Integer};
        match (a, b) {
            (Integer(x), Float(y)) | (Float(y), Integer(x)) => *x as f64 == *y,
            (Array(x), Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same(a, b)),
            _ => a == b,
        }
    }

    #[test]
    fn the_docs_table_lists_every_setting_with_its_default() {
        let defaults = toml::Table::try_from(ScpSettings::default()).expect("serialisable");
        let rows = docs_table();
        let mut documented: Vec<&str> = rows.iter().map(|(k, _)| k.as_str()).collect();
        let mut fields: Vec<&str> = defaults.keys().map(String::as_str).collect();
        documented.sort_unstable();
        fields.sort_unstable();
        assert_eq!(
            documented, fields,
            "docs/problem-format.md [scp] vs ScpSettings"
        );
        for (key, default) in &rows {
            assert!(
                same(&toml_value(default), &defaults[key.as_str()]),
                "scp.{key}: the docs say {default}, the code {}",
                defaults[key.as_str()]
            );
        }
    }

    #[test]
    fn a_table_keeps_the_defaults_of_the_keys_it_omits() {
        let s: ScpSettings = toml::from_str("lam_vc = 200\nrho = [0.0, 0.2, 0.8]").expect("valid");
        assert_eq!(s.lam_vc, 200.0);
        assert_eq!(s.rho, [0.0, 0.2, 0.8]);
        assert_eq!(s.max_iterations, ScpSettings::default().max_iterations);
        assert!(toml::from_str::<ScpSettings>("lam_vcc = 1").is_err());
    }

    #[test]
    fn the_clarabel_names_of_0_1_still_set_the_conic_solver() {
        let old: ScpSettings =
            toml::from_str("clarabel_max_iterations = 40\nclarabel_tolerance = 1e-7")
                .expect("the old names are aliases");
        assert_eq!((old.conic_max_iterations, old.conic_tolerance), (40, 1e-7));
        let both =
            toml::from_str::<ScpSettings>("conic_tolerance = 1e-7\nclarabel_tolerance = 1e-6");
        assert!(
            both.is_err_and(|e| e.to_string().contains("duplicate field")),
            "one setting, two names"
        );
        let written = toml::to_string(&ScpSettings::default()).expect("serialisable");
        assert!(written.contains("conic_tolerance") && !written.contains("clarabel"));
        for former in FORMER_NAMES {
            let table = format!("{former} = 1");
            assert!(toml::from_str::<ScpSettings>(&table).is_ok(), "{former}");
        }
    }

    #[test]
    fn validate_names_the_key_at_fault() {
        assert_eq!(ScpSettings::default().validate(), Ok(()));
        let bad = |s: ScpSettings| s.validate().expect_err("out of range").key;
        let d = ScpSettings::default;
        assert_eq!(bad(ScpSettings { lam_vb: 0.0, ..d() }), "lam_vb");
        assert_eq!(
            bad(ScpSettings {
                margin_angle: f64::NAN,
                ..d()
            }),
            "margin_angle"
        );
        assert_eq!(
            bad(ScpSettings {
                trust_weight_bounds: [2.0, 1.0],
                ..d()
            }),
            "trust_weight_bounds"
        );
        assert_eq!(
            bad(ScpSettings {
                rho: [0.5, 0.1, 0.9],
                ..d()
            }),
            "rho"
        );
        assert_eq!(
            bad(ScpSettings {
                max_iterations: 0,
                ..d()
            }),
            "max_iterations"
        );
        assert_eq!(
            bad(ScpSettings {
                scan_points: 1,
                ..d()
            }),
            "scan_points"
        );
        assert_eq!(
            bad(ScpSettings {
                quadrature_points: 0,
                ..d()
            }),
            "quadrature_points"
        );
    }
}
