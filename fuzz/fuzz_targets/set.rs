//! Any bytes as `--set KEY=VALUE` lines applied to the reference problem, then parsed and
//! resolved as `trajopt solve --set …` does.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use trajopt::problem::overrides::Override;

const REFERENCE: &str = include_str!("../../problems/fr3v2_pick_place.toml");

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(mut table) = REFERENCE.parse::<toml::Table>() else {
        return;
    };
    for line in text.lines().take(8) {
        let Ok(o) = Override::parse(line) else {
            return;
        };
        if o.apply(&mut table).is_err() {
            return;
        }
    }
    let Ok(edited) = toml::to_string(&table) else {
        return;
    };
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../problems/fuzz.toml");
    let _ = trajopt::problem::parse(&path, &edited);
});
