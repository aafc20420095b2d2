//! The `trajopt` metadata record of the file (see the module docs of [`super`]).

use std::collections::BTreeMap;

use crate::output::Report;
use crate::problem::ScpSettings;

/// The solver settings as serialised (serde, the names of `[scp]`): one `scp.<key>` entry per
/// setting with its value as JSON, which reads as TOML too (`key = value` under `[scp]` sets it
/// back), and `scp_settings`, the whole table as one JSON object in the order of the struct.
/// Empty if the settings do not serialise (they always do: numbers, booleans, arrays of them).
fn settings_entries(settings: &ScpSettings) -> Vec<(String, String)> {
    let (Ok(table), Ok(serde_json::Value::Object(fields))) = (
        serde_json::to_string(settings),
        serde_json::to_value(settings),
    ) else {
        return vec![];
    };
    let mut entries: Vec<(String, String)> = fields
        .iter()
        .map(|(key, value)| (format!("scp.{key}"), value.to_string()))
        .collect();
    entries.push(("scp_settings".into(), table));
    entries
}

/// The `trajopt` metadata record.
pub(super) fn metadata(report: &Report) -> BTreeMap<String, String> {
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
    m.extend(settings_entries(report.settings));
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_setting_is_an_entry_that_reads_back_as_toml() {
        let settings = ScpSettings {
            conic_tolerance: 1e-7,
            rho: [0.0, 0.2, 0.8],
            ..ScpSettings::default()
        };
        let entries = settings_entries(&settings);
        let get = |k: &str| {
            let found = entries.iter().find(|(n, _)| n == k);
            found.map(|(_, v)| v.as_str())
        };
        assert_eq!(get("scp.max_iterations"), Some("200"));
        assert_eq!(get("scp.rho"), Some("[0.0,0.2,0.8]"));
        assert_eq!(get("scp.conic_tolerance"), Some("1e-7"));
        assert_eq!(get("scp.second_order_correction"), Some("true"));
        // One entry per setting, and `key = value` lines make the same settings again.
        let table = toml::Table::try_from(&settings).expect("serialisable");
        assert_eq!(entries.len(), table.len() + 1);
        let lines: Vec<String> = entries
            .iter()
            .filter_map(|(k, v)| Some(format!("{} = {v}", k.strip_prefix("scp.")?)))
            .collect();
        let back: ScpSettings = toml::from_str(&lines.join("\n")).expect("valid TOML");
        assert_eq!(back, settings);
        // The whole table as JSON, in the order of the struct.
        let json = get("scp_settings").expect("the table");
        assert!(json.starts_with("{\"max_iterations\":200,"), "{json}");
        let back: ScpSettings = serde_json::from_str(json).expect("valid JSON");
        assert_eq!(back, settings);
    }
}
