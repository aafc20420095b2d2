//! What gives MJCF bodies their mass, as MuJoCo reads it: the geoms' `mass`, `density`,
//! `group` and `shellinertia`, the meshes' `inertia`, the compiler's `inertiafromgeom`,
//! `inertiagrouprange`, `boundmass`, `boundinertia`, `balanceinertia` and `settotalmass`, and
//! `<option gravity>` with its `<flag gravity damper>` switches.
//!
//! The masses themselves are computed when a dynamics model asks for them
//! ([`crate::model::inertia`]), so that a model whose mesh files are absent still loads for
//! kinematics.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use crate::model::{GeomMass, InertiaFromGeom, MeshInertia, ModelError, Physics};

use super::props::Props;
use super::reader::Element;

/// The physics settings of the `<mujoco>` element `root` (later elements override earlier ones).
pub(super) fn physics(root: &Element) -> Result<Physics, ModelError> {
    let mut physics = Physics::default();
    for element in root.children_named("compiler") {
        let props = Props::of(element);
        if let Some(choice) = props.choice("inertiafromgeom", &["false", "true", "auto"])? {
            physics.inertia_from_geom = match choice {
                "false" => InertiaFromGeom::False,
                "true" => InertiaFromGeom::True,
                _ => InertiaFromGeom::Auto,
            };
        }
        if let Some([lo, hi]) = props.array::<2>("inertiagrouprange")? {
            let range = "inertiagrouprange";
            physics.inertia_group_range =
                [integer(&props, range, lo)?, integer(&props, range, hi)?];
        }
        if let Some(v) = non_negative(&props, "boundmass")? {
            physics.bound_mass = v;
        }
        if let Some(v) = non_negative(&props, "boundinertia")? {
            physics.bound_inertia = v;
        }
        if let Some(v) = props.choice("balanceinertia", &["true", "false"])? {
            physics.balance_inertia = v == "true";
        }
        if let Some(v) = props.float("settotalmass")? {
            // MuJoCo ignores values ≤ 0 (its default is −1).
            physics.total_mass = (v > 0.0).then_some(v);
        }
    }
    let mut gravity_on = true;
    for element in root.children_named("option") {
        let props = Props::of(element);
        if let Some(g) = props.array::<3>("gravity")? {
            physics.gravity = Vector3::from(g);
        }
        for flag in element.children_named("flag") {
            let props = Props::of(flag);
            if let Some(v) = props.choice("gravity", &["enable", "disable"])? {
                gravity_on = v == "enable";
            }
            if let Some(v) = props.choice("damper", &["enable", "disable"])? {
                physics.damping = v == "enable";
            }
        }
    }
    if !gravity_on {
        physics.gravity = Vector3::zeros();
    }
    Ok(physics)
}

/// A geom's mass attributes (its own over its class's); `mesh` is its mesh's `inertia` and
/// `refpos`/`refquat` frame.
pub(super) fn geom_mass(
    props: &Props,
    (mesh_inertia, mesh_reference): (MeshInertia, Isometry3<f64>),
) -> Result<GeomMass, ModelError> {
    let defaults = GeomMass::default();
    let mass = non_negative(props, "mass")?;
    let density = non_negative(props, "density")?.unwrap_or(defaults.density);
    let group = match props.int("group")? {
        Some(g) => g,
        None => defaults.group,
    };
    let shell = props
        .choice("shellinertia", &["true", "false"])?
        .is_some_and(|v| v == "true");
    Ok(GeomMass {
        mass,
        density,
        group,
        shell,
        mesh_inertia,
        mesh_reference,
    })
}

/// A `<mesh>`'s `refpos` and `refquat` (deprecated in MuJoCo, still honoured).
pub(super) fn mesh_reference(props: &Props) -> Result<Isometry3<f64>, ModelError> {
    let pos = Vector3::from(props.array::<3>("refpos")?.unwrap_or_default());
    let [w, x, y, z] = props.array::<4>("refquat")?.unwrap_or([1.0, 0.0, 0.0, 0.0]);
    let rotation =
        UnitQuaternion::try_new(Quaternion::new(w, x, y, z), f64::EPSILON).ok_or_else(|| {
            props
                .error("refquat", "'refquat' has a zero-length quaternion")
                .with_hint("write a non-zero quaternion, e.g. refquat=\"1 0 0 0\"")
        })?;
    Ok(Isometry3::from_parts(Translation3::from(pos), rotation))
}

/// A `<mesh>`'s `inertia` (MuJoCo's default: `legacy`).
pub(super) fn mesh_inertia(props: &Props) -> Result<MeshInertia, ModelError> {
    let choice = props.choice("inertia", &["legacy", "exact", "convex", "shell"])?;
    Ok(match choice {
        Some("exact") => MeshInertia::Exact,
        Some("convex") => MeshInertia::Convex,
        Some("shell") => MeshInertia::Shell,
        _ => MeshInertia::Legacy,
    })
}

/// Attribute `name` as a number ≥ 0.
fn non_negative(props: &Props, name: &str) -> Result<Option<f64>, ModelError> {
    match props.float(name)? {
        Some(v) if v < 0.0 => Err(props
            .error(name, format!("'{name}' = {v} is negative"))
            .with_hint(format!("write '{name}' as a number ≥ 0"))),
        other => Ok(other),
    }
}

/// One number of attribute `name` that must be a whole number.
fn integer(props: &Props, name: &str, value: f64) -> Result<i64, ModelError> {
    if value.fract() == 0.0 && value.abs() < 1e15 {
        Ok(value as i64)
    } else {
        Err(props
            .error(name, format!("'{name}' holds {value}, not a whole number"))
            .with_hint(format!(
                "write '{name}' as two whole numbers, e.g. {name}=\"0 5\""
            )))
    }
}
