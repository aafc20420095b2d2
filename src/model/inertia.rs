//! Body mass properties as a robot file defines them, computed as MuJoCo's compiler does
//! (`mjCBody::Compile`, `mjCBody::InertiaFromGeom`, `mjCGeom::GetVolume`/`SetInertia`).
//!
//! A body's inertial comes from its geoms when the compiler's `inertiafromgeom` says so
//! (`true`; `auto` — the default — for bodies without `<inertial>`) and at least one of its
//! geoms in `inertiagrouprange` weighs more than 10⁻¹⁴ kg; otherwise it is its `<inertial>`,
//! or nothing. A geom weighs its `mass` when written (if its volume exceeds 10⁻¹⁴ m³), else
//! `density` × volume. Its inertia about its own centre is the solid's (or the shell's, with
//! `shellinertia`):
//!
//! | shape | volume | principal moments (x, y, z) |
//! |---|---|---|
//! | sphere r | 4πr³/3 | 2mr²/5 each |
//! | box a, b, c (half sizes) | 8abc | m(b²+c²)/3, m(a²+c²)/3, m(a²+b²)/3 |
//! | ellipsoid a, b, c | 4πabc/3 | m(b²+c²)/5, m(a²+c²)/5, m(a²+b²)/5 |
//! | cylinder r, half length h | 2πr²h | m(3r²+4h²)/12 (x, y), mr²/2 (z) |
//! | capsule r, h | πr²(2h + 4r/3) | cylinder part + two hemispheres, see [`capsule`] |
//!
//! A mesh geom's volume, centre and inertia are its mesh's, computed from its file as MuJoCo
//! does (see [`super::mesh_inertia`]); a missing file is an error naming the body and the fix.
//! Several geoms combine about their common centre of mass (parallel-axis theorem). Then, as
//! in MuJoCo, the mass is raised to `boundmass` and each principal moment to `boundinertia`,
//! and principal moments that violate A + B ≥ C are an error unless `balanceinertia` makes
//! them their mean. `settotalmass` is [`mass_scale`].

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::{Isometry3, Matrix3, SymmetricEigen, Translation3, UnitQuaternion, Vector3};

use super::mesh_inertia::mesh_mass;
use super::{Body, Geom, GeomShape, InertiaFromGeom, Inertial, ModelError, Physics, RobotModel};

/// MuJoCo's `mjEPS`: geoms lighter than this, and volumes smaller, do not count.
const EPS: f64 = 1e-14;
/// Relative slack of the A + B ≥ C test on computed principal moments (rounding only).
const TRIANGLE_SLACK: f64 = 1e-12;

/// The mass properties of body `body` (an index into `model.bodies`), `None` when it has no
/// mass and no inertia. `Err` names the body and why its inertial cannot be used.
pub fn body_inertial(
    model: &RobotModel,
    physics: &Physics,
    body: usize,
) -> Result<Option<Inertial>, ModelError> {
    let b = &model.bodies[body];
    // The root (MuJoCo's world, the URDF root link) never moves; MuJoCo gives the world nothing.
    if body == 0 && model.format == super::ModelFormat::Mjcf {
        return Ok(None);
    }
    let from_geoms = match physics.inertia_from_geom {
        InertiaFromGeom::True => true,
        InertiaFromGeom::Auto => b.inertial.is_none(),
        InertiaFromGeom::False => false,
    };
    let mut inertial = if from_geoms {
        geoms_inertial(model, physics, b)?.or_else(|| b.inertial.clone())
    } else {
        b.inertial.clone()
    };
    if model.format == super::ModelFormat::Mjcf {
        // A body with no mass source gets MuJoCo's: nothing, at the inertial frame MuJoCo gives
        // it — the body's own pose in its parent, read in the body's frame (which only matters
        // once `boundmass` gives it a mass).
        let none = || Inertial {
            mass: 0.0,
            frame: b.parent_from_body,
            inertia: Matrix3::zeros(),
        };
        inertial = Some(bounded(model, physics, b, inertial.unwrap_or_else(none))?);
    } else if let Some(i) = inertial {
        inertial = Some(checked(model, physics, b, i)?);
    }
    Ok(inertial.filter(|i| i.mass > 0.0 || i.inertia.abs().max() > 0.0))
}

/// `settotalmass`: the factor every body's mass and inertia is scaled by so that all bodies
/// together weigh the total asked for (1 without it). Needs every body's mass.
pub fn mass_scale(model: &RobotModel, physics: &Physics) -> Result<f64, ModelError> {
    let Some(total) = physics.total_mass else {
        return Ok(1.0);
    };
    let mut mass = 0.0;
    for body in 0..model.bodies.len() {
        mass += body_inertial(model, physics, body)?.map_or(0.0, |i| i.mass);
    }
    // As mj_setTotalmass: avoid zeros.
    Ok((total / mass.max(1e-15)).max(1e-15))
}

/// The mass properties of one geom: mass, a frame at its centre of mass, and its inertia about
/// that centre in that frame's axes.
struct GeomInertia {
    mass: f64,
    frame: Isometry3<f64>,
    inertia: Matrix3<f64>,
}

/// The inertial of the body's weighing geoms combined, `None` when none weighs.
fn geoms_inertial(
    model: &RobotModel,
    physics: &Physics,
    body: &Body,
) -> Result<Option<Inertial>, ModelError> {
    let [lo, hi] = physics.inertia_group_range;
    let mut parts = Vec::new();
    for geom in body
        .geoms
        .iter()
        .filter(|g| (lo..=hi).contains(&g.mass.group))
    {
        if let Some(part) = geom_inertia(model, body, geom)?
            && part.mass > EPS
        {
            parts.push(part);
        }
    }
    let inertial = match parts.as_slice() {
        [] => None,
        [one] => Some(Inertial {
            mass: one.mass,
            frame: one.frame,
            inertia: one.inertia,
        }),
        _ => {
            let mass: f64 = parts.iter().map(|p| p.mass).sum();
            let com = parts
                .iter()
                .map(|p| p.mass * p.frame.translation.vector)
                .sum::<Vector3<f64>>()
                / mass;
            let mut inertia = Matrix3::zeros();
            for p in &parts {
                let r = p.frame.rotation.to_rotation_matrix().into_inner();
                inertia += r * p.inertia * r.transpose();
                inertia += off_centre(p.mass, &(p.frame.translation.vector - com));
            }
            Some(Inertial {
                mass,
                frame: Isometry3::translation(com.x, com.y, com.z),
                inertia,
            })
        }
    };
    Ok(inertial)
}

/// The parallel-axis term of mass `m` at offset `d`: m (|d|² 1 − d dᵀ).
pub(crate) fn off_centre(m: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    m * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
}

/// One geom's mass properties (MuJoCo's `mjCGeom::Compile` mass rule); `None` when it weighs
/// nothing.
fn geom_inertia(
    model: &RobotModel,
    body: &Body,
    geom: &Geom,
) -> Result<Option<GeomInertia>, ModelError> {
    if let GeomShape::Mesh { file, scale } = &geom.shape {
        return mesh_geom(model, body, geom, file.as_deref(), scale);
    }
    let shell = geom.mass.shell;
    let volume = volume(&geom.shape, shell);
    let mass = match geom.mass.mass {
        Some(m) if m == 0.0 || volume <= EPS => return Ok(None),
        Some(m) => m,
        None if geom.mass.density == 0.0 => return Ok(None),
        None => geom.mass.density * volume,
    };
    Ok(Some(GeomInertia {
        mass,
        frame: geom.frame,
        inertia: Matrix3::from_diagonal(&moments(&geom.shape, mass, shell)),
    }))
}

/// A mesh geom's mass properties, from its file's triangles (see [`super::mesh_inertia`]).
fn mesh_geom(
    model: &RobotModel,
    body: &Body,
    geom: &Geom,
    file: Option<&Path>,
    scale: &Vector3<f64>,
) -> Result<Option<GeomInertia>, ModelError> {
    let gm = &geom.mass;
    if gm.mass == Some(0.0) || (gm.mass.is_none() && gm.density == 0.0) {
        return Ok(None);
    }
    let what = geom_label(geom);
    let fix = format!(
        "give body '{}' an <inertial> (then MuJoCo's default inertiafromgeom=\"auto\" ignores its geoms), or the geom mass=\"0\"",
        body.name
    );
    let fail = |message: String, hint: String| {
        located(
            ModelError::new(&model.source, message).with_hint(hint),
            body,
            geom,
        )
    };
    let Some(file) = file else {
        let message = format!(
            "body '{}' takes its mass from {what}, which names no file",
            body.name
        );
        return Err(fail(message, fix));
    };
    if !file.exists() {
        let message = format!(
            "body '{}' takes its mass from {what}, whose file '{}' does not exist",
            body.name,
            file.display()
        );
        return Err(fail(
            message,
            format!("put the mesh file there (check meshdir), or {fix}"),
        ));
    }
    let mesh = super::mesh::read_triangles(file)
        .and_then(|t| mesh_mass(&t, &gm.mesh_reference, scale, gm.mesh_inertia))
        .map_err(|reason| {
            let message = format!(
                "body '{}' takes its mass from {what} ('{}'), but {reason}",
                body.name,
                file.display()
            );
            fail(message, format!("fix the mesh, or {fix}"))
        })?;
    let mass = match gm.mass {
        Some(_) if mesh.volume <= EPS => return Ok(None),
        Some(m) => m,
        None => gm.density * mesh.volume,
    };
    let centre = Isometry3::from_parts(Translation3::from(mesh.com), UnitQuaternion::identity());
    Ok(Some(GeomInertia {
        mass,
        frame: geom.frame * centre,
        inertia: mesh.inertia * (mass / mesh.volume),
    }))
}

fn geom_label(geom: &Geom) -> String {
    match &geom.name {
        Some(name) => format!("mesh geom '{name}'"),
        None => "a mesh geom".to_string(),
    }
}

fn located(err: ModelError, body: &Body, geom: &Geom) -> ModelError {
    let err = err.in_element(format!("body '{}'", body.name));
    match geom.line.or(body.line) {
        Some(line) => err.at(line, 1),
        None => err,
    }
}

/// MuJoCo's `GetVolume`: the volume of a primitive, or its surface area for a shell.
fn volume(shape: &GeomShape, shell: bool) -> f64 {
    match *shape {
        GeomShape::Sphere { radius: r } => {
            if shell {
                4.0 * PI * r * r
            } else {
                4.0 * PI * r * r * r / 3.0
            }
        }
        GeomShape::Capsule {
            radius: r,
            half_length,
        } => {
            let h = 2.0 * half_length;
            if shell {
                4.0 * PI * r * r + 2.0 * PI * r * h
            } else {
                PI * (r * r * h + 4.0 * r * r * r / 3.0)
            }
        }
        GeomShape::Cylinder {
            radius: r,
            half_length,
        } => {
            let h = 2.0 * half_length;
            if shell {
                2.0 * PI * r * r + 2.0 * PI * r * h
            } else {
                PI * r * r * h
            }
        }
        GeomShape::Ellipsoid { radii: s } => {
            if shell {
                // Thomsen's approximation of the surface area, as MuJoCo.
                let p = 1.6075;
                let sum = (s.x * s.y).powf(p) + (s.y * s.z).powf(p) + (s.z * s.x).powf(p);
                4.0 * PI * (sum / 3.0).powf(1.0 / p)
            } else {
                4.0 * PI * s.x * s.y * s.z / 3.0
            }
        }
        GeomShape::Box { half_extents: s } => {
            if shell {
                8.0 * (s.x * s.y + s.y * s.z + s.z * s.x)
            } else {
                s.x * s.y * s.z * 8.0
            }
        }
        GeomShape::Plane | GeomShape::Mesh { .. } => 0.0,
    }
}

/// MuJoCo's `SetInertia`: the principal moments of a primitive of mass `m` about its centre.
fn moments(shape: &GeomShape, m: f64, shell: bool) -> Vector3<f64> {
    match *shape {
        GeomShape::Sphere { radius: r } if shell => Vector3::repeat(2.0 * m * r * r / 3.0),
        GeomShape::Sphere { radius: r } => Vector3::repeat(2.0 * m * r * r / 5.0),
        GeomShape::Capsule {
            radius,
            half_length,
        } => capsule(m, radius, half_length, shell),
        GeomShape::Cylinder {
            radius,
            half_length,
        } => cylinder(m, radius, half_length, shell),
        GeomShape::Ellipsoid { radii } => ellipsoid(m, &radii, shell),
        GeomShape::Box { half_extents } => cuboid(m, &half_extents, shell),
        GeomShape::Plane | GeomShape::Mesh { .. } => Vector3::zeros(),
    }
}

/// A capsule as MuJoCo splits it: a cylinder of height 2h and two hemispheres, the spheres'
/// share of the mass by volume (by area for a shell), each hemisphere shifted along z.
fn capsule(m: f64, r: f64, half: f64, shell: bool) -> Vector3<f64> {
    let h = 2.0 * half;
    if !shell {
        let sphere = m * 4.0 * r / (4.0 * r + 3.0 * h);
        let cylinder = m - sphere;
        let across = cylinder * (3.0 * r * r + h * h) / 12.0;
        let along = cylinder * r * r / 2.0;
        let sphere_inertia = 2.0 * sphere * r * r / 5.0;
        let shift = sphere * h * (3.0 * r + 2.0 * h) / 8.0;
        let x = across + sphere_inertia + shift;
        return Vector3::new(x, x, along + sphere_inertia);
    }
    let a_sphere = 4.0 * PI * r * r;
    let a_cylinder = 2.0 * PI * r * h;
    let sphere = m * a_sphere / (a_sphere + a_cylinder);
    let cylinder = m - sphere;
    let across = cylinder * (6.0 * r * r + h * h) / 12.0;
    let along = cylinder * r * r;
    let sphere_inertia = 2.0 * sphere * r * r / 3.0;
    let com = r / 2.0;
    let pos = half + com;
    let x = across + sphere_inertia + sphere * (pos * pos - com * com);
    Vector3::new(x, x, along + sphere_inertia)
}

fn cylinder(m: f64, r: f64, half: f64, shell: bool) -> Vector3<f64> {
    let h = 2.0 * half;
    if !shell {
        let x = m * (3.0 * r * r + h * h) / 12.0;
        return Vector3::new(x, x, m * r * r / 2.0);
    }
    let a_disk = PI * r * r;
    let a_side = 2.0 * PI * r * h;
    let disk = m * a_disk / (2.0 * a_disk + a_side);
    let side = m - 2.0 * disk;
    let x = side * (6.0 * r * r + h * h) / 12.0 + 2.0 * (disk * r * r / 4.0 + disk * half * half);
    let z = side * r * r + 2.0 * (disk * r * r / 2.0);
    Vector3::new(x, x, z)
}

fn ellipsoid(m: f64, s: &Vector3<f64>, shell: bool) -> Vector3<f64> {
    let solid = |m: f64, s: &Vector3<f64>| {
        let (a, b, c) = (s.x * s.x, s.y * s.y, s.z * s.z);
        Vector3::new(m * (b + c) / 5.0, m * (a + c) / 5.0, m * (a + b) / 5.0)
    };
    if !shell {
        return solid(m, s);
    }
    // MuJoCo: the solid grown by 10⁻⁶ minus the solid, at the density that gives mass m.
    let grown = s.add_scalar(1e-6);
    let inner = 4.0 * PI * s.x * s.y * s.z / 3.0;
    let outer = 4.0 * PI * grown.x * grown.y * grown.z / 3.0;
    let density = m / (outer - inner);
    solid(outer * density, &grown) - solid(inner * density, s)
}

fn cuboid(m: f64, s: &Vector3<f64>, shell: bool) -> Vector3<f64> {
    let (a, b, c) = (s.x * s.x, s.y * s.y, s.z * s.z);
    if !shell {
        return Vector3::new(m * (b + c) / 3.0, m * (a + c) / 3.0, m * (a + b) / 3.0);
    }
    let (lx, ly, lz) = (2.0 * s.x, 2.0 * s.y, 2.0 * s.z);
    let (a0, a1, a2) = (lx * ly, ly * lz, lz * lx);
    let total = 2.0 * (a0 + a1 + a2);
    let (m0, m1, m2) = (m * a0 / total, m * a1 / total, m * a2 / total);
    let ix = m0 * ly * ly / 12.0 + m1 * (ly * ly + lz * lz) / 12.0 + m2 * lz * lz / 12.0;
    let iy = m0 * lx * lx / 12.0 + m1 * lz * lz / 12.0 + m2 * (lx * lx + lz * lz) / 12.0;
    let iz = m0 * (lx * lx + ly * ly) / 12.0 + m1 * ly * ly / 12.0 + m2 * lx * lx / 12.0;
    Vector3::new(
        2.0 * (m0 * c + m2 * b + ix),
        2.0 * (m0 * c + m1 * a + iy),
        2.0 * (m1 * a + m2 * b + iz),
    )
}

/// MuJoCo's bounds and checks on a body's mass and principal moments (MJCF).
fn bounded(
    model: &RobotModel,
    physics: &Physics,
    body: &Body,
    mut inertial: Inertial,
) -> Result<Inertial, ModelError> {
    inertial.mass = inertial.mass.max(physics.bound_mass);
    let eig = SymmetricEigen::new(inertial.inertia);
    let raised = eig.eigenvalues.map(|v| v.max(physics.bound_inertia));
    if raised != eig.eigenvalues {
        inertial.inertia =
            eig.eigenvectors * Matrix3::from_diagonal(&raised) * eig.eigenvectors.transpose();
    }
    checked(model, physics, body, inertial)
}

/// Negative masses and moments are errors; so are moments that violate A + B ≥ C, unless
/// `balanceinertia` replaces them by their mean.
fn checked(
    model: &RobotModel,
    physics: &Physics,
    body: &Body,
    mut inertial: Inertial,
) -> Result<Inertial, ModelError> {
    let error = |message: String, hint: &str| {
        let err = ModelError::new(&model.source, message)
            .in_element(format!("body '{}'", body.name))
            .with_hint(hint);
        match body.line {
            Some(line) => err.at(line, 1),
            None => err,
        }
    };
    let m = SymmetricEigen::new(inertial.inertia).eigenvalues;
    let scale = m.abs().sum();
    let slack = TRIANGLE_SLACK * scale;
    if inertial.mass < 0.0 || m.min() < -slack {
        return Err(error(
            format!(
                "negative mass or principal moment of inertia (mass {}, moments {:.6e} {:.6e} {:.6e})",
                inertial.mass, m[0], m[1], m[2]
            ),
            "write a mass ≥ 0 and a positive semi-definite inertia tensor",
        ));
    }
    let violated = (0..3).any(|i| m[(i + 1) % 3] + m[(i + 2) % 3] < m[i] - slack);
    if violated {
        if !physics.balance_inertia {
            return Err(error(
                format!(
                    "the principal moments of inertia {:.6e} {:.6e} {:.6e} violate A + B ≥ C (no real body has them)",
                    m[0], m[1], m[2]
                ),
                "fix the inertia tensor, or (MJCF) set <compiler balanceinertia=\"true\"/> to replace the moments by their mean",
            ));
        }
        inertial.inertia = Matrix3::identity() * (m.sum() / 3.0);
    }
    Ok(inertial)
}

#[cfg(test)]
mod tests;
