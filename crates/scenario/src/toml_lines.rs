//! Mapping scenario-file keys to lines and byte offsets to keys, so that every error can say
//! `file:line: key: message` (docs/design.md §4, §6).
//!
//! The TOML text is parsed once more into `toml::de::DeTable`, which keeps the byte span of
//! every key and value. Two questions are answered from it: "which key holds this byte offset"
//! (for serde errors, which carry a span) and "on which line is this dotted key" (for
//! validation errors, which carry a key such as `robot.length_um`).

use toml::de::{DeTable, DeValue};

/// One key or value found in the document: its dotted path and its byte span.
#[derive(Debug, Clone)]
struct Entry {
    path: String,
    key_start: usize,
    value_span: std::ops::Range<usize>,
}

/// An index of every key in a TOML document.
#[derive(Debug, Clone, Default)]
pub struct KeyIndex {
    entries: Vec<Entry>,
    line_starts: Vec<usize>,
}

fn walk(prefix: &str, table: &DeTable<'_>, out: &mut Vec<Entry>) {
    for (k, v) in table.iter() {
        let path = if prefix.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{prefix}.{}", k.get_ref())
        };
        out.push(Entry {
            path: path.clone(),
            key_start: k.span().start,
            value_span: v.span(),
        });
        walk_value(&path, v.get_ref(), out);
    }
}

fn walk_value(path: &str, v: &DeValue<'_>, out: &mut Vec<Entry>) {
    match v {
        DeValue::Table(t) => walk(path, t, out),
        DeValue::Array(a) => {
            for (i, item) in a.iter().enumerate() {
                let p = format!("{path}[{i}]");
                out.push(Entry {
                    path: p.clone(),
                    key_start: item.span().start,
                    value_span: item.span(),
                });
                walk_value(&p, item.get_ref(), out);
            }
        }
        _ => {}
    }
}

impl KeyIndex {
    /// Indexes `text`. A document that does not parse gives an index with only line numbers
    /// (the parse error itself then carries the position).
    pub fn new(text: &str) -> Self {
        let mut entries = Vec::new();
        if let Ok(doc) = DeTable::parse(text) {
            walk("", doc.get_ref(), &mut entries);
        }
        let mut line_starts = vec![0];
        line_starts.extend(
            text.bytes()
                .enumerate()
                .filter(|(_, b)| *b == b'\n')
                .map(|(i, _)| i + 1),
        );
        KeyIndex {
            entries,
            line_starts,
        }
    }

    /// 1-based line of byte `offset`.
    pub fn line_of_offset(&self, offset: usize) -> usize {
        match self.line_starts.binary_search(&offset) {
            Ok(i) => i + 1,
            Err(i) => i,
        }
    }

    /// The innermost key whose key or value covers byte `offset`, as a dotted path
    /// (`world.obstacles[1].circle.radius`).
    pub fn key_at(&self, offset: usize) -> Option<String> {
        self.entries
            .iter()
            .filter(|e| {
                (e.key_start <= offset && offset < e.value_span.end.max(e.key_start + 1))
                    || e.value_span.contains(&offset)
            })
            .max_by_key(|e| e.key_start)
            .map(|e| e.path.clone())
    }

    /// 1-based line where the dotted key `path` is written, if the file writes it. When the key
    /// itself is absent, the line of its closest written ancestor (e.g. the `[robot]` header
    /// for `robot.length_um`) is not returned: the value came from a default.
    pub fn line_of_key(&self, path: &str) -> Option<usize> {
        self.entries
            .iter()
            .find(|e| e.path == path)
            .map(|e| self.line_of_offset(e.key_start))
    }

    /// Every float in the document that is NaN or infinite, as (dotted key, line).
    pub fn non_finite_floats(text: &str) -> Vec<(String, usize)> {
        let idx = KeyIndex::new(text);
        let mut out = Vec::new();
        if let Ok(doc) = DeTable::parse(text) {
            collect_non_finite("", doc.get_ref(), &idx, &mut out);
        }
        out
    }
}

fn float_is_non_finite(v: &DeValue<'_>) -> bool {
    match v {
        DeValue::Float(f) => {
            let s = f.as_str().trim_start_matches(['+', '-']);
            s == "nan" || s == "inf"
        }
        _ => false,
    }
}

fn collect_non_finite(
    prefix: &str,
    table: &DeTable<'_>,
    idx: &KeyIndex,
    out: &mut Vec<(String, usize)>,
) {
    for (k, v) in table.iter() {
        let path = if prefix.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{prefix}.{}", k.get_ref())
        };
        collect_value(&path, v, idx, out);
    }
}

fn collect_value(
    path: &str,
    v: &toml::Spanned<DeValue<'_>>,
    idx: &KeyIndex,
    out: &mut Vec<(String, usize)>,
) {
    match v.get_ref() {
        DeValue::Table(t) => collect_non_finite(path, t, idx, out),
        DeValue::Array(a) => {
            for (i, item) in a.iter().enumerate() {
                collect_value(&format!("{path}[{i}]"), item, idx, out);
            }
        }
        other => {
            if float_is_non_finite(other) {
                out.push((path.to_string(), idx.line_of_offset(v.span().start)));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "name = \"x\"\n\n[robot]\nlength_um = 75.0\n\n[world]\nobstacles = [\n  { circle = { center = [1.0, 2.0], radius = 3.0 } },\n]\n";

    #[test]
    fn finds_lines_of_keys() {
        let idx = KeyIndex::new(DOC);
        assert_eq!(idx.line_of_key("name"), Some(1));
        assert_eq!(idx.line_of_key("robot.length_um"), Some(4));
        assert_eq!(idx.line_of_key("world.obstacles[0].circle.radius"), Some(8));
        assert_eq!(idx.line_of_key("robot.width_um"), None);
    }

    #[test]
    fn finds_key_at_offset() {
        let idx = KeyIndex::new(DOC);
        let off = DOC.find("radius").unwrap();
        assert_eq!(
            idx.key_at(off).as_deref(),
            Some("world.obstacles[0].circle.radius")
        );
        let off = DOC.find("75.0").unwrap();
        assert_eq!(idx.key_at(off).as_deref(), Some("robot.length_um"));
    }

    #[test]
    fn flags_nan_and_inf() {
        let bad = KeyIndex::non_finite_floats("a = 1.0\n[b]\nc = nan\nd = [1.0, -inf]\n");
        assert_eq!(bad, vec![("b.c".to_string(), 3), ("b.d[1]".to_string(), 4)]);
    }
}
