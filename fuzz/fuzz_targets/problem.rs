//! Any bytes as a problem file in problems/: parsed, then (when it parses) its robot model
//! loaded and the problem resolved, as `trajopt solve` does before solving.
//! Errors are expected; a panic, an abort or a hang is a defect.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = trajopt_fuzz::repo_path("problems/fuzz.toml");
    if let Ok(parsed) = trajopt::problem::parse(&path, text) {
        trajopt_fuzz::resolve(&parsed);
    }
});
