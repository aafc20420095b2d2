//! MJCF (MuJoCo XML) ⇒ [`RobotModel`].
//!
//! Stages: `reader` turns the XML (with its `<include>`s) into one owned element tree that
//! remembers file, line and column; `compiler` reads `<compiler>`; `defaults` resolves
//! `<default>` classes; `props` reads an element's attributes over its class's; `orient` reads
//! MuJoCo's orientation forms; `build` assembles bodies, joints, geoms, sites and actuator force
//! limits, and `keyframes` the `<keyframe>`s. Elements and attributes the model types have no
//! use for are ignored.

mod build;
mod compiler;
mod defaults;
mod keyframes;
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
