//! `<keyframe>`: named configurations (the IK seed of a problem may name one).

use crate::model::{Body, Joint, JointKind, Keyframe, ModelError};

use super::props::Props;
use super::reader::Element;

/// `<keyframe><key>`s. `qpos` runs over all joints in model order (7 numbers per free joint,
/// 4 per ball, 1 per hinge or slide); only hinge and slide values are kept.
pub(super) fn keyframes(root: &Element, bodies: &[Body]) -> Result<Vec<Keyframe>, ModelError> {
    let joints: Vec<&Joint> = bodies.iter().flat_map(|b| &b.joints).collect();
    let width = |j: &Joint| match j.kind {
        JointKind::Free => 7,
        JointKind::Ball => 4,
        JointKind::Revolute | JointKind::Prismatic => 1,
    };
    let nq: usize = joints.iter().map(|j| width(j)).sum();
    let keys = root
        .children_named("keyframe")
        .flat_map(|k| k.children_named("key"));
    let mut keyframes = Vec::new();
    for (i, key) in keys.enumerate() {
        let props = Props::of(key);
        let qpos = props.floats("qpos")?;
        if let Some(q) = &qpos
            && q.len() != nq
        {
            return Err(props
                .error("qpos", format!("'qpos' has {} values but the model has {nq}", q.len()))
                .with_hint("list one value per hinge/slide joint, 4 per ball joint and 7 per free joint, in joint order"));
        }
        let mut offset = 0;
        let mut values = Vec::new();
        for joint in &joints {
            if width(joint) == 1 {
                // Without `qpos` a key holds MuJoCo's qpos0: every joint at its reference.
                let value = qpos.as_ref().map_or(joint.reference, |q| q[offset]);
                values.push((joint.name.clone(), value));
            }
            offset += width(joint);
        }
        keyframes.push(Keyframe {
            name: props
                .str("name")
                .map_or_else(|| format!("key{i}"), str::to_string),
            qpos: values,
        });
    }
    Ok(keyframes)
}
