//! Arrays written with more (or fewer) elements than the key holds: serde reads a fixed-size
//! array such as a point `[x, y]` from its first elements and silently drops the rest, so the
//! written document is compared with what was decoded (docs/design.md §6).

use toml::de::{DeTable, DeValue};

/// The first array in `text` whose length differs from the same key's array in `decoded`, as
/// (dotted key, byte offset of the array, written length, decoded length).
pub fn first_length_mismatch(
    text: &str,
    decoded: &toml::Value,
) -> Option<(String, usize, usize, usize)> {
    let doc = DeTable::parse(text).ok()?;
    let toml::Value::Table(t) = decoded else {
        return None;
    };
    walk_table("", doc.get_ref(), t)
}

fn walk_table(
    prefix: &str,
    written: &DeTable<'_>,
    decoded: &toml::Table,
) -> Option<(String, usize, usize, usize)> {
    for (k, v) in written.iter() {
        let path = if prefix.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{prefix}.{}", k.get_ref())
        };
        if let Some(d) = decoded.get(k.get_ref().as_ref() as &str)
            && let Some(found) = walk_value(&path, v, d)
        {
            return Some(found);
        }
    }
    None
}

fn walk_value(
    path: &str,
    written: &toml::Spanned<DeValue<'_>>,
    decoded: &toml::Value,
) -> Option<(String, usize, usize, usize)> {
    match (written.get_ref(), decoded) {
        (DeValue::Table(w), toml::Value::Table(d)) => walk_table(path, w, d),
        (DeValue::Array(w), toml::Value::Array(d)) => {
            if w.len() != d.len() {
                return Some((path.to_string(), written.span().start, w.len(), d.len()));
            }
            w.iter()
                .zip(d)
                .enumerate()
                .find_map(|(i, (wi, di))| walk_value(&format!("{path}[{i}]"), wi, di))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize, serde::Deserialize)]
    struct Doc {
        p: [f64; 2],
        list: Vec<[f64; 2]>,
    }

    fn check(text: &str) -> Option<(String, usize, usize, usize)> {
        let d: Doc = toml::from_str(text).unwrap();
        first_length_mismatch(text, &toml::Value::try_from(&d).unwrap())
    }

    #[test]
    fn finds_dropped_elements_at_any_depth() {
        assert_eq!(check("p = [1.0, 2.0]\nlist = [[1.0, 2.0]]\n"), None);
        let t = "p = [1.0, 2.0]\nlist = [[1.0, 2.0], [3.0, 4.0, 5.0]]\n";
        // Whether serde drops the third element or not, a mismatch must not pass unnoticed:
        // either the decode fails or the check names the key.
        if let Ok(d) = toml::from_str::<Doc>(t) {
            let m = first_length_mismatch(t, &toml::Value::try_from(&d).unwrap());
            let (key, off, n, k) = m.expect("a dropped element is found");
            assert_eq!((key.as_str(), n, k), ("list[1]", 3, 2));
            assert_eq!(&t[off..off + 1], "[");
        }
    }
}
