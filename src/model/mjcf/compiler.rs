//! `<compiler>`: how angles are written, whether ranges limit by default, where meshes are.

use std::path::{Path, PathBuf};

use crate::model::ModelError;

use super::orient::Angles;
use super::props::Props;
use super::reader::Element;

/// `<compiler>` settings this loader needs (later `<compiler>` elements override earlier ones).
pub(super) struct Compiler {
    pub angles: Angles,
    autolimits: bool,
    /// Directory mesh files are relative to.
    pub meshdir: PathBuf,
}

impl Compiler {
    pub fn read(path: &Path, root: &Element) -> Result<Compiler, ModelError> {
        let mut angles = Angles::default();
        let mut autolimits = true;
        let mut meshdir = None;
        let mut assetdir = None;
        for element in root.children_named("compiler") {
            let props = Props::of(element);
            if let Some(angle) = props.choice("angle", &["degree", "radian"])? {
                angles.degrees = angle == "degree";
            }
            if let Some(seq) = props.get("eulerseq") {
                angles.seq = Angles::parse_seq(seq)?;
            }
            autolimits = flag(&props, "autolimits")?.unwrap_or(autolimits);
            meshdir = props.str("meshdir").or(meshdir);
            assetdir = props.str("assetdir").or(assetdir);
        }
        let model_dir = path.parent().unwrap_or(Path::new(""));
        Ok(Compiler {
            angles,
            autolimits,
            // `meshdir` takes precedence over `assetdir`; both are relative to the model.
            meshdir: model_dir.join(meshdir.or(assetdir).unwrap_or("")),
        })
    }

    /// A `range`-like attribute under MuJoCo's `limited` rule: `flag="true"` uses it,
    /// `"false"` ignores it, `"auto"` (or absent) uses it when it is written and `autolimits`
    /// is on. `"0 0"` means no limits.
    pub fn limits(
        &self,
        props: &Props,
        flag: &str,
        range: &str,
    ) -> Result<Option<[f64; 2]>, ModelError> {
        let values = props.array::<2>(range)?;
        let limited = match props.choice(flag, &["true", "false", "auto"])? {
            Some("true") => true,
            Some("false") => false,
            _ => self.autolimits && values.is_some(),
        };
        match values {
            Some([lo, hi]) if limited && lo > hi => Err(props
                .error(
                    range,
                    format!("'{range}' = \"{lo} {hi}\" has its lower bound above its upper bound"),
                )
                .with_hint(format!("write '{range}' as \"lower upper\""))),
            Some(r) if limited && r != [0.0, 0.0] => Ok(Some(r)),
            _ => Ok(None),
        }
    }
}

/// A `true`/`false` attribute.
fn flag(props: &Props, name: &str) -> Result<Option<bool>, ModelError> {
    Ok(props.choice(name, &["true", "false"])?.map(|v| v == "true"))
}
