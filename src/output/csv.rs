//! The CSV files: `trajectory.csv` (the dense rollout), `nodes.csv` (the solver's nodes) and
//! `iterations.csv` (one row per SCP iteration).
//!
//! Plain CSV: a header row first, no comment lines, `\n` line ends, numbers in Rust's shortest
//! round-trip form ([`number`]), so the same trajectory always gives the same bytes.
//!
//! Joint columns are grouped by quantity: all `q_<joint>` columns (chain order), then all
//! `qd_<joint>`, then all `tau_<joint>`.

use std::fmt::Write;

use crate::kinematics::{Chain, so3};
use crate::problem::NodeTrajectory;
use crate::scp::IterationRecord;
use crate::verify::DenseTrajectory;

/// A number as written to CSV: shortest round-trip digits, plain decimal for 1e-5 ≤ |x| < 1e16
/// and exponent form (`1.5e-7`) otherwise; −0.0 is written `0`; non-finite as `NaN`, `inf`,
/// `-inf` (which Python, NumPy and pandas read back as floats).
pub fn number(x: f64) -> String {
    let mut s = String::new();
    push_number(&mut s, x);
    s
}

/// Appends [`number`]`(x)` to `out`.
fn push_number(out: &mut String, x: f64) {
    // Writing into a String cannot fail.
    let _ = if x == 0.0 {
        out.write_str("0")
    } else if !x.is_finite() || (1e-5..1e16).contains(&x.abs()) {
        write!(out, "{x}")
    } else {
        write!(out, "{x:e}")
    };
}

/// Appends `,` and [`number`] of each value to `out`.
fn push_numbers(out: &mut String, values: impl IntoIterator<Item = f64>) {
    for x in values {
        out.push(',');
        push_number(out, x);
    }
}

/// A text field, quoted (with doubled quotes) only when it contains `,`, `"` or a line break.
pub fn text(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Header names `q_<joint>…, qd_<joint>…, tau_<joint>…` in chain order.
fn joint_headers(chain: &Chain) -> Vec<String> {
    ["q", "qd", "tau"]
        .iter()
        .flat_map(|prefix| {
            chain
                .joints()
                .iter()
                .map(move |j| text(&format!("{prefix}_{}", j.name)))
        })
        .collect()
}

fn push_row(out: &mut String, fields: impl IntoIterator<Item = String>) {
    let mut first = true;
    for f in fields {
        if !first {
            out.push(',');
        }
        out.push_str(&f);
        first = false;
    }
    out.push('\n');
}

/// Joint values of one row, padded with NaN to `nq` if a row is short.
fn joint_values<'a>(nq: usize, rows: [&'a [f64]; 3]) -> impl Iterator<Item = f64> + 'a {
    rows.into_iter()
        .flat_map(move |r| (0..nq).map(move |j| r.get(j).copied().unwrap_or(f64::NAN)))
}

/// `trajectory.csv`: `time, q_*, qd_*, tau_*, ee_x, ee_y, ee_z, ee_qw, ee_qx, ee_qy, ee_qz`, one
/// row per dense sample; the EE quaternion (w ≥ 0) is `so3::quaternion_from_matrix` of its
/// rotation.
pub fn trajectory_csv(chain: &Chain, dense: &DenseTrajectory) -> String {
    let nq = chain.dof();
    // About 20 bytes a field: one allocation.
    let mut out = String::with_capacity((dense.time.len() + 1) * (3 * nq + 8) * 20);
    let header = std::iter::once("time".to_string())
        .chain(joint_headers(chain))
        .chain(
            ["ee_x", "ee_y", "ee_z", "ee_qw", "ee_qx", "ee_qy", "ee_qz"]
                .iter()
                .map(|s| s.to_string()),
        );
    push_row(&mut out, header);
    for (i, &t) in dense.time.iter().enumerate() {
        let ee = &dense.ee[i];
        let p = ee.translation.vector;
        let q = so3::quaternion_from_matrix(&ee.rotation.to_rotation_matrix().into_inner());
        push_number(&mut out, t);
        push_numbers(
            &mut out,
            joint_values(nq, [&dense.q[i], &dense.qd[i], &dense.tau[i]]),
        );
        push_numbers(&mut out, [p.x, p.y, p.z, q.w, q.i, q.j, q.k]);
        out.push('\n');
    }
    out
}

/// `nodes.csv`: `node, time, duration, s, q_*, qd_*, tau_*`, one row per node. `duration` is
/// the interval starting at the node (0 for the last node) and `s = duration · (N − 1)` its
/// time dilation.
pub fn nodes_csv(chain: &Chain, nodes: &NodeTrajectory) -> String {
    let nq = chain.dof();
    let n = nodes.q.len();
    let segments = n.saturating_sub(1) as f64;
    let mut out = String::new();
    let header = ["node", "time", "duration", "s"]
        .iter()
        .map(|s| s.to_string())
        .chain(joint_headers(chain));
    push_row(&mut out, header);
    for k in 0..n {
        let duration = if k + 1 < n {
            nodes.durations.get(k).copied().unwrap_or(f64::NAN)
        } else {
            0.0
        };
        let time = nodes.time.get(k).copied().unwrap_or(f64::NAN);
        let _ = write!(out, "{k}");
        push_numbers(&mut out, [time, duration, duration * segments]);
        let rows = [row(&nodes.q, k), row(&nodes.qd, k), row(&nodes.tau, k)];
        push_numbers(&mut out, joint_values(nq, rows));
        out.push('\n');
    }
    out
}

/// Row `k` of `rows`, or an empty row when missing (its fields are then written as NaN).
fn row(rows: &[Vec<f64>], k: usize) -> &[f64] {
    rows.get(k).map_or(&[], |r| r.as_slice())
}

/// Header of `iterations.csv`: the [`IterationRecord`] field names, in declaration order.
pub const ITERATION_COLUMNS: [&str; 15] = [
    "iteration",
    "cost",
    "trust_step",
    "virtual_control",
    "buffer",
    "predicted_reduction",
    "actual_reduction",
    "accepted",
    "step_scale",
    "trust_weight",
    "subproblem_status",
    "subproblem_iterations",
    "ms_discretize",
    "ms_assemble",
    "ms_conic",
];

/// `iterations.csv`: every [`IterationRecord`] field, `accepted` as 0/1, `subproblem_status` as
/// text (quoted only if it needs to be).
pub fn iterations_csv(records: &[IterationRecord]) -> String {
    let mut out = String::new();
    push_row(&mut out, ITERATION_COLUMNS.iter().map(|s| s.to_string()));
    for r in records {
        // Exhaustive destructuring: a new field fails to compile until it gets a column.
        let IterationRecord {
            iteration,
            cost,
            trust_step,
            virtual_control,
            buffer,
            predicted_reduction,
            actual_reduction,
            accepted,
            step_scale,
            trust_weight,
            subproblem_status,
            subproblem_iterations,
            ms_discretize,
            ms_assemble,
            ms_conic,
        } = r;
        let mut row = String::new();
        let _ = write!(
            row,
            "{iteration},{},{},{},{},{},{},{},{},{},{},{subproblem_iterations},{},{},{}",
            number(*cost),
            number(*trust_step),
            number(*virtual_control),
            number(*buffer),
            number(*predicted_reduction),
            number(*actual_reduction),
            u8::from(*accepted),
            number(*step_scale),
            number(*trust_weight),
            text(&subproblem_status.to_string()),
            number(*ms_discretize),
            number(*ms_assemble),
            number(*ms_conic),
        );
        out.push_str(&row);
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scp::ConicStatus;
    use crate::verify::{rollout, test_problem};

    fn parse(csv: &str) -> (Vec<String>, Vec<Vec<String>>) {
        let mut lines = csv.lines();
        let header = lines
            .next()
            .unwrap()
            .split(',')
            .map(str::to_string)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect();
        (header, rows)
    }

    #[test]
    fn numbers_round_trip_and_are_normalised() {
        for x in [
            0.1,
            -2.5,
            1.0 / 3.0,
            1e-7,
            -3.2e-12,
            6.02e23,
            1e16,
            123456.789,
            f64::MIN_POSITIVE,
        ] {
            let s = number(x);
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
            assert!(s.len() < 30, "{s}");
        }
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(1.0), "1");
        assert_eq!(number(1e-7), "1e-7");
        assert_eq!(number(f64::NAN), "NaN");
        assert_eq!(number(f64::NEG_INFINITY), "-inf");
        assert_eq!(text("a,b\"c"), "\"a,b\"\"c\"");
        assert_eq!(text("Solved"), "Solved");
    }

    #[test]
    fn trajectory_csv_has_the_header_and_one_row_per_sample() {
        let (problem, nodes) = test_problem::passing_case();
        let dense = rollout(&problem, &nodes);
        let csv = trajectory_csv(&problem.chain, &dense);
        let (header, rows) = parse(&csv);
        assert_eq!(
            header,
            [
                "time", "q_j1", "q_j2", "q_j3", "qd_j1", "qd_j2", "qd_j3", "tau_j1", "tau_j2",
                "tau_j3", "ee_x", "ee_y", "ee_z", "ee_qw", "ee_qx", "ee_qy", "ee_qz"
            ]
        );
        // 1.2 s at 10 ms: 0 … 1.19 and 1.2 exactly.
        assert_eq!(rows.len(), dense.time.len());
        assert_eq!(rows.len(), 121);
        assert!(rows.iter().all(|r| r.len() == header.len()));
        assert_eq!(rows[0][0], "0");
        assert_eq!(rows[120][0], "1.2");
        // Values parse back to exactly what was written.
        let last = &rows[120];
        assert_eq!(last[1].parse::<f64>().unwrap(), dense.q[120][0]);
        assert_eq!(
            last[12].parse::<f64>().unwrap(),
            dense.ee[120].translation.z
        );
        let qw: f64 = last[13].parse().unwrap();
        assert!(qw >= 0.0);
        // Starting at rest and at q = 0: velocities are written as 0, never -0.
        assert!(rows[0][4..7].iter().all(|s| s == "0"));
        assert!(!csv.contains("-0,") && !csv.contains('#'));
        // Deterministic.
        assert_eq!(
            csv,
            trajectory_csv(&problem.chain, &rollout(&problem, &nodes))
        );
    }

    #[test]
    fn nodes_csv_rows_durations_and_dilation() {
        let (problem, nodes) = test_problem::passing_case();
        let csv = nodes_csv(&problem.chain, &nodes);
        let (header, rows) = parse(&csv);
        assert_eq!(&header[..4], ["node", "time", "duration", "s"]);
        assert_eq!(header.len(), 4 + 9);
        assert_eq!(header[4], "q_j1");
        assert_eq!(header[12], "tau_j3");
        assert_eq!(rows.len(), 9);
        let h: f64 = rows[0][2].parse().unwrap();
        assert_eq!(h, nodes.durations[0]);
        let s: f64 = rows[0][3].parse().unwrap();
        assert!((s - 1.2).abs() < 1e-12);
        assert_eq!(rows[8][0], "8");
        assert_eq!(rows[8][2], "0");
        assert_eq!(rows[8][3], "0");
        assert_eq!(rows[8][10].parse::<f64>().unwrap(), -2.0);
    }

    #[test]
    fn iterations_csv_has_every_field() {
        let records = vec![
            IterationRecord {
                iteration: 0,
                cost: 1.5,
                accepted: true,
                subproblem_status: ConicStatus::Solved,
                subproblem_iterations: 12,
                ..Default::default()
            },
            IterationRecord {
                iteration: 1,
                cost: 1.25,
                accepted: false,
                subproblem_status: ConicStatus::AlmostSolved,
                actual_reduction: -0.0,
                ..Default::default()
            },
        ];
        let csv = iterations_csv(&records);
        let (header, rows) = parse(&csv);
        assert_eq!(header, ITERATION_COLUMNS);
        assert_eq!(rows.len(), 2);
        assert!(rows.iter().all(|r| r.len() == 15));
        assert_eq!(rows[0][7], "1");
        assert_eq!(rows[1][7], "0");
        assert_eq!(rows[0][10], "Solved");
        assert_eq!(rows[0][11], "12");
        assert_eq!(rows[1][6], "0");
        assert_eq!(
            iterations_csv(&[]),
            format!("{}\n", ITERATION_COLUMNS.join(","))
        );
    }
}
