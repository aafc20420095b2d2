//! Any bytes as a problem file: parsed, then (when it parses) resolved against the FR3 v2 model.
//! Errors are expected; a panic, an abort or a hang is a defect.
#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

fn model() -> &'static trajopt::model::RobotModel {
    static MODEL: OnceLock<trajopt::model::RobotModel> = OnceLock::new();
    MODEL.get_or_init(|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/fr3v2.xml");
        trajopt::model::load(&path).expect("the shipped model loads")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../problems/fuzz.toml");
    if let Ok(parsed) = trajopt::problem::parse(&path, text) {
        let _ = trajopt::problem::resolve(&parsed, model());
    }
});
