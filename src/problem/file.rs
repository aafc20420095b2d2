//! The problem file as written: a serde mirror of the TOML, with no logic and no validation.
//!
//! Every table rejects unknown keys. Units are those of the format (degrees where a key says
//! `_deg`, otherwise radians, metres, seconds); `resolve.rs` converts, applies defaults and checks
//! every value. The format is documented key by key in `docs/problem-format.md`.

use std::fmt;

use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};

/// The whole problem file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProblemFile {
    /// Problem name; default: the file stem.
    pub name: Option<String>,
    pub robot: RobotSection,
    pub limits: LimitsSection,
    pub grid: GridSection,
    pub waypoints: Vec<WaypointEntry>,
    #[serde(default)]
    pub orientation_windows: Vec<OrientationWindowEntry>,
    pub floor: Option<FloorSection>,
    #[serde(default)]
    pub obstacles: Vec<ObstacleEntry>,
    #[serde(default)]
    pub capsules: Vec<CapsuleEntry>,
    pub self_collision: Option<SelfCollisionSection>,
    /// Safety distance kept from every obstacle and between self-collision pairs (m);
    /// default 0. An obstacle's own `margin` replaces it.
    pub collision_margin: Option<f64>,
    pub time: TimeSection,
    pub output: Option<OutputSection>,
    pub scp: Option<ScpSection>,
}

/// `[robot]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    /// MJCF or URDF file, relative to the problem file.
    pub model: String,
    /// End-effector body, link or site; default: the model's unique leaf body.
    pub ee: Option<String>,
    /// Seed of the inverse kinematics: a keyframe name or joint values.
    pub ik_seed: Option<JointValues>,
    /// Fixed start configuration (rad / m), one value per chain joint.
    pub start: Option<Vec<f64>>,
    /// Where the link capsules come from: `"file"` (default: `[[capsules]]`) or `"model"` (one
    /// enclosing capsule per collision geom of the model).
    pub capsules: Option<String>,
}

/// `[limits]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    pub q_min: Option<Vec<f64>>,
    pub q_max: Option<Vec<f64>>,
    pub qd_max: Option<PerJoint>,
    pub tau_max: Option<FromModel>,
    pub inertia: Vec<f64>,
}

/// `[grid]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSection {
    pub nodes_per_segment: Option<usize>,
    pub nodes: Option<usize>,
}

/// `[[waypoints]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointEntry {
    pub name: Option<String>,
    pub position: [f64; 3],
    pub orientation_wxyz: [f64; 4],
    pub tolerance: f64,
}

/// `[[orientation_windows]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrientationWindowEntry {
    pub name: Option<String>,
    pub from: WaypointRef,
    pub to: WaypointRef,
    pub max_angle_deg: f64,
    /// Default: the orientation of waypoint `from`.
    pub target_wxyz: Option<[f64; 4]>,
}

/// `[floor]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloorSection {
    pub z: f64,
}

/// `[[obstacles]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleEntry {
    pub name: Option<String>,
    /// `"sphere"` (default), `"capsule"`, `"box"` or `"half_space"`.
    pub shape: Option<String>,
    /// Sphere and box centre.
    pub center: Option<[f64; 3]>,
    /// Sphere and capsule radius.
    pub radius: Option<f64>,
    /// Capsule segment ends.
    pub from: Option<[f64; 3]>,
    pub to: Option<[f64; 3]>,
    /// Box half-extents along its own axes.
    pub half_extents: Option<[f64; 3]>,
    /// Box orientation; default identity.
    pub orientation_wxyz: Option<[f64; 4]>,
    /// Half-space: a point on its plane and the normal pointing to the free side.
    pub point: Option<[f64; 3]>,
    pub normal: Option<[f64; 3]>,
    /// Safety distance to keep; default `collision_margin`.
    pub margin: Option<f64>,
}

/// `[[capsules]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapsuleEntry {
    pub name: Option<String>,
    /// `"base"`, `"ee"`, `"joint<i>"` (1-based) or a chain joint name.
    pub from: String,
    pub to: String,
    pub radius: f64,
}

/// `[self_collision]`: keep non-adjacent capsules apart.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SelfCollisionSection {
    /// Default true (the section's presence turns it on).
    pub enabled: Option<bool>,
    /// Capsule name pairs never checked.
    #[serde(default)]
    pub exclude: Vec<[String; 2]>,
}

/// `[time]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSection {
    pub max: f64,
    pub guess: Option<f64>,
    pub dilation: Option<[f64; 2]>,
}

/// `[output]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    pub sample_period: Option<f64>,
    /// Also write the ROS 2 files (`trajectory_ros2.mcap`, `trajectory.json`), as `--ros2` does.
    pub ros2: Option<bool>,
}

/// `[scp]`: every field of [`crate::scp::ScpSettings`], same names, all optional.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScpSection {
    pub max_iterations: Option<usize>,
    pub lam_cost: Option<f64>,
    pub lam_vc: Option<f64>,
    pub lam_vb: Option<f64>,
    pub trust_weight: Option<f64>,
    pub trust_weight_bounds: Option<[f64; 2]>,
    pub rho: Option<[f64; 3]>,
    pub tol_reduction: Option<f64>,
    pub tol_defect: Option<f64>,
    pub tol_constraint: Option<f64>,
    pub ctcs_epsilon: Option<f64>,
    pub margin_distance: Option<f64>,
    pub margin_angle: Option<f64>,
    pub scan_points: Option<usize>,
    pub interior_samples: Option<usize>,
    pub quadrature_points: Option<usize>,
    pub second_order_correction: Option<bool>,
    pub step_doublings: Option<usize>,
    pub screen_threshold: Option<f64>,
    pub clarabel_max_iterations: Option<u32>,
    pub clarabel_tolerance: Option<f64>,
}

/// A configuration: a keyframe of the model by name, or one value per joint.
#[derive(Clone, Debug, PartialEq)]
pub enum JointValues {
    Keyframe(String),
    Values(Vec<f64>),
}

/// One number for every joint, or one per joint.
#[derive(Clone, Debug, PartialEq)]
pub enum PerJoint {
    All(f64),
    Each(Vec<f64>),
}

/// `"model"` (take the values from the robot model), one number for every joint, or one per joint.
#[derive(Clone, Debug, PartialEq)]
pub enum FromModel {
    Model,
    All(f64),
    Each(Vec<f64>),
}

/// A waypoint by 0-based index or by name.
#[derive(Clone, Debug, PartialEq)]
pub enum WaypointRef {
    Index(usize),
    Name(String),
}

fn numbers<'de, A: SeqAccess<'de>>(mut seq: A) -> Result<Vec<f64>, A::Error> {
    let mut values = Vec::with_capacity(seq.size_hint().unwrap_or(0));
    while let Some(v) = seq.next_element::<f64>()? {
        values.push(v);
    }
    Ok(values)
}

impl<'de> Deserialize<'de> for JointValues {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = JointValues;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a keyframe name or an array of joint values")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<JointValues, E> {
                Ok(JointValues::Keyframe(s.to_string()))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<JointValues, A::Error> {
                numbers(seq).map(JointValues::Values)
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for PerJoint {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = PerJoint;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or an array of numbers (one per joint)")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<PerJoint, E> {
                Ok(PerJoint::All(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<PerJoint, E> {
                Ok(PerJoint::All(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<PerJoint, E> {
                Ok(PerJoint::All(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<PerJoint, A::Error> {
                numbers(seq).map(PerJoint::Each)
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for FromModel {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = FromModel;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("\"model\", a number or an array of numbers (one per joint)")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<FromModel, E> {
                if s == "model" {
                    Ok(FromModel::Model)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(s), &self))
                }
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<FromModel, E> {
                Ok(FromModel::All(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<FromModel, E> {
                Ok(FromModel::All(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<FromModel, E> {
                Ok(FromModel::All(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<FromModel, A::Error> {
                numbers(seq).map(FromModel::Each)
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for WaypointRef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = WaypointRef;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a waypoint index (0-based) or a waypoint name")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<WaypointRef, E> {
                Ok(WaypointRef::Name(s.to_string()))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<WaypointRef, E> {
                usize::try_from(v)
                    .map(WaypointRef::Index)
                    .map_err(|_| E::invalid_value(de::Unexpected::Signed(v), &self))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<WaypointRef, E> {
                usize::try_from(v)
                    .map(WaypointRef::Index)
                    .map_err(|_| E::invalid_value(de::Unexpected::Unsigned(v), &self))
            }
        }
        d.deserialize_any(V)
    }
}
