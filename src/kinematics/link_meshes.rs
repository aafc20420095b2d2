//! The mesh files drawn for the links of a chain (the MCAP's `/robot` scene): found once, when
//! a run starts, so that writing the outputs touches no other file.

use std::path::PathBuf;

use nalgebra::{Isometry3, Vector3};

use super::chain::Chain;
use crate::model::{GeomShape, RobotModel, mesh};

/// A mesh of a chain link, for `/robot`: drawn as a model primitive locked to the link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkMesh {
    /// The link's frame name in `/tf`.
    pub link: String,
    /// Pose of the mesh in the link frame.
    pub pose: Isometry3<f64>,
    /// The mesh file (it exists).
    pub file: PathBuf,
    pub scale: Vector3<f64>,
}

/// The meshes of the chain's links whose files exist: the visual meshes of a body, or its
/// collision meshes when it has no visual ones.
pub fn link_meshes(model: &RobotModel, chain: &Chain) -> Vec<LinkMesh> {
    let mut meshes = Vec::new();
    for link in chain.links() {
        let geoms = &model.bodies[link.body].geoms;
        let has_visual = geoms
            .iter()
            .any(|g| !g.collision && matches!(g.shape, GeomShape::Mesh { .. }));
        for g in geoms.iter().filter(|g| g.collision != has_visual) {
            if let GeomShape::Mesh {
                file: Some(file),
                scale,
            } = &g.shape
                && let Some(file) = mesh::existing_file(file)
            {
                meshes.push(LinkMesh {
                    link: link.name.clone(),
                    pose: g.frame,
                    file,
                    scale: *scale,
                });
            }
        }
    }
    meshes
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn existing_link_meshes_become_frame_locked_models() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/capsules");
        let model = crate::model::load(&dir.join("mesh_arm.xml")).expect("test model");
        let chain = Chain::from_model(&model, Some("tcp")).expect("chain");
        let meshes = link_meshes(&model, &chain);
        // The chain links' meshes that exist: ASCII STL, OBJ, binary STL.
        let names: Vec<(&str, &str)> = meshes
            .iter()
            .map(|m| {
                (
                    m.link.as_str(),
                    m.file.file_name().and_then(|f| f.to_str()).unwrap_or(""),
                )
            })
            .collect();
        assert_eq!(
            names,
            [
                ("base", "cube.stl"),
                ("link2", "link.obj"),
                ("link3", "wedge_binary.stl")
            ]
        );
        assert!((meshes[0].pose.translation.vector.z - 0.05).abs() < 1e-15);
        let missing = crate::model::load(&dir.join("missing_mesh.xml")).expect("test model");
        let chain_missing = Chain::from_model(&missing, None).expect("chain");
        assert!(link_meshes(&missing, &chain_missing).is_empty());
    }
}
