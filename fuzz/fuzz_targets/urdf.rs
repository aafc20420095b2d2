//! Any bytes as a URDF model in tests/fixtures/urdf/ (meshes resolve there): read, then its
//! chain and link capsules derived, as `trajopt check` does.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let path = trajopt_fuzz::repo_path("tests/fixtures/urdf/fuzz.urdf");
        if let Ok(model) = trajopt::model::urdf::parse(&path, text) {
            trajopt_fuzz::derive_chain(&model);
        }
    }
});
