//! Every bad input, once, at the command line: exit code 2, nothing written, and the message the
//! user sees — file, line:column, key or element, what is wrong, the hint — pinned by a snapshot
//! in `tests/snapshots/<case>.txt` (see `tests/common/bad_input.rs`; re-bless deliberate changes
//! with `TRAJOPT_BLESS=1 cargo test --release --test bad_inputs`).
//!
//! Problem cases edit the reference problem `problems/fr3v2_pick_place.toml` in one place.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

mod common;

use common::bad_input::{BadInput, CASE_FILE};
use common::{edited_reference, reference_text, repo};

/// One `#[test]` per case, named by the case, whose snapshot has the same name.
macro_rules! cases {
    ($($(#[$doc:meta])* $name:ident: $case:expr;)*) => {
        $(
            $(#[$doc])*
            #[test]
            fn $name() {
                $case.check(stringify!($name));
            }
        )*
    };
}

/// The reference problem with one edit.
fn problem(nth: usize, from: &str, to: &str) -> BadInput {
    BadInput::problem(&edited_reference(nth, from, to))
}

/// The reference problem as it is, with `--set KEY=VALUE`.
fn set(key_value: &str) -> BadInput {
    BadInput::problem(&reference_text()).set(key_value)
}

/// The reference problem with its obstacle's keys replaced by `keys`.
fn obstacle(keys: &str) -> BadInput {
    problem(
        0,
        "center = [0.45, 0.0, 0.28]\nradius = 0.055\n",
        &format!("{keys}\n"),
    )
}

/// The reference problem with one waypoint only.
fn one_waypoint() -> BadInput {
    let text = reference_text();
    let first = text.find("[[waypoints]]").expect("waypoints");
    let second = first + 1 + text[first + 1..].find("[[waypoints]]").expect("a second");
    let windows = text.find("# Loose during transit").expect("windows");
    BadInput::problem(&format!("{}{}", &text[..second], &text[windows..]))
}

/// `trajopt check MODEL ARGS…`.
fn check(args: &[&str]) -> BadInput {
    BadInput::command(&[&["check"], args].concat())
}

/// `trajopt fk robots/fr3v2.xml ARGS…`.
fn fk(args: &[&str]) -> BadInput {
    BadInput::command(&[&["fk", "robots/fr3v2.xml"], args].concat())
}

// ---- the problem file: reading, syntax, keys and types ----
cases! {
    missing_problem_file: BadInput::command(&["solve", "problems/absent.toml", "-o", "out"]);
    toml_syntax_error: problem(0, "[grid]", "[grid");
    unknown_top_level_table: problem(0, "[floor]", "[flor]");
    unknown_key_with_a_near_miss: problem(2, "tolerance = 0.01", "toleranse = 0.01");
    unknown_scp_key: problem(0, "scan_points = 16", "scan_ponts = 16");
    string_for_a_number: problem(0, "radius = 0.055", "radius = \"big\"");
    string_for_a_per_joint_value: problem(0, "qd_max = 2.5 ", "qd_max = \"fast\" ");
    unknown_word_for_tau_max: problem(0, "tau_max = \"model\"", "tau_max = \"modle\"");
    negative_waypoint_index: problem(0, "from = 1 ", "from = -1 ");
    float_for_an_scp_integer: problem(0, "max_iterations = 200", "max_iterations = 1.5");
    missing_required_key: problem(1, "tolerance = 0.01\n", "");
    nan_number: problem(0, "radius = 0.055", "radius = nan");
    negative_infinity_in_an_array: problem(0, "0.45, 0.25, 0.06", "0.45, -inf, 0.06");
    infinite_scp_setting: problem(0, "lam_vc = 100.0", "lam_vc = inf");
    empty_name: problem(0, "name = \"fr3v2_pick_place\"", "name = \" \"");
}

// ---- the robot ----
cases! {
    missing_robot_model: BadInput::problem(&reference_text()).without_robots();
    robot_model_with_a_bad_joint: problem(
        0,
        "model = \"../robots/fr3v2.xml\"",
        "model = \"../tests/models/mjcf/bad/zero_axis.xml\"",
    );
    unknown_end_effector: problem(0, "ee = \"fr3v2_link8\"", "ee = \"flange\"");
    unknown_keyframe: problem(0, "ik_seed = \"home\"", "ik_seed = \"ready\"");
    ik_seed_with_too_few_values: problem(0, "ik_seed = \"home\"", "ik_seed = [0.0, 0.0, 0.0]");
    start_outside_the_limits: problem(
        0,
        "ik_seed = \"home\"",
        "start = [0.0, 0.0, 0.0, 0.0, 0.0, 1.5, 0.0]",
    );
    start_away_from_the_first_waypoint: problem(
        0,
        "ik_seed = \"home\"",
        "start = [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0]",
    );
    unknown_capsule_source: problem(0, "# the flange\n", "# the flange\ncapsules = \"mesh\"\n");
    model_capsules_and_file_capsules: problem(0, "# the flange\n", "# the flange\ncapsules = \"model\"\n");
}

// ---- limits ----
cases! {
    q_min_below_the_model_range: problem(0, "-1.7837", "-1.9");
    q_min_not_below_q_max: problem(0, "0.5445", "4.6");
    too_many_inertia_values: problem(0, "0.01]", "0.01, 0.01]");
    zero_inertia: problem(0, "0.02, 0.01]", "0.0, 0.01]");
    qd_max_missing_and_not_in_the_model: problem(0, "qd_max = 2.5 ", "");
    negative_qd_max_of_one_joint: problem(
        0,
        "qd_max = 2.5 ",
        "qd_max = [2.5, 2.5, 2.5, -2.5, 2.5, 2.5, 2.5] ",
    );
    zero_tau_max: problem(0, "tau_max = \"model\"", "tau_max = 0");
}

/// The reference problem with `[dynamics]` keys `keys` after `[limits]`, and its
/// `limits.inertia` line kept (`keep_inertia`) or removed.
fn dynamics(keys: &str, keep_inertia: bool) -> BadInput {
    let inertia = "inertia = [0.10, 0.08, 0.07, 0.06, 0.03, 0.02, 0.01]";
    let text = reference_text();
    let at = text.find(inertia).expect("limits.inertia");
    let end = at + text[at..].find('\n').expect("its line") + 1;
    let kept = if keep_inertia { &text[at..end] } else { "" };
    BadInput::problem(&format!(
        "{}{kept}\n[dynamics]\n{keys}\n{}",
        &text[..at],
        &text[end..]
    ))
}

// ---- dynamics ----
cases! {
    unknown_dynamics_model: dynamics("model = \"rigid\"", false);
    diagonal_without_inertia: problem(0, "inertia = [0.10, 0.08, 0.07, 0.06, 0.03, 0.02, 0.01]", "");
    rigid_body_with_inertia: dynamics("model = \"rigid_body\"", true);
    gravity_of_the_diagonal_model: dynamics("gravity = [0.0, 0.0, -9.81]", true);
    non_finite_gravity: dynamics("model = \"rigid_body\"\ngravity = [0.0, nan, -9.81]", false);
    negative_payload_mass: dynamics(
        "model = \"rigid_body\"\npayload = { mass = -1.0, com = [0.0, 0.0, 0.05] }",
        false,
    );
    unknown_payload_key: dynamics("model = \"rigid_body\"\npayload = { mass = 1.0, cog = [0.0, 0.0, 0.05] }", false);
}

// ---- grid, waypoints and orientation windows ----
cases! {
    too_few_waypoints: one_waypoint();
    negative_tolerance: problem(2, "tolerance = 0.01", "tolerance = -0.01");
    zero_quaternion: problem(
        0,
        "orientation_wxyz = [0.0, 1.0, 0.0, 0.0]",
        "orientation_wxyz = [0, 0, 0, 0]",
    );
    nodes_that_do_not_fit_the_waypoints: problem(0, "nodes_per_segment = 2", "nodes = 12");
    nodes_that_disagree_with_nodes_per_segment: problem(
        0,
        "nodes_per_segment = 2",
        "nodes_per_segment = 2\nnodes = 12",
    );
    zero_nodes_per_segment: problem(0, "nodes_per_segment = 2", "nodes_per_segment = 0");
    grid_without_nodes: problem(0, "nodes_per_segment = 2", "");
    window_past_the_last_waypoint: problem(0, "to = 5 ", "to = 6 ");
    window_ending_before_it_starts: problem(0, "to = 3 ", "to = 1 ");
    window_by_an_ambiguous_name: problem(0, "from = 1 ", "from = \"pre_grasp\" ");
    window_by_an_unknown_name: problem(0, "from = 1 ", "from = \"nowhere\" ");
    window_angle_of_zero: problem(0, "max_angle_deg = 60.0", "max_angle_deg = 0.0");
}

/// The reference problem with a `[workspace]` table of `keys` before its floor.
fn workspace(keys: &str) -> BadInput {
    problem(0, "[floor]", &format!("[workspace]\n{keys}\n\n[floor]"))
}

// ---- the workspace box ----
cases! {
    workspace_min_not_below_max: workspace("min = [0.2, -0.5, 0.0]\nmax = [0.8, 0.5, 0.0]");
    workspace_with_an_infinite_corner: workspace("min = [0.2, -0.5, 0.0]\nmax = [inf, 0.5, 1.0]");
    workspace_without_max: workspace("min = [0.2, -0.5, 0.0]");
    workspace_corner_of_two_values: workspace("min = [0.2, -0.5]\nmax = [0.8, 0.5, 1.0]");
}

// ---- obstacles, capsules, self-collision ----
cases! {
    zero_obstacle_radius: problem(0, "radius = 0.055", "radius = 0.0");
    obstacle_of_an_unknown_shape: obstacle("shape = \"cone\"\ncenter = [0.45, 0.0, 0.28]");
    obstacle_key_of_another_shape: problem(0, "radius = 0.055", "radius = 0.055\nhalf_extents = [5, 5, 5]");
    obstacle_key_with_a_near_miss: problem(0, "radius = 0.055", "raduis = 0.055");
    capsule_obstacle_without_radius: obstacle(
        "shape = \"capsule\"\nfrom = [0.45, 0.0, 0.2]\nto = [0.45, 0.0, 0.3]",
    );
    box_without_half_extents: obstacle("shape = \"box\"\ncenter = [0.45, 0.0, 0.28]");
    box_with_a_zero_half_extent: obstacle(
        "shape = \"box\"\ncenter = [0.45, 0.0, 0.28]\nhalf_extents = [0.1, 0.0, 0.1]",
    );
    cylinder_with_a_zero_length_axis: obstacle(
        "shape = \"cylinder\"\nfrom = [0.45, 0.0, 0.2]\nto = [0.45, 0.0, 0.2]\nradius = 0.05",
    );
    cylinder_with_a_centre: obstacle(
        "shape = \"cylinder\"\ncenter = [0.45, 0.0, 0.28]\nradius = 0.05",
    );
    cylinder_without_to: obstacle("shape = \"cylinder\"\nfrom = [0.45, 0.0, 0.2]\nradius = 0.05");
    half_space_with_a_zero_normal: obstacle(
        "shape = \"half_space\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 0.0]",
    );
    negative_obstacle_margin: problem(0, "radius = 0.055", "radius = 0.055\nmargin = -0.01");
    negative_collision_margin: problem(
        0,
        "name = \"fr3v2_pick_place\"\n",
        "name = \"fr3v2_pick_place\"\ncollision_margin = -0.01\n",
    );
    negative_capsule_radius: problem(0, "radius = 0.032", "radius = -0.032");
    unknown_keypoint: problem(0, "to = \"joint1\"", "to = \"joint9\"");
    self_collision_exclude_of_an_unknown_capsule: problem(
        0,
        "enabled = true",
        "exclude = [[\"link7\", \"elbow\"]]",
    );
}

// ---- time, output, solver settings ----
cases! {
    zero_time_max: problem(0, "max = 5.0", "max = 0.0");
    guess_above_time_max: problem(0, "guess = 5.0", "guess = 6.0");
    guess_outside_the_dilation_bounds: problem(0, "guess = 5.0", "guess = 1.0");
    dilation_bounds_reversed: problem(0, "dilation = [1.5, 15.0]", "dilation = [15.0, 1.5]");
    dilation_longer_than_time_max: problem(0, "dilation = [1.5, 15.0]", "dilation = [6.0, 15.0]");
    zero_sample_period: problem(0, "sample_period = 0.01", "sample_period = 0");
    scp_rho_out_of_order: problem(0, "rho = [0.0, 0.1, 0.9]", "rho = [0.0, 0.95, 0.9]");
    negative_scp_weight: problem(0, "lam_cost = 1.0", "lam_cost = -1.0");
    negative_scp_margin: problem(0, "screen_threshold = 0.05", "screen_threshold = -0.05");
    zero_scp_iterations: problem(0, "max_iterations = 200", "max_iterations = 0");
    too_few_scan_points: problem(0, "scan_points = 16", "scan_points = 1");
}

// ---- --set overrides and several problems ----
cases! {
    set_unknown_key: set("scp.lam_vcc=3");
    set_value_out_of_range: set("waypoints[2].tolerance=-1");
    set_index_past_the_end: set("waypoints[9].tolerance=0.1");
    set_word_for_a_number: set("obstacles.0.radius=big");
    set_key_of_another_shape: set("obstacles.0.half_extents=[5,5,5]");
    set_unknown_end_effector: set("robot.ee=flange");
    set_without_a_value: set("scp.lam_vc");
    set_malformed_key: set("0.x=1");
    set_below_a_number: set("obstacles.0.radius.x=1");
    two_problems_with_one_stem: BadInput::command(
        &["solve", CASE_FILE, "more/case.toml", "-o", "out"],
    )
    .file(CASE_FILE, &reference_text())
    .file("more/case.toml", &reference_text());
}

// ---- robot models (`check`) ----
cases! {
    check_missing_model: check(&["tests/models/no_such_robot.xml"]);
    check_empty_model: check(&["tests/models/mjcf/bad/empty.xml"]);
    check_truncated_mjcf: check(&["tests/models/mjcf/bad/truncated.xml"]);
    check_truncated_urdf: check(&["tests/models/urdf/truncated.urdf"]);
    check_unknown_default_class: check(&["tests/models/mjcf/bad/unknown_class.xml"]);
    check_nan_attribute: check(&["tests/models/mjcf/bad/nan_attribute.xml"]);
    check_non_numeric_attribute: check(&["tests/models/mjcf/bad/non_numeric.xml"]);
    check_zero_length_axis: check(&["tests/models/mjcf/bad/zero_axis.xml"]);
    check_ball_joint_on_the_chain: check(&["tests/models/mjcf/bad/ball_joint.xml", "--ee", "ee"]);
    check_duplicate_body_names: check(&["tests/models/mjcf/bad/duplicate_names.xml"]);
    check_urdf_cycle: check(&["tests/models/urdf/bad/cycle.urdf"]);
    check_urdf_joint_to_a_missing_link: check(&["tests/models/urdf/bad/missing_link.urdf"]);
    check_urdf_revolute_joint_without_limit: check(
        &["tests/models/urdf/bad/revolute_no_limit.urdf"],
    );
    check_unknown_end_effector: check(&["robots/fr3v2.xml", "--ee", "gripper"]);
    check_unknown_end_effector_of_a_branching_model: check(
        &["tests/models/mjcf/branching.xml", "--ee", "nowhere"],
    );
    check_several_leaves_without_an_end_effector: check(&["tests/models/mjcf/branching.xml"]);
}

/// A real model with several leaves (the Panda's fingers), read in place; skipped when
/// `../shared` is absent.
#[test]
fn check_menagerie_panda_without_an_end_effector() {
    let rel = "../shared/robots/menagerie/panda.xml";
    if !repo("").join(rel).is_file() {
        eprintln!("skipped: {rel} is absent");
        return;
    }
    BadInput::in_repo(&["check", rel]).check("check_menagerie_panda_without_an_end_effector");
}

// ---- joint values (`fk`) ----
cases! {
    fk_too_few_values: fk(&["--q", "0,0,0"]);
    fk_too_many_values: fk(&["--q", "0,0,0,0,0,0,0,0"]);
    fk_nan_value: fk(&["--q", "0,NaN,0,0,0,0,0"]);
    fk_infinite_value: fk(&["--q", "0,0,0,0,0,0,inf"]);
    fk_word_for_a_value: fk(&["--q", "0,0,zero,0,0,0,0"]);
    fk_q_file_with_a_bad_line: fk(&["--q-file", "q.txt"]).file(
        "q.txt",
        "0,0,0,0,0,0,0\n\n0,0,0,0,0,0,0\n0,0,x,0,0,0,0\n0,0,0,0,0,0,0\n",
    );
    fk_q_file_with_a_short_line: fk(&["--q-file", "q.txt"]).file("q.txt", "0,0,0,0,0,0,0\n0,0,0\n");
    fk_empty_q_file: fk(&["--q-file", "q.txt"]).file("q.txt", "\n\n");
    fk_missing_q_file: fk(&["--q-file", "no_such_q_file.txt"]);
    fk_without_q: fk(&[]);
    fk_with_q_and_q_file: fk(&["--q", "0,0,0,0,0,0,0", "--q-file", "q.txt"])
        .file("q.txt", "0,0,0,0,0,0,0\n");
    fk_on_a_bad_model: BadInput::command(&["fk", "tests/models/mjcf/bad/zero_axis.xml", "--q", "0,0"]);
    fk_unknown_end_effector: fk(&["--ee", "tcp", "--q", "0,0,0,0,0,0,0"]);
}

// ---- starting problems (`init`) ----
cases! {
    init_missing_model: BadInput::command(&["init", "robots/no_such_robot.xml"]);
    init_unknown_end_effector: BadInput::command(&["init", "robots/fr3v2.xml", "--ee", "tcp"]);
    init_over_an_existing_file: BadInput::command(&["init", "robots/ur5e.xml", "-o", "mine.toml"])
        .file("mine.toml", "# my problem\n");
    init_into_a_missing_folder: BadInput::command(&["init", "robots/ur5e.xml", "-o", "no_such_folder/p.toml"]);
    init_force_without_a_file: BadInput::command(&["init", "robots/ur5e.xml", "--force"]);
}

/// One reproducer per kind of TOML syntax or type error the mutation campaign met (each a
/// one-place edit of the reference problem): `(name, nth occurrence, from, to)`.
const TOML_KINDS: &[(&str, usize, &str, &str)] = &[
    (
        "duplicate_key",
        0,
        "tolerance = 0.01\n",
        "tolerance = 0.01\ntolerance = 0.02\n",
    ),
    ("duplicate_table", 0, "[grid]", "[robot]"),
    ("key_with_no_value", 0, "qd_max = 2.5", "qd_max"),
    ("invalid_unquoted_key", 0, "qd_max = 2.5", "qd%max = 2.5"),
    ("empty_unquoted_key", 0, "qd_max = 2.5", "= 2.5"),
    (
        "unquoted_string",
        0,
        "tau_max = \"model\"",
        "tau_max = model",
    ),
    (
        "unclosed_array",
        0,
        "position = [0.45, 0.0, 0.55]",
        "position = [0.45, 0.0, 0.55",
    ),
    ("unclosed_array_table", 0, "[[waypoints]]", "[[waypoints]"),
    ("unclosed_table", 0, "[grid]", "[grid"),
    (
        "comment_control_character",
        0,
        "# the flange",
        "# the \u{1}flange",
    ),
    (
        "text_after_a_value",
        0,
        "ee = \"fr3v2_link8\"",
        "ee = \"fr3v2_link8\" x",
    ),
    ("unclosed_string", 0, "name = \"home\"", "name = \"home"),
    ("invalid_float", 0, "qd_max = 2.5", "qd_max = 2.5.1"),
    ("invalid_fraction", 0, "qd_max = 2.5", "qd_max = 2."),
    ("invalid_exponent", 0, "qd_max = 2.5", "qd_max = 2.5e"),
    ("leading_zero", 0, "qd_max = 2.5", "qd_max = 02"),
    ("uppercase_radix", 0, "qd_max = 2.5", "qd_max = 0B1"),
    ("lone_carriage_return", 0, "# the flange", "# the\rflange"),
    (
        "missing_comma_in_array",
        0,
        "[0.45, 0.0, 0.55]",
        "[0.45 0.0, 0.55]",
    ),
    (
        "equals_in_array",
        0,
        "[0.45, 0.0, 0.55]",
        "[0.45, 0.0 = 0.55]",
    ),
    ("invalid_boolean", 0, "qd_max = 2.5", "qd_max = tru"),
    ("bad_escape", 0, "name = \"home\"", "name = \"ho\\qme\""),
    (
        "float_for_a_count",
        0,
        "nodes_per_segment = 2",
        "nodes_per_segment = 1e10",
    ),
    (
        "negative_count",
        0,
        "nodes_per_segment = 2",
        "nodes_per_segment = -1",
    ),
    (
        "number_for_an_array",
        0,
        "position = [0.45, 0.0, 0.55]",
        "position = 1",
    ),
    ("number_for_a_string", 0, "ee = \"fr3v2_link8\"", "ee = 8"),
];

#[test]
fn toml_error_kinds() {
    for (name, nth, from, to) in TOML_KINDS {
        problem(*nth, from, to).check(&format!("toml_{name}"));
    }
}

/// Every kind: refused, with `file:line:col` and a `hint:` line.
#[test]
fn every_toml_error_kind_has_a_place_and_a_hint() {
    for (name, nth, from, to) in TOML_KINDS {
        let out = problem(*nth, from, to).run();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        let first = err.lines().next().unwrap_or_default();
        let place = first
            .strip_prefix(&format!("error: {CASE_FILE}:"))
            .and_then(|rest| {
                rest.split(':')
                    .take(2)
                    .map(str::parse::<u32>)
                    .collect::<Result<Vec<_>, _>>()
                    .ok()
            });
        assert!(
            place.is_some_and(|p| p.len() == 2),
            "{name}: no line:col\n{err}"
        );
        assert!(
            err.lines().any(|l| l.starts_with("  hint: ")),
            "{name}: no hint\n{err}"
        );
    }
}
