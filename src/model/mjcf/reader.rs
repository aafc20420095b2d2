//! XML ⇒ an owned element tree with `<include>`s spliced in and every element and attribute
//! tagged with its file, line and column.
//!
//! roxmltree documents borrow their text, and an included file is a separate document, so the
//! loader works on this owned copy instead: one tree for the whole model, positions intact.

use std::collections::HashSet;
use std::fmt;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use crate::model::ModelError;

/// Where something was written: file and 1-based line/column.
#[derive(Clone, Debug)]
pub(super) struct Pos {
    pub file: Rc<Path>,
    pub line: u32,
    pub col: u32,
}

impl Pos {
    /// An error located here.
    pub fn error(&self, message: impl Into<String>) -> ModelError {
        ModelError::new(&self.file, message).at(self.line, self.col)
    }
}

/// One attribute value and where it was written.
#[derive(Clone, Debug)]
pub(super) struct Attr {
    pub value: String,
    pub pos: Pos,
}

/// One XML element of the model.
#[derive(Debug)]
pub(super) struct Element {
    pub tag: String,
    pub attrs: Vec<(String, Attr)>,
    pub children: Vec<Element>,
    pub pos: Pos,
}

impl Element {
    /// The attribute `name` as written on this element.
    pub fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|(n, _)| n == name).map(|(_, a)| a)
    }

    /// The value of attribute `name` as written on this element.
    pub fn value(&self, name: &str) -> Option<&str> {
        self.attr(name).map(|a| a.value.as_str())
    }

    /// Child elements called `tag`, in file order.
    pub fn children_named<'a>(&'a self, tag: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.tag == tag)
    }

    /// An error about this element, located at it and naming it.
    pub fn error(&self, message: impl Into<String>) -> ModelError {
        self.pos.error(message).in_element(self.to_string())
    }
}

/// `joint 'j4'` when named, else `<joint>`.
impl fmt::Display for Element {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.value("name") {
            Some(name) => write!(f, "{} '{name}'", self.tag),
            None => write!(f, "<{}>", self.tag),
        }
    }
}

/// Reads the model `text` of file `path`: its `<mujoco>` root, includes spliced in.
pub(super) fn read(path: &Path, text: &str) -> Result<Element, ModelError> {
    let main_dir = directory_of(path);
    let mut reader = Reader {
        main_dir,
        open: HashSet::new(),
    };
    let root = reader.document(path, text)?;
    if root.tag != "mujoco" {
        return Err(root
            .pos
            .error(format!("the root element is <{}>, not <mujoco>", root.tag))
            .with_hint(
                "an MJCF model starts with <mujoco model=\"...\">; for URDF use a .urdf file",
            ));
    }
    Ok(root)
}

fn directory_of(path: &Path) -> PathBuf {
    path.parent().map(Path::to_path_buf).unwrap_or_default()
}

struct Reader {
    /// Directory of the main model file, MuJoCo's base for include paths.
    main_dir: PathBuf,
    /// Files on the current include chain, to catch cycles.
    open: HashSet<PathBuf>,
}

impl Reader {
    /// Parses one file into its root element.
    fn document(&mut self, path: &Path, text: &str) -> Result<Element, ModelError> {
        let doc = roxmltree::Document::parse(text)
            .map_err(|e| crate::model::syntax::xml_error(path, text, &e, "mujoco"))?;
        let file: Rc<Path> = Rc::from(path);
        let key = identity(path);
        self.open.insert(key.clone());
        let root = self.element(&doc, doc.root_element(), &file);
        self.open.remove(&key);
        root
    }

    fn element(
        &mut self,
        doc: &roxmltree::Document,
        node: roxmltree::Node,
        file: &Rc<Path>,
    ) -> Result<Element, ModelError> {
        let pos = position(doc, node.range().start, file);
        let attrs = node
            .attributes()
            .map(|a| {
                let attr = Attr {
                    value: a.value().to_string(),
                    pos: position(doc, a.range().start, file),
                };
                (a.name().to_string(), attr)
            })
            .collect();
        let mut children = Vec::new();
        for child in node.children().filter(roxmltree::Node::is_element) {
            if child.tag_name().name() == "include" {
                children.extend(self.include(doc, child, file)?);
            } else {
                children.push(self.element(doc, child, file)?);
            }
        }
        Ok(Element {
            tag: node.tag_name().name().to_string(),
            attrs,
            children,
            pos,
        })
    }

    /// The children of the root of the file named by `<include file>`.
    fn include(
        &mut self,
        doc: &roxmltree::Document,
        node: roxmltree::Node,
        file: &Rc<Path>,
    ) -> Result<Vec<Element>, ModelError> {
        let pos = position(doc, node.range().start, file);
        let Some(name) = node.attribute("file") else {
            return Err(pos
                .error("<include> has no 'file' attribute")
                .with_hint("write <include file=\"other.xml\"/>"));
        };
        let target = self.resolve(Path::new(name), file);
        if self.open.contains(&identity(&target)) {
            return Err(pos
                .error(format!(
                    "include cycle: '{}' includes itself",
                    target.display()
                ))
                .in_element(format!("include '{name}'"))
                .with_hint("remove the <include> that leads back to a file being read"));
        }
        let text = std::fs::read_to_string(&target).map_err(|e| {
            pos.error(format!("cannot read included file '{}': {e}", target.display()))
                .in_element(format!("include '{name}'"))
                .with_hint("include paths are relative to the including file's directory or the main model's directory")
        })?;
        Ok(self.document(&target, &text)?.children)
    }

    /// An include path: relative to the including file's directory if it exists there, else to
    /// the main model's directory (MuJoCo's rule).
    fn resolve(&self, name: &Path, including: &Path) -> PathBuf {
        if name.is_absolute() {
            return name.to_path_buf();
        }
        let beside = directory_of(including).join(name);
        if beside.exists() {
            beside
        } else {
            self.main_dir.join(name)
        }
    }
}

/// A file's identity for cycle detection: its canonical path when it exists.
fn identity(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

fn position(doc: &roxmltree::Document, offset: usize, file: &Rc<Path>) -> Pos {
    let at = doc.text_pos_at(offset);
    Pos {
        file: Rc::clone(file),
        line: at.row,
        col: at.col,
    }
}
