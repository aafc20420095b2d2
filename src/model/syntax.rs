//! XML syntax errors, reported where they are: roxmltree puts an unexpected end of the file at
//! 1:1, so that case is moved to the end of the text.

use std::path::Path;

use super::ModelError;

/// The error for a document that roxmltree cannot parse; `root` names the expected root
/// element (`mujoco`, `robot`) for the hints.
pub(crate) fn xml_error(path: &Path, text: &str, err: &roxmltree::Error, root: &str) -> ModelError {
    use roxmltree::Error as E;
    match err {
        E::UnexpectedEndOfStream | E::UnclosedRootNode => {
            let (line, column) = end_position(text);
            ModelError::syntax(path, "the file ends inside an XML element")
                .at(line, column)
                .with_hint(format!(
                    "the file looks truncated: close every element, ending with </{root}>"
                ))
        }
        E::NoRootNode => {
            let what = if text.trim().is_empty() {
                "the file is empty"
            } else {
                "the file holds no XML element"
            };
            ModelError::syntax(path, what)
                .at(1, 1)
                .with_hint(format!("the file must hold one <{root}> element"))
        }
        _ => {
            let pos = err.pos();
            ModelError::syntax(path, format!("not well-formed XML: {err}"))
                .at(pos.row, pos.col)
                .with_hint("fix the XML syntax at this position (unclosed or mismatched tags, unquoted attributes)")
        }
    }
}

/// The 1-based line and column just past the end of `text`.
fn end_position(text: &str) -> (u32, u32) {
    let last_line = text.rsplit('\n').next().unwrap_or_default();
    let line = text.matches('\n').count() + 1;
    let column = last_line.chars().count() + 1;
    let clamp = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
    (clamp(line), clamp(column))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_truncated_document_is_reported_at_its_end() {
        let text = "<robot name=\"r\">\n  <link name=\"a\">\n";
        let err = roxmltree::Document::parse(text).expect_err("truncated");
        let e = xml_error(Path::new("t.urdf"), text, &err, "robot");
        assert!(matches!(e, ModelError::Syntax(_)), "{e}");
        assert_eq!(e.diagnostic().position, Some((3, 1)));
    }
}
