//! Scenarios as TOML text: written by the serializer (so a built-in round-trips exactly) and
//! read with every problem reported at once, each with its line and key path.

use std::ops::Range;

use toml_edit::{Document, DocumentMut, Item, Value};

use super::*;

/// One problem in a scenario file.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioDiagnostic {
    /// 1-based line of the key (None if the key is absent, e.g. a missing field).
    pub line: Option<usize>,
    /// Key path, e.g. `controllers.gfxtsmc.gam` or `faults[0].joint`.
    pub key: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

/// Every problem of one scenario file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{} problem(s) in {file}:\n{}", .diagnostics.len(), .diagnostics.iter().map(|d| format!("  {file}:{}: {}: {}", d.line.map_or("-".to_string(), |l| l.to_string()), d.key, d.message)).collect::<Vec<_>>().join("\n"))]
pub struct ScenarioTextError {
    /// The file as named by the caller.
    pub file: String,
    /// A syntax error alone, or the unknown keys and bad types, then the range checks.
    pub diagnostics: Vec<ScenarioDiagnostic>,
}

/// Every key of a document with the byte span of its key (or value, for array elements).
struct KeyIndex {
    entries: Vec<(String, Range<usize>)>,
}

impl KeyIndex {
    fn new(doc: &Document<String>) -> Self {
        let mut entries = Vec::new();
        walk_table(doc.as_table(), "", &mut entries);
        Self { entries }
    }

    /// The innermost key whose span contains `span`'s start.
    fn path_at(&self, span: &Range<usize>) -> Option<&str> {
        self.entries.iter().filter(|(_, r)| r.start <= span.start && span.start < r.end.max(r.start + 1)).min_by_key(|(_, r)| r.end - r.start).map(|(p, _)| p.as_str())
    }

    /// Span of a key path, or of its longest present prefix (`initial.position_offset[5]` falls
    /// back to `initial.position_offset`).
    fn span_of(&self, path: &str) -> Option<Range<usize>> {
        let mut p = path;
        loop {
            if let Some((_, r)) = self.entries.iter().find(|(k, _)| k == p) {
                return Some(r.clone());
            }
            let cut = p.rfind(['.', '['])?;
            p = &p[..cut];
        }
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() { key.to_string() } else { format!("{prefix}.{key}") }
}

fn walk_table(t: &toml_edit::Table, prefix: &str, out: &mut Vec<(String, Range<usize>)>) {
    for (k, item) in t.iter() {
        let path = join(prefix, k);
        // Both spans: serde reports unknown keys at the key and bad values at the value.
        for s in [t.key(k).and_then(|key| key.span()), item.span()].into_iter().flatten() {
            out.push((path.clone(), s));
        }
        walk_item(item, &path, out);
    }
}

fn walk_item(item: &Item, path: &str, out: &mut Vec<(String, Range<usize>)>) {
    match item {
        Item::Table(t) => walk_table(t, path, out),
        Item::ArrayOfTables(a) => {
            for (i, t) in a.iter().enumerate() {
                let p = format!("{path}[{i}]");
                if let Some(s) = t.span() {
                    out.push((p.clone(), s));
                }
                walk_table(t, &p, out);
            }
        }
        Item::Value(v) => walk_value(v, path, out),
        Item::None => {}
    }
}

fn walk_value(v: &Value, path: &str, out: &mut Vec<(String, Range<usize>)>) {
    match v {
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                let p = format!("{path}[{i}]");
                if let Some(s) = x.span() {
                    out.push((p.clone(), s));
                }
                walk_value(x, &p, out);
            }
        }
        Value::InlineTable(t) => {
            for (k, x) in t.iter() {
                let p = join(path, k);
                for s in [t.key(k).and_then(|key| key.span()), x.span()].into_iter().flatten() {
                    out.push((p.clone(), s));
                }
                walk_value(x, &p, out);
            }
        }
        _ => {}
    }
}

fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Removes the key at a dotted/indexed path from a mutable document; false if not found.
fn remove_path(doc: &mut DocumentMut, path: &str) -> bool {
    let mut parts: Vec<(String, Option<usize>)> = Vec::new();
    for seg in path.split('.') {
        match seg.split_once('[') {
            Some((k, rest)) => parts.push((k.to_string(), rest.trim_end_matches(']').parse().ok())),
            None => parts.push((seg.to_string(), None)),
        }
    }
    let Some(((last, None), init)) = parts.split_last().map(|(l, i)| (l.clone(), i)) else { return false };
    let mut table: &mut dyn toml_edit::TableLike = doc.as_table_mut();
    for (k, idx) in init {
        let Some(item) = table.get_mut(k) else { return false };
        let next: Option<&mut dyn toml_edit::TableLike> = match (item, idx) {
            (Item::ArrayOfTables(a), Some(i)) => a.get_mut(*i).map(|t| t as &mut dyn toml_edit::TableLike),
            (Item::Value(Value::Array(a)), Some(i)) => a.get_mut(*i).and_then(|v| v.as_inline_table_mut()).map(|t| t as &mut dyn toml_edit::TableLike),
            (it, None) => it.as_table_like_mut(),
            _ => None,
        };
        match next {
            Some(t) => table = t,
            None => return false,
        }
    }
    table.remove(&last).is_some()
}

impl Scenario {
    /// The scenario as TOML, in the serializer's canonical form.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario is always representable in TOML")
    }

    /// Parses and validates a scenario file; `file` names it in messages.
    pub fn from_toml(text: &str, file: &str) -> Result<Scenario, ScenarioTextError> {
        parse_checked(text, file, |s: &Scenario| match s.validate() {
            Err(ScenarioError::Invalid { errors, .. }) => errors,
            _ => Vec::new(),
        })
    }
}

/// Parses a TOML file of any of ftc's file kinds (scenarios, campaigns) with every problem
/// reported at once: the syntax error alone, or every unknown key and bad type, then every
/// range check of `check`, each with its line and key path; `file` names it in messages.
pub fn parse_checked<T: serde::de::DeserializeOwned>(text: &str, file: &str, check: impl Fn(&T) -> Vec<FieldError>) -> Result<T, ScenarioTextError> {
    let err = |diagnostics| ScenarioTextError { file: file.into(), diagnostics };
    let doc = match Document::parse(text.to_string()) {
        Ok(d) => d,
        Err(e) => {
            let line = e.span().map(|s| line_of(text, s.start));
            return Err(err(vec![ScenarioDiagnostic { line, key: "(syntax)".into(), message: e.message().trim().to_string() }]));
        }
    };
    let index = KeyIndex::new(&doc);
    let mut diagnostics = Vec::new();
    let mut current = text.to_string();
    // Unknown keys are removed one by one so that all of them are reported, not the first.
    let scenario = loop {
        match toml::from_str::<T>(&current) {
            Ok(s) => break Some(s),
            Err(e) => {
                let cur_doc = Document::parse(current.clone()).ok();
                let path = e.span().zip(cur_doc.as_ref()).and_then(|(s, d)| KeyIndex::new(d).path_at(&s).map(str::to_string));
                let message = e.message().trim().to_string();
                let key = path.clone().unwrap_or_else(|| "(top level)".into());
                let line = index.span_of(&key).map(|s| line_of(text, s.start));
                diagnostics.push(ScenarioDiagnostic { line, key: key.clone(), message: message.clone() });
                let removable = message.starts_with("unknown field") && diagnostics.len() < 100;
                let mut m: DocumentMut = match current.parse() {
                    Ok(m) => m,
                    Err(_) => break None,
                };
                if !(removable && path.is_some() && remove_path(&mut m, &key)) {
                    break None;
                }
                current = m.to_string();
            }
        }
    };
    if let Some(s) = &scenario {
        for fe in check(s) {
            let line = index.span_of(&fe.field).map(|r| line_of(text, r.start));
            diagnostics.push(ScenarioDiagnostic { line, key: fe.field.clone(), message: format!("{} = {}: {}", fe.field, fe.value, fe.allowed) });
        }
    }
    match scenario {
        Some(s) if diagnostics.is_empty() => Ok(s),
        _ => Err(err(diagnostics)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_round_trip_through_toml() {
        for name in SCENARIOS {
            let s = Scenario::builtin(name).unwrap();
            let text = s.to_toml();
            let back = Scenario::from_toml(&text, name).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(back, s);
            assert_eq!(back.to_toml(), text);
        }
    }

    #[test]
    fn every_unknown_key_and_bad_value_is_reported_with_its_line() {
        let text = Scenario::paper_fault().to_toml();
        let text = text.replacen("gam = 0.75", "gam = 1.25\ngamma = 3.0", 1).replacen("kp = 200.0", "kp = -1.0\nki = 2.0", 1);
        let e = Scenario::from_toml(&text, "x.toml").unwrap_err();
        let msg = e.to_string();
        let line = |needle: &str| text.lines().position(|l| l.trim_start().starts_with(needle)).unwrap() + 1;
        assert!(msg.contains(&format!("x.toml:{}: controllers.gfxtsmc.gamma: unknown field `gamma`", line("gamma ="))), "{msg}");
        assert!(msg.contains(&format!("x.toml:{}: controllers.ctc.ki: unknown field", line("ki ="))), "{msg}");
        assert!(msg.contains(&format!("x.toml:{}: controllers.gfxtsmc.gam: controllers.gfxtsmc.gam = 1.25: must lie in (0.5, 1)", line("gam ="))), "{msg}");
        assert!(msg.contains("controllers.ctc.kp = -1: must be a finite number > 0"), "{msg}");
        assert_eq!(e.diagnostics.len(), 4, "{msg}");
    }

    #[test]
    fn syntax_and_type_errors_name_the_line() {
        let e = Scenario::from_toml("name = \"a\"\n[timing\n", "bad.toml").unwrap_err();
        assert_eq!(e.diagnostics[0].line, Some(2), "{e}");
        let text = Scenario::paper_fault().to_toml().replacen("duration = 40.0", "duration = \"long\"", 1);
        let e = Scenario::from_toml(&text, "t.toml").unwrap_err();
        assert!(e.to_string().contains("timing.duration"), "{e}");
    }
}
