//! Body inertials against closed forms, and MuJoCo's rules for which source counts.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use super::*;
use crate::model::mjcf;

fn load(xml: &str) -> (RobotModel, Physics) {
    mjcf::parse_with_physics(Path::new("/robots/test.xml"), xml).unwrap_or_else(|e| panic!("{e}"))
}

/// The inertial of body `name` in a model whose worldbody is `bodies`, under `head`.
fn inertial_of(head: &str, bodies: &str, name: &str) -> Result<Option<Inertial>, ModelError> {
    let (model, physics) = load(&format!(
        "<mujoco>{head}<worldbody>{bodies}</worldbody></mujoco>"
    ));
    let index = model.body_index(name).expect("body");
    body_inertial(&model, &physics, index)
}

fn inertial(head: &str, bodies: &str) -> Inertial {
    inertial_of(head, bodies, "b")
        .unwrap_or_else(|e| panic!("{e}"))
        .expect("a mass")
}

/// The inertia about the centre of mass in the body frame.
fn body_inertia(i: &Inertial) -> Matrix3<f64> {
    let r = i.frame.rotation.to_rotation_matrix().into_inner();
    r * i.inertia * r.transpose()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

fn assert_diag(i: &Inertial, d: [f64; 3]) {
    let m = body_inertia(i);
    for k in 0..3 {
        assert!(
            close(m[(k, k)], d[k]),
            "moment {k}: {} vs {}",
            m[(k, k)],
            d[k]
        );
    }
    assert!((m - Matrix3::from_diagonal(&m.diagonal())).abs().max() < 1e-15 * m.abs().max());
}

#[test]
fn solid_primitives_have_their_closed_forms() {
    let r = 0.1;
    let i = inertial(
        "",
        r#"<body name="b"><geom type="sphere" size="0.1"/></body>"#,
    );
    let m = 1000.0 * 4.0 / 3.0 * PI * r * r * r;
    assert!(close(i.mass, m));
    assert_diag(&i, [0.4 * m * r * r; 3]);

    let i = inertial(
        "",
        r#"<body name="b"><geom type="box" size="0.1 0.2 0.3" density="500"/></body>"#,
    );
    let m = 500.0 * 0.2 * 0.4 * 0.6;
    assert!(close(i.mass, m));
    let (a, b, c) = (0.2f64, 0.4f64, 0.6f64); // full sides
    assert_diag(
        &i,
        [
            m * (b * b + c * c) / 12.0,
            m * (a * a + c * c) / 12.0,
            m * (a * a + b * b) / 12.0,
        ],
    );

    let i = inertial(
        "",
        r#"<body name="b"><geom type="cylinder" size="0.05 0.2" mass="3"/></body>"#,
    );
    let (r, l) = (0.05, 0.4);
    assert_diag(
        &i,
        [
            3.0 * (3.0 * r * r + l * l) / 12.0,
            3.0 * (3.0 * r * r + l * l) / 12.0,
            1.5 * r * r,
        ],
    );

    let i = inertial(
        "",
        r#"<body name="b"><geom type="ellipsoid" size="0.1 0.2 0.3" mass="2"/></body>"#,
    );
    assert_diag(
        &i,
        [
            2.0 * (0.04 + 0.09) / 5.0,
            2.0 * (0.01 + 0.09) / 5.0,
            2.0 * (0.01 + 0.04) / 5.0,
        ],
    );
}

#[test]
fn a_capsule_is_a_cylinder_and_two_offset_hemispheres() {
    let (r, h, rho) = (0.05f64, 0.3f64, 1000.0);
    let i = inertial(
        "",
        r#"<body name="b"><geom type="capsule" size="0.05 0.15"/></body>"#,
    );
    let cyl = rho * PI * r * r * h;
    let sph = rho * 4.0 / 3.0 * PI * r * r * r;
    assert!(close(i.mass, cyl + sph));
    // Each hemisphere (mass sph/2) has its centre 3r/8 beyond the cylinder's end; its own
    // transverse moment about that centre is (2/5 − 9/64) (sph/2) r².
    let hemi = sph / 2.0;
    let offset = h / 2.0 + 3.0 * r / 8.0;
    let transverse = cyl * (3.0 * r * r + h * h) / 12.0
        + 2.0 * ((0.4 - 9.0 / 64.0) * hemi * r * r + hemi * offset * offset);
    let axial = cyl * r * r / 2.0 + 0.4 * sph * r * r;
    assert_diag(&i, [transverse, transverse, axial]);
}

#[test]
fn shells_spread_the_mass_on_the_surface() {
    let i = inertial(
        "",
        r#"<body name="b"><geom type="sphere" size="0.2" mass="1" shellinertia="true"/></body>"#,
    );
    assert_diag(&i, [2.0 / 3.0 * 0.04; 3]);
    // A thin-walled tube of mass 1: the side weighs 2πrh / (2πrh + 2πr²).
    let i = inertial(
        "",
        r#"<body name="b"><geom type="cylinder" size="0.1 0.5" density="2" shellinertia="true"/></body>"#,
    );
    let area = 2.0 * PI * 0.1 * 1.0 + 2.0 * PI * 0.01;
    assert!(close(i.mass, 2.0 * area));
}

#[test]
fn several_geoms_combine_about_their_common_centre() {
    let i = inertial(
        "",
        r#"<body name="b">
             <geom type="sphere" size="0.1" mass="1" pos="0.3 0 0"/>
             <geom type="sphere" size="0.1" mass="3" pos="-0.1 0 0"/>
           </body>"#,
    );
    assert!(close(i.mass, 4.0));
    assert!((i.frame.translation.vector - Vector3::new(0.0, 0.0, 0.0)).norm() < 1e-15);
    let own = 0.4 * 0.01;
    // Parallel axis about the common centre: 1·0.3² + 3·0.1² about y and z.
    let shift = 0.09 + 0.03;
    assert_diag(&i, [4.0 * own, 4.0 * own + shift, 4.0 * own + shift]);
}

#[test]
fn fromto_and_frames_place_and_turn_the_geom() {
    // A capsule along x from fromto: its long axis moment lies along the body's x.
    let i = inertial(
        "",
        r#"<body name="b"><frame pos="0 0 1"><geom type="capsule" size="0.02" fromto="0 0 0 0.4 0 0" mass="1"/></frame></body>"#,
    );
    assert!((i.frame.translation.vector - Vector3::new(0.2, 0.0, 1.0)).norm() < 1e-15);
    let m = body_inertia(&i);
    assert!(m[(0, 0)] < m[(1, 1)] && close(m[(1, 1)], m[(2, 2)]), "{m}");
}

#[test]
fn which_source_counts_follows_inertiafromgeom() {
    let bodies = r#"<body name="b"><inertial mass="7" diaginertia="1 1 1"/><geom type="sphere" size="0.1" mass="2"/></body>
                    <body name="c"><geom type="sphere" size="0.1" mass="2"/></body>
                    <body name="e"><inertial mass="5" diaginertia="1 1 1"/><geom type="sphere" size="0.1" mass="0"/></body>"#;
    let mass = |head: &str, name: &str| {
        inertial_of(head, bodies, name)
            .unwrap()
            .map_or(0.0, |i| i.mass)
    };
    // auto (the default): <inertial> where there is one, else the geoms.
    assert_eq!((mass("", "b"), mass("", "c")), (7.0, 2.0));
    let t = r#"<compiler inertiafromgeom="true"/>"#;
    // true: the geoms win, unless none of them weighs.
    assert_eq!((mass(t, "b"), mass(t, "c"), mass(t, "e")), (2.0, 2.0, 5.0));
    let f = r#"<compiler inertiafromgeom="false"/>"#;
    assert_eq!((mass(f, "b"), mass(f, "c")), (7.0, 0.0));
}

#[test]
fn geoms_outside_the_group_range_or_without_density_weigh_nothing() {
    let bodies = r#"<body name="b">
        <geom type="sphere" size="0.1" mass="1"/>
        <geom type="sphere" size="0.1" mass="5" group="3"/>
        <geom type="sphere" size="0.1" density="0"/>
        <geom type="plane" size="1 1 1" mass="9"/>
      </body>"#;
    assert_eq!(inertial("", bodies).mass, 6.0);
    let range = r#"<compiler inertiagrouprange="0 2"/>"#;
    assert_eq!(inertial(range, bodies).mass, 1.0);
    // A class can set the density, and childclass applies it to the geoms inside.
    let classes = r#"<default><default class="light"><geom density="10"/></default></default>"#;
    let i = inertial(
        classes,
        r#"<body name="b" childclass="light"><geom type="box" size="0.5 0.5 0.5"/></body>"#,
    );
    assert!(close(i.mass, 10.0));
}

#[test]
fn bounds_raise_mass_and_moments_and_balance_fixes_the_triangle_inequality() {
    let head = r#"<compiler boundmass="0.5" boundinertia="0.01"/>"#;
    let i = inertial(
        head,
        r#"<body name="b"><inertial mass="0.1" diaginertia="0.1 0.1 0.001"/></body>"#,
    );
    assert_eq!(i.mass, 0.5);
    assert_diag(&i, [0.1, 0.1, 0.01]);
    // A massless body gets the bounds too, at its own frame.
    let i = inertial(head, r#"<body name="b"/>"#);
    assert_eq!(i.mass, 0.5);
    assert_diag(&i, [0.01; 3]);

    let bad = r#"<body name="b"><inertial mass="1" diaginertia="1 1 3"/></body>"#;
    let e = inertial_of("", bad, "b").unwrap_err();
    assert!(
        e.to_string().contains("A + B ≥ C") && e.to_string().contains("balanceinertia"),
        "{e}"
    );
    let i = inertial(r#"<compiler balanceinertia="true"/>"#, bad);
    assert_diag(&i, [5.0 / 3.0; 3]);
}

#[test]
fn settotalmass_scales_every_body() {
    let (model, physics) = load(
        r#"<mujoco><compiler settotalmass="10"/><worldbody>
             <body name="a"><geom type="sphere" size="0.1" mass="1"/></body>
             <body name="b"><inertial mass="4" diaginertia="1 1 1"/></body>
           </worldbody></mujoco>"#,
    );
    assert!(close(mass_scale(&model, &physics).unwrap(), 2.0));
    assert_eq!(mass_scale(&model, &Physics::default()).unwrap(), 1.0);
}

#[test]
fn a_missing_mesh_names_the_body_and_the_fix() {
    let e = inertial_of(
        "<asset><mesh name=\"m\" file=\"no/such.stl\"/></asset>",
        r#"<body name="b"><geom name="shell" type="mesh" mesh="m"/></body>"#,
        "b",
    )
    .unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("body 'b'") && text.contains("'shell'") && text.contains("such.stl"),
        "{text}"
    );
    assert!(
        text.contains("does not exist") && text.contains("<inertial>"),
        "{text}"
    );
    // With an <inertial>, the mesh is not needed.
    let ok = inertial_of(
        "<asset><mesh name=\"m\" file=\"no/such.stl\"/></asset>",
        r#"<body name="b"><inertial mass="1" diaginertia="1 1 1"/><geom type="mesh" mesh="m"/></body>"#,
        "b",
    );
    assert_eq!(ok.unwrap().unwrap().mass, 1.0);
}

#[test]
fn option_gravity_and_flags() {
    let (_, p) = load("<mujoco><worldbody/></mujoco>");
    assert_eq!(p.gravity, Vector3::new(0.0, 0.0, -9.81));
    assert!(p.damping);
    let (_, p) = load(r#"<mujoco><option gravity="0 -1 0"/><worldbody/></mujoco>"#);
    assert_eq!(p.gravity, Vector3::new(0.0, -1.0, 0.0));
    let (_, p) = load(
        r#"<mujoco><option gravity="0 -1 0"><flag gravity="disable" damper="disable"/></option><worldbody/></mujoco>"#,
    );
    assert_eq!(p.gravity, Vector3::zeros());
    assert!(!p.damping);
}

#[test]
fn a_mesh_geom_weighs_its_volume() {
    let dir = env!("CARGO_MANIFEST_DIR");
    // cube.stl: a 0.1 m cube centred at the origin (ASCII STL, which trajopt reads too).
    let i = inertial(
        &format!(
            r#"<compiler meshdir="{dir}/tests/models/meshes"/><asset><mesh file="cube.stl"/></asset>"#
        ),
        r#"<body name="b"><geom type="mesh" mesh="cube" pos="0 0 0.3"/></body>"#,
    );
    assert!(
        close(i.mass, 1.0) || (i.mass - 1.0).abs() < 1e-6,
        "{}",
        i.mass
    );
    assert!((i.frame.translation.vector - Vector3::new(0.0, 0.0, 0.3)).norm() < 1e-8);
    let side = 0.1f32 as f64;
    let m = i.mass;
    let expected = m * 2.0 * side * side / 12.0;
    assert_diag_loose(&i, expected);
    // With `mass`, the density follows.
    let i = inertial(
        &format!(
            r#"<compiler meshdir="{dir}/tests/models/meshes"/><asset><mesh file="cube.stl"/></asset>"#
        ),
        r#"<body name="b"><geom type="mesh" mesh="cube" mass="3"/></body>"#,
    );
    assert_eq!(i.mass, 3.0);
}

fn assert_diag_loose(i: &Inertial, d: f64) {
    let m = body_inertia(i);
    for k in 0..3 {
        assert!(
            (m[(k, k)] - d).abs() < 1e-9 * d,
            "moment {k}: {} vs {d}",
            m[(k, k)]
        );
    }
}
