//! MJCF `<default>` classes, resolved as MuJoCo does: the top-level
//! `<default>` is class `main`; a nested `<default class="X">` inherits every
//! attribute of its parent class it does not set. An element takes its
//! class from its own `class` attribute, else from the `childclass` of the
//! nearest enclosing body (or frame) that has one, else `main`; an
//! attribute the element does not set comes from that class's `<joint>`
//! (`<geom>`, ...) entry, walking up the class tree.

use std::collections::HashMap;

use super::tree::El;
use crate::error::ModelError;

struct Class {
    parent: Option<String>,
    /// Element tag -> attributes this class sets for it.
    elems: HashMap<String, Vec<(String, String)>>,
}

pub(crate) struct Defaults {
    classes: HashMap<String, Class>,
}

impl Defaults {
    pub fn of(root: &El) -> Result<Self, ModelError> {
        let mut d = Defaults { classes: HashMap::from([("main".to_string(), Class { parent: None, elems: HashMap::new() })]) };
        for top in root.kids("default") {
            if let Some(c) = top.attr("class").filter(|c| *c != "main") {
                return Err(top.err(format!("class=\"{c}\": the top-level <default> is class main; nest other classes inside it")));
            }
            d.add("main", None, top)?;
        }
        Ok(d)
    }

    fn add(&mut self, name: &str, parent: Option<&str>, el: &El) -> Result<(), ModelError> {
        if name != "main" || parent.is_some() {
            if self.classes.contains_key(name) {
                return Err(el.err(format!("default class '{name}' is defined twice")));
            }
            self.classes.insert(name.to_string(), Class { parent: parent.map(str::to_string), elems: HashMap::new() });
        }
        for c in &el.children {
            if c.tag == "default" {
                let child = c.attr("class").ok_or_else(|| c.err("a nested <default> needs a class attribute"))?;
                self.add(child, Some(name), c)?;
            } else {
                let class = self.classes.get_mut(name).expect("class was just inserted");
                class.elems.entry(c.tag.clone()).or_default().extend(c.attrs.iter().cloned());
            }
        }
        Ok(())
    }

    /// Checks that `class` exists (for the element that names it).
    pub fn check(&self, el: &El, class: &str) -> Result<(), ModelError> {
        if self.classes.contains_key(class) {
            Ok(())
        } else {
            let mut names: Vec<&str> = self.classes.keys().map(String::as_str).collect();
            names.sort_unstable();
            Err(el.err(format!("class=\"{class}\" is not a default class; defined: {}", names.join(", "))))
        }
    }

    /// Attribute `key` of `el` (tag `el.tag`) in class `class`: the element's
    /// own value, else the nearest class up the tree that sets it.
    pub fn attr<'a>(&'a self, el: &'a El, class: &str, key: &str) -> Option<&'a str> {
        if let Some(v) = el.attr(key) {
            return Some(v);
        }
        let mut c = Some(class);
        while let Some(name) = c {
            let class = self.classes.get(name)?;
            if let Some(v) = class.elems.get(&el.tag).and_then(|a| a.iter().rev().find(|(k, _)| k == key)) {
                return Some(&v.1);
            }
            c = class.parent.as_deref();
        }
        None
    }
}
