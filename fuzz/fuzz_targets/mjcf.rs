//! Any bytes as an MJCF model (includes resolve against robots/).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/fuzz.xml");
        let _ = trajopt::model::mjcf::parse_with_physics(&path, text);
    }
});
