//! MJCF (MuJoCo XML) ⇒ [`RobotModel`].
//!
//! Stages: `reader` turns the XML (with its `<include>`s) into one owned element tree that
//! remembers file, line and column; `defaults` resolves `<default>` classes; `orient` reads
//! MuJoCo's orientation forms; `build` assembles bodies, joints, geoms, sites, actuator force
//! limits and keyframes. Elements and attributes the model types have no use for are ignored.

mod build;
mod defaults;
mod orient;
mod props;
mod reader;
#[cfg(test)]
mod tests;

use std::path::Path;

use super::{ModelError, RobotModel};

/// Parses the MJCF document `text`, read from `path` (includes resolve relative to it).
pub fn parse(path: &Path, text: &str) -> Result<RobotModel, ModelError> {
    let root = reader::read(path, text)?;
    build::build(path, &root)
}
