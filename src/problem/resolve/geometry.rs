//! `collision_margin`, `[[obstacles]]`, `[[capsules]]` (or the model's collision geoms) and
//! `[self_collision]`: what must stay apart, and by how much.

use nalgebra::{Rotation3, Vector3};

use super::super::error::ProblemError;
use super::super::file::{ObstacleEntry, ShapeEntry};
use super::super::{Keypoint, LinkCapsule, Obstacle};
use super::Resolver;
use crate::geometry::Shape;
use crate::geometry::{Capsule, Cuboid, Cylinder, HalfSpace, Sphere, segment_distance};
use crate::kinematics::{Frames, Skip, links_adjacent, self_collision_pairs};

/// Checked capsule pairs, and skipped ones with the reason.
type SelfCollisionPairs = (Vec<[usize; 2]>, Vec<([usize; 2], String)>);

impl Resolver<'_> {
    /// `collision_margin` (default 0): kept from obstacles and between self-collision pairs.
    pub(super) fn collision_margin(&self) -> Result<f64, ProblemError> {
        let margin = self.file.collision_margin.unwrap_or(0.0);
        if margin.is_nan() || margin < 0.0 {
            return Err(self
                .error("collision_margin", format!("must be ≥ 0 (got {margin})"))
                .with_hint(
                    "the safety distance kept from obstacles and between links, in metres",
                ));
        }
        Ok(margin)
    }

    /// The obstacles, each with its margin (default `default_margin`).
    pub(super) fn obstacles(&self, default_margin: f64) -> Result<Vec<Obstacle>, ProblemError> {
        let entries = self.file.obstacles.iter().enumerate();
        entries
            .map(|(i, o)| self.obstacle(i, o, default_margin))
            .collect()
    }

    /// One `[[obstacles]]` entry: its shape, checked, and its margin.
    fn obstacle(
        &self,
        i: usize,
        o: &ObstacleEntry,
        default_margin: f64,
    ) -> Result<Obstacle, ProblemError> {
        let key = |k: &str| format!("obstacles[{i}].{k}");
        let shape = self.shape(&key, &o.shape)?;
        let margin = o.margin.unwrap_or(default_margin);
        if margin.is_nan() || margin < 0.0 {
            return Err(self
                .error(&key("margin"), format!("must be ≥ 0 (got {margin})"))
                .with_hint("the safety distance in metres"));
        }
        Ok(Obstacle {
            name: o.name.clone().unwrap_or_else(|| format!("obstacle{i}")),
            shape,
            margin,
        })
    }

    /// An obstacle's shape, its values checked; `key` names a key of the obstacle's table.
    fn shape(
        &self,
        key: &dyn Fn(&str) -> String,
        entry: &ShapeEntry,
    ) -> Result<Shape, ProblemError> {
        let radius = |r: f64| {
            if r > 0.0 {
                Ok(r)
            } else {
                Err(self
                    .error(&key("radius"), format!("must be > 0 (got {r})"))
                    .with_hint("a length in metres"))
            }
        };
        Ok(match entry {
            ShapeEntry::Sphere { center, radius: r } => Shape::Sphere(Sphere {
                center: Vector3::from(*center),
                radius: radius(*r)?,
            }),
            ShapeEntry::Capsule {
                from,
                to,
                radius: r,
            } => Shape::Capsule(Capsule {
                a: Vector3::from(*from),
                b: Vector3::from(*to),
                radius: radius(*r)?,
            }),
            ShapeEntry::Box {
                center,
                half_extents,
                orientation_wxyz,
            } => self.cuboid(key, center, half_extents, orientation_wxyz.as_ref())?,
            ShapeEntry::Cylinder {
                from,
                to,
                radius: r,
            } => {
                let (a, b) = (Vector3::from(*from), Vector3::from(*to));
                // Finite ends apart by more than rounding: the axis has a direction.
                if (b - a).norm().partial_cmp(&1e-9) != Some(std::cmp::Ordering::Greater) {
                    return Err(self
                        .error(
                            &key("to"),
                            "the cylinder's axis has zero length (`from` = `to`)",
                        )
                        .with_hint("`from` and `to` are the centres of its two flat ends"));
                }
                Shape::Cylinder(Cylinder {
                    a,
                    b,
                    radius: radius(*r)?,
                })
            }
            ShapeEntry::HalfSpace { point, normal } => {
                let normal = Vector3::from(*normal);
                if normal.norm() < 1e-12 {
                    return Err(self.error(&key("normal"), "the normal has zero length").with_hint("the direction from the obstacle into free space, e.g. [0, 0, 1] for a table top"));
                }
                Shape::HalfSpace(HalfSpace {
                    point: Vector3::from(*point),
                    normal: normal.normalize(),
                })
            }
        })
    }

    /// A box obstacle: positive half-extents and a unit quaternion.
    fn cuboid(
        &self,
        key: &dyn Fn(&str) -> String,
        center: &[f64; 3],
        half_extents: &[f64; 3],
        orientation_wxyz: Option<&[f64; 4]>,
    ) -> Result<Shape, ProblemError> {
        if half_extents.iter().any(|h| h.is_nan() || *h <= 0.0) {
            return Err(self
                .error(&key("half_extents"), "every half-extent must be > 0")
                .with_hint("half the box's size along each of its axes, in metres"));
        }
        let rotation = match orientation_wxyz {
            None => Rotation3::identity(),
            Some(q) => self
                .unit_quaternion(&key("orientation_wxyz"), *q)?
                .to_rotation_matrix(),
        };
        Ok(Shape::Box(Cuboid {
            center: Vector3::from(*center),
            half_extents: Vector3::from(*half_extents),
            rotation,
        }))
    }

    /// The link capsules: `[[capsules]]` between keypoints, or the model's collision geoms
    /// (`robot.capsules = "model"`).
    pub(super) fn capsules(&self) -> Result<Vec<LinkCapsule>, ProblemError> {
        let mut capsules = Vec::with_capacity(self.file.capsules.len());
        for (i, c) in self.file.capsules.iter().enumerate() {
            let key = format!("capsules[{i}]");
            let from = self.keypoint(&format!("{key}.from"), &c.from)?;
            let to = self.keypoint(&format!("{key}.to"), &c.to)?;
            if c.radius.is_nan() || c.radius < 0.0 {
                return Err(self
                    .error(
                        &format!("{key}.radius"),
                        format!("must be ≥ 0 (got {})", crate::diagnostic::Num(c.radius)),
                    )
                    .with_hint("the capsule's radius in metres (0 for a bare segment)"));
            }
            capsules.push(LinkCapsule {
                name: c
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("{}-{}", c.from, c.to)),
                from,
                to,
                radius: c.radius,
            });
        }
        match self.file.robot.capsules.as_deref() {
            None | Some("file") => Ok(capsules),
            Some("model") if !capsules.is_empty() => Err(self
                .error("robot.capsules", "\"model\" takes the capsules from the robot model, but the file also lists [[capsules]]")
                .with_hint("keep one source: drop the [[capsules]] entries or robot.capsules")),
            Some("model") => self.model_capsules(),
            Some(other) => Err(self
                .error("robot.capsules", format!("unknown source `{other}`"))
                .with_hint("\"file\" (the [[capsules]] entries, the default) or \"model\" (one capsule per collision geom of the robot model)")),
        }
    }

    /// A keypoint by name: `base`, `ee`, `joint<i>` (1-based) or a chain joint's name.
    fn keypoint(&self, key: &str, s: &str) -> Result<Keypoint, ProblemError> {
        match s {
            "base" => return Ok(Keypoint::Base),
            "ee" => return Ok(Keypoint::Ee),
            _ => {}
        }
        let names = self.joint_names();
        let by_name = names.iter().position(|n| *n == s);
        let by_number = s
            .strip_prefix("joint")
            .and_then(|d| d.parse::<usize>().ok())
            .filter(|&i| i >= 1 && i <= names.len())
            .map(|i| i - 1);
        match (by_name, by_number) {
            (Some(a), Some(b)) if a != b => Err(self
                .error(
                    key,
                    format!(
                        "'{s}' is ambiguous: chain joint {} is named '{s}', but '{s}' also means chain joint {}",
                        a + 1,
                        b + 1
                    ),
                )
                .with_hint(format!("write 'joint{}' for the joint named '{s}'", a + 1))),
            (Some(j), _) | (None, Some(j)) => Ok(Keypoint::Joint(j)),
            (None, None) => Err(self
                .error(key, format!("unknown keypoint '{s}'"))
                .with_hint(format!(
                    "use \"base\", \"joint1\" … \"joint{}\" (1-based, root to tip), \"ee\", or a chain joint name: {}",
                    names.len(),
                    names.join(", ")
                ))),
        }
    }

    /// The model's collision geoms as capsules between points fixed to their links.
    fn model_capsules(&self) -> Result<Vec<LinkCapsule>, ProblemError> {
        let chain = &self.chain;
        let geoms = crate::kinematics::link_capsules(self.model, chain).map_err(|source| {
            let e = self.parsed.model_error(
                "robot.capsules",
                "cannot derive capsules from the model",
                source.clone(),
            );
            match source.diagnostic().hint {
                Some(_) => e,
                None => e.with_hint("give the capsules in the problem file ([[capsules]]) instead"),
            }
        })?;
        if geoms.is_empty() {
            return Err(self
                .error(
                    "robot.capsules",
                    "the model has no collision geoms on the chain",
                )
                .with_hint("give the capsules in the problem file ([[capsules]]) instead"));
        }
        Ok(geoms
            .iter()
            .map(|g| {
                let link = &chain.links()[g.link];
                let point = |p: &Vector3<f64>| Keypoint::Link {
                    link: g.link,
                    n_joints: link.n_joints,
                    home: (link.home * nalgebra::Point3::from(*p)).coords,
                };
                LinkCapsule {
                    name: g.name.clone(),
                    from: point(&g.a),
                    to: point(&g.b),
                    radius: g.radius,
                }
            })
            .collect())
    }

    /// The capsule pairs `[self_collision]` keeps apart: every pair except those sharing a
    /// keypoint (adjacent links), those the file excludes by name, and those already touching at
    /// the named configuration `at` (`self_collision.touching_at`, not the IK seed: the pairs
    /// enforced must not change with the guess), which are reported instead of enforced.
    pub(super) fn self_collision(
        &self,
        capsules: &[LinkCapsule],
        (seed, at_name): &(Vec<f64>, String),
    ) -> Result<SelfCollisionPairs, ProblemError> {
        let Some(section) = &self.file.self_collision else {
            return Ok((Vec::new(), Vec::new()));
        };
        if !section.enabled.unwrap_or(true) {
            return Ok((Vec::new(), Vec::new()));
        }
        let index = |name: &str, key: String| {
            capsules.iter().position(|c| c.name == name).ok_or_else(|| {
                let names: Vec<&str> = capsules.iter().map(|c| c.name.as_str()).collect();
                self.error(&key, format!("no capsule named '{name}'"))
                    .with_hint(format!(
                        "name capsules of [[capsules]]: {}",
                        names.join(", ")
                    ))
            })
        };
        let mut excluded = Vec::new();
        for (i, [a, b]) in section.exclude.iter().enumerate() {
            let a = index(a, format!("self_collision.exclude[{i}][0]"))?;
            let b = index(b, format!("self_collision.exclude[{i}][1]"))?;
            excluded.push([a.min(b), a.max(b)]);
        }
        let chain = &self.chain;
        let frames = Frames::new(chain, seed);
        // Capsules fixed to links are adjacent when their links are (joined by one joint, or
        // welded); keypoint capsules when they share a keypoint.
        let adjacent = |a: usize, b: usize| {
            let (ca, cb) = (&capsules[a], &capsules[b]);
            match (ca.from.link(), cb.from.link()) {
                (Some(la), Some(lb)) => links_adjacent(chain, la, lb),
                _ => [ca.from, ca.to]
                    .iter()
                    .any(|k| *k == cb.from || *k == cb.to),
            }
        };
        let touching = |a: usize, b: usize| {
            let (ca, cb) = (&capsules[a], &capsules[b]);
            let gap = segment_distance(
                &ca.from.position(&frames),
                &ca.to.position(&frames),
                &cb.from.position(&frames),
                &cb.to.position(&frames),
            ) - ca.radius
                - cb.radius;
            (gap <= 0.0).then_some(gap)
        };
        let (pairs, skips) = self_collision_pairs(capsules.len(), adjacent, &excluded, touching);
        let skipped = skips
            .into_iter()
            .map(|(pair, why)| {
                let reason = match why {
                    Skip::Adjacent => "adjacent (a shared keypoint)".to_string(),
                    Skip::Excluded => "excluded by self_collision.exclude".to_string(),
                    Skip::Touching(gap) => format!("touching at {at_name} (gap {gap:.4} m)"),
                };
                (pair, reason)
            })
            .collect();
        Ok((pairs, skipped))
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Resolver, fixture};
    use super::*;

    #[test]
    fn keypoints_are_base_ee_numbered_or_named_joints() {
        let (parsed, model) = fixture(include_str!("../../../problems/fr3v2_pick_place.toml"));
        let r = Resolver::new(&parsed, &model).expect("a chain");
        let at = |s: &str| r.keypoint("capsules[0].to", s).map_err(|e| e.to_string());
        assert_eq!(at("base"), Ok(Keypoint::Base));
        assert_eq!(at("ee"), Ok(Keypoint::Ee));
        assert_eq!(at("joint1"), Ok(Keypoint::Joint(0)));
        assert_eq!(at("fr3v2_joint7"), Ok(Keypoint::Joint(6)));
        for bad in ["joint0", "joint8", "elbow"] {
            assert!(
                at(bad).is_err_and(|e| e.contains("unknown keypoint")),
                "{bad}"
            );
        }
    }

    #[test]
    fn a_joint_named_like_another_joints_number_is_ambiguous() {
        // Chain joint 1 is called `joint2`: "joint2" could mean either.
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let model = crate::model::mjcf::parse(
            &dir.join("swapped.xml"),
            r#"<mujoco><worldbody><body name="a"><joint name="joint2" axis="0 0 1"/>
               <body name="b" pos="0 0 1"><joint name="elbow" axis="0 1 0"/></body>
               </body></worldbody></mujoco>"#,
        )
        .expect("a model");
        let text = include_str!("../../../problems/fr3v2_pick_place.toml");
        let (parsed, _) = fixture(&text.replace("ee = \"fr3v2_link8\"", "ee = \"b\""));
        let r = Resolver::new(&parsed, &model).expect("a chain");
        let e = r
            .keypoint("capsules[0].to", "joint2")
            .expect_err("ambiguous");
        assert!(e.diagnostic().message.contains("is ambiguous"), "{e}");
        assert_eq!(
            e.diagnostic().hint.as_deref(),
            Some("write 'joint1' for the joint named 'joint2'")
        );
        assert_eq!(r.keypoint("k", "joint1").ok(), Some(Keypoint::Joint(0)));
        assert_eq!(r.keypoint("k", "elbow").ok(), Some(Keypoint::Joint(1)));
    }
}
