//! The element tree ⇒ [`RobotModel`]: compiler settings, the body tree with its joints, geoms
//! and sites, actuator force limits, keyframes.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Point3, Unit, Vector3};

use crate::model::{
    Body, Geom, GeomShape, Inertial, Joint, JointKind, MeshInertia, ModelError, ModelFormat,
    RobotModel, Site,
};

use super::compiler::Compiler;
use super::defaults::{ACTUATORS, Defaults, Kind};
use super::keyframes::keyframes;
use super::mass;
use super::orient;
use super::props::{ORIENTATION_ATTRS, Props};
use super::reader::Element;

/// Elements that generate bodies in ways this loader does not expand.
const UNSUPPORTED: [&str; 4] = ["attach", "replicate", "composite", "flexcomp"];

/// Builds the model whose `<mujoco>` element is `root`, read from `path`.
pub(super) fn build(path: &Path, root: &Element) -> Result<RobotModel, ModelError> {
    let compiler = Compiler::read(path, root)?;
    let defaults = Defaults::read(root)?;
    let meshes = meshes(root, &defaults, &compiler)?;
    let mut builder = Builder {
        compiler,
        defaults,
        meshes,
        bodies: vec![world(root)],
        body_names: HashSet::from(["world".to_string()]),
        joints: HashMap::new(),
        sites: 0,
    };
    for worldbody in root.children_named("worldbody") {
        builder.tree(worldbody)?;
    }
    builder.actuators(root)?;
    let keyframes = keyframes(root, &builder.bodies)?;
    let name = root
        .value("model")
        .map(str::to_string)
        .or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .unwrap_or_default();
    Ok(RobotModel {
        name,
        format: ModelFormat::Mjcf,
        source: path.to_path_buf(),
        bodies: builder.bodies,
        keyframes,
    })
}

/// Body 0: the `<worldbody>`.
fn world(root: &Element) -> Body {
    Body {
        name: "world".to_string(),
        parent: None,
        parent_from_body: Isometry3::identity(),
        joints: Vec::new(),
        inertial: None,
        geoms: Vec::new(),
        sites: Vec::new(),
        line: root.children_named("worldbody").next().map(|w| w.pos.line),
    }
}

/// A mesh asset: its file (resolved), scale, and how its inertia is computed and in which frame.
struct MeshAsset {
    file: Option<PathBuf>,
    scale: Vector3<f64>,
    inertia: (MeshInertia, Isometry3<f64>),
}

/// `<asset><mesh>` by name; a mesh without a name is called by its file's stem.
fn meshes(
    root: &Element,
    defaults: &Defaults,
    compiler: &Compiler,
) -> Result<HashMap<String, MeshAsset>, ModelError> {
    let mut meshes = HashMap::new();
    for element in root
        .children_named("asset")
        .flat_map(|a| a.children_named("mesh"))
    {
        let props = defaults.props(element, Kind::Mesh, None)?;
        let file = props.str("file").map(Path::new);
        let name = props.str("name").map(str::to_string).or_else(|| {
            file.and_then(Path::file_stem)
                .map(|s| s.to_string_lossy().into_owned())
        });
        let Some(name) = name else {
            return Err(element
                .error("a <mesh> has neither 'name' nor 'file'")
                .with_hint("give the mesh a name or a file"));
        };
        let asset = MeshAsset {
            file: file.map(|f| compiler.meshdir.join(f)),
            scale: Vector3::from(props.array::<3>("scale")?.unwrap_or([1.0; 3])),
            inertia: (mass::mesh_inertia(&props)?, mass::mesh_reference(&props)?),
        };
        if meshes.insert(name.clone(), asset).is_some() {
            return Err(element
                .error(format!("mesh '{name}' is defined twice"))
                .with_hint(
                    "give each mesh a unique name (an unnamed mesh is named after its file)",
                ));
        }
    }
    Ok(meshes)
}

struct Builder {
    compiler: Compiler,
    defaults: Defaults,
    meshes: HashMap<String, MeshAsset>,
    bodies: Vec<Body>,
    /// The names in `bodies`.
    body_names: HashSet<String>,
    /// Joint name ⇒ (body index, index in the body's joints).
    joints: HashMap<String, (usize, usize)>,
    /// Sites so far, to name unnamed ones.
    sites: usize,
}

/// A `<worldbody>`, `<body>` or `<frame>` whose children are being read: the element and its
/// next child, the body they belong to, the pose of the enclosing frames in that body, and the
/// `childclass` in force.
struct Scope<'e> {
    element: &'e Element,
    next: usize,
    body: usize,
    frame: Isometry3<f64>,
    childclass: Option<&'e str>,
}

impl Builder {
    /// The bodies under a `<worldbody>`, depth first in file order. The walk keeps its own
    /// stack of [`Scope`]s rather than recursing, so that no nesting depth can overflow the call
    /// stack.
    fn tree(&mut self, worldbody: &Element) -> Result<(), ModelError> {
        let mut stack = vec![Scope {
            element: worldbody,
            next: 0,
            body: 0,
            frame: Isometry3::identity(),
            childclass: None,
        }];
        while let Some(scope) = stack.last_mut() {
            let Some(child) = scope.element.children.get(scope.next) else {
                stack.pop();
                continue;
            };
            scope.next += 1;
            let (body, frame, childclass) = (scope.body, scope.frame, scope.childclass);
            let inner = match child.tag.as_str() {
                "body" => {
                    let (index, childclass) = self.body(child, body, &frame, childclass)?;
                    (index, Isometry3::identity(), childclass)
                }
                "frame" => {
                    let inner = frame * orient::pose(&Props::of(child), &self.compiler.angles)?;
                    (body, inner, self.childclass(child, childclass)?)
                }
                _ => {
                    self.item(child, body, &frame, childclass)?;
                    continue;
                }
            };
            stack.push(Scope {
                element: child,
                next: 0,
                body: inner.0,
                frame: inner.1,
                childclass: inner.2,
            });
        }
        Ok(())
    }

    /// A child of a body (or of a frame in it) other than a body or frame; `frame` is the pose
    /// of the enclosing frames in the body.
    fn item(
        &mut self,
        child: &Element,
        body: usize,
        frame: &Isometry3<f64>,
        childclass: Option<&str>,
    ) -> Result<(), ModelError> {
        match child.tag.as_str() {
            "joint" | "freejoint" | "inertial" if body == 0 => {
                return Err(child
                    .error(format!(
                        "<{}> is not allowed directly in <worldbody>",
                        child.tag
                    ))
                    .with_hint("the world body is fixed and massless: put it inside a <body>"));
            }
            "joint" | "freejoint" => {
                let joint = self.joint(child, frame, childclass)?;
                self.add_joint(child, body, joint)?;
            }
            "inertial" => self.bodies[body].inertial = Some(self.inertial(child, frame)?),
            "geom" => {
                if let Some(geom) = self.geom(child, frame, childclass)? {
                    self.bodies[body].geoms.push(geom);
                }
            }
            "site" => {
                let site = self.site(child, frame, childclass)?;
                self.bodies[body].sites.push(site);
            }
            tag if UNSUPPORTED.contains(&tag) => {
                return Err(child
                    .error(format!("<{tag}> is not supported"))
                    .with_hint(format!("expand the <{tag}> into plain <body> elements (e.g. save the model from MuJoCo with mj_saveLastXML)")));
            }
            _ => {}
        }
        Ok(())
    }

    /// The `childclass` of `element` (checked), else the inherited one.
    fn childclass<'e>(
        &self,
        element: &'e Element,
        inherited: Option<&'e str>,
    ) -> Result<Option<&'e str>, ModelError> {
        match element.attr("childclass") {
            Some(attr) => Ok(Some(self.defaults.check(attr, element)?)),
            None => Ok(inherited),
        }
    }

    /// Adds the body of `element` below body `parent`: its index, and the `childclass` its
    /// children inherit.
    fn body<'e>(
        &mut self,
        element: &'e Element,
        parent: usize,
        frame: &Isometry3<f64>,
        childclass: Option<&'e str>,
    ) -> Result<(usize, Option<&'e str>), ModelError> {
        let props = Props::of(element);
        let index = self.bodies.len();
        let name = props
            .str("name")
            .map_or_else(|| format!("body{index}"), str::to_string);
        if !self.body_names.insert(name.clone()) {
            return Err(element
                .error(format!("there is already a body called '{name}'"))
                .with_hint("give each body a unique name"));
        }
        let childclass = self.childclass(element, childclass)?;
        self.bodies.push(Body {
            name,
            parent: Some(parent),
            parent_from_body: frame * orient::pose(&props, &self.compiler.angles)?,
            joints: Vec::new(),
            inertial: None,
            geoms: Vec::new(),
            sites: Vec::new(),
            line: Some(element.pos.line),
        });
        Ok((index, childclass))
    }

    fn add_joint(
        &mut self,
        element: &Element,
        body: usize,
        joint: Joint,
    ) -> Result<(), ModelError> {
        let slot = (body, self.bodies[body].joints.len());
        if self.joints.insert(joint.name.clone(), slot).is_some() {
            return Err(element
                .error(format!("there is already a joint called '{}'", joint.name))
                .with_hint("give each joint a unique name"));
        }
        self.bodies[body].joints.push(joint);
        Ok(())
    }

    /// A `<joint>` or `<freejoint>`; `frame` maps its axis and anchor into the body.
    fn joint(
        &self,
        element: &Element,
        frame: &Isometry3<f64>,
        childclass: Option<&str>,
    ) -> Result<Joint, ModelError> {
        let props = if element.tag == "freejoint" {
            Props::of(element)
        } else {
            self.defaults.props(element, Kind::Joint, childclass)?
        };
        let kind = match props.choice("type", &["hinge", "slide", "ball", "free"])? {
            _ if element.tag == "freejoint" => JointKind::Free,
            Some("slide") => JointKind::Prismatic,
            Some("ball") => JointKind::Ball,
            Some("free") => JointKind::Free,
            _ => JointKind::Revolute,
        };
        let axis = match kind {
            JointKind::Revolute | JointKind::Prismatic => joint_axis(&props)?,
            JointKind::Ball | JointKind::Free => Vector3::z_axis(),
        };
        let angles = &self.compiler.angles;
        let angular = matches!(kind, JointKind::Revolute | JointKind::Ball);
        let to_si = |v: f64| if angular { angles.radians(v) } else { v };
        let limits = match kind {
            JointKind::Free => None,
            _ => self
                .compiler
                .limits(&props, "limited", "range")?
                .map(|r| r.map(to_si)),
        };
        let effort = self
            .compiler
            .limits(&props, "actuatorfrclimited", "actuatorfrcrange")?
            .map(max_abs);
        let anchor = Point3::from(props.array::<3>("pos")?.unwrap_or_default());
        Ok(Joint {
            name: self.joint_name(&props),
            kind,
            axis: frame.rotation * axis,
            anchor: (frame * anchor).coords,
            reference: props.float("ref")?.map_or(0.0, to_si),
            limits,
            effort,
            velocity: None,
            damping: props.float("damping")?.unwrap_or(0.0),
            armature: props.float("armature")?.unwrap_or(0.0),
            mimic: None,
            line: Some(element.pos.line),
        })
    }

    /// The joint's name, or `joint<i>` (i counting all joints) when it has none.
    fn joint_name(&self, props: &Props) -> String {
        props
            .str("name")
            .map_or_else(|| format!("joint{}", self.joints.len()), str::to_string)
    }

    fn inertial(&self, element: &Element, frame: &Isometry3<f64>) -> Result<Inertial, ModelError> {
        let props = Props::of(element);
        let Some(mass) = props.float("mass")? else {
            return Err(element
                .error("<inertial> has no 'mass'")
                .with_hint("add mass=\"...\" (kg)"));
        };
        if mass < 0.0 {
            return Err(props
                .error("mass", format!("mass {mass} is negative"))
                .with_hint("write a mass ≥ 0 (kg)"));
        }
        let inertia = match (
            props.array::<3>("diaginertia")?,
            props.array::<6>("fullinertia")?,
        ) {
            (Some(d), None) => Matrix3::from_diagonal(&Vector3::from(d)),
            (None, Some([a, b, c, ab, ac, bc])) => {
                if let Some(form) = ORIENTATION_ATTRS.iter().find(|f| props.has(f)) {
                    return Err(props
                        .error(form, "fullinertia cannot be combined with an inertial orientation")
                        .with_hint("drop the orientation (fullinertia is written in the body frame) or use diaginertia"));
                }
                Matrix3::new(a, ab, ac, ab, b, bc, ac, bc, c)
            }
            (Some(_), Some(_)) => {
                return Err(props
                    .error(
                        "fullinertia",
                        "both 'diaginertia' and 'fullinertia' are given",
                    )
                    .with_hint("give the inertia once"));
            }
            (None, None) => {
                return Err(element
                    .error("<inertial> has neither 'diaginertia' nor 'fullinertia'")
                    .with_hint("add diaginertia=\"Ixx Iyy Izz\" (kg·m²)"));
            }
        };
        Ok(Inertial {
            mass,
            frame: frame * orient::pose(&props, &self.compiler.angles)?,
            inertia,
        })
    }

    /// A `<geom>`; `None` for height fields and SDFs, which have no [`GeomShape`].
    fn geom(
        &self,
        element: &Element,
        frame: &Isometry3<f64>,
        childclass: Option<&str>,
    ) -> Result<Option<Geom>, ModelError> {
        let props = self.defaults.props(element, Kind::Geom, childclass)?;
        let types = [
            "plane",
            "hfield",
            "sphere",
            "capsule",
            "ellipsoid",
            "cylinder",
            "box",
            "mesh",
            "sdf",
        ];
        let kind = props.choice("type", &types)?.unwrap_or("sphere");
        let segment = match kind {
            "capsule" | "cylinder" | "box" | "ellipsoid" => props.array::<6>("fromto")?,
            _ => None,
        };
        let (pose, half_length) = match segment {
            Some(points) => {
                let (pose, half) = orient::fromto(points).ok_or_else(|| {
                    props
                        .error("fromto", "'fromto' has two equal points")
                        .with_hint("give two different end points")
                })?;
                (pose, Some(half))
            }
            None => (orient::pose(&props, &self.compiler.angles)?, None),
        };
        let shape = match kind {
            "hfield" | "sdf" => return Ok(None),
            "mesh" => self.mesh(&props)?,
            _ => primitive(&props, kind, half_length)?,
        };
        let contype = props.int("contype")?.unwrap_or(1);
        let conaffinity = props.int("conaffinity")?.unwrap_or(1);
        let mesh_inertia = props
            .str("mesh")
            .and_then(|m| self.meshes.get(m))
            .map_or((MeshInertia::Legacy, Isometry3::identity()), |m| m.inertia);
        Ok(Some(Geom {
            name: props.str("name").map(str::to_string),
            shape,
            frame: frame * pose,
            collision: !(contype == 0 && conaffinity == 0),
            mass: mass::geom_mass(&props, mesh_inertia)?,
            line: Some(element.pos.line),
        }))
    }

    /// The shape of a mesh geom, from its `<asset><mesh>`.
    fn mesh(&self, props: &Props) -> Result<GeomShape, ModelError> {
        let Some(name) = props.str("mesh") else {
            return Err(props
                .element()
                .error("a geom of type 'mesh' has no 'mesh' attribute")
                .with_hint("name an <asset><mesh>: mesh=\"...\""));
        };
        match self.meshes.get(name) {
            Some(asset) => Ok(GeomShape::Mesh {
                file: asset.file.clone(),
                scale: asset.scale,
            }),
            None => Err(props
                .error("mesh", format!("unknown mesh '{name}'"))
                .with_hint("define it in <asset><mesh name=... file=...> (an unnamed mesh is named after its file)")),
        }
    }

    fn site(
        &mut self,
        element: &Element,
        frame: &Isometry3<f64>,
        childclass: Option<&str>,
    ) -> Result<Site, ModelError> {
        let props = self.defaults.props(element, Kind::Site, childclass)?;
        let name = props
            .str("name")
            .map_or_else(|| format!("site{}", self.sites), str::to_string);
        self.sites += 1;
        Ok(Site {
            name,
            frame: frame * orient::pose(&props, &self.compiler.angles)?,
            line: Some(element.pos.line),
        })
    }

    /// Joint force limits from `<actuator>`s, for joints without `actuatorfrcrange`.
    fn actuators(&mut self, root: &Element) -> Result<(), ModelError> {
        let elements = root
            .children_named("actuator")
            .flat_map(|a| a.children.iter())
            .filter(|e| ACTUATORS.contains(&e.tag.as_str()));
        for element in elements {
            let props = self.defaults.props(element, Kind::Actuator, None)?;
            // Actuators on tendons, sites or bodies bound no single joint.
            let Some(target) = ["joint", "jointinparent"]
                .into_iter()
                .find(|a| props.has(a))
            else {
                continue;
            };
            let name = props.str(target).unwrap_or_default();
            let Some(&(body, index)) = self.joints.get(name) else {
                return Err(props
                    .error(target, format!("unknown joint '{name}'"))
                    .with_hint("name a <joint> of the model"));
            };
            let effort = self.actuator_effort(element, &props)?;
            let joint = &mut self.bodies[body].joints[index];
            // `actuatorfrcrange` bounds the joint's total actuator force, so it wins.
            if joint.effort.is_none() {
                joint.effort = effort;
            }
        }
        Ok(())
    }

    /// The largest joint force an actuator can apply: its `forcerange`, else for a direct
    /// force actuator (`motor`, or `general` with fixed gain and no bias) its `ctrlrange`
    /// times its gain; both times its gear.
    fn actuator_effort(&self, element: &Element, props: &Props) -> Result<Option<f64>, ModelError> {
        let gear = props
            .floats("gear")?
            .and_then(|g| g.first().copied())
            .unwrap_or(1.0)
            .abs();
        if let Some(force) = self.compiler.limits(props, "forcelimited", "forcerange")? {
            return Ok(Some(max_abs(force) * gear));
        }
        let gain = match element.tag.as_str() {
            "motor" => 1.0,
            "general" if direct_force(props) => props
                .floats("gainprm")?
                .and_then(|g| g.first().copied())
                .unwrap_or(1.0)
                .abs(),
            // Other shortcuts' controls are positions, velocities, pressures, …
            _ => return Ok(None),
        };
        let ctrl = self.compiler.limits(props, "ctrllimited", "ctrlrange")?;
        Ok(ctrl.map(|c| max_abs(c) * gain * gear))
    }
}

/// Whether a `<general>` actuator's force is gain × control (no bias, fixed gain).
fn direct_force(props: &Props) -> bool {
    props.str("biastype").is_none_or(|b| b.trim() == "none")
        && props.str("gaintype").is_none_or(|g| g.trim() == "fixed")
}

/// A hinge or slide axis: unit, from `axis` (default +z).
fn joint_axis(props: &Props) -> Result<Unit<Vector3<f64>>, ModelError> {
    let axis = Vector3::from(props.array::<3>("axis")?.unwrap_or([0.0, 0.0, 1.0]));
    Unit::try_new(axis, f64::EPSILON).ok_or_else(|| {
        props
            .error("axis", "the joint axis has zero length")
            .with_hint("give a non-zero direction, e.g. axis=\"0 0 1\"")
    })
}

/// A primitive shape from `size`; `half_length` comes from `fromto` when it was given.
fn primitive(props: &Props, kind: &str, half_length: Option<f64>) -> Result<GeomShape, ModelError> {
    let needed = match (kind, half_length) {
        ("plane", _) => return Ok(GeomShape::Plane),
        // With `fromto`, MuJoCo reads a box's or ellipsoid's half width from size[0] alone.
        ("sphere", _) | (_, Some(_)) => 1,
        ("capsule" | "cylinder", None) => 2,
        _ => 3,
    };
    let Some(size) = props.at_least("size", needed)? else {
        return Err(props
            .element()
            .error(format!("a '{kind}' geom has no 'size'"))
            .with_hint(format!(
                "add size=\"...\" with {needed} number(s), or give it a class that sets size"
            )));
    };
    if size.len() > 3 {
        return Err(props
            .error(
                "size",
                format!("'size' has {} numbers, at most 3 are allowed", size.len()),
            )
            .with_hint("write 1 to 3 numbers, as the geom type needs"));
    }
    // `needed` guarantees the indices below.
    let length = |i: usize| half_length.unwrap_or_else(|| size[i]);
    Ok(match kind {
        "sphere" => GeomShape::Sphere { radius: size[0] },
        "capsule" => GeomShape::Capsule {
            radius: size[0],
            half_length: length(1),
        },
        "cylinder" => GeomShape::Cylinder {
            radius: size[0],
            half_length: length(1),
        },
        "box" => GeomShape::Box {
            half_extents: cross_section(&size, half_length),
        },
        _ => GeomShape::Ellipsoid {
            radii: cross_section(&size, half_length),
        },
    })
}

/// A box's or ellipsoid's half sizes: from `size`, or with `fromto` size[0] twice and the
/// segment's half length (MuJoCo's rule).
fn cross_section(size: &[f64], half_length: Option<f64>) -> Vector3<f64> {
    match half_length {
        Some(h) => Vector3::new(size[0], size[0], h),
        None => Vector3::new(size[0], size[1], size[2]),
    }
}

fn max_abs([lo, hi]: [f64; 2]) -> f64 {
    lo.abs().max(hi.abs())
}
