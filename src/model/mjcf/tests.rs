//! MJCF loader tests: each documented MuJoCo behaviour on inline XML, then the Menagerie models.

// The Menagerie files write rounded values such as 3.1415; the tests compare with them as written.
#![allow(clippy::approx_constant)]

use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};

use super::parse;
use crate::diagnostic::Diagnostic;
use crate::model::{GeomShape, Joint, JointKind, ModelError, RobotModel};

const TOL: f64 = 1e-9;

fn model(xml: &str) -> RobotModel {
    parse(Path::new("/robots/test.xml"), xml).unwrap_or_else(|e| panic!("{e}"))
}

fn error(xml: &str) -> Diagnostic {
    match parse(Path::new("/robots/test.xml"), xml) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.diagnostic().clone(),
    }
}

fn joint<'a>(model: &'a RobotModel, name: &str) -> &'a Joint {
    model
        .bodies
        .iter()
        .flat_map(|b| &b.joints)
        .find(|j| j.name == name)
        .unwrap_or_else(|| panic!("no joint {name}"))
}

fn body_pose(model: &RobotModel, name: &str) -> Isometry3<f64> {
    model.bodies[model.body_index(name).unwrap()].parent_from_body
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    (a - b).norm() < 1e-6
}

fn same_rotation(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> bool {
    a.angle_to(b) < 1e-6
}

fn rot(axis: usize, degrees: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(
        &nalgebra::Unit::new_unchecked(Vector3::ith(axis, 1.0)),
        degrees.to_radians(),
    )
}

/// A model with one body `b` written with `attrs`, under `compiler`.
fn one_body(compiler: &str, attrs: &str) -> RobotModel {
    model(&format!(
        r#"<mujoco>{compiler}<worldbody><body name="b" {attrs}/></worldbody></mujoco>"#
    ))
}

fn rotation_of(compiler: &str, attrs: &str) -> UnitQuaternion<f64> {
    body_pose(&one_body(compiler, attrs), "b").rotation
}

// ---- body tree ----

#[test]
fn world_is_body_zero_and_bodies_are_depth_first() {
    let m = model(
        r#"<mujoco model="arm">
          <worldbody>
            <geom type="plane" size="1 1 0.1"/>
            <site name="origin"/>
            <body name="a" pos="1 2 3">
              <body name="a1"><body name="a11"/></body>
              <body name="a2"/>
            </body>
            <body name="b"/>
          </worldbody>
        </mujoco>"#,
    );
    assert_eq!(m.name, "arm");
    let names: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["world", "a", "a1", "a11", "a2", "b"]);
    let parents: Vec<Option<usize>> = m.bodies.iter().map(|b| b.parent).collect();
    assert_eq!(parents, [None, Some(0), Some(1), Some(2), Some(1), Some(0)]);
    assert_eq!(m.bodies[0].parent_from_body, Isometry3::identity());
    assert_eq!(m.bodies[0].geoms[0].shape, GeomShape::Plane);
    assert_eq!(m.bodies[0].sites[0].name, "origin");
    assert!(close(
        &body_pose(&m, "a").translation.vector,
        &Vector3::new(1.0, 2.0, 3.0)
    ));
    assert_eq!(m.bodies[1].line, Some(5));
}

#[test]
fn duplicate_body_or_joint_names_are_errors() {
    let e = error(r#"<mujoco><worldbody><body name="a"/><body name="a"/></worldbody></mujoco>"#);
    assert!(e.message.contains("already a body called 'a'"), "{e}");
    let e = error(
        r#"<mujoco><worldbody><body name="a"><joint name="j"/></body>
           <body name="b"><joint name="j"/></body></worldbody></mujoco>"#,
    );
    assert!(e.message.contains("already a joint called 'j'"), "{e}");
    assert_eq!(e.position.map(|p| p.0), Some(2));
}

#[test]
fn attach_and_replicate_are_not_supported() {
    for tag in ["attach", "replicate"] {
        let e = error(&format!(
            r#"<mujoco><worldbody><body name="a"><{tag}/></body></worldbody></mujoco>"#
        ));
        assert!(e.message.contains("not supported"), "{e}");
        assert_eq!(e.position, Some((1, 35)));
    }
}

// ---- orientation ----

#[test]
fn angles_default_to_degrees() {
    assert!(same_rotation(
        &rotation_of("", r#"euler="0 0 90""#),
        &rot(2, 90.0)
    ));
    assert!(same_rotation(
        &rotation_of("", r#"axisangle="0 0 2 90""#),
        &rot(2, 90.0)
    ));
    let radian = r#"<compiler angle="radian"/>"#;
    assert!(same_rotation(
        &rotation_of(radian, r#"euler="0 0 1.5707963267948966""#),
        &rot(2, 90.0)
    ));
    assert!(same_rotation(
        &rotation_of(radian, r#"axisangle="0 0 1 1.5707963267948966""#),
        &rot(2, 90.0)
    ));
}

#[test]
fn quat_xyaxes_and_zaxis_ignore_the_angle_unit() {
    for compiler in ["", r#"<compiler angle="radian"/>"#] {
        assert!(same_rotation(
            &rotation_of(compiler, r#"quat="2 0 0 2""#),
            &rot(2, 90.0)
        ));
        assert!(same_rotation(
            &rotation_of(compiler, r#"xyaxes="0 1 0 -1 0 0""#),
            &rot(2, 90.0)
        ));
        assert!(same_rotation(
            &rotation_of(compiler, r#"zaxis="0 -1 0""#),
            &rot(0, 90.0)
        ));
    }
}

#[test]
fn quat_is_normalised_and_zero_quat_is_an_error() {
    let q = rotation_of("", r#"quat="1 1 0 0""#);
    assert!(same_rotation(&q, &rot(0, 90.0)));
    let e = error(r#"<mujoco><worldbody><body quat="0 0 0 0"/></worldbody></mujoco>"#);
    assert!(e.message.contains("zero-length"), "{e}");
}

#[test]
fn xyaxes_orthogonalises_y_against_x() {
    let q = rotation_of("", r#"xyaxes="2 0 0 1 3 0""#);
    assert!(same_rotation(&q, &UnitQuaternion::identity()));
    let q = rotation_of("", r#"xyaxes="0 0 1 1 0 1""#);
    let r = q.to_rotation_matrix();
    assert!(close(&r.matrix().column(0).into(), &Vector3::z()));
    assert!(close(&r.matrix().column(1).into(), &Vector3::x()));
    assert!(close(&r.matrix().column(2).into(), &Vector3::y()));
}

#[test]
fn zaxis_is_the_minimal_rotation_and_half_turn_when_antiparallel() {
    let q = rotation_of("", r#"zaxis="1 0 1""#);
    assert!(close(
        &(q * Vector3::z()),
        &Vector3::new(1.0, 0.0, 1.0).normalize()
    ));
    // Minimal: the rotation axis is perpendicular to both z and the target.
    assert!(same_rotation(&q, &rot(1, 45.0)));
    assert!(same_rotation(
        &rotation_of("", r#"zaxis="0 0 -3""#),
        &rot(0, 180.0)
    ));
    assert!(same_rotation(
        &rotation_of("", r#"zaxis="0 0 5""#),
        &UnitQuaternion::identity()
    ));
}

#[test]
fn eulerseq_lower_case_rotates_with_the_frame_upper_case_is_fixed() {
    let seq = |s: &str| format!(r#"<compiler eulerseq="{s}"/>"#);
    let (x, y, z) = (rot(0, 90.0), rot(1, 90.0), rot(2, 30.0));
    let euler = r#"euler="90 90 30""#;
    assert!(same_rotation(&rotation_of("", euler), &(x * y * z)));
    assert!(same_rotation(
        &rotation_of(&seq("xyz"), euler),
        &(x * y * z)
    ));
    assert!(same_rotation(
        &rotation_of(&seq("XYZ"), euler),
        &(z * y * x)
    ));
    // Mixed: x on the moving frame, then Y about the fixed axis, then z on the moving frame.
    assert!(same_rotation(
        &rotation_of(&seq("xYz"), euler),
        &(y * x * z)
    ));
    let zyx = rotation_of(&seq("zyx"), r#"euler="30 90 90""#);
    assert!(same_rotation(&zyx, &(z * y * x)));
    let e = error(r#"<mujoco><compiler eulerseq="xyw"/></mujoco>"#);
    assert!(e.message.contains("eulerseq"), "{e}");
}

#[test]
fn two_orientation_forms_are_an_error() {
    let e =
        error(r#"<mujoco><worldbody><body quat="1 0 0 0" euler="0 0 0"/></worldbody></mujoco>"#);
    assert!(e.message.contains("'quat' and 'euler'"), "{e}");
    assert!(e.position.is_some());
}

// ---- compiler angle units ----

#[test]
fn hinge_range_and_ref_follow_the_angle_unit_slide_and_keyframes_do_not() {
    let xml = |compiler: &str| {
        format!(
            r#"<mujoco>{compiler}<worldbody><body name="b">
                 <joint name="h" range="-90 45" ref="90"/>
                 <joint name="s" type="slide" range="-90 45" ref="2"/>
               </body></worldbody>
               <keyframe><key qpos="90 3"/></keyframe></mujoco>"#
        )
    };
    let m = model(&xml(""));
    let h = joint(&m, "h");
    assert_eq!(
        h.limits.map(|l| l.map(f64::to_degrees).map(f64::round)),
        Some([-90.0, 45.0])
    );
    assert!((h.reference - FRAC_PI_2).abs() < TOL);
    let s = joint(&m, "s");
    assert_eq!(s.limits, Some([-90.0, 45.0]));
    assert_eq!(s.reference, 2.0);
    assert_eq!(
        m.keyframes[0].qpos,
        [("h".to_string(), 90.0), ("s".to_string(), 3.0)]
    );

    let m = model(&xml(r#"<compiler angle="radian"/>"#));
    assert_eq!(joint(&m, "h").limits, Some([-90.0, 45.0]));
    assert_eq!(joint(&m, "h").reference, 90.0);
}

// ---- joints ----

#[test]
fn joint_kinds_axes_anchors_and_order() {
    let m = model(
        r#"<mujoco><worldbody><body name="b">
             <joint name="z" damping="2" armature="0.5"/>
             <joint name="s" type="slide" axis="0 3 4" pos="1 2 3"/>
             <joint name="ball" type="ball"/>
           </body>
           <body name="f"><freejoint name="free"/></body></worldbody></mujoco>"#,
    );
    let names: Vec<&str> = m.bodies[1].joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["z", "s", "ball"]);
    let z = joint(&m, "z");
    assert_eq!(
        (z.kind, z.damping, z.armature),
        (JointKind::Revolute, 2.0, 0.5)
    );
    assert!(close(&z.axis, &Vector3::z()));
    let s = joint(&m, "s");
    assert_eq!(s.kind, JointKind::Prismatic);
    assert!(close(&s.axis, &Vector3::new(0.0, 0.6, 0.8)));
    assert!(close(&s.anchor, &Vector3::new(1.0, 2.0, 3.0)));
    assert_eq!(joint(&m, "ball").kind, JointKind::Ball);
    assert_eq!(joint(&m, "free").kind, JointKind::Free);
    assert_eq!(z.line, Some(2));
}

#[test]
fn zero_joint_axis_is_an_error_with_line_and_hint() {
    let e = error(
        r#"<mujoco><worldbody><body name="b">
             <joint name="j4" axis="0 0 0"/></body></worldbody></mujoco>"#,
    );
    assert_eq!(e.context.as_deref(), Some("joint 'j4'"));
    assert_eq!(e.position.map(|p| p.0), Some(2));
    assert!(e.message.contains("zero length"), "{e}");
    assert!(e.hint.is_some());
}

#[test]
fn joint_limit_rules() {
    let limits = |compiler: &str, attrs: &str| {
        let m = model(&format!(
            r#"<mujoco><compiler angle="radian" {compiler}/><worldbody><body>
                 <joint name="j" {attrs}/></body></worldbody></mujoco>"#
        ));
        joint(&m, "j").limits
    };
    assert_eq!(limits("", r#"range="-1 2""#), Some([-1.0, 2.0]));
    assert_eq!(
        limits("", r#"range="-1 2" limited="auto""#),
        Some([-1.0, 2.0])
    );
    assert_eq!(limits("", r#"range="-1 2" limited="false""#), None);
    assert_eq!(limits("", r#"range="0 0""#), None);
    assert_eq!(limits("", ""), None);
    assert_eq!(limits(r#"autolimits="false""#, r#"range="-1 2""#), None);
    assert_eq!(
        limits(r#"autolimits="false""#, r#"range="-1 2" limited="true""#),
        Some([-1.0, 2.0])
    );
    let e = error(r#"<mujoco><worldbody><body><joint range="2 1"/></body></worldbody></mujoco>"#);
    assert!(e.message.contains("lower bound above"), "{e}");
    let e = error(r#"<mujoco><worldbody><body><joint limited="yes"/></body></worldbody></mujoco>"#);
    assert!(
        e.hint
            .as_deref()
            .unwrap_or_default()
            .contains("true, false, auto"),
        "{e}"
    );
}

#[test]
fn actuatorfrcrange_gives_effort() {
    let m = model(
        r#"<mujoco><worldbody><body>
             <joint name="a" actuatorfrcrange="-87 60"/>
             <joint name="b" actuatorfrcrange="-87 60" actuatorfrclimited="false"/>
           </body></worldbody></mujoco>"#,
    );
    assert_eq!(joint(&m, "a").effort, Some(87.0));
    assert_eq!(joint(&m, "b").effort, None);
}

#[test]
fn joints_in_the_world_are_errors() {
    let e = error(r#"<mujoco><worldbody><joint/></worldbody></mujoco>"#);
    assert!(e.message.contains("worldbody"), "{e}");
}

// ---- defaults ----

#[test]
fn default_classes_inherit_and_resolve_in_mujoco_order() {
    let m = model(
        r#"<mujoco><compiler angle="radian"/>
           <default>
             <joint damping="1" axis="0 1 0"/>
             <default class="arm">
               <joint damping="2" range="-1 1"/>
               <default class="arm/wrist"><joint armature="3"/></default>
             </default>
             <default class="other"><joint damping="5"/></default>
           </default>
           <worldbody>
             <body name="plain"><joint name="main"/></body>
             <body name="arm" childclass="arm">
               <joint name="own_childclass"/>
               <joint name="explicit" damping="7" class="arm/wrist"/>
               <body><joint name="inherited_childclass"/>
                 <joint name="own_class" class="other"/></body>
             </body>
           </worldbody></mujoco>"#,
    );
    let main = joint(&m, "main");
    assert_eq!((main.damping, main.limits), (1.0, None));
    assert!(close(&main.axis, &Vector3::y()));
    let own = joint(&m, "own_childclass");
    assert_eq!((own.damping, own.limits), (2.0, Some([-1.0, 1.0])));
    let explicit = joint(&m, "explicit");
    assert_eq!((explicit.damping, explicit.armature), (7.0, 3.0));
    assert!(close(&explicit.axis, &Vector3::y()));
    assert_eq!(joint(&m, "inherited_childclass").damping, 2.0);
    // A class replaces the childclass: `other` inherits from main, not from `arm`.
    let other = joint(&m, "own_class");
    assert_eq!((other.damping, other.limits), (5.0, None));
}

#[test]
fn unknown_class_is_an_error_with_line() {
    let e = error(
        r#"<mujoco><worldbody><body>
             <geom class="nope" size="1"/></body></worldbody></mujoco>"#,
    );
    assert!(e.message.contains("unknown default class 'nope'"), "{e}");
    assert_eq!(e.position.map(|p| p.0), Some(2));
    let e = error(r#"<mujoco><worldbody><body childclass="x"/></worldbody></mujoco>"#);
    assert!(e.message.contains("'x'"), "{e}");
    let e =
        error(r#"<mujoco><default><default class="a"/><default class="a"/></default></mujoco>"#);
    assert!(e.message.contains("defined twice"), "{e}");
}

#[test]
fn geoms_sites_and_actuators_take_class_defaults() {
    let m = model(
        r#"<mujoco>
           <default>
             <geom type="box" size="1 2 3"/>
             <default class="visual"><geom contype="0" conaffinity="0"/></default>
             <default class="tip"><site pos="0 0 1"/></default>
             <default class="servo"><motor ctrlrange="-2 2" gear="10"/></default>
           </default>
           <worldbody><body childclass="tip">
             <joint name="j"/>
             <geom name="g" class="visual"/>
             <geom name="c" type="sphere" size="0.5"/>
             <site name="s"/>
           </body></worldbody>
           <actuator><motor class="servo" joint="j"/></actuator></mujoco>"#,
    );
    let geoms = &m.bodies[1].geoms;
    assert_eq!(
        geoms[0].shape,
        GeomShape::Box {
            half_extents: Vector3::new(1.0, 2.0, 3.0)
        }
    );
    assert!(!geoms[0].collision);
    assert_eq!(geoms[1].shape, GeomShape::Sphere { radius: 0.5 });
    assert!(geoms[1].collision);
    assert!(close(
        &m.bodies[1].sites[0].frame.translation.vector,
        &Vector3::z()
    ));
    assert_eq!(joint(&m, "j").effort, Some(20.0));
}

#[test]
fn a_class_orientation_gives_way_to_the_elements_own() {
    let m = model(
        r#"<mujoco><default><site euler="90 0 0"/></default>
           <worldbody><site name="a"/><site name="b" quat="1 0 0 1"/></worldbody></mujoco>"#,
    );
    assert!(same_rotation(
        &m.bodies[0].sites[0].frame.rotation,
        &rot(0, 90.0)
    ));
    assert!(same_rotation(
        &m.bodies[0].sites[1].frame.rotation,
        &rot(2, 90.0)
    ));
}

// ---- frames ----

#[test]
fn frames_move_bodies_geoms_sites_and_joints() {
    let m = model(
        r#"<mujoco><default><default class="c"><geom size="0.2"/></default></default>
           <worldbody>
             <frame pos="1 0 0" euler="0 0 90">
               <body name="a" pos="1 0 0">
                 <frame pos="0 0 1" childclass="c">
                   <geom name="g"/>
                   <site name="s" pos="1 0 0"/>
                   <joint name="j" pos="1 0 0" axis="1 0 0"/>
                   <frame pos="0 0 1"><body name="inner"/></frame>
                 </frame>
               </body>
             </frame>
           </worldbody></mujoco>"#,
    );
    let a = body_pose(&m, "a");
    assert!(close(&a.translation.vector, &Vector3::new(1.0, 1.0, 0.0)));
    assert!(same_rotation(&a.rotation, &rot(2, 90.0)));
    let body = &m.bodies[1];
    assert_eq!(body.geoms[0].shape, GeomShape::Sphere { radius: 0.2 });
    assert!(close(
        &body.geoms[0].frame.translation.vector,
        &Vector3::z()
    ));
    assert!(close(
        &body.sites[0].frame.translation.vector,
        &Vector3::new(1.0, 0.0, 1.0)
    ));
    let j = joint(&m, "j");
    assert!(close(&j.anchor, &Vector3::new(1.0, 0.0, 1.0)));
    assert!(close(&j.axis, &Vector3::x()));
    assert!(close(
        &body_pose(&m, "inner").translation.vector,
        &Vector3::new(0.0, 0.0, 2.0)
    ));
    assert_eq!(m.bodies[2].parent, Some(1));
}

// ---- inertial ----

#[test]
fn inertial_diag_and_full() {
    let m = model(
        r#"<mujoco><worldbody>
             <body name="d"><inertial pos="0 0 1" quat="0 0 0 1" mass="2" diaginertia="1 2 3"/></body>
             <body name="f"><inertial mass="1" fullinertia="1 2 3 0.1 0.2 0.3"/></body>
           </worldbody></mujoco>"#,
    );
    let d = m.bodies[1].inertial.as_ref().unwrap();
    assert_eq!(d.mass, 2.0);
    assert_eq!(
        d.inertia,
        Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0))
    );
    assert!(close(&d.frame.translation.vector, &Vector3::z()));
    assert!(same_rotation(&d.frame.rotation, &rot(2, 180.0)));
    let f = m.bodies[2].inertial.as_ref().unwrap();
    assert_eq!(
        f.inertia,
        Matrix3::new(1.0, 0.1, 0.2, 0.1, 2.0, 0.3, 0.2, 0.3, 3.0)
    );
    let e = error(r#"<mujoco><worldbody><body><inertial mass="1"/></body></worldbody></mujoco>"#);
    assert!(e.message.contains("diaginertia"), "{e}");
}

// ---- geoms ----

#[test]
fn geom_sizes_per_type() {
    let m = model(
        r#"<mujoco><worldbody>
             <geom size="0.1"/>
             <geom type="capsule" size="0.1 0.5"/>
             <geom type="cylinder" size="0.1 0.5 9"/>
             <geom type="box" size="1 2 3"/>
             <geom type="ellipsoid" size="1 2 3"/>
           </worldbody></mujoco>"#,
    );
    let shapes: Vec<&GeomShape> = m.bodies[0].geoms.iter().map(|g| &g.shape).collect();
    assert_eq!(shapes[0], &GeomShape::Sphere { radius: 0.1 });
    assert_eq!(
        shapes[1],
        &GeomShape::Capsule {
            radius: 0.1,
            half_length: 0.5
        }
    );
    assert_eq!(
        shapes[2],
        &GeomShape::Cylinder {
            radius: 0.1,
            half_length: 0.5
        }
    );
    assert_eq!(
        shapes[3],
        &GeomShape::Box {
            half_extents: Vector3::new(1.0, 2.0, 3.0)
        }
    );
    assert_eq!(
        shapes[4],
        &GeomShape::Ellipsoid {
            radii: Vector3::new(1.0, 2.0, 3.0)
        }
    );
    let e = error(r#"<mujoco><worldbody><geom type="box" size="1 2"/></worldbody></mujoco>"#);
    assert!(e.message.contains("needs at least 3"), "{e}");
}

#[test]
fn fromto_replaces_pos_and_orientation() {
    let m = model(
        r#"<mujoco><worldbody>
             <geom type="capsule" fromto="0 0 0 2 0 0" size="0.1" pos="5 5 5"/>
             <geom type="box" fromto="0 0 0 0 0 -2" size="0.1 0.2"/>
           </worldbody></mujoco>"#,
    );
    let capsule = &m.bodies[0].geoms[0];
    assert_eq!(
        capsule.shape,
        GeomShape::Capsule {
            radius: 0.1,
            half_length: 1.0
        }
    );
    assert!(close(&capsule.frame.translation.vector, &Vector3::x()));
    assert!(close(
        &(capsule.frame.rotation * Vector3::z()),
        &Vector3::x()
    ));
    // Along a fromto, MuJoCo makes a box size[0] wide both ways (size[1] is not read).
    let boxed = &m.bodies[0].geoms[1];
    assert_eq!(
        boxed.shape,
        GeomShape::Box {
            half_extents: Vector3::new(0.1, 0.1, 1.0)
        }
    );
    assert!(close(
        &(boxed.frame.rotation * Vector3::z()),
        &-Vector3::z()
    ));
}

#[test]
fn mesh_geoms_resolve_through_assets_and_meshdir() {
    let xml = |compiler: &str| {
        format!(
            r#"<mujoco>{compiler}
               <asset><mesh file="parts/link1.stl"/><mesh name="hand" file="/abs/hand.obj" scale="2 2 2"/></asset>
               <worldbody><geom type="mesh" mesh="link1"/><geom type="mesh" mesh="hand"/></worldbody></mujoco>"#
        )
    };
    let file = |m: &RobotModel, i: usize| match &m.bodies[0].geoms[i].shape {
        GeomShape::Mesh { file, scale } => (file.clone(), *scale),
        other => panic!("not a mesh: {other:?}"),
    };
    let m = model(&xml(r#"<compiler meshdir="assets"/>"#));
    assert_eq!(
        file(&m, 0),
        (
            Some(PathBuf::from("/robots/assets/parts/link1.stl")),
            Vector3::repeat(1.0)
        )
    );
    assert_eq!(
        file(&m, 1),
        (Some(PathBuf::from("/abs/hand.obj")), Vector3::repeat(2.0))
    );
    let m = model(&xml(r#"<compiler assetdir="shared"/>"#));
    assert_eq!(
        file(&m, 0).0,
        Some(PathBuf::from("/robots/shared/parts/link1.stl"))
    );
    let m = model(&xml(r#"<compiler assetdir="shared" meshdir="meshes"/>"#));
    assert_eq!(
        file(&m, 0).0,
        Some(PathBuf::from("/robots/meshes/parts/link1.stl"))
    );
    let e = error(r#"<mujoco><worldbody><geom type="mesh" mesh="nope"/></worldbody></mujoco>"#);
    assert!(e.message.contains("unknown mesh 'nope'"), "{e}");
}

// ---- actuators ----

#[test]
fn actuator_force_limits() {
    let m = model(
        r#"<mujoco><compiler angle="radian"/>
           <default><general forcerange="-5 5"/></default>
           <worldbody><body>
             <joint name="frc" actuatorfrcrange="-1 1"/>
             <joint name="general"/>
             <joint name="motor"/>
             <joint name="position"/>
             <joint name="servo"/>
             <joint name="off"/>
           </body></worldbody>
           <actuator>
             <general joint="frc"/>
             <general joint="general" gear="2"/>
             <motor joint="motor" ctrlrange="-3 2" gear="-4" forcelimited="false"/>
             <position joint="position" ctrlrange="-3 3" forcelimited="false"/>
             <general joint="servo" biastype="affine" ctrlrange="-3 3" forcelimited="false"/>
             <motor joint="off" ctrlrange="-3 3" ctrllimited="false" forcelimited="false"/>
           </actuator></mujoco>"#,
    );
    assert_eq!(joint(&m, "frc").effort, Some(1.0));
    assert_eq!(joint(&m, "general").effort, Some(10.0));
    assert_eq!(joint(&m, "motor").effort, Some(12.0));
    assert_eq!(joint(&m, "position").effort, None);
    assert_eq!(joint(&m, "servo").effort, None);
    assert_eq!(joint(&m, "off").effort, None);
    let e = error(
        r#"<mujoco><worldbody><body><joint name="j"/></body></worldbody>
           <actuator><motor joint="k"/></actuator></mujoco>"#,
    );
    assert!(e.message.contains("unknown joint 'k'"), "{e}");
    assert_eq!(e.position.map(|p| p.0), Some(2));
}

// ---- keyframes ----

#[test]
fn keyframes_skip_free_and_ball_values() {
    let m = model(
        r#"<mujoco><compiler angle="radian"/><worldbody>
             <body><freejoint/><body><joint name="h" ref="0.5"/><joint type="ball"/>
               <joint name="s" type="slide"/></body></body>
           </worldbody>
           <keyframe>
             <key name="home" qpos="1 2 3 1 0 0 0 0.7 1 0 0 0 0.2"/>
             <key/>
           </keyframe></mujoco>"#,
    );
    assert_eq!(m.keyframes[0].name, "home");
    assert_eq!(
        m.keyframes[0].qpos,
        [("h".to_string(), 0.7), ("s".to_string(), 0.2)]
    );
    assert_eq!(m.keyframes[1].name, "key1");
    assert_eq!(
        m.keyframes[1].qpos,
        [("h".to_string(), 0.5), ("s".to_string(), 0.0)]
    );
    let e = error(
        r#"<mujoco><worldbody><body><joint/></body></worldbody>
           <keyframe><key qpos="1 2"/></keyframe></mujoco>"#,
    );
    assert!(e.message.contains("2 values but the model has 1"), "{e}");
}

// ---- numbers and XML ----

#[test]
fn bad_numbers_name_attribute_element_file_and_place() {
    for (value, what) in [
        ("0 0 x", "not a finite number"),
        ("0 1", "has 2 numbers"),
        ("0 nan 1", "not a finite"),
        ("inf 0 1", "not a finite"),
    ] {
        let e = error(&format!(
            "<mujoco><worldbody><body name=\"b\">\n  <joint name=\"j4\" axis=\"{value}\"/></body></worldbody></mujoco>"
        ));
        assert!(
            e.message.contains("'axis'") && e.message.contains(what),
            "{e}"
        );
        assert_eq!(e.context.as_deref(), Some("joint 'j4'"));
        assert_eq!(e.file, PathBuf::from("/robots/test.xml"));
        assert_eq!(e.position, Some((2, 20)));
        assert!(e.hint.is_some());
    }
}

#[test]
fn bad_number_in_a_default_points_at_the_default() {
    let e = error(
        "<mujoco><default>\n<joint damping=\"lots\"/></default>\
         <worldbody><body><joint name=\"j\"/></body></worldbody></mujoco>",
    );
    assert_eq!(e.position, Some((2, 8)));
    assert!(e.message.contains("<default>"), "{e}");
}

#[test]
fn malformed_documents_are_errors_with_positions() {
    assert!(error("").message.contains("empty"));
    assert!(error("not xml").message.contains("XML"));
    let e = error("<mujoco><body></mujoco>");
    assert!(e.message.contains("XML") && e.position.is_some(), "{e}");
    // A truncated file is reported where it ends, not at 1:1.
    let e = error("<mujoco>\n<worldbody>");
    assert_eq!(e.position, Some((2, 12)), "{e}");
    let e = error("<robot name=\"r\"/>");
    assert!(e.message.contains("not <mujoco>"), "{e}");
}

// ---- includes ----

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&path, text).unwrap();
    path
}

fn load(path: &Path) -> Result<RobotModel, ModelError> {
    parse(path, &std::fs::read_to_string(path).unwrap())
}

#[test]
fn includes_splice_children_relative_to_the_including_file_or_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let main = write(
        dir.path(),
        "main.xml",
        r#"<mujoco><include file="parts/defaults.xml"/>
           <worldbody><body name="base"><include file="parts/arm.xml"/></body></worldbody></mujoco>"#,
    );
    write(
        dir.path(),
        "parts/defaults.xml",
        r#"<mujoco><default><joint damping="3"/></default></mujoco>"#,
    );
    // `parts/arm.xml` includes `hand.xml` (beside it) and `tool.xml` (beside the main file).
    write(
        dir.path(),
        "parts/arm.xml",
        r#"<mujoco><body name="arm"><joint name="j"/><include file="hand.xml"/><include file="tool.xml"/></body></mujoco>"#,
    );
    write(
        dir.path(),
        "parts/hand.xml",
        r#"<mujoco><body name="hand"/></mujoco>"#,
    );
    write(
        dir.path(),
        "tool.xml",
        r#"<mujoco><body name="tool"/></mujoco>"#,
    );
    let m = load(&main).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["world", "base", "arm", "hand", "tool"]);
    assert_eq!(joint(&m, "j").damping, 3.0);
}

#[test]
fn include_cycles_and_errors_in_included_files() {
    let dir = tempfile::tempdir().unwrap();
    let main = write(
        dir.path(),
        "main.xml",
        r#"<mujoco><include file="a.xml"/></mujoco>"#,
    );
    write(
        dir.path(),
        "a.xml",
        r#"<mujoco><include file="main.xml"/></mujoco>"#,
    );
    let e = load(&main).err().unwrap().diagnostic().clone();
    assert!(e.message.contains("cycle"), "{e}");

    let main = write(
        dir.path(),
        "bad.xml",
        r#"<mujoco><worldbody><include file="body.xml"/></worldbody></mujoco>"#,
    );
    let included = write(
        dir.path(),
        "body.xml",
        "<mujoco>\n<body pos=\"1 2\"/></mujoco>",
    );
    let e = load(&main).err().unwrap().diagnostic().clone();
    assert_eq!(e.file, included);
    assert_eq!(e.position, Some((2, 7)));

    let main = write(
        dir.path(),
        "missing.xml",
        r#"<mujoco><include file="nope.xml"/></mujoco>"#,
    );
    let e = load(&main).err().unwrap().diagnostic().clone();
    assert_eq!(e.file, main);
    assert!(e.message.contains("nope.xml"), "{e}");
}

// ---- Menagerie ----

fn menagerie(file: &str) -> Option<RobotModel> {
    let path = Path::new("/work/shared/robots/menagerie").join(file);
    if !path.exists() {
        eprintln!("skipping: {} not found", path.display());
        return None;
    }
    Some(load(&path).unwrap_or_else(|e| panic!("{e}")))
}

fn joint_names(m: &RobotModel) -> Vec<&str> {
    m.bodies
        .iter()
        .flat_map(|b| &b.joints)
        .map(|j| j.name.as_str())
        .collect()
}

#[test]
fn menagerie_fr3v2() {
    let Some(m) = menagerie("fr3v2.xml") else {
        return;
    };
    assert_eq!(m.name, "fr3v2");
    assert_eq!(joint_names(&m).len(), 7);
    let leaf = m.body_index("fr3v2_link8").unwrap();
    assert!(m.leaves().contains(&leaf));
    let j4 = joint(&m, "fr3v2_joint4");
    assert_eq!(j4.limits, Some([-3.0770, -0.1169]));
    assert_eq!(j4.effort, Some(87.0));
    assert_eq!(joint(&m, "fr3v2_joint7").effort, Some(12.0));
    assert_eq!(j4.damping, 0.003);
    assert_eq!(j4.armature, 0.195);
    assert_eq!(
        m.keyframes[0].qpos[3],
        ("fr3v2_joint4".to_string(), -1.57079)
    );
    let link2 = body_pose(&m, "fr3v2_link2");
    assert!(same_rotation(&link2.rotation, &rot(0, -90.0)));
    let visual = &m.bodies[m.body_index("fr3v2_link1").unwrap()].geoms;
    assert!(visual[0].collision && !visual[1].collision);
}

#[test]
fn menagerie_panda_torque_limits_come_from_actuators() {
    let Some(m) = menagerie("panda.xml") else {
        return;
    };
    let names = joint_names(&m);
    assert_eq!(names.len(), 9);
    for (name, effort) in [
        ("joint1", 87.0),
        ("joint4", 87.0),
        ("joint5", 12.0),
        ("joint7", 12.0),
    ] {
        assert_eq!(joint(&m, name).effort, Some(effort), "{name}");
    }
    // The finger actuator drives a tendon, not a joint.
    assert_eq!(joint(&m, "finger_joint1").effort, None);
    let finger = joint(&m, "finger_joint1");
    assert_eq!(finger.kind, JointKind::Prismatic);
    assert!(close(&finger.axis, &Vector3::y()));
    assert_eq!(finger.limits, Some([0.0, 0.04]));
    assert_eq!(joint(&m, "joint4").limits, Some([-3.0718, -0.0698]));
    assert_eq!(joint(&m, "joint1").limits, Some([-2.8973, 2.8973]));
    let hand = m.body_index("hand").unwrap();
    let fingers: Vec<usize> = (0..m.bodies.len())
        .filter(|&i| m.bodies[i].parent == Some(hand))
        .collect();
    assert_eq!(fingers.len(), 2);
    assert_eq!(m.keyframes[0].qpos.len(), 9);
    let pad = &m.bodies[fingers[0]].geoms[3];
    assert_eq!(
        pad.shape,
        GeomShape::Box {
            half_extents: Vector3::new(0.0085, 0.004, 0.0085)
        }
    );
    assert!(close(
        &pad.frame.translation.vector,
        &Vector3::new(0.0, 0.0055, 0.0445)
    ));
}

#[test]
fn menagerie_ur5e_axes_come_from_default_classes() {
    let Some(m) = menagerie("ur5e.xml") else {
        return;
    };
    assert_eq!(joint_names(&m).len(), 6);
    assert!(close(&joint(&m, "shoulder_pan_joint").axis, &Vector3::z()));
    assert!(close(&joint(&m, "shoulder_lift_joint").axis, &Vector3::y()));
    assert!(close(&joint(&m, "wrist_3_joint").axis, &Vector3::y()));
    assert_eq!(joint(&m, "elbow_joint").limits, Some([-3.1415, 3.1415]));
    assert_eq!(joint(&m, "wrist_1_joint").limits, Some([-6.28319, 6.28319]));
    assert_eq!(joint(&m, "shoulder_lift_joint").effort, Some(150.0));
    assert_eq!(joint(&m, "wrist_1_joint").effort, Some(28.0));
    assert_eq!(joint(&m, "wrist_1_joint").damping, 15.0);
    let base = body_pose(&m, "base");
    assert!(same_rotation(&base.rotation, &rot(2, 90.0)));
    let last = &m.bodies[m.body_index("wrist_3_link").unwrap()].geoms[1];
    assert_eq!(
        last.shape,
        GeomShape::Cylinder {
            radius: 0.04,
            half_length: 0.02
        }
    );
    match &m.bodies[1].geoms[0].shape {
        GeomShape::Mesh { file, .. } => {
            assert!(file.as_ref().unwrap().ends_with("assets/base_0.obj"));
        }
        other => panic!("not a mesh: {other:?}"),
    }
}

#[test]
fn menagerie_iiwa14() {
    let Some(m) = menagerie("iiwa14.xml") else {
        return;
    };
    assert_eq!(joint_names(&m).len(), 7);
    assert_eq!(joint(&m, "joint2").limits, Some([-2.0944, 2.0944]));
    assert_eq!(joint(&m, "joint7").limits, Some([-3.05433, 3.05433]));
    // Position servos (affine bias) without forcerange bound no torque.
    assert_eq!(joint(&m, "joint1").effort, None);
    let link7 = &m.bodies[m.body_index("link7").unwrap()];
    assert_eq!(link7.sites[0].name, "attachment_site");
    assert_eq!(link7.geoms[1].shape, GeomShape::Sphere { radius: 0.06 });
    let half_turn = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(0.0, 0.0, 1.0, 1.0));
    assert!(same_rotation(&body_pose(&m, "link2").rotation, &half_turn));
}
