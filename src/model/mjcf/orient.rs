//! MuJoCo's orientation forms (`quat`, `axisangle`, `euler`, `xyaxes`, `zaxis`) and poses.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::model::ModelError;

use super::props::{ORIENTATION_ATTRS, Props};
use super::reader::Attr;

/// `<compiler angle eulerseq>`: how angles are written.
#[derive(Clone, Copy, Debug)]
pub(super) struct Angles {
    /// Angles in degrees (MuJoCo's default) rather than radians.
    pub degrees: bool,
    /// Per rotation: axis index and whether it turns about the moving (lower-case) axes.
    pub seq: [(usize, bool); 3],
}

impl Default for Angles {
    fn default() -> Self {
        Angles {
            degrees: true,
            seq: [(0, true), (1, true), (2, true)],
        }
    }
}

impl Angles {
    /// An angle as written, in radians.
    pub fn radians(&self, value: f64) -> f64 {
        if self.degrees {
            value.to_radians()
        } else {
            value
        }
    }

    /// Parses `eulerseq`: three letters from `xyzXYZ`.
    pub fn parse_seq(attr: &Attr) -> Result<[(usize, bool); 3], ModelError> {
        let letters: Vec<char> = attr.value.trim().chars().collect();
        let parsed: Option<Vec<(usize, bool)>> = letters
            .iter()
            .map(|c| {
                let axis = "xyz".find(c.to_ascii_lowercase())?;
                Some((axis, c.is_ascii_lowercase()))
            })
            .collect();
        match parsed.map(<[(usize, bool); 3]>::try_from) {
            Some(Ok(seq)) => Ok(seq),
            _ => Err(attr
                .pos
                .error(format!(
                    "eulerseq = \"{}\" is not three of the letters xyzXYZ",
                    attr.value
                ))
                .in_element("<compiler>")
                .with_hint(
                    "e.g. eulerseq=\"xyz\" (lower case: rotating axes; upper case: fixed axes)",
                )),
        }
    }

    /// The rotation of `euler` angles (radians) in this sequence.
    fn euler(&self, angles: [f64; 3]) -> UnitQuaternion<f64> {
        let mut q = UnitQuaternion::identity();
        for (&(axis, moving), angle) in self.seq.iter().zip(angles) {
            let r = UnitQuaternion::from_axis_angle(&basis(axis), angle);
            // Moving axes compose on the right, fixed axes on the left.
            q = if moving { q * r } else { r * q };
        }
        q
    }
}

fn basis(axis: usize) -> Unit<Vector3<f64>> {
    Unit::new_unchecked(Vector3::ith(axis, 1.0))
}

/// `pos` and orientation of an element, as a pose in its parent.
pub(super) fn pose(props: &Props, angles: &Angles) -> Result<Isometry3<f64>, ModelError> {
    let pos = props.array::<3>("pos")?.unwrap_or_default();
    let rotation = orientation(props, angles)?;
    Ok(Isometry3::from_parts(
        Translation3::from(Vector3::from(pos)),
        rotation,
    ))
}

/// The orientation an element writes (identity when it writes none).
pub(super) fn orientation(
    props: &Props,
    angles: &Angles,
) -> Result<UnitQuaternion<f64>, ModelError> {
    let given: Vec<&str> = ORIENTATION_ATTRS
        .iter()
        .copied()
        .filter(|f| props.has(f))
        .collect();
    match given.as_slice() {
        [] => Ok(UnitQuaternion::identity()),
        [form] => form_rotation(props, form, angles),
        [first, second, ..] => Err(props
            .error(
                second,
                format!("both '{first}' and '{second}' give the orientation"),
            )
            .with_hint("give the orientation once: quat, axisangle, euler, xyaxes or zaxis")),
    }
}

fn form_rotation(
    props: &Props,
    form: &str,
    angles: &Angles,
) -> Result<UnitQuaternion<f64>, ModelError> {
    let degenerate = |what: &str| {
        props
            .error(form, format!("'{form}' has a zero-length {what}"))
            .with_hint(format!("write a non-zero {what}"))
    };
    match form {
        "quat" => {
            let [w, x, y, z] = props.array::<4>(form)?.unwrap_or([1.0, 0.0, 0.0, 0.0]);
            let q = nalgebra::Quaternion::new(w, x, y, z);
            UnitQuaternion::try_new(q, f64::EPSILON).ok_or_else(|| degenerate("quaternion"))
        }
        "axisangle" => {
            let [x, y, z, angle] = props.array::<4>(form)?.unwrap_or_default();
            let axis = Unit::try_new(Vector3::new(x, y, z), f64::EPSILON)
                .ok_or_else(|| degenerate("axis"))?;
            Ok(UnitQuaternion::from_axis_angle(
                &axis,
                angles.radians(angle),
            ))
        }
        "euler" => {
            let e = props.array::<3>(form)?.unwrap_or_default();
            Ok(angles.euler(e.map(|a| angles.radians(a))))
        }
        "xyaxes" => {
            let v = props.array::<6>(form)?.unwrap_or_default();
            let x = Vector3::new(v[0], v[1], v[2]);
            let y = Vector3::new(v[3], v[4], v[5]);
            xy_rotation(x, y).ok_or_else(|| degenerate("or parallel axis"))
        }
        // "zaxis", the last of ORIENTATION_ATTRS.
        _ => {
            let z = Vector3::from(props.array::<3>(form)?.unwrap_or_default());
            z_rotation(z).ok_or_else(|| degenerate("axis"))
        }
    }
}

/// The frame whose x axis is along `x` and whose y axis is `y` made orthogonal to it.
fn xy_rotation(x: Vector3<f64>, y: Vector3<f64>) -> Option<UnitQuaternion<f64>> {
    let x = x.try_normalize(f64::EPSILON)?;
    let y = (y - x * x.dot(&y)).try_normalize(f64::EPSILON)?;
    let z = x.cross(&y);
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    Some(UnitQuaternion::from_rotation_matrix(&r))
}

/// The smallest rotation taking +z to `z`; half a turn about x when `z` points along −z.
fn z_rotation(z: Vector3<f64>) -> Option<UnitQuaternion<f64>> {
    let z = z.try_normalize(f64::EPSILON)?;
    let rotation = UnitQuaternion::rotation_between(&Vector3::z(), &z).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    });
    Some(rotation)
}

/// The pose of a `fromto` segment: centre at the midpoint, local z from the first point to the
/// second; with its half length.
pub(super) fn fromto(p: [f64; 6]) -> Option<(Isometry3<f64>, f64)> {
    let a = Vector3::new(p[0], p[1], p[2]);
    let b = Vector3::new(p[3], p[4], p[5]);
    let d = b - a;
    let rotation = z_rotation(d)?;
    let centre = Translation3::from((a + b) / 2.0);
    Some((Isometry3::from_parts(centre, rotation), d.norm() / 2.0))
}
