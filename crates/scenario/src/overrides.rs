//! Scenario overrides and parameter grids (`helinav montecarlo --set KEY=V1,V2,...`,
//! docs/cluster.md "Parameter sweeps").
//!
//! An override is a dotted scenario key (`disturbance.scale`, `controller.kind`,
//! `actuation.coil_gain`) and one TOML value. It is applied to the scenario file's TOML table
//! *before* the scenario is decoded and validated, so an override is checked exactly like a key
//! written in the file (unknown key, wrong type, value out of range), and the error names the
//! key. A grid is the Cartesian product of several `--set` lists: the first key varies slowest,
//! the last fastest.

use crate::scenario::{Scenario, ScenarioError};
use crate::toml_lines::KeyIndex;
use std::path::Path;
use toml::{Table, Value};

/// One `--set` argument: a dotted key and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct SetArg {
    /// Dotted scenario key, e.g. `disturbance.scale`.
    pub key: String,
    /// The values, in the order written.
    pub values: Vec<Value>,
}

/// One grid point: the value of each `--set` key (in the order of the `--set` arguments).
pub type GridPoint = Vec<(String, Value)>;

/// A bad override: the key (or the whole argument) and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--set {key}: {message}")]
pub struct OverrideError {
    /// The dotted key (or the argument as written when it has no key).
    pub key: String,
    /// What is wrong.
    pub message: String,
}

fn err(key: &str, message: impl Into<String>) -> OverrideError {
    OverrideError {
        key: key.to_string(),
        message: message.into(),
    }
}

/// Splits `s` at the commas outside brackets, braces and quotes.
fn split_top_level(s: &str) -> Vec<&str> {
    let (mut depth, mut quote, mut start) = (0i32, None::<char>, 0);
    let mut out = Vec::new();
    for (i, c) in s.char_indices() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => depth -= 1,
            (None, ',') if depth == 0 => {
                out.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&s[start..]);
    out
}

/// One value as TOML (`0.5`, `2`, `true`, `"plos"`, `[1.0, 2.0]`); a bare word that is not
/// TOML (`plos-pid`) is taken as a string.
pub fn parse_value(key: &str, text: &str) -> Result<Value, OverrideError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(err(key, "empty value"));
    }
    match toml::from_str::<Table>(&format!("v = {t}")) {
        Ok(mut tab) => tab.remove("v").ok_or_else(|| err(key, "no value")),
        Err(_) if t.chars().all(|c| c.is_alphanumeric() || "-_.+".contains(c)) => {
            Ok(Value::String(t.to_string()))
        }
        Err(e) => Err(err(
            key,
            format!("`{t}` is not a TOML value: {}", e.message().trim()),
        )),
    }
}

/// Checks a dotted key's shape: non-empty segments of letters, digits, `_` and `-`.
fn check_key(key: &str) -> Result<Vec<&str>, OverrideError> {
    let segs: Vec<&str> = key.split('.').collect();
    if segs.iter().any(|s| {
        s.is_empty()
            || !s
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    }) {
        return Err(err(
            key,
            "expected a dotted scenario key such as disturbance.scale",
        ));
    }
    Ok(segs)
}

/// Parses `KEY=V1,V2,...` (at least one value, no value twice).
pub fn parse_set(arg: &str) -> Result<SetArg, OverrideError> {
    let Some((key, rhs)) = arg.split_once('=') else {
        return Err(err(arg, "expected KEY=V1,V2,..."));
    };
    let key = key.trim();
    check_key(key)?;
    let values = split_top_level(rhs)
        .into_iter()
        .map(|v| parse_value(key, v))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, v) in values.iter().enumerate() {
        if values[..i].contains(v) {
            return Err(err(key, format!("value {v} given twice")));
        }
    }
    Ok(SetArg {
        key: key.to_string(),
        values,
    })
}

/// Most points of one grid (the product of the `--set` lists).
pub const MAX_GRID_POINTS: u64 = 10_000;

/// Two override values that mean the same (`1` and `1.0` for a number).
fn same_value(a: &Value, b: &Value) -> bool {
    let num = |v: &Value| match v {
        Value::Integer(i) => Some(*i as f64),
        Value::Float(x) => Some(*x),
        _ => None,
    };
    match (num(a), num(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// The grid over `sets`: the Cartesian product, first key slowest, last fastest. No `--set`
/// gives one empty point; a key given twice is an error.
pub fn grid(sets: &[SetArg]) -> Result<Vec<GridPoint>, OverrideError> {
    for (i, s) in sets.iter().enumerate() {
        if sets[..i].iter().any(|o| o.key == s.key) {
            return Err(err(
                &s.key,
                "given twice (list all its values in one --set)",
            ));
        }
    }
    for s in sets {
        for (j, v) in s.values.iter().enumerate() {
            if s.values[..j].iter().any(|w| same_value(w, v)) {
                return Err(err(&s.key, format!("the value {v} is given twice")));
            }
        }
    }
    // The size is known before anything is built.
    let size = sets
        .iter()
        .try_fold(1u64, |n, s| n.checked_mul(s.values.len() as u64))
        .filter(|&n| n <= MAX_GRID_POINTS)
        .ok_or_else(|| {
            err(
                &sets
                    .iter()
                    .map(|s| s.key.as_str())
                    .collect::<Vec<_>>()
                    .join(" × "),
                format!("the grid would have more than {MAX_GRID_POINTS} points"),
            )
        })?;
    let mut points: Vec<GridPoint> = Vec::with_capacity(size as usize);
    points.push(Vec::new());
    for s in sets {
        points = points
            .into_iter()
            .flat_map(|p| {
                s.values.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push((s.key.clone(), v.clone()));
                    q
                })
            })
            .collect();
    }
    Ok(points)
}

/// Sets the dotted `key` in `table` to `value`, creating missing tables on the way. A segment
/// that exists but is not a table (`disturbance.scale.x`) is an error naming the key.
pub fn set_dotted(table: &mut Table, key: &str, value: Value) -> Result<(), OverrideError> {
    let segs = check_key(key)?;
    let (last, parents) = segs.split_last().ok_or_else(|| err(key, "empty key"))?;
    let mut t = table;
    for (i, s) in parents.iter().enumerate() {
        let entry = t
            .entry(s.to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        t = match entry {
            Value::Table(sub) => sub,
            _ => {
                return Err(err(
                    key,
                    format!("`{}` is not a table", segs[..=i].join(".")),
                ));
            }
        };
    }
    if matches!(t.get(*last), Some(Value::Table(_))) && !value.is_table() {
        return Err(err(key, "is a table: set one of its keys"));
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// Applies every override of `point` to `table`, in order.
pub fn apply(table: &mut Table, point: &GridPoint) -> Result<(), OverrideError> {
    for (k, v) in point {
        set_dotted(table, k, v.clone())?;
    }
    Ok(())
}

/// The scenario of `text` (the file `file` in folder `base_dir`) with `point` applied, decoded
/// and validated like [`Scenario::parse`]. With no override the text is parsed as it is. An
/// error on an overridden key is reported as `FILE with --set KEY=VALUE: KEY: message`; an
/// error elsewhere keeps the file's own line.
pub fn scenario_with(
    text: &str,
    file: &str,
    base_dir: &Path,
    point: &GridPoint,
) -> Result<Scenario, ScenarioError> {
    if point.is_empty() {
        return Scenario::parse(text, file, base_dir);
    }
    let label = format!(
        "{file} with {}",
        point
            .iter()
            .map(|(k, v)| format!("--set {k}={v}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    let plain = |message: String| ScenarioError {
        file: label.clone(),
        line: None,
        key: None,
        message,
    };
    let mut table: Table = toml::from_str(text).map_err(|e| ScenarioError {
        file: file.to_string(),
        line: None,
        key: None,
        message: e.message().trim().to_string(),
    })?;
    apply(&mut table, point).map_err(|e| plain(e.to_string()))?;
    let edited = toml::to_string(&table).map_err(|e| plain(e.to_string()))?;
    Scenario::parse(&edited, &label, base_dir).map_err(|mut e| {
        // Lines of the edited text mean nothing to the user: the original file's line when the
        // key is written there, none for an overridden key.
        let overridden = e.key.as_deref().is_some_and(|k| {
            point
                .iter()
                .any(|(o, _)| k == o || k.starts_with(&format!("{o}.")))
        });
        e.line = match (&e.key, overridden) {
            (Some(k), false) => KeyIndex::new(text).line_of_key(k),
            _ => None,
        };
        e
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_and_lists() {
        let s = parse_set("disturbance.scale=0,0.5,1,2,4").unwrap();
        assert_eq!(s.key, "disturbance.scale");
        assert_eq!(
            s.values,
            vec![
                Value::Integer(0),
                Value::Float(0.5),
                Value::Integer(1),
                Value::Integer(2),
                Value::Integer(4)
            ]
        );
        let s = parse_set("controller.kind=plos,plos-pid,\"ilos\"").unwrap();
        assert_eq!(
            s.values,
            ["plos", "plos-pid", "ilos"]
                .map(|x| Value::String(x.into()))
                .to_vec()
        );
        let s = parse_set("task.start=[1.0, 2.0],[3.0,4.0]").unwrap();
        assert_eq!(s.values.len(), 2);
        assert_eq!(
            s.values[1],
            Value::Array(vec![Value::Float(3.0), Value::Float(4.0)])
        );
        for bad in [
            "disturbance.scale",
            "=1",
            "a..b=1",
            "a.b=",
            "a.b=1,,2",
            "a.b=1,1",
            "a b=1",
        ] {
            assert!(parse_set(bad).is_err(), "{bad}");
        }
        let e = parse_set("disturbance.scale=1,1").unwrap_err();
        assert_eq!(e.key, "disturbance.scale");
    }

    #[test]
    fn grid_is_the_cartesian_product_last_key_fastest() {
        let sets = [
            parse_set("a.x=1,2,3").unwrap(),
            parse_set("b=true,false").unwrap(),
        ];
        let g = grid(&sets).unwrap();
        assert_eq!(g.len(), 6);
        let flat: Vec<(i64, bool)> = g
            .iter()
            .map(|p| (p[0].1.as_integer().unwrap(), p[1].1.as_bool().unwrap()))
            .collect();
        assert_eq!(
            flat,
            vec![
                (1, true),
                (1, false),
                (2, true),
                (2, false),
                (3, true),
                (3, false)
            ]
        );
        assert_eq!(grid(&[]).unwrap(), vec![Vec::new()]);
        let twice = [parse_set("a=1").unwrap(), parse_set("a=2").unwrap()];
        assert_eq!(grid(&twice).unwrap_err().key, "a");
        // 1 and 1.0 are one value.
        assert!(parse_set("a=1,1.0").map_or(true, |same| grid(&[same]).is_err()));
        // Nine keys of ten values: 10⁹ points, refused before one is built.
        let nine: Vec<SetArg> = (0..9)
            .map(|k| parse_set(&format!("k{k}=0,1,2,3,4,5,6,7,8,9")).unwrap())
            .collect();
        let e = grid(&nine).unwrap_err();
        assert!(e.message.contains("more than 10000 points"), "{e:?}");
        // 10 000 points are fine.
        assert_eq!(grid(&nine[..4]).unwrap().len(), 10_000);
    }

    #[test]
    fn set_dotted_creates_and_replaces() {
        let mut t: Table = toml::from_str("[disturbance]\nscale = 1.0\n").unwrap();
        set_dotted(&mut t, "disturbance.scale", Value::Float(2.5)).unwrap();
        set_dotted(&mut t, "controller.kind", Value::String("pid".into())).unwrap();
        assert_eq!(t["disturbance"]["scale"], Value::Float(2.5));
        assert_eq!(t["controller"]["kind"], Value::String("pid".into()));
        let e = set_dotted(&mut t, "disturbance.scale.x", Value::Integer(1)).unwrap_err();
        assert_eq!(e.key, "disturbance.scale.x");
        assert!(e.message.contains("`disturbance.scale` is not a table"));
        let e = set_dotted(&mut t, "disturbance", Value::Integer(1)).unwrap_err();
        assert_eq!(e.key, "disturbance");
    }

    const CURVE: &str = "name = \"c\"\nmode = \"follow\"\n[task]\nstart = [200.0, 630.0]\n\
        reference = { polyline = [[200.0, 660.0], [1600.0, 660.0]] }\n\
        [disturbance]\nscale = 1.0\n";

    #[test]
    fn overridden_scenario_equals_the_edited_file() {
        let point: GridPoint = vec![
            ("disturbance.scale".into(), Value::Float(2.5)),
            ("controller.kind".into(), Value::String("pid".into())),
        ];
        let a = scenario_with(CURVE, "c.toml", Path::new("."), &point).unwrap();
        let edited = CURVE.replace("scale = 1.0", "scale = 2.5") + "[controller]\nkind = \"pid\"\n";
        let b = Scenario::parse(&edited, "c.toml", Path::new(".")).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.disturbance.scale, 2.5);
        // No override: the file as it is.
        let c = scenario_with(CURVE, "c.toml", Path::new("."), &Vec::new()).unwrap();
        assert_eq!(c, Scenario::parse(CURVE, "c.toml", Path::new(".")).unwrap());
        assert_eq!(c.disturbance.scale, 1.0);
    }

    #[test]
    fn bad_overrides_name_the_key() {
        for (k, v) in [
            ("disturbance.scale", Value::Float(-1.0)),
            ("disturbance.scael", Value::Float(1.0)),
            ("disturbance.scale", Value::String("abc".into())),
            ("controller.kind", Value::String("nope".into())),
        ] {
            let point: GridPoint = vec![(k.to_string(), v)];
            let e = scenario_with(CURVE, "c.toml", Path::new("."), &point).unwrap_err();
            let shown = e.to_string();
            assert!(shown.contains(k), "{shown}");
            assert!(shown.starts_with("c.toml with --set "), "{shown}");
            assert_eq!(e.line, None, "{shown}");
        }
    }
}
