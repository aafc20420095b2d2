//! `docs/summary.schema.json` (JSON Schema draft 2020-12) against the summary.json files trajopt
//! writes, with a small validator of the keywords the schema uses — `type`, `properties`,
//! `required`, `additionalProperties`, `items`, `enum` — and nothing else: a schema keyword it
//! does not know is an error, so the schema cannot say more than is checked.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

mod common;

use serde_json::{Value, json};

use common::repo;

/// Keywords that only annotate.
const ANNOTATIONS: [&str; 4] = ["$schema", "$id", "title", "description"];

fn type_matches(name: &str, v: &Value) -> bool {
    match name {
        "null" => v.is_null(),
        "boolean" => v.is_boolean(),
        "string" => v.is_string(),
        "number" => v.is_number(),
        "integer" => v.is_i64() || v.is_u64(),
        "array" => v.is_array(),
        "object" => v.is_object(),
        other => panic!("unknown type {other}"),
    }
}

/// Every way `v` breaks `schema`, as `path: what`.
fn validate(schema: &Value, v: &Value, path: &str, errors: &mut Vec<String>) {
    let Some(s) = schema.as_object() else {
        return errors.push(format!("{path}: the schema is not an object"));
    };
    for key in s.keys() {
        let known = [
            "type",
            "properties",
            "required",
            "additionalProperties",
            "items",
            "enum",
        ];
        assert!(
            known.contains(&key.as_str()) || ANNOTATIONS.contains(&key.as_str()),
            "{path}: the validator does not know the keyword {key}"
        );
    }
    if let Some(t) = s.get("type") {
        let names: Vec<&str> = match t {
            Value::String(n) => vec![n.as_str()],
            Value::Array(a) => a.iter().filter_map(Value::as_str).collect(),
            _ => panic!("{path}: bad type"),
        };
        if !names.iter().any(|n| type_matches(n, v)) {
            errors.push(format!("{path}: {v} is not of type {t}"));
            return;
        }
    }
    if let Some(options) = s.get("enum").and_then(Value::as_array)
        && !options.contains(v)
    {
        errors.push(format!("{path}: {v} is not one of {options:?}"));
    }
    if let Some(obj) = v.as_object() {
        let props = s.get("properties").and_then(Value::as_object);
        for r in s
            .get("required")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let r = r.as_str().unwrap();
            if !obj.contains_key(r) {
                errors.push(format!("{path}: missing {r}"));
            }
        }
        for (k, value) in obj {
            let sub = format!("{path}.{k}");
            match (props.and_then(|p| p.get(k)), s.get("additionalProperties")) {
                (Some(p), _) => validate(p, value, &sub, errors),
                (None, Some(Value::Bool(false))) => errors.push(format!("{sub}: not allowed")),
                (None, Some(Value::Bool(true)) | None) => {}
                (None, Some(extra)) => validate(extra, value, &sub, errors),
            }
        }
    }
    if let (Some(items), Some(a)) = (s.get("items"), v.as_array()) {
        for (i, value) in a.iter().enumerate() {
            validate(items, value, &format!("{path}[{i}]"), errors);
        }
    }
}

fn errors(schema: &Value, v: &Value) -> Vec<String> {
    let mut out = Vec::new();
    validate(schema, v, "$", &mut out);
    out
}

fn schema() -> Value {
    let text = std::fs::read_to_string(repo("docs/summary.schema.json")).unwrap();
    serde_json::from_str(&text).expect("the schema is JSON")
}

/// `trajopt solve` on `problem` with `extra` arguments into a temporary folder: its summary.json.
fn summary_of(problem: &str, extra: &[&str]) -> Value {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let mut args = vec![
        "solve",
        problem,
        "-q",
        "--no-mcap",
        "--no-plots",
        "--no-html",
        "-o",
    ];
    args.push(out.to_str().unwrap());
    args.extend(extra);
    let o = common::run(&args);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        common::stderr(&o)
    );
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn the_validator_catches_what_the_schema_forbids() {
    let schema = json!({
        "type": "object",
        "properties": {
            "n": {"type": "integer"},
            "x": {"type": ["number", "null"]},
            "s": {"enum": ["a", "b"]},
            "list": {"type": "array", "items": {"type": "string"}},
            "map": {"type": "object", "additionalProperties": {"type": "boolean"}}
        },
        "required": ["n"],
        "additionalProperties": false
    });
    let good = json!({"n": 3, "x": null, "s": "a", "list": ["p"], "map": {"k": true}});
    assert_eq!(errors(&schema, &good), Vec::<String>::new());
    for (bad, what) in [
        (json!({"x": 1.5}), "missing n"),
        (json!({"n": 1.5}), "is not of type"),
        (json!({"n": 1, "x": "1"}), "is not of type"),
        (json!({"n": 1, "s": "c"}), "is not one of"),
        (json!({"n": 1, "list": ["p", 2]}), "$.list[1]"),
        (json!({"n": 1, "map": {"k": 1}}), "$.map.k"),
        (json!({"n": 1, "extra": 0}), "$.extra: not allowed"),
        (json!([1]), "is not of type"),
    ] {
        let e = errors(&schema, &bad);
        assert!(e.iter().any(|m| m.contains(what)), "{bad} → {e:?}");
    }
}

#[test]
fn summaries_of_a_verified_and_a_failed_run_follow_the_schema() {
    let schema = schema();
    assert_eq!(
        schema["$schema"],
        "https://json-schema.org/draft/2020-12/schema"
    );
    let verified = summary_of("problems/ur5e_pick_place.toml", &[]);
    assert_eq!(errors(&schema, &verified), Vec::<String>::new());
    assert_eq!(verified["robot"]["model"], "robots/ur5e.xml", "normalised");
    let failed = summary_of(
        "tests/problems/fr3v2_unreachable.toml",
        &["--set", "scp.max_iterations=3"],
    );
    assert_eq!(failed["converged"], false);
    assert_eq!(errors(&schema, &failed), Vec::<String>::new());
    // Shared waypoint names stay distinct keys.
    let reference = summary_of(
        "problems/fr3v2_pick_place.toml",
        &["--set", "scp.max_iterations=2"],
    );
    assert_eq!(errors(&schema, &reference), Vec::<String>::new());
    let keys: Vec<&String> = reference["violations"]
        .as_object()
        .unwrap()
        .keys()
        .collect();
    assert!(
        keys.iter().any(|k| k.as_str() == "waypoint:pre_grasp#1"),
        "{keys:?}"
    );
    assert!(
        keys.iter().any(|k| k.as_str() == "waypoint:pre_grasp#3"),
        "{keys:?}"
    );
}
