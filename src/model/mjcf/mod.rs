//! MJCF (MuJoCo XML) ⇒ [`RobotModel`].
//!
//! Stages: `reader` turns the XML (with its `<include>`s) into one owned element tree that
//! remembers file, line and column; `compiler` reads `<compiler>`; `defaults` resolves
//! `<default>` classes; `props` reads an element's attributes over its class's; `orient` reads
//! MuJoCo's orientation forms; `build` assembles bodies, joints, geoms, sites and actuator force
//! limits, and `keyframes` the `<keyframe>`s; `mass` reads what gives bodies their mass (geom
//! densities, the compiler's mass settings) and `<option>` gravity. Elements and attributes the
//! model types have no use for are ignored.

mod build;
mod compiler;
mod defaults;
mod keyframes;
mod mass;
mod orient;
mod props;
mod reader;
#[cfg(test)]
mod tests;

use std::path::Path;

use super::{ModelError, Physics, RobotModel};

/// Parses the MJCF document `text`, read from `path` (includes resolve relative to it).
pub fn parse(path: &Path, text: &str) -> Result<RobotModel, ModelError> {
    parse_with_physics(path, text).map(|(model, _)| model)
}

/// [`parse`], with the file's gravity and mass settings.
pub fn parse_with_physics(path: &Path, text: &str) -> Result<(RobotModel, Physics), ModelError> {
    let doc = reader::read(path, text)?;
    let model = build::build(path, &doc.root).map_err(|e| doc.annotate(e))?;
    let physics = mass::physics(&doc.root).map_err(|e| doc.annotate(e))?;
    Ok((model, physics))
}
