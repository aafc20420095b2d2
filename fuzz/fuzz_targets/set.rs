//! Any bytes as up to eight `--set KEY=VALUE` arguments (one a line) on the reference problem:
//! read with the overrides, its model loaded and resolved, as `trajopt solve P --set …` does.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let overrides: Vec<String> = text.lines().take(8).map(str::to_owned).collect();
    if overrides.is_empty() {
        return;
    }
    let path = trajopt_fuzz::repo_path("problems/fr3v2_pick_place.toml");
    if let Ok(parsed) = trajopt::problem::read_with_overrides(&path, &overrides) {
        trajopt_fuzz::resolve(&parsed);
    }
});
