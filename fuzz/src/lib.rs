//! What the fuzz targets share: where their inputs pretend to live, and the robot models a
//! problem names, loaded once per path as `trajopt solve` loads them.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use trajopt::model::RobotModel;
use trajopt::problem::{self, ParsedProblem};

/// A path in the repository (the file need not exist): relative includes, meshes and
/// `robot.model` resolve against its folder, as they would for a file saved there.
pub fn repo_path(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(relative)
}

/// Model files kept loaded; a fuzzed `robot.model` naming yet another file is loaded each time.
const CACHED_MODELS: usize = 16;

/// Resolves a parsed problem against the model its `robot.model` names, like `trajopt solve`
/// (`load_model`, then `resolve`). Errors are expected; a panic, abort or hang is a defect.
pub fn resolve(parsed: &ParsedProblem) {
    static MODELS: Mutex<Option<HashMap<PathBuf, Option<RobotModel>>>> = Mutex::new(None);
    let path = parsed.model_path();
    let mut guard = MODELS.lock().unwrap_or_else(|e| e.into_inner());
    let models = guard.get_or_insert_with(HashMap::new);
    if !models.contains_key(&path) {
        let model = problem::load_model(parsed).ok();
        if models.len() >= CACHED_MODELS {
            if let Some(model) = model {
                let _ = problem::resolve(parsed, &model);
            }
            return;
        }
        models.insert(path.clone(), model);
    }
    if let Some(Some(model)) = models.get(&path) {
        let _ = problem::resolve(parsed, model);
    }
}

/// The end-effector chain `trajopt check` derives from a model (its default end-effector) and
/// the capsules fitted to its links' collision geoms.
pub fn derive_chain(model: &RobotModel) {
    if let Ok(chain) = trajopt::kinematics::Chain::from_model(model, None) {
        let _ = trajopt::kinematics::link_capsules_lenient(model, &chain);
    }
}
