//! The `trajopt` metadata record of the file (see the module docs of [`super`]).

use std::collections::BTreeMap;

use crate::output::Report;

/// The `Debug` form `Name { a: 1, b: [2, 3] }` as (`a`, `1`), (`b`, `[2, 3]`); empty if the
/// text does not have that shape.
fn debug_fields(text: &str) -> Vec<(String, String)> {
    let Some(inner) = text
        .split_once(" { ")
        .and_then(|(_, rest)| rest.strip_suffix(" }"))
    else {
        return vec![];
    };
    let mut fields = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    let mut push = |part: &str| {
        if let Some((k, v)) = part.split_once(": ") {
            fields.push((k.trim().to_string(), v.trim().to_string()));
        }
    };
    for (i, ch) in inner.char_indices() {
        match ch {
            '[' | '(' | '{' => depth += 1,
            ']' | ')' | '}' => depth -= 1,
            ',' if depth == 0 => {
                push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    push(&inner[start..]);
    fields
}

/// The `trajopt` metadata record.
pub(super) fn metadata(report: &Report) -> BTreeMap<String, String> {
    let settings = format!("{:?}", report.settings);
    let mut m = BTreeMap::new();
    m.insert(
        "trajopt_version".into(),
        env!("CARGO_PKG_VERSION").to_string(),
    );
    m.insert("problem".into(), report.problem.name.clone());
    m.insert(
        "problem_file".into(),
        report.problem_file.display().to_string(),
    );
    m.insert(
        "problem_file_fnv1a64".into(),
        format!("{:016x}", report.problem_hash),
    );
    m.insert("overrides".into(), report.overrides.join(" "));
    m.insert(
        "robot_model".into(),
        crate::output::summary::lexical(report.robot_model)
            .display()
            .to_string(),
    );
    m.insert("status".into(), report.solution.status.code().into());
    m.insert(
        "final_time".into(),
        format!("{}", report.verification.final_time),
    );
    for (k, v) in debug_fields(&settings) {
        m.insert(format!("scp.{k}"), v);
    }
    m.insert("scp_settings".into(), settings);
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scp::ScpSettings;

    #[test]
    fn settings_debug_splits_into_fields() {
        let fields = debug_fields(&format!("{:?}", ScpSettings::default()));
        let get = |k: &str| fields.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str());
        assert_eq!(get("max_iterations"), Some("200"));
        assert_eq!(get("trust_weight_bounds"), Some("[0.001, 1000000.0]"));
        assert_eq!(get("second_order_correction"), Some("true"));
        assert_eq!(fields.len(), 21);
        assert!(debug_fields("not a struct").is_empty());
    }
}
