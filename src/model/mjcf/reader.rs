//! XML ⇒ an owned element tree with `<include>`s spliced in and every element and attribute
//! tagged with its file, line and column.
//!
//! roxmltree documents borrow their text, and an included file is a separate document, so the
//! loader works on this owned copy instead: one tree for the whole model, positions intact.

use std::collections::{HashMap, HashSet};
use std::fmt;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use crate::model::ModelError;
use crate::model::syntax::Positions;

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

/// Dropped with a stack rather than by recursion: a deeply nested tree must not overflow the
/// call stack on the way out either.
impl Drop for Element {
    fn drop(&mut self) {
        let mut pending = std::mem::take(&mut self.children);
        while let Some(mut element) = pending.pop() {
            pending.append(&mut element.children);
        }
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

/// The most elements a model may have, its included files' counted in: a robot of hundreds of
/// bodies has thousands; the limit keeps a generated or hostile file from filling the memory.
pub(crate) const MAX_ELEMENTS: usize = 1_000_000;

/// The deepest chain of files including each other.
const MAX_INCLUDE_DEPTH: usize = 64;

/// The element tree of a model, and where each included file was included from.
pub(super) struct Document {
    pub root: Element,
    includes: Includes,
}

impl Document {
    /// `error`, with a note for every `<include>` that led to the file it is in.
    pub fn annotate(&self, error: ModelError) -> ModelError {
        self.includes.annotate(error)
    }
}

/// For each included file, the `<include>` element that first brought it in.
#[derive(Default)]
struct Includes(HashMap<PathBuf, (Pos, String)>);

impl Includes {
    fn annotate(&self, mut error: ModelError) -> ModelError {
        let mut file = error.diagnostic().file.clone();
        let mut seen = HashSet::new();
        while let Some((pos, name)) = self.0.get(&file) {
            if !seen.insert(file.clone()) {
                break;
            }
            error = error.with_note(format!(
                "included from {}:{}:{}: <include file=\"{name}\">",
                pos.file.display(),
                pos.line,
                pos.col
            ));
            file = pos.file.to_path_buf();
        }
        error
    }
}

/// Reads the model `text` of file `path`: its `<mujoco>` root, includes spliced in.
pub(super) fn read(path: &Path, text: &str) -> Result<Document, ModelError> {
    let mut reader = Reader {
        main_dir: directory_of(path),
        open: Vec::new(),
        includes: Includes::default(),
        bytes: text.len() as u64,
        elements: 0,
    };
    let root = match reader.document(path, text) {
        Ok(root) => root,
        Err(e) => return Err(reader.includes.annotate(e)),
    };
    if root.tag != "mujoco" {
        return Err(root
            .pos
            .error(format!("the root element is <{}>, not <mujoco>", root.tag))
            .with_hint(
                "an MJCF model starts with <mujoco model=\"...\">; for URDF use a .urdf file",
            ));
    }
    Ok(Document {
        root,
        includes: reader.includes,
    })
}

fn directory_of(path: &Path) -> PathBuf {
    path.parent().map(Path::to_path_buf).unwrap_or_default()
}

struct Reader {
    /// Directory of the main model file, MuJoCo's base for include paths.
    main_dir: PathBuf,
    /// Files on the current include chain, to catch cycles.
    open: Vec<PathBuf>,
    includes: Includes,
    /// Bytes read so far, the main file's and every included file's.
    bytes: u64,
    /// Elements made so far.
    elements: usize,
}

/// An element being made: it, and the children of its XML node still to read.
type Open<'a, 'input> = (Element, roxmltree::Children<'a, 'input>);

impl Reader {
    /// Parses one file into its root element.
    fn document(&mut self, path: &Path, text: &str) -> Result<Element, ModelError> {
        let doc = crate::model::syntax::parse_xml(path, text, "mujoco")?;
        let file: Rc<Path> = Rc::from(path);
        self.open.push(identity(path));
        let root = self.tree(&doc, &file);
        self.open.pop();
        root
    }

    /// The element tree of `doc`, made depth first with a stack of its own rather than by
    /// recursion, so that no nesting depth can overflow the call stack.
    fn tree(&mut self, doc: &roxmltree::Document, file: &Rc<Path>) -> Result<Element, ModelError> {
        let at = Positions::new(doc.input_text());
        let root = doc.root_element();
        let mut stack: Vec<Open> = vec![(self.element(&at, root, file)?, root.children())];
        loop {
            let Some((_, children)) = stack.last_mut() else {
                // The stack starts non-empty and a pop of its last entry returns below.
                return Err(ModelError::syntax(file, "the file holds no XML element"));
            };
            match children.next() {
                Some(child) if !child.is_element() => {}
                Some(child) if child.tag_name().name() == "include" => {
                    let spliced = self.include(&at, child, file)?;
                    if let Some((parent, _)) = stack.last_mut() {
                        parent.children.extend(spliced);
                    }
                }
                Some(child) => stack.push((self.element(&at, child, file)?, child.children())),
                None => {
                    let Some((done, _)) = stack.pop() else {
                        continue;
                    };
                    match stack.last_mut() {
                        Some((parent, _)) => parent.children.push(done),
                        None => return Ok(done),
                    }
                }
            }
        }
    }

    /// The element of `node`, without its children.
    fn element(
        &mut self,
        at: &Positions,
        node: roxmltree::Node,
        file: &Rc<Path>,
    ) -> Result<Element, ModelError> {
        let pos = position(at, node.range().start, file);
        self.elements += 1;
        if self.elements > MAX_ELEMENTS {
            return Err(pos
                .error(format!(
                    "the model has more than {MAX_ELEMENTS} XML elements (its included files counted in)"
                ))
                .with_hint("a robot model has thousands of elements: check that this is the file you meant"));
        }
        let attrs = node
            .attributes()
            .map(|a| {
                let attr = Attr {
                    value: a.value().to_string(),
                    pos: position(at, a.range().start, file),
                };
                (a.name().to_string(), attr)
            })
            .collect();
        Ok(Element {
            tag: node.tag_name().name().to_string(),
            attrs,
            children: Vec::new(),
            pos,
        })
    }

    /// The children of the root of the file named by `<include file>`.
    fn include(
        &mut self,
        at: &Positions,
        node: roxmltree::Node,
        file: &Rc<Path>,
    ) -> Result<Vec<Element>, ModelError> {
        let pos = position(at, node.range().start, file);
        let Some(name) = node.attribute("file") else {
            return Err(pos
                .error("<include> has no 'file' attribute")
                .with_hint("write <include file=\"other.xml\"/>"));
        };
        let element = format!("include '{name}'");
        let target = self.resolve(Path::new(name), file);
        if self.open.contains(&identity(&target)) {
            return Err(pos
                .error(format!(
                    "include cycle: '{}' includes itself",
                    target.display()
                ))
                .in_element(element)
                .with_hint("remove the <include> that leads back to a file being read"));
        }
        if self.open.len() >= MAX_INCLUDE_DEPTH {
            return Err(pos
                .error(format!(
                    "more than {MAX_INCLUDE_DEPTH} files include each other in a chain"
                ))
                .in_element(element)
                .with_hint("include the parts from fewer levels of files"));
        }
        let budget = crate::model::MAX_MODEL_BYTES.saturating_sub(self.bytes);
        let text = crate::input::read_text(&target, budget).map_err(|e| {
            let too_large = matches!(e, crate::input::ReadError::TooLarge { .. });
            let message = match too_large {
                true => format!(
                    "with '{}' the model's files hold more than {} MiB, the most trajopt reads for a model",
                    target.display(),
                    crate::model::MAX_MODEL_BYTES >> 20
                ),
                false => format!("cannot read included file '{}': {e}", target.display()),
            };
            let hint = match too_large || !e.is_not_found() {
                true => e.hint(),
                false => "include paths are relative to the including file's directory or the main model's directory",
            };
            pos.error(message).in_element(&element).with_hint(hint)
        })?;
        self.bytes += text.len() as u64;
        self.includes
            .0
            .entry(target.clone())
            .or_insert_with(|| (pos.clone(), name.to_string()));
        let mut root = self.document(&target, &text)?;
        Ok(std::mem::take(&mut root.children))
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

fn position(at: &Positions, offset: usize, file: &Rc<Path>) -> Pos {
    let (line, col) = at.at(offset);
    Pos {
        file: Rc::clone(file),
        line,
        col,
    }
}
