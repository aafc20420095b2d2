//! Robot models: MJCF or URDF file ⇒ [`RobotModel`], a kinematic tree in one common form.
//!
//! The loaders own every format quirk (MuJoCo's default classes and angle units, URDF's
//! roll-pitch-yaw, …); everything downstream sees only this module's types. A model is the robot
//! *as written*: body poses at the modelled configuration, joint axes in body frames, limits in
//! radians/metres. The kinematic chain and its screw axes are derived from it in
//! [`crate::kinematics`].
//!
//! What a file says about the physics beyond the tree (gravity, how body masses are derived from
//! geoms) is a [`Physics`], read with [`load_with_physics`]; [`inertia::body_inertial`] gives a
//! body's mass properties as the file defines them.

mod error;
pub mod inertia;
pub mod mesh;
mod mesh_inertia;
pub mod mjcf;
mod physics;
mod syntax;
#[cfg(test)]
pub(crate) mod testing;
pub mod urdf;

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Unit, Vector3};

pub use error::ModelError;
pub use physics::{InertiaFromGeom, Physics};

/// The file format a model was read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelFormat {
    Mjcf,
    Urdf,
}

impl ModelFormat {
    /// Lower-case name as printed in `trajopt check --json`.
    pub fn as_str(self) -> &'static str {
        match self {
            ModelFormat::Mjcf => "mjcf",
            ModelFormat::Urdf => "urdf",
        }
    }
}

/// A robot's kinematic tree, as written in its file.
#[derive(Clone, Debug)]
pub struct RobotModel {
    /// Model name (`<mujoco model>` or `<robot name>`).
    pub name: String,
    pub format: ModelFormat,
    /// The file the model was read from.
    pub source: PathBuf,
    /// Bodies (MJCF) or links (URDF) in depth-first file order; parents come before children.
    /// Index 0 is the root: MuJoCo's `world` body, or the URDF root link.
    pub bodies: Vec<Body>,
    /// Named configurations (MJCF `<keyframe>`), `qpos` per joint name.
    pub keyframes: Vec<Keyframe>,
}

/// One rigid body (MJCF `<body>`, URDF `<link>`).
#[derive(Clone, Debug)]
pub struct Body {
    pub name: String,
    /// Index of the parent body in [`RobotModel::bodies`]; `None` only for the root.
    pub parent: Option<usize>,
    /// Pose of this body's frame in its parent's frame at the modelled configuration
    /// (MJCF: every joint at its `ref`; URDF: every joint at zero). For URDF this is the joint
    /// origin, so the link frame is the joint frame.
    pub parent_from_body: Isometry3<f64>,
    /// Joints moving this body relative to its parent, applied in file order. Empty for a body
    /// welded to its parent (MJCF body without joints, URDF fixed joint).
    pub joints: Vec<Joint>,
    pub inertial: Option<Inertial>,
    /// Geometry attached to this body (kept for collision work).
    pub geoms: Vec<Geom>,
    /// Named frames attached to this body (MJCF `<site>`).
    pub sites: Vec<Site>,
    /// Line of the element in its file, for messages.
    pub line: Option<u32>,
}

/// The kind of a joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// MJCF `hinge`, URDF `revolute` / `continuous`.
    Revolute,
    /// MJCF `slide`, URDF `prismatic`.
    Prismatic,
    /// MJCF `ball`, URDF `spherical` / `planar`: not supported on a chain.
    Ball,
    /// MJCF `free` / `<freejoint>`, URDF `floating`: not supported on a chain.
    Free,
}

impl JointKind {
    /// `"revolute"` / `"prismatic"` / `"ball"` / `"free"`.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
            JointKind::Ball => "ball",
            JointKind::Free => "free",
        }
    }
}

/// A joint between a body and its parent.
#[derive(Clone, Debug)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    /// Unit axis in the body frame (MJCF) or joint frame (URDF).
    pub axis: Unit<Vector3<f64>>,
    /// A point on the axis, in the body frame (MJCF joint `pos`; zero for URDF).
    pub anchor: Vector3<f64>,
    /// Joint value at the modelled pose (MJCF `ref`; zero for URDF). The body moves by
    /// `q − reference` from its modelled pose.
    pub reference: f64,
    /// `[lower, upper]` in radians / metres; `None` when unlimited.
    pub limits: Option<[f64; 2]>,
    /// Maximum absolute force/torque (N or N·m); `None` when the model gives none.
    pub effort: Option<f64>,
    /// Maximum absolute velocity (rad/s or m/s); `None` when the model gives none.
    pub velocity: Option<f64>,
    pub damping: f64,
    pub armature: f64,
    /// Joint this one mimics (URDF `<mimic>`); a mimic joint cannot be on a chain.
    pub mimic: Option<String>,
    pub line: Option<u32>,
}

/// Mass properties of a body, in its frame.
#[derive(Clone, Debug)]
pub struct Inertial {
    pub mass: f64,
    /// Pose of the inertia frame (centre of mass, principal axes) in the body frame.
    pub frame: Isometry3<f64>,
    /// Rotational inertia about the centre of mass, in the inertia frame (kg·m²).
    pub inertia: Matrix3<f64>,
}

/// A geometric primitive attached to a body.
#[derive(Clone, Debug)]
pub struct Geom {
    pub name: Option<String>,
    pub shape: GeomShape,
    /// Pose of the shape in the body frame. Capsules and cylinders lie along the local z axis.
    pub frame: Isometry3<f64>,
    /// Whether the geom takes part in collisions (MJCF `contype`/`conaffinity` not both zero,
    /// URDF `<collision>` rather than `<visual>`).
    pub collision: bool,
    /// How the geom would weigh in its body's mass (MuJoCo's `inertiafromgeom`).
    pub mass: GeomMass,
    pub line: Option<u32>,
}

/// The attributes of a geom that give its mass (MJCF `mass`, `density`, `group`,
/// `shellinertia`, and its mesh's `inertia`). Whether they count is decided by the model's
/// [`Physics`] (see [`inertia::body_inertial`]); URDF geoms never count.
#[derive(Clone, Debug, PartialEq)]
pub struct GeomMass {
    /// `mass` (kg) when written; it then overrides the density.
    pub mass: Option<f64>,
    /// `density` (kg/m³, or kg/m² for a shell); MuJoCo's default is 1000.
    pub density: f64,
    /// `group`, compared with the compiler's `inertiagrouprange`.
    pub group: i64,
    /// `shellinertia`: the mass lies on the surface.
    pub shell: bool,
    /// For a mesh geom, its mesh's `inertia` attribute.
    pub mesh_inertia: MeshInertia,
    /// For a mesh geom, its mesh's `refpos`/`refquat`: the frame its vertices are read in.
    pub mesh_reference: Isometry3<f64>,
}

impl Default for GeomMass {
    /// MuJoCo's defaults: density 1000, group 0, a solid.
    fn default() -> Self {
        GeomMass {
            mass: None,
            density: 1000.0,
            group: 0,
            shell: false,
            mesh_inertia: MeshInertia::Legacy,
            mesh_reference: Isometry3::identity(),
        }
    }
}

/// How MuJoCo computes a mesh's volume and inertia (`<mesh inertia>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshInertia {
    /// MuJoCo's default: every face's tetrahedron counted positive.
    Legacy,
    /// Signed tetrahedra: exact for a closed, consistently oriented mesh.
    Exact,
    /// The convex hull's volume.
    Convex,
    /// The mass on the surface.
    Shell,
}

/// Shape of a [`Geom`]; lengths in metres.
#[derive(Clone, Debug, PartialEq)]
pub enum GeomShape {
    Sphere {
        radius: f64,
    },
    /// Along local z, between z = −half_length and z = +half_length.
    Capsule {
        radius: f64,
        half_length: f64,
    },
    /// Along local z, between z = −half_length and z = +half_length.
    Cylinder {
        radius: f64,
        half_length: f64,
    },
    Box {
        half_extents: Vector3<f64>,
    },
    Ellipsoid {
        radii: Vector3<f64>,
    },
    Plane,
    /// A mesh, by its file as the loader resolved it ([`mesh::resolve_path`]: relative to the
    /// MJCF `meshdir` or to the URDF; a ROS `package://` path as written).
    Mesh {
        file: Option<PathBuf>,
        scale: Vector3<f64>,
    },
}

/// A named frame fixed to a body (MJCF `<site>`).
#[derive(Clone, Debug)]
pub struct Site {
    pub name: String,
    /// Pose of the site in its body's frame.
    pub frame: Isometry3<f64>,
    pub line: Option<u32>,
}

/// A named configuration.
#[derive(Clone, Debug)]
pub struct Keyframe {
    pub name: String,
    /// Joint values (MuJoCo `qpos`, raw radians/metres) by joint name, in model joint order.
    pub qpos: Vec<(String, f64)>,
}

impl RobotModel {
    /// Index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Indices of the bodies that have no children.
    pub fn leaves(&self) -> Vec<usize> {
        let mut has_child = vec![false; self.bodies.len()];
        for body in &self.bodies {
            if let Some(p) = body.parent {
                has_child[p] = true;
            }
        }
        (0..self.bodies.len()).filter(|&i| !has_child[i]).collect()
    }
}

/// The most bytes a model is read from: the largest model file, and the total of a model's file
/// and every file it includes. The largest MuJoCo Menagerie models, inline meshes included, are a
/// few megabytes.
pub const MAX_MODEL_BYTES: u64 = 64 << 20;

/// The largest magnitude of a number in a model (lengths in metres, masses, limits): no robot
/// comes near it, and larger values overflow to infinity in products and squares.
pub const MAX_NUMBER: f64 = 1e9;

/// The most bytes a mesh file (STL, OBJ) is read from: about 1.3 million binary-STL triangles.
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// Reads a robot model, choosing the format by extension (`.urdf` ⇒ URDF, `.xml`/`.mjcf` ⇒
/// MJCF) or, failing that, by the root element.
pub fn load(path: &Path) -> Result<RobotModel, ModelError> {
    load_with_physics(path).map(|(model, _)| model)
}

/// [`load`], with what the file says about gravity and masses (for dynamics).
pub fn load_with_physics(path: &Path) -> Result<(RobotModel, Physics), ModelError> {
    let text =
        crate::input::read_text(path, MAX_MODEL_BYTES).map_err(|e| ModelError::read(path, &e))?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let is_urdf = match ext.as_deref() {
        Some("urdf") => true,
        Some("xml") | Some("mjcf") => text.contains("<robot") && !text.contains("<mujoco"),
        _ => text.contains("<robot"),
    };
    if is_urdf {
        Ok((urdf::parse(path, &text)?, Physics::urdf()))
    } else {
        mjcf::parse_with_physics(path, &text)
    }
}
