//! Any bytes as an MJCF model in robots/ (includes and meshes resolve there): read and built
//! with its physics, then its chain and link capsules derived, as `trajopt check` does.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let path = trajopt_fuzz::repo_path("robots/fuzz.xml");
        if let Ok((model, _physics)) = trajopt::model::mjcf::parse_with_physics(&path, text) {
            trajopt_fuzz::derive_chain(&model);
        }
    }
});
