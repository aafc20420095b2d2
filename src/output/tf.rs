//! The frame tree the recordings publish on `/tf`: the kinematic tree of the chain, each link
//! parented to the one before it — `world` → first link → … → last link → `ee` — with the pose of
//! each frame in its parent's, as ROS's tf and Foxglove's transform tree expect.
//!
//! A link called `world` is the world frame itself (a URDF's root link often is) and gets no
//! transform of its own; its children hang on `world`.

use nalgebra::Isometry3;

use crate::kinematics::{Chain, Frames};

/// The world frame every transform tree starts from.
pub const WORLD_FRAME: &str = "world";
/// The frame of the end-effector, a child of the last chain link.
pub const EE_FRAME: &str = "ee";

/// One edge of the tree: `child`'s pose in `parent`'s frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Edge<'a> {
    pub parent: &'a str,
    pub child: &'a str,
    pub pose: Isometry3<f64>,
}

/// The tree at the configuration `frames` was evaluated at, root first.
pub fn frame_tree<'c>(chain: &'c Chain, frames: &Frames) -> Vec<Edge<'c>> {
    let mut edges = Vec::with_capacity(chain.links().len() + 1);
    let mut parent = (WORLD_FRAME, Isometry3::identity());
    for (l, link) in chain.links().iter().enumerate() {
        let world_pose = frames.link_pose(chain, l);
        if link.name != WORLD_FRAME {
            edges.push(Edge {
                parent: parent.0,
                child: &link.name,
                pose: parent.1.inverse() * world_pose,
            });
        }
        parent = (&link.name, world_pose);
    }
    edges.push(Edge {
        parent: parent.0,
        child: EE_FRAME,
        pose: parent.1.inverse() * frames.ee,
    });
    edges
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::testing::Run;

    #[test]
    fn composing_the_tree_gives_every_world_pose() {
        let run = Run::passing(0);
        let chain = &run.problem.chain;
        let i = run.dense.time.len() / 2;
        let frames = Frames::new(chain, &run.dense.q[i]);
        let edges = frame_tree(chain, &frames);
        assert_eq!(edges.len(), chain.links().len() + 1);
        assert_eq!(edges[0].parent, WORLD_FRAME);
        let mut world = std::collections::HashMap::from([(WORLD_FRAME, Isometry3::identity())]);
        for e in &edges {
            let parent = world[e.parent];
            world.insert(e.child, parent * e.pose);
        }
        for (l, link) in chain.links().iter().enumerate() {
            let expected = frames.link_pose(chain, l);
            let got = world[link.name.as_str()];
            assert!((got.translation.vector - expected.translation.vector).norm() < 1e-12);
            assert!(got.rotation.angle_to(&expected.rotation) < 1e-12);
            if l > 0 {
                assert_eq!(
                    edges[l].parent,
                    chain.links()[l - 1].name,
                    "a chain, not a star"
                );
            }
        }
        let ee = world[EE_FRAME];
        assert!((ee.translation.vector - run.dense.ee[i].translation.vector).norm() < 1e-12);
    }
}
