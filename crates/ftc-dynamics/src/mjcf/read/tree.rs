//! The MJCF element tree with `<include file>` spliced in, as MuJoCo does
//! before anything else: the included file's root must be `<mujoco>` and
//! its children take the include's place; paths are relative to the folder
//! of the top-level file; a file is included at most once (MuJoCo refuses
//! repeats, and that also stops include cycles). Every element keeps its
//! file and line so messages can point at it.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use crate::error::ModelError;

/// One element: tag, attributes in file order, children, where it was read.
#[derive(Debug)]
pub(crate) struct El {
    pub tag: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<El>,
    pub file: Rc<str>,
    pub line: u32,
}

impl El {
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// `<tag name="...">` or `<tag>`, for messages.
    pub fn label(&self) -> String {
        match self.attr("name") {
            Some(n) => format!("<{} name=\"{n}\">", self.tag),
            None => format!("<{}>", self.tag),
        }
    }

    pub fn err(&self, problem: impl Into<String>) -> ModelError {
        ModelError::Mjcf { file: self.file.to_string(), line: self.line, element: self.label(), problem: problem.into() }
    }

    pub fn kids<'a>(&'a self, tag: &'a str) -> impl Iterator<Item = &'a El> + 'a {
        self.children.iter().filter(move |c| c.tag == tag)
    }
}

struct Reader {
    /// Folder of the top-level file (None: text without a file, no includes).
    base: Option<PathBuf>,
    seen: HashSet<PathBuf>,
}

/// The tree of the file at `path`, includes resolved.
pub(crate) fn read_file(path: &Path) -> Result<El, ModelError> {
    let text = std::fs::read_to_string(path).map_err(|e| ModelError::Mjcf { file: path.display().to_string(), line: 0, element: "<mujoco>".into(), problem: format!("cannot read the file: {e}") })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut r = Reader { base: Some(base), seen: HashSet::from([path.canonicalize().unwrap_or_else(|_| path.to_path_buf())]) };
    r.parse(&text, &path.display().to_string())
}

/// The tree of MJCF text; `label` names it in messages. `<include>` is
/// refused (there is no folder to resolve it in).
pub(crate) fn read_str(text: &str, label: &str) -> Result<El, ModelError> {
    Reader { base: None, seen: HashSet::new() }.parse(text, label)
}

impl Reader {
    fn parse(&mut self, text: &str, file: &str) -> Result<El, ModelError> {
        let doc = roxmltree::Document::parse(text).map_err(|e| ModelError::Mjcf { file: file.to_string(), line: e.pos().row, element: "XML".into(), problem: format!("malformed XML: {e}") })?;
        let file: Rc<str> = Rc::from(file);
        let root = self.convert(&doc, doc.root_element(), &file)?;
        if root.tag != "mujoco" {
            return Err(root.err("the root element must be <mujoco>"));
        }
        Ok(root)
    }

    fn convert(&mut self, doc: &roxmltree::Document, node: roxmltree::Node, file: &Rc<str>) -> Result<El, ModelError> {
        let line = doc.text_pos_at(node.range().start).row;
        let attrs = node.attributes().map(|a| (a.name().to_string(), a.value().to_string())).collect();
        let mut el = El { tag: node.tag_name().name().to_string(), attrs, children: vec![], file: file.clone(), line };
        for c in node.children().filter(roxmltree::Node::is_element) {
            let child = self.convert(doc, c, file)?;
            if child.tag == "include" {
                el.children.extend(self.include(&child)?);
            } else {
                el.children.push(child);
            }
        }
        Ok(el)
    }

    fn include(&mut self, inc: &El) -> Result<Vec<El>, ModelError> {
        let name = inc.attr("file").ok_or_else(|| inc.err("needs a file attribute"))?;
        let base = self.base.as_ref().ok_or_else(|| inc.err(format!("file=\"{name}\": MJCF text without a file cannot include; load it from a file")))?;
        let path = base.join(name);
        let key = path.canonicalize().unwrap_or_else(|_| path.clone());
        if !self.seen.insert(key) {
            return Err(inc.err(format!("file=\"{name}\" is included twice (or includes itself); MuJoCo allows each file once")));
        }
        let text = std::fs::read_to_string(&path).map_err(|e| inc.err(format!("file=\"{name}\": cannot read {}: {e}", path.display())))?;
        let root = self.parse(&text, &path.display().to_string())?;
        Ok(root.children)
    }
}
