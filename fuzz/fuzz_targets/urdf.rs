//! Any bytes as a URDF model.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/fuzz.urdf");
        let _ = trajopt::model::urdf::parse(&path, text);
    }
});
