//! [`Model`]: the rigid-body model of a chain — per joint, the mass it moves, its armature and
//! damping — and gravity. Immutable once built; the algorithms write into a [`super::Data`].
//!
//! Each chain joint i moves one rigid body: the chain link(s) it is the last joint of, with
//! every body off the chain (fingers, tools, fixed children; bodies past the end-effector)
//! welded at its default configuration (MJCF: joints at `ref`, MuJoCo's `qpos0`; URDF: joints
//! at zero) and lumped in: masses add, centres of mass average by mass, inertias add about the
//! common centre by the parallel-axis theorem. Bodies fixed to the world (a base, a table) weigh
//! nothing in the dynamics. The lumped body is stored in the world frame at the chain's q = 0,
//! like the screw axes, so that at q its pose is the PoE prefix `Π_{j ≤ i} exp(ξⱼ qⱼ)`.

use nalgebra::{Isometry3, Matrix3, Vector3};

use crate::kinematics::Chain;
use crate::model::{Inertial, JointKind, ModelError, ModelFormat, Physics, RobotModel, inertia};

/// Masses below this (kg) and inertias below it (kg·m²) are none (MuJoCo's `mjMINVAL`).
const NEGLIGIBLE: f64 = 1e-15;

/// The mass properties of the body a joint moves, world frame, at q = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyInertia {
    /// kg.
    pub mass: f64,
    /// Centre of mass at q = 0, world coordinates (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, world axes at q = 0 (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl BodyInertia {
    /// The inertial `i` of a body whose frame is at `pose` in the world.
    fn placed(i: &Inertial, pose: &Isometry3<f64>, scale: f64) -> BodyInertia {
        let frame = pose * i.frame;
        let r = frame.rotation.to_rotation_matrix().into_inner();
        BodyInertia {
            mass: i.mass * scale,
            com: frame.translation.vector,
            inertia: r * i.inertia * r.transpose() * scale,
        }
    }

    /// Bodies welded together, about their common centre of mass.
    fn combined(parts: &[BodyInertia]) -> BodyInertia {
        let mass: f64 = parts.iter().map(|p| p.mass).sum();
        let com = if mass > NEGLIGIBLE {
            parts.iter().map(|p| p.mass * p.com).sum::<Vector3<f64>>() / mass
        } else {
            Vector3::zeros()
        };
        let inertia = parts
            .iter()
            .map(|p| p.inertia + inertia::off_centre(p.mass, &(p.com - com)))
            .sum();
        BodyInertia { mass, com, inertia }
    }
}

/// The rigid-body model of a chain (Pinocchio's `Model`).
#[derive(Clone, Debug)]
pub struct Model {
    chain: Chain,
    bodies: Vec<BodyInertia>,
    armature: Vec<f64>,
    damping: Vec<f64>,
    gravity: Vector3<f64>,
}

impl Model {
    /// The model of `chain` (built from `robot`) with the masses, armature, damping and gravity
    /// `robot`'s file gives. `Err` when a body's inertial is unusable or a joint moves no mass
    /// (its mass matrix would be singular): the message names the body.
    pub fn new(robot: &RobotModel, physics: &Physics, chain: &Chain) -> Result<Model, ModelError> {
        let n = chain.dof();
        let scale = inertia::mass_scale(robot, physics)?;
        let carriers = carriers(robot, chain);
        let mut parts: Vec<Vec<BodyInertia>> = vec![Vec::new(); n];
        for (b, carrier) in carriers.iter().enumerate() {
            let Some(Carrier { joint, pose }) = carrier else {
                continue;
            };
            if let Some(i) = inertia::body_inertial(robot, physics, b)? {
                parts[*joint].push(BodyInertia::placed(&i, pose, scale));
            }
        }
        let joint_data = |f: fn(&crate::model::Joint) -> f64| -> Vec<f64> {
            chain
                .joints()
                .iter()
                .map(|j| {
                    let body = &robot.bodies[j.body];
                    body.joints.iter().find(|m| m.name == j.name).map_or(0.0, f)
                })
                .collect()
        };
        let damping = if physics.damping {
            joint_data(|j| j.damping)
        } else {
            vec![0.0; n]
        };
        let model = Model {
            chain: chain.clone(),
            bodies: parts.iter().map(|p| BodyInertia::combined(p)).collect(),
            armature: joint_data(|j| j.armature),
            damping,
            gravity: physics.gravity,
        };
        model.check_masses(robot)?;
        Ok(model)
    }

    /// The same model under another gravity (m/s², world frame).
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Model {
        self.gravity = gravity;
        self
    }

    /// The same model carrying a point mass of `mass` kg fixed to the end-effector at `com`
    /// (metres, in the end-effector's frame): lumped into the last joint's body like the bodies
    /// past the chain.
    pub fn with_payload(mut self, mass: f64, com: Vector3<f64>) -> Model {
        let n = self.dof();
        if n == 0 || mass <= 0.0 {
            return self;
        }
        let payload = BodyInertia {
            mass,
            com: (self.chain.home() * nalgebra::Point3::from(com)).coords,
            inertia: Matrix3::zeros(),
        };
        let last = &mut self.bodies[n - 1];
        *last = BodyInertia::combined(&[last.clone(), payload]);
        self
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// The kinematic chain: joint order, screw axes.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Per joint, the lumped body it moves (world frame at q = 0).
    pub fn bodies(&self) -> &[BodyInertia] {
        &self.bodies
    }

    /// Per joint, the reflected rotor inertia added to the mass matrix's diagonal (kg·m² or kg).
    pub fn armature(&self) -> &[f64] {
        &self.armature
    }

    /// Per joint, the viscous damping coefficient: τ gains `damping ∘ q̇` (N·m·s/rad or N·s/m).
    pub fn damping(&self) -> &[f64] {
        &self.damping
    }

    /// Gravitational acceleration, world frame (m/s²).
    pub fn gravity(&self) -> &Vector3<f64> {
        &self.gravity
    }

    /// Every joint must move some mass (for a slide: some mass; for a hinge: mass or inertia)
    /// or have armature, else the mass matrix is singular whatever the configuration.
    fn check_masses(&self, robot: &RobotModel) -> Result<(), ModelError> {
        let n = self.dof();
        for i in 0..n {
            let beyond = &self.bodies[i..];
            let mass: f64 = beyond.iter().map(|b| b.mass).sum();
            let inertia: f64 = beyond.iter().map(|b| b.inertia.trace()).sum();
            let joint = &self.chain.joints()[i];
            let moves = match joint.kind {
                JointKind::Prismatic => mass > NEGLIGIBLE,
                _ => mass > NEGLIGIBLE || inertia > NEGLIGIBLE,
            };
            if moves || self.armature[i] > NEGLIGIBLE {
                continue;
            }
            let body = &robot.bodies[joint.body];
            let last = self
                .chain
                .links()
                .last()
                .map_or(body.name.as_str(), |l| robot.bodies[l.body].name.as_str());
            let which = if last == body.name {
                format!("body '{}' has no mass", body.name)
            } else {
                format!("no body from '{}' to '{last}' has mass", body.name)
            };
            let hint = match robot.format {
                ModelFormat::Mjcf => format!(
                    "give body '{}' an <inertial mass=\"...\" diaginertia=\"...\"/>, or geoms with a mass or density (MuJoCo's inertiafromgeom), or the joint armature",
                    body.name
                ),
                ModelFormat::Urdf => format!(
                    "give link '{}' an <inertial> with <mass value=\"...\"/> and <inertia .../>",
                    body.name
                ),
            };
            let mut err = ModelError::new(
                &robot.source,
                format!("joint '{}' moves no mass: {which}", joint.name),
            )
            .in_element(format!("body '{}'", body.name))
            .with_hint(hint);
            if let Some(line) = body.line {
                err = err.at(line, 1);
            }
            return Err(err);
        }
        Ok(())
    }
}

/// The joint whose body a model body rides with, and the body's world pose at q = 0.
#[derive(Clone, Debug)]
struct Carrier {
    joint: usize,
    pose: Isometry3<f64>,
}

/// For every body of `robot`: `None` when it is fixed to the world, else the chain joint that
/// moves it (the last joint of its nearest chain ancestor) and its pose at q = 0, off-chain
/// joints at their default.
fn carriers(robot: &RobotModel, chain: &Chain) -> Vec<Option<Carrier>> {
    let mut out: Vec<Option<Carrier>> = vec![None; robot.bodies.len()];
    for (b, body) in robot.bodies.iter().enumerate() {
        if let Some(link) = chain.links().iter().find(|l| l.body == b) {
            out[b] = (link.n_joints > 0).then(|| Carrier {
                joint: link.n_joints - 1,
                pose: link.home,
            });
        } else if let Some(p) = body.parent {
            // Parents come before children, so the parent's carrier is known.
            out[b] = out[p].as_ref().map(|c| Carrier {
                joint: c.joint,
                pose: c.pose * body.parent_from_body,
            });
        }
    }
    out
}
