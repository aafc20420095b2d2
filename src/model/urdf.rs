//! URDF ⇒ [`RobotModel`], on urdf-rs, with the tree validation urdf-rs leaves out.

use std::path::Path;

use super::{ModelError, RobotModel};

/// Parses the URDF document `text`, read from `path`.
pub fn parse(path: &Path, _text: &str) -> Result<RobotModel, ModelError> {
    Err(ModelError::new(path, "URDF loading is not implemented yet"))
}
