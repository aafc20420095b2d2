//! The problem file as written: a serde mirror of the TOML, checking keys and types but no values.
//!
//! Every table rejects unknown keys (an obstacle's table, the keys of other shapes). Units are those of the format (degrees where a key says
//! `_deg`, otherwise radians, metres, seconds); `resolve/` converts, applies defaults and checks
//! every value. The format is documented key by key in `docs/problem-format.md`.

use std::fmt;

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};

use super::ScpSettings;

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
    /// Solver settings; every key has a default.
    #[serde(default)]
    pub scp: ScpSettings,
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

/// `[[obstacles]]`: one solid, `shape = "…"` (default `"sphere"`) with exactly the keys of that
/// shape, besides `name`, `shape` and `margin`.
#[derive(Clone, Debug, PartialEq)]
pub struct ObstacleEntry {
    pub name: Option<String>,
    /// Safety distance to keep; default `collision_margin`.
    pub margin: Option<f64>,
    pub shape: ShapeEntry,
}

/// An obstacle's shape, with its keys.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeEntry {
    Sphere {
        center: [f64; 3],
        radius: f64,
    },
    /// The segment `from`–`to`, swept by a sphere of `radius`.
    Capsule {
        from: [f64; 3],
        to: [f64; 3],
        radius: f64,
    },
    /// `half_extents` along the box's own axes; `orientation_wxyz` default identity.
    Box {
        center: [f64; 3],
        half_extents: [f64; 3],
        orientation_wxyz: Option<[f64; 4]>,
    },
    /// A `point` on the plane and the `normal` pointing to the free side.
    HalfSpace {
        point: [f64; 3],
        normal: [f64; 3],
    },
}

/// The `shape` key of an obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    Sphere,
    Capsule,
    Box,
    HalfSpace,
}

impl ShapeKind {
    /// The keys an obstacle table of this shape takes.
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            ShapeKind::Sphere => &["name", "shape", "center", "radius", "margin"],
            ShapeKind::Capsule => &["name", "shape", "from", "to", "radius", "margin"],
            ShapeKind::Box => &[
                "name",
                "shape",
                "center",
                "half_extents",
                "orientation_wxyz",
                "margin",
            ],
            ShapeKind::HalfSpace => &["name", "shape", "point", "normal", "margin"],
        }
    }
}

/// Every key an obstacle table may hold, read (and type-checked) before its shape is known.
#[derive(Default)]
struct ObstacleKeys {
    name: Option<String>,
    shape: Option<ShapeKind>,
    margin: Option<f64>,
    center: Option<[f64; 3]>,
    radius: Option<f64>,
    from: Option<[f64; 3]>,
    to: Option<[f64; 3]>,
    half_extents: Option<[f64; 3]>,
    orientation_wxyz: Option<[f64; 4]>,
    point: Option<[f64; 3]>,
    normal: Option<[f64; 3]>,
    /// The keys as written, in order.
    written: Vec<String>,
}

impl ObstacleKeys {
    /// The entry of the table's shape: a key of another shape (or of none) is an unknown key,
    /// listing the keys this shape takes; a key it needs and lacks is a missing one.
    fn into_entry<E: de::Error>(self) -> Result<ObstacleEntry, E> {
        let kind = self.shape.unwrap_or(ShapeKind::Sphere);
        if let Some(key) = self
            .written
            .iter()
            .find(|k| !kind.keys().contains(&k.as_str()))
        {
            return Err(E::unknown_field(key, kind.keys()));
        }
        let shape = match kind {
            ShapeKind::Sphere => ShapeEntry::Sphere {
                center: need(self.center, "center")?,
                radius: need(self.radius, "radius")?,
            },
            ShapeKind::Capsule => ShapeEntry::Capsule {
                from: need(self.from, "from")?,
                to: need(self.to, "to")?,
                radius: need(self.radius, "radius")?,
            },
            ShapeKind::Box => ShapeEntry::Box {
                center: need(self.center, "center")?,
                half_extents: need(self.half_extents, "half_extents")?,
                orientation_wxyz: self.orientation_wxyz,
            },
            ShapeKind::HalfSpace => ShapeEntry::HalfSpace {
                point: need(self.point, "point")?,
                normal: need(self.normal, "normal")?,
            },
        };
        Ok(ObstacleEntry {
            name: self.name,
            margin: self.margin,
            shape,
        })
    }
}

/// A required key's value, or serde's "missing field".
fn need<T, E: de::Error>(value: Option<T>, key: &'static str) -> Result<T, E> {
    value.ok_or_else(|| E::missing_field(key))
}

impl<'de> Deserialize<'de> for ObstacleEntry {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ObstacleEntry;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an obstacle table")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ObstacleEntry, A::Error> {
                let mut k = ObstacleKeys::default();
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "name" => k.name = Some(map.next_value()?),
                        "shape" => k.shape = Some(map.next_value()?),
                        "margin" => k.margin = Some(map.next_value()?),
                        "center" => k.center = Some(map.next_value()?),
                        "radius" => k.radius = Some(map.next_value()?),
                        "from" => k.from = Some(map.next_value()?),
                        "to" => k.to = Some(map.next_value()?),
                        "half_extents" => k.half_extents = Some(map.next_value()?),
                        "orientation_wxyz" => k.orientation_wxyz = Some(map.next_value()?),
                        "point" => k.point = Some(map.next_value()?),
                        "normal" => k.normal = Some(map.next_value()?),
                        _ => {
                            map.next_value::<de::IgnoredAny>()?;
                        }
                    }
                    k.written.push(key);
                }
                k.into_entry()
            }
        }
        d.deserialize_map(V)
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn obstacle(table: &str) -> Result<ObstacleEntry, String> {
        #[derive(Debug, Deserialize)]
        struct One {
            obstacles: Vec<ObstacleEntry>,
        }
        let one: One =
            toml::from_str(&format!("[[obstacles]]\n{table}")).map_err(|e| e.to_string())?;
        Ok(one.obstacles[0].clone())
    }

    #[test]
    fn each_shape_takes_its_keys_and_a_table_without_shape_is_a_sphere() {
        let sphere = obstacle("name = \"ball\"\ncenter = [1, 2, 3]\nradius = 0.5\nmargin = 0.01");
        assert_eq!(
            sphere,
            Ok(ObstacleEntry {
                name: Some("ball".into()),
                margin: Some(0.01),
                shape: ShapeEntry::Sphere {
                    center: [1.0, 2.0, 3.0],
                    radius: 0.5
                },
            })
        );
        let capsule =
            obstacle("shape = \"capsule\"\nfrom = [0, 0, 0]\nto = [0, 0, 1]\nradius = 0.1");
        assert!(matches!(
            capsule.map(|o| o.shape),
            Ok(ShapeEntry::Capsule { .. })
        ));
        let cube = "shape = \"box\"\ncenter = [0, 0, 0]\nhalf_extents = [1, 1, 1]";
        let rotated = format!("{cube}\norientation_wxyz = [1, 0, 0, 0]");
        for (table, orientation) in [
            (cube.to_string(), None),
            (rotated, Some([1.0, 0.0, 0.0, 0.0])),
        ] {
            let shape = obstacle(&table).map(|o| o.shape);
            assert!(
                matches!(shape, Ok(ShapeEntry::Box { orientation_wxyz, .. }) if orientation_wxyz == orientation),
                "{table}"
            );
        }
        let plane = obstacle("shape = \"half_space\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]");
        assert!(matches!(
            plane.map(|o| o.shape),
            Ok(ShapeEntry::HalfSpace { .. })
        ));
    }

    #[test]
    fn another_shapes_key_is_unknown_and_a_missing_one_is_named() {
        let e =
            obstacle("center = [0, 0, 0]\nradius = 1\nnormal = [0, 0, 1]").expect_err("refused");
        assert!(
            e.contains("unknown field `normal`, expected one of `name`, `shape`, `center`, `radius`, `margin`"),
            "{e}"
        );
        let e = obstacle("shape = \"box\"\ncenter = [0, 0, 0]").expect_err("refused");
        assert!(e.contains("missing field `half_extents`"), "{e}");
        let e = obstacle("shape = \"cylinder\"").expect_err("refused");
        assert!(e.contains("unknown variant `cylinder`"), "{e}");
        let e = obstacle("center = [0, 0, 0]\nradius = \"big\"").expect_err("refused");
        assert!(e.contains("invalid type: string \"big\""), "{e}");
    }
}
