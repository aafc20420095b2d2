//! [`Physics`]: what a robot file says about its physics beyond the kinematic tree — gravity,
//! and how the bodies' masses are derived (MuJoCo's `<compiler>` mass settings).

use nalgebra::Vector3;

/// MuJoCo's `<compiler inertiafromgeom>`: when a body's mass comes from its geoms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InertiaFromGeom {
    /// Never: a body without `<inertial>` is massless.
    False,
    /// Always, over any `<inertial>` (a body whose geoms weigh nothing keeps its `<inertial>`).
    True,
    /// For bodies without `<inertial>` (MuJoCo's default).
    Auto,
}

/// Model-wide physics settings of a robot file.
#[derive(Clone, Debug, PartialEq)]
pub struct Physics {
    /// Gravitational acceleration in the world frame (m/s²): MJCF `<option gravity>` (zero when
    /// `<flag gravity="disable"/>`), URDF (0, 0, −9.81).
    pub gravity: Vector3<f64>,
    /// Whether joint damping acts (MJCF `<flag damper="disable"/>` turns it off).
    pub damping: bool,
    pub inertia_from_geom: InertiaFromGeom,
    /// `inertiagrouprange`: only geoms whose group lies in it weigh.
    pub inertia_group_range: [i64; 2],
    /// `boundmass`: every body weighs at least this (kg).
    pub bound_mass: f64,
    /// `boundinertia`: every principal moment of inertia is at least this (kg·m²).
    pub bound_inertia: f64,
    /// `balanceinertia`: principal moments that violate A + B ≥ C become their mean instead of
    /// an error.
    pub balance_inertia: bool,
    /// `settotalmass`: masses and inertias are scaled so that all bodies weigh this (kg).
    pub total_mass: Option<f64>,
}

/// Standard gravity along −z (MuJoCo's default, and the convention for URDF).
pub const STANDARD_GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

impl Default for Physics {
    /// MuJoCo's defaults.
    fn default() -> Self {
        Physics {
            gravity: STANDARD_GRAVITY,
            damping: true,
            inertia_from_geom: InertiaFromGeom::Auto,
            inertia_group_range: [0, 5],
            bound_mass: 0.0,
            bound_inertia: 0.0,
            balance_inertia: false,
            total_mass: None,
        }
    }
}

impl Physics {
    /// URDF: masses only from `<inertial>`, standard gravity.
    pub fn urdf() -> Self {
        Physics {
            inertia_from_geom: InertiaFromGeom::False,
            ..Physics::default()
        }
    }
}
