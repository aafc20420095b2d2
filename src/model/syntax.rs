//! Reading XML safely, and saying where things are in it.
//!
//! [`parse_xml`] parses with roxmltree under limits (no DTD, a bounded number of nodes) and
//! reports syntax errors where they are: roxmltree puts an unexpected end of the file at 1:1, so
//! that case is moved to the end of the text, and a DTD is reported as refused, not as bad
//! syntax. [`Positions`] turns byte offsets into lines and columns in time linear in the text
//! when asked in file order (roxmltree's own `text_pos_at` scans from the start each time).

use std::cell::Cell;
use std::path::Path;

use super::ModelError;

/// The most XML nodes (elements, text, comments) a file may hold.
pub(crate) const MAX_XML_NODES: u32 = 4_000_000;

/// The deepest nesting of elements in a model file. MuJoCo's XML reader (tinyxml2) stops at
/// 500; the loaders here have no recursion, so the bound only keeps absurd files out.
pub(crate) const MAX_XML_DEPTH: usize = 100_000;

/// Parses `text` (read from `path`) as XML without DTDs and with at most [`MAX_XML_NODES`]
/// nodes; `root` names the expected root element (`mujoco`, `robot`) for the hints.
pub(crate) fn parse_xml<'t>(
    path: &Path,
    text: &'t str,
    root: &str,
) -> Result<roxmltree::Document<'t>, ModelError> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: MAX_XML_NODES,
        entity_resolver: None,
    };
    let doc = roxmltree::Document::parse_with_options(text, options)
        .map_err(|e| xml_error(path, text, &e, root))?;
    // Depth by node id, parents before children in document order.
    let mut depth = vec![0usize; doc.descendants().count() + 1];
    for node in doc.descendants().filter(roxmltree::Node::is_element) {
        let parent = node.parent().map_or(0, |p| depth[p.id().get_usize()]);
        let d = parent + 1;
        depth[node.id().get_usize()] = d;
        if d > MAX_XML_DEPTH {
            let (line, column) = Positions::new(text).at(node.range().start);
            return Err(ModelError::syntax(
                path,
                format!("elements are nested more than {MAX_XML_DEPTH} deep"),
            )
            .at(line, column)
            .with_hint("a robot model nests bodies tens deep, not thousands"));
        }
    }
    Ok(doc)
}

/// Byte offsets ⇒ 1-based line and column (in characters) of one text.
pub(crate) struct Positions<'t> {
    text: &'t str,
    /// Byte offset of the start of each line.
    line_starts: Vec<usize>,
    /// The last answer, (offset, line index, column), to go on from.
    last: Cell<(usize, usize, u32)>,
}

impl<'t> Positions<'t> {
    pub fn new(text: &'t str) -> Self {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Positions {
            text,
            line_starts,
            last: Cell::new((0, 0, 1)),
        }
    }

    /// The line and column of byte `offset`: O(log lines) for the line, and for the column the
    /// characters since the last answer (when it is on the same line, before `offset`) or since
    /// the start of the line.
    pub fn at(&self, offset: usize) -> (u32, u32) {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.line_starts.partition_point(|&s| s <= offset) - 1;
        let (last_offset, last_line, last_column) = self.last.get();
        let (from, base) = if last_line == line && last_offset <= offset {
            (last_offset, last_column)
        } else {
            (self.line_starts[line], 1)
        };
        let column = base + self.text[from..offset].chars().count() as u32;
        self.last.set((offset, line, column));
        let clamp = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
        (clamp(line + 1), column)
    }
}

/// The error for a document that roxmltree cannot parse; `root` names the expected root
/// element (`mujoco`, `robot`) for the hints.
pub(crate) fn xml_error(path: &Path, text: &str, err: &roxmltree::Error, root: &str) -> ModelError {
    use roxmltree::Error as E;
    match err {
        E::DtdDetected => {
            let offset = text.find("<!DOCTYPE").unwrap_or(0);
            let (line, column) = Positions::new(text).at(offset);
            ModelError::syntax(
                path,
                "the file has a document type declaration (<!DOCTYPE …>): DTDs and entities are refused, for safety",
            )
            .at(line, column)
            .with_hint("remove the <!DOCTYPE …> declaration: robot models need none, and entities that expand text are a way to exhaust the memory")
        }
        E::NodesLimitReached => ModelError::syntax(
            path,
            format!("the file holds more than {MAX_XML_NODES} XML nodes"),
        )
        .with_hint(
            "a robot model has thousands of elements: check that this is the file you meant",
        ),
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
