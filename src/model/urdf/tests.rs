use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::parse;
use crate::diagnostic::Diagnostic;
use crate::model::{GeomShape, Joint, JointKind, ModelError, ModelFormat, RobotModel};

const FILE: &str = "robot.urdf";

fn parse_str(text: &str) -> Result<RobotModel, ModelError> {
    parse(Path::new(FILE), text)
}

/// `inner` inside a `<robot>`.
fn robot(inner: &str) -> String {
    format!("<robot name=\"r\">\n{inner}\n</robot>\n")
}

fn ok(inner: &str) -> RobotModel {
    let text = robot(inner);
    parse_str(&text).unwrap_or_else(|e| panic!("{e}\n--- in:\n{text}"))
}

fn err(inner: &str) -> Diagnostic {
    match parse_str(&robot(inner)) {
        Ok(_) => panic!("accepted:\n{inner}"),
        Err(e) => e.diagnostic().clone(),
    }
}

/// 1-based line of the first line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> u32 {
    let index = text.lines().position(|l| l.contains(needle));
    u32::try_from(index.expect("needle in text") + 1).expect("small file")
}

/// Links `base` and `l1` joined by `joint`.
fn one_joint(joint: &str) -> String {
    format!("<link name=\"base\"/>\n<link name=\"l1\"/>\n{joint}")
}

fn joint_of(model: &RobotModel, body: &str) -> Joint {
    let index = model.body_index(body).expect("body exists");
    let joints = &model.bodies[index].joints;
    assert_eq!(joints.len(), 1, "one joint on {body}");
    joints[0].clone()
}

fn revolute(extra: &str) -> String {
    one_joint(&format!(
        r#"<joint name="j" type="revolute"><parent link="base"/><child link="l1"/>{extra}</joint>"#
    ))
}

const LIMIT: &str = r#"<limit lower="-1" upper="2" effort="30" velocity="4"/>"#;

// ---- tree and order ----

#[test]
fn bodies_are_links_depth_first_from_the_root() {
    // Declared out of order: the root `a` is not first, and `c` is declared before its parent.
    let model = ok(r#"
        <link name="c"/><link name="a"/><link name="b"/><link name="d"/>
        <joint name="a_d" type="fixed"><parent link="a"/><child link="d"/></joint>
        <joint name="b_c" type="fixed"><parent link="b"/><child link="c"/></joint>
        <joint name="a_b" type="fixed"><parent link="a"/><child link="b"/></joint>"#);
    let names: Vec<&str> = model.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["a", "d", "b", "c"]);
    let parents: Vec<Option<usize>> = model.bodies.iter().map(|b| b.parent).collect();
    assert_eq!(parents, [None, Some(0), Some(0), Some(2)]);
    assert_eq!(model.name, "r");
    assert_eq!(model.format, ModelFormat::Urdf);
    assert_eq!(model.source, PathBuf::from(FILE));
    assert!(model.keyframes.is_empty());
    assert!(model.bodies.iter().all(|b| b.sites.is_empty()));
}

#[test]
fn a_lone_link_is_the_root() {
    let model = ok(r#"<link name="only"/>"#);
    assert_eq!(model.bodies.len(), 1);
    assert!(model.bodies[0].parent.is_none());
    assert!(model.bodies[0].joints.is_empty());
    assert_eq!(
        model.bodies[0].parent_from_body,
        nalgebra::Isometry3::identity()
    );
}

#[test]
fn duplicate_link_names_are_an_error() {
    let text = robot(
        r#"<link name="a"/>
<link name="a"/>"#,
    );
    let e = parse_str(&text)
        .expect_err("duplicate")
        .diagnostic()
        .clone();
    assert_eq!(e.file, PathBuf::from(FILE));
    assert_eq!(e.context.as_deref(), Some("link 'a'"));
    assert_eq!(e.position, Some((3, 1)));
    assert!(e.message.contains("second link named 'a'"), "{e}");
    assert!(e.hint.is_some());
}

#[test]
fn duplicate_joint_names_are_an_error() {
    let e = err(r#"<link name="a"/><link name="b"/><link name="c"/>
        <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
        <joint name="j" type="fixed"><parent link="b"/><child link="c"/></joint>"#);
    assert_eq!(e.context.as_deref(), Some("joint 'j'"));
    assert!(e.message.contains("second joint named 'j'"), "{e}");
    assert_eq!(e.position.map(|p| p.0), Some(4));
}

#[test]
fn a_missing_parent_or_child_link_is_an_error() {
    let e = err(&one_joint(
        r#"<joint name="j" type="fixed"><parent link="nope"/><child link="l1"/></joint>"#,
    ));
    assert!(
        e.message.contains("parent link 'nope' does not exist"),
        "{e}"
    );
    assert_eq!(e.context.as_deref(), Some("joint 'j'"));
    assert!(e.position.is_some());
    let e = err(&one_joint(
        r#"<joint name="j" type="fixed"><parent link="base"/><child link="gone"/></joint>"#,
    ));
    assert!(
        e.message.contains("child link 'gone' does not exist"),
        "{e}"
    );
}

#[test]
fn several_roots_are_an_error_listing_them() {
    let e = err(r#"<link name="a"/>
<link name="b"/>
<link name="c"/>
<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>"#);
    assert!(e.message.contains("several root links"), "{e}");
    assert!(
        e.message.contains("'a' (line 2)") && e.message.contains("'c' (line 4)"),
        "{e}"
    );
    assert_eq!(e.context.as_deref(), Some("link 'c'"));
    assert!(e.hint.is_some());
}

#[test]
fn no_root_is_a_cycle_error() {
    let e = err(r#"<link name="a"/><link name="b"/>
        <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
        <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>"#);
    assert!(e.message.contains("cycle"), "{e}");
    assert!(
        e.message.contains("'ab'") && e.message.contains("'ba'"),
        "{e}"
    );
    assert!(e.position.is_some() && e.context.is_some() && e.hint.is_some());
}

#[test]
fn a_cycle_beside_a_root_is_an_error() {
    // `root` is the unique root, but b and c hang on a loop it does not reach.
    let e = err(r#"<link name="root"/><link name="b"/><link name="c"/>
        <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
        <joint name="cb" type="fixed"><parent link="c"/><child link="b"/></joint>"#);
    assert!(e.message.contains("cycle"), "{e}");
    assert!(
        e.message.contains("'bc'") && e.message.contains("'cb'"),
        "{e}"
    );
}

#[test]
fn a_link_with_two_parent_joints_is_an_error() {
    let e = err(r#"<link name="a"/><link name="b"/><link name="c"/>
        <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
        <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint>
        <joint name="cb" type="fixed"><parent link="c"/><child link="b"/></joint>"#);
    assert!(e.message.contains("two parent joints"), "{e}");
    assert!(e.message.contains("'ab'"), "{e}");
    assert_eq!(e.context.as_deref(), Some("joint 'cb'"));
    assert_eq!(e.position.map(|p| p.0), Some(5));
}

#[test]
fn a_joint_from_a_link_to_itself_is_an_error() {
    let e = err(r#"<link name="a"/>
        <joint name="aa" type="fixed"><parent link="a"/><child link="a"/></joint>"#);
    assert!(e.message.contains("to itself"), "{e}");
}

#[test]
fn a_robot_without_links_is_an_error() {
    let e = parse_str("<robot name=\"empty\"/>")
        .expect_err("no links")
        .diagnostic()
        .clone();
    assert!(e.message.contains("no links"), "{e}");
}

// ---- joints ----

#[test]
fn joint_origin_is_the_body_pose_with_rpy_as_z_y_x() {
    let model = ok(&revolute(&format!(
        r#"<origin xyz="1 2 3" rpy="0.3 -0.5 1.1"/>{LIMIT}"#
    )));
    let pose = model.bodies[1].parent_from_body;
    assert!((pose.translation.vector - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-12);
    let expected = Rotation3::from_axis_angle(&Vector3::z_axis(), 1.1)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), -0.5)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), 0.3);
    let actual = pose.rotation.to_rotation_matrix();
    assert!((actual.matrix() - expected.matrix()).norm() < 1e-12);
}

#[test]
fn quat_xyzw_sets_the_rotation_in_urdf_1_1() {
    let half = (FRAC_PI_2 / 2.0).sin();
    let text = format!(
        r#"<robot name="r" version="1.1"><link name="base"/><link name="l1"/>
        <joint name="j" type="fixed"><origin quat_xyzw="0 0 {half} {half}"/>
        <parent link="base"/><child link="l1"/></joint></robot>"#
    );
    let model = parse_str(&text).expect("parses");
    let rotation = model.bodies[1].parent_from_body.rotation;
    let expected = Rotation3::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2);
    assert!((rotation.to_rotation_matrix().matrix() - expected.matrix()).norm() < 1e-9);
}

#[test]
fn revolute_joint_reads_axis_limits_effort_velocity_damping() {
    let model = ok(&revolute(&format!(
        r#"<axis xyz="0 0 2"/>{LIMIT}<dynamics damping="0.7" friction="0.1"/>"#
    )));
    let j = joint_of(&model, "l1");
    assert_eq!(j.name, "j");
    assert_eq!(j.kind, JointKind::Revolute);
    assert_eq!(j.axis.into_inner(), Vector3::z());
    assert_eq!(j.anchor, Vector3::zeros());
    assert_eq!(j.reference, 0.0);
    assert_eq!(j.limits, Some([-1.0, 2.0]));
    assert_eq!(j.effort, Some(30.0));
    assert_eq!(j.velocity, Some(4.0));
    assert_eq!(j.damping, 0.7);
    assert_eq!(j.armature, 0.0);
    assert_eq!(j.mimic, None);
}

#[test]
fn axis_defaults_to_x_and_is_normalised() {
    let j = joint_of(&ok(&revolute(LIMIT)), "l1");
    assert_eq!(j.axis.into_inner(), Vector3::x());
    let j = joint_of(
        &ok(&revolute(&format!(r#"<axis xyz="3 4 0"/>{LIMIT}"#))),
        "l1",
    );
    assert!((j.axis.into_inner() - Vector3::new(0.6, 0.8, 0.0)).norm() < 1e-15);
}

#[test]
fn a_zero_axis_is_an_error() {
    let e = err(&revolute(&format!(r#"<axis xyz="0 0 0"/>{LIMIT}"#)));
    assert!(e.message.contains("zero length"), "{e}");
    assert_eq!(e.context.as_deref(), Some("joint 'j'"));
    assert_eq!(e.position.map(|p| p.0), Some(4));
}

#[test]
fn revolute_and_prismatic_joints_need_a_limit_element() {
    let e = err(&revolute(r#"<axis xyz="0 0 1"/>"#));
    assert!(e.message.contains("revolute joint without <limit>"), "{e}");
    assert_eq!(e.context.as_deref(), Some("joint 'j'"));
    assert_eq!(e.position, Some((4, 1)));
    assert!(e.hint.as_deref().is_some_and(|h| h.contains("continuous")));
    let e = err(&one_joint(
        r#"<joint name="p" type="prismatic"><parent link="base"/><child link="l1"/></joint>"#,
    ));
    assert!(e.message.contains("prismatic joint without <limit>"), "{e}");
}

#[test]
fn a_limit_without_lower_and_upper_is_zero_before_urdf_1_2_and_none_after() {
    let limit = r#"<limit effort="5" velocity="1"/>"#;
    assert_eq!(
        joint_of(&ok(&revolute(limit)), "l1").limits,
        Some([0.0, 0.0])
    );
    let text = format!(
        "<robot name=\"r\" version=\"1.2\">{}</robot>",
        revolute(limit)
    );
    let model = parse_str(&text).expect("parses");
    assert_eq!(joint_of(&model, "l1").limits, None);
}

#[test]
fn lower_above_upper_is_an_error() {
    let e = err(&revolute(
        r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#,
    ));
    assert!(e.message.contains("above the upper"), "{e}");
}

#[test]
fn continuous_joint_is_an_unlimited_revolute() {
    let model = ok(&one_joint(
        r#"<joint name="c" type="continuous"><parent link="base"/><child link="l1"/>
        <limit lower="-1" upper="1" effort="2" velocity="3"/></joint>"#,
    ));
    let j = joint_of(&model, "l1");
    assert_eq!(j.kind, JointKind::Revolute);
    assert_eq!(j.limits, None);
    assert_eq!((j.effort, j.velocity), (Some(2.0), Some(3.0)));
    // Without <limit> a continuous joint is fine, and has no effort or velocity bound.
    let model = ok(&one_joint(
        r#"<joint name="c" type="continuous"><parent link="base"/><child link="l1"/></joint>"#,
    ));
    let j = joint_of(&model, "l1");
    assert_eq!((j.limits, j.effort, j.velocity), (None, None, None));
}

#[test]
fn prismatic_joint_has_limits() {
    let model = ok(&one_joint(
        r#"<joint name="p" type="prismatic"><parent link="base"/><child link="l1"/>
        <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="100" velocity="0.2"/></joint>"#,
    ));
    let j = joint_of(&model, "l1");
    assert_eq!(j.kind, JointKind::Prismatic);
    assert_eq!(j.axis.into_inner(), Vector3::y());
    assert_eq!(j.limits, Some([0.0, 0.04]));
}

#[test]
fn zero_effort_and_velocity_mean_none() {
    let j = joint_of(
        &ok(&revolute(
            r#"<limit lower="-1" upper="1" effort="0" velocity="0"/>"#,
        )),
        "l1",
    );
    assert_eq!((j.effort, j.velocity), (None, None));
}

#[test]
fn fixed_joint_welds_its_child() {
    let model = ok(&one_joint(
        r#"<joint name="f" type="fixed"><origin xyz="0 0 1"/><parent link="base"/><child link="l1"/></joint>"#,
    ));
    let body = &model.bodies[1];
    assert!(body.joints.is_empty());
    assert_eq!(body.parent, Some(0));
    assert_eq!(body.parent_from_body.translation.vector, Vector3::z());
}

#[test]
fn floating_planar_and_spherical_joints_map_to_free_and_ball() {
    for (urdf_type, kind) in [
        ("floating", JointKind::Free),
        ("planar", JointKind::Ball),
        ("spherical", JointKind::Ball),
    ] {
        let model = ok(&one_joint(&format!(
            r#"<joint name="x" type="{urdf_type}"><parent link="base"/><child link="l1"/></joint>"#
        )));
        let j = joint_of(&model, "l1");
        assert_eq!(j.kind, kind, "{urdf_type}");
        assert_eq!(j.limits, None);
    }
}

#[test]
fn mimic_names_the_mimicked_joint() {
    let model = ok(&format!(
        r#"<link name="base"/><link name="l1"/><link name="l2"/>
        <joint name="a" type="prismatic"><parent link="base"/><child link="l1"/>{LIMIT}</joint>
        <joint name="b" type="prismatic"><parent link="base"/><child link="l2"/>{LIMIT}
          <mimic joint="a" multiplier="1" offset="0"/></joint>"#
    ));
    assert_eq!(joint_of(&model, "l1").mimic, None);
    assert_eq!(joint_of(&model, "l2").mimic.as_deref(), Some("a"));
}

#[test]
fn joints_inside_transmission_and_ros2_control_are_not_joints() {
    let model = ok(&format!(
        r#"{}
        <transmission name="t"><type>SimpleTransmission</type>
          <joint name="j"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
          <joint name="ghost"/>
          <actuator name="m"><mechanicalReduction>1</mechanicalReduction></actuator>
        </transmission>
        <ros2_control name="rc" type="system">
          <joint name="j"><command_interface name="position"/></joint>
        </ros2_control>"#,
        revolute(LIMIT)
    ));
    assert_eq!(model.bodies.len(), 2);
    assert_eq!(
        model.bodies.iter().map(|b| b.joints.len()).sum::<usize>(),
        1
    );
}

#[test]
fn lines_of_links_and_joints_are_recorded() {
    let text = robot(&revolute(LIMIT));
    let model = parse_str(&text).expect("parses");
    assert_eq!(model.bodies[0].line, Some(line_of(&text, "name=\"base\"")));
    assert_eq!(model.bodies[1].line, Some(line_of(&text, "name=\"l1\"")));
    assert_eq!(joint_of(&model, "l1").line, Some(line_of(&text, "<joint")));
}

// ---- inertial and geometry ----

#[test]
fn inertial_reads_frame_mass_and_symmetric_inertia() {
    let model = ok(r#"<link name="a">
        <inertial><origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/><mass value="2.5"/>
          <inertia ixx="1" ixy="0.1" ixz="0.2" iyy="2" iyz="0.3" izz="3"/></inertial>
        </link>"#);
    let inertial = model.bodies[0].inertial.as_ref().expect("inertial");
    assert_eq!(inertial.mass, 2.5);
    assert_eq!(
        inertial.inertia,
        Matrix3::new(1.0, 0.1, 0.2, 0.1, 2.0, 0.3, 0.2, 0.3, 3.0)
    );
    assert!((inertial.frame.translation.vector - Vector3::new(0.1, 0.0, 0.0)).norm() < 1e-15);
    assert!((inertial.frame.rotation.angle() - FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn a_link_without_inertial_has_none() {
    assert!(ok(r#"<link name="a"/>"#).bodies[0].inertial.is_none());
}

#[test]
fn visual_and_collision_shapes_are_read_with_half_sizes() {
    let text = robot(
        r#"<link name="a">
<visual name="v"><origin xyz="0 0 1"/><geometry><box size="1 2 3"/></geometry>
  <material name="red"><color rgba="1 0 0 1"/></material></visual>
<visual><geometry><mesh filename="package://arm/meshes/a.stl"/></geometry></visual>
<collision><geometry><cylinder radius="0.1" length="0.4"/></geometry></collision>
<collision><geometry><capsule radius="0.2" length="0.6"/></geometry></collision>
<collision><geometry><sphere radius="0.3"/></geometry></collision>
<collision><geometry><mesh filename="meshes/b.obj" scale="2 2 2"/></geometry></collision>
</link>"#,
    );
    let model = parse_str(&text).expect("parses");
    let geoms = &model.bodies[0].geoms;
    let shapes: Vec<&GeomShape> = geoms.iter().map(|g| &g.shape).collect();
    assert_eq!(
        shapes,
        [
            &GeomShape::Box {
                half_extents: Vector3::new(0.5, 1.0, 1.5)
            },
            &GeomShape::Mesh {
                file: Some(PathBuf::from("package://arm/meshes/a.stl")),
                scale: Vector3::repeat(1.0)
            },
            &GeomShape::Cylinder {
                radius: 0.1,
                half_length: 0.2
            },
            &GeomShape::Capsule {
                radius: 0.2,
                half_length: 0.3
            },
            &GeomShape::Sphere { radius: 0.3 },
            &GeomShape::Mesh {
                file: Some(PathBuf::from("meshes/b.obj")),
                scale: Vector3::repeat(2.0)
            },
        ]
    );
    let collision: Vec<bool> = geoms.iter().map(|g| g.collision).collect();
    assert_eq!(collision, [false, false, true, true, true, true]);
    assert_eq!(geoms[0].name.as_deref(), Some("v"));
    assert_eq!(geoms[0].frame.translation.vector, Vector3::z());
    assert_eq!(geoms[0].line, Some(line_of(&text, "<visual name")));
    assert_eq!(geoms[5].line, Some(line_of(&text, "b.obj")));
}

#[test]
fn materials_and_unknown_link_children_do_not_matter() {
    // urdf-rs alone rejects a <texture/> without filename; such files exist (iCub, Romeo).
    let model = ok(
        r#"<material name="m"><texture/><color rgba="1 1 1 1"/></material>
        <link name="a">
          <visual><geometry><sphere radius="1"/></geometry>
            <material name="m"><texture/></material></visual>
          <collision_checking><capsule name="c"/></collision_checking>
        </link>"#,
    );
    assert_eq!(model.bodies[0].geoms.len(), 1);
}

// ---- bad input ----

#[test]
fn an_empty_file_is_an_error() {
    for text in ["", "  \n"] {
        let e = parse_str(text).expect_err("empty").diagnostic().clone();
        assert!(e.message.contains("empty"), "{e}");
        assert_eq!(e.file, PathBuf::from(FILE));
    }
}

#[test]
fn truncated_xml_is_an_error() {
    let e = parse_str("<robot name=\"r\">\n  <link name=\"a\">\n")
        .expect_err("truncated")
        .diagnostic()
        .clone();
    assert!(e.message.contains("ends inside an XML element"), "{e}");
    assert_eq!(e.position, Some((3, 1)));
    assert!(e.hint.as_deref().is_some_and(|h| h.contains("truncated")));
}

#[test]
fn malformed_xml_is_an_error_at_its_position() {
    let e = parse_str("<robot name=\"r\">\n  <link name=\"a\"></joint>\n</robot>")
        .expect_err("bad")
        .diagnostic()
        .clone();
    assert!(e.message.contains("not well-formed XML"), "{e}");
    assert_eq!(e.position.map(|p| p.0), Some(2));
}

#[test]
fn a_non_robot_root_is_an_error() {
    let e = parse_str("<mujoco model=\"m\"/>")
        .expect_err("mjcf")
        .diagnostic()
        .clone();
    assert!(e.message.contains("not <robot>"), "{e}");
}

#[test]
fn a_non_numeric_attribute_is_an_error_at_the_attribute() {
    let text = robot(&revolute(
        r#"<limit lower="-1" upper="one" effort="1" velocity="1"/>"#,
    ));
    let e = parse_str(&text)
        .expect_err("non-numeric")
        .diagnostic()
        .clone();
    assert!(
        e.message.contains("`upper`") && e.message.contains("\"one\""),
        "{e}"
    );
    assert_eq!(e.context.as_deref(), Some("joint 'j'"));
    let line = line_of(&text, "upper=");
    let column = text
        .lines()
        .nth(line as usize - 1)
        .and_then(|l| l.find("upper="));
    assert_eq!(e.position, Some((line, column.expect("upper") as u32 + 1)));
}

#[test]
fn a_number_list_with_a_bad_entry_is_an_error() {
    // urdf-rs would silently read "1 x 2 3" as [1, 2, 3].
    let e = err(&revolute(&format!(r#"<origin xyz="1 x 2 3"/>{LIMIT}"#)));
    assert!(
        e.message.contains("`xyz`") && e.message.contains("3 finite numbers"),
        "{e}"
    );
    let e = err(&revolute(&format!(r#"<origin xyz="1 2"/>{LIMIT}"#)));
    assert!(e.message.contains("3 finite numbers"), "{e}");
}

#[test]
fn nan_and_infinity_are_errors_except_in_limits() {
    let e = err(r#"<link name="a"><inertial><mass value="NaN"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#);
    assert!(
        e.message.contains("`value`") && e.message.contains("NaN"),
        "{e}"
    );
    assert_eq!(e.context.as_deref(), Some("link 'a'"));
    let e = err(&revolute(
        r#"<limit lower="nan" upper="1" effort="1" velocity="1"/>"#,
    ));
    assert!(e.message.contains("`lower`"), "{e}");
    let e = err(&revolute(&format!(r#"<origin xyz="inf 0 0"/>{LIMIT}"#)));
    assert!(e.message.contains("`xyz`"), "{e}");
    let j = joint_of(
        &ok(&revolute(
            r#"<limit lower="-1" upper="1" effort="inf" velocity="1"/>"#,
        )),
        "l1",
    );
    assert_eq!(j.effort, None);
}

#[test]
fn missing_required_attributes_and_elements_are_errors() {
    let e = err(r#"<link name="a"><inertial><mass/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#);
    assert!(e.message.contains("<mass> has no `value`"), "{e}");
    let e = err(&one_joint(
        r#"<joint name="j" type="fixed"><parent link="base"/></joint>"#,
    ));
    assert!(e.message.contains("<joint> has no <child>"), "{e}");
    assert_eq!(e.context.as_deref(), Some("joint 'j'"));
    let e = err(r#"<link name="a"><visual><geometry/></visual></link>"#);
    assert!(e.message.contains("no shape"), "{e}");
    let e = err(r#"<link/>"#);
    assert!(e.message.contains("no `name`"), "{e}");
    let e = err(&revolute(r#"<limit lower="-1" upper="1" effort="1"/>"#));
    assert!(e.message.contains("no `velocity`"), "{e}");
}

#[test]
fn an_unknown_joint_type_is_an_error() {
    let e = err(&one_joint(
        r#"<joint name="j" type="hinge"><parent link="base"/><child link="l1"/></joint>"#,
    ));
    assert!(e.message.contains("unknown joint type \"hinge\""), "{e}");
    assert!(e.hint.as_deref().is_some_and(|h| h.contains("continuous")));
}

// ---- files under tests/models/urdf ----

fn model_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/models/urdf")
        .join(name)
}

#[test]
fn two_link_arm_file_loads() {
    let model = crate::model::load(&model_file("two_link_arm.urdf")).expect("loads");
    assert_eq!(model.name, "two_link_arm");
    let names: Vec<&str> = model.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["base", "upper_arm", "forearm", "tool"]);
    let joints: Vec<&str> = model
        .bodies
        .iter()
        .flat_map(|b| &b.joints)
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(joints, ["shoulder", "elbow"]);
    assert_eq!(joint_of(&model, "upper_arm").damping, 0.1);
    assert_eq!(model.leaves(), [3]);
}

#[test]
fn truncated_file_is_an_error_naming_it() {
    let path = model_file("truncated.urdf");
    let e = crate::model::load(&path)
        .expect_err("truncated")
        .diagnostic()
        .clone();
    assert_eq!(e.file, path);
    assert!(e.to_string().starts_with(&path.display().to_string()));
}
