//! MJCF (MuJoCo XML) ⇒ [`RobotModel`].

use std::path::Path;

use super::{ModelError, RobotModel};

/// Parses the MJCF document `text`, read from `path` (includes resolve relative to it).
pub fn parse(path: &Path, _text: &str) -> Result<RobotModel, ModelError> {
    Err(ModelError::new(path, "MJCF loading is not implemented yet"))
}
