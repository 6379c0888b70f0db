//! The unit and meaning of every scenario key, and the commented defaults that
//! `helinav scenarios --defaults` prints from them: each `key = value` line of
//! [`helinav_scenario::Scenario::defaults_toml`] gets a `# unit — meaning` comment.
//!
//! The sections declared with [`helinav_core::param_table!`] ([`DECLARED`]) carry their keys'
//! units and meanings themselves; [`OTHER_KEYS`] lists the other keys.

use helinav_core::param_table::ParamSpec;
use std::borrow::Cow;

/// The sections declared with [`helinav_core::param_table!`], each with its sub-tables.
pub const DECLARED: &[&[ParamSpec]] = helinav_scenario::scenario::DECLARED_SECTIONS;

/// The keys not declared with [`helinav_core::param_table!`] (the top-level keys, `[world]`
/// and `[task]`): (dotted key, unit (empty: none), meaning).
pub const OTHER_KEYS: &[(&str, &str, &str)] = &[
    (
        "name",
        "",
        "Run name (the default output folder is runs/NAME/)",
    ),
    ("seed", "", "Seed of every random draw of the run"),
    ("duration_s", "s", "Longest run time"),
    ("mode", "", "follow or navigate"),
    (
        "world.obstacles",
        "µm",
        "Static obstacles: { circle = { center, radius } }, { rect = { min, max } }, { polygon = … }",
    ),
    (
        "world.events",
        "µm, s",
        "Obstacles appearing during the run: { at_s, circle|rect|polygon, velocity_um_s }; triggered by the robot with when_robot_within_um (µm from its edge) and/or after_event (an earlier event's index), at_s then only arms it",
    ),
    (
        "task.reference",
        "µm",
        "Follow mode: the path, { polyline = [[x, y], …] } or { sine = { from, to, amplitude_um, periods } }",
    ),
    ("task.start", "µm", "Start position of the robot's centroid"),
    (
        "task.start_heading_rad",
        "rad",
        "Start heading of the body axis, rad from +x, counter-clockwise",
    ),
];

/// Longest meaning printed, characters (a longer one is cut at a word, with ` …`).
const MAX_MEANING: usize = 90;

/// The meaning of a declared key as one comment: the first sentence of its doc comment
/// without rustdoc markup and `[assume]` marks, cut to [`MAX_MEANING`], then the names it
/// accepts and the key it defaults to.
fn meaning_of(spec: &ParamSpec) -> String {
    let doc = spec
        .meaning()
        .replace(" \\[assume\\]", "")
        .replace("[`", "")
        .replace("`]", "")
        .replace('`', "");
    // A sentence ends at a full stop before a capital (not in "eq. 17" or "i.e. full").
    let end = doc
        .match_indices(". ")
        .find(|(i, _)| doc[i + 2..].starts_with(char::is_uppercase))
        .map_or(doc.len(), |(i, _)| i);
    let first = doc[..end].strip_suffix('.').unwrap_or(&doc[..end]);
    let mut m = if first.chars().count() <= MAX_MEANING {
        first.to_string()
    } else {
        let cut: String = first.chars().take(MAX_MEANING).collect();
        let cut = cut.rsplit_once(' ').map_or(cut.as_str(), |(head, _)| head);
        format!("{} …", cut.trim_end_matches([',', ';', ':']))
    };
    if !spec.choices.is_empty() {
        m.push_str(&format!(": {}", spec.choices.join(", ")));
    }
    if let Some(from) = spec.default_from {
        m.push_str(&format!(" ({from} when absent)"));
    }
    m
}

/// Every key of the declared sections (sub-tables expanded).
pub fn declared_keys() -> Vec<&'static ParamSpec> {
    let mut keys = Vec::new();
    for section in DECLARED {
        ParamSpec::for_each_key(section, &mut |p| keys.push(p));
    }
    keys
}

/// The unit and meaning of `key`.
pub fn describe(key: &str) -> Option<(&'static str, Cow<'static, str>)> {
    if let Some(spec) = declared_keys().into_iter().find(|p| p.key == key) {
        return Some((spec.unit, Cow::Owned(meaning_of(spec))));
    }
    OTHER_KEYS
        .iter()
        .find(|(k, _, _)| *k == key)
        .map(|(_, u, m)| (*u, Cow::Borrowed(*m)))
}

/// The reference path the printed defaults carry as an example (it has no default), µm.
pub const EXAMPLE_REFERENCE: &str = "reference = { polyline = [[150.0, 150.0], [1500.0, 150.0]] }";

/// Column the comments start at.
const COMMENT_COLUMN: usize = 34;

/// `text` (a TOML document as `toml` pretty-prints it) with every multi-line array joined onto
/// one line and a `# unit — meaning` comment after every `key = value`. Errors list the keys
/// that have no description ([`describe`]).
pub fn commented(text: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut section = String::new();
    let mut missing = Vec::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        let t = line.trim();
        if t.starts_with('[') && t.ends_with(']') && !t.contains('=') {
            section = t.trim_matches(|c| c == '[' || c == ']').to_string();
            out.push_str(line);
            out.push('\n');
            if section == "task" && !text.contains("\nreference = ") {
                // No default: an example, so that the document runs as it is.
                let (unit, meaning) =
                    describe("task.reference").unwrap_or(("µm", Cow::Borrowed("the path")));
                out.push_str(&format!(
                    "{EXAMPLE_REFERENCE}  # {unit} — {meaning} (no default; an example)\n"
                ));
            }
            continue;
        }
        let Some((k, v)) = line.split_once(" = ").filter(|_| !t.starts_with('#')) else {
            out.push_str(line);
            out.push('\n');
            continue;
        };
        let mut value = v.trim().to_string();
        if value.starts_with('[') && !value.ends_with(']') {
            // A pretty-printed array: gather its items onto one line.
            let mut items = Vec::new();
            let rest = value.trim_start_matches('[').trim();
            if !rest.is_empty() {
                items.push(rest.trim_end_matches(',').to_string());
            }
            for l in lines.by_ref() {
                let l = l.trim();
                if l == "]" {
                    break;
                }
                items.push(l.trim_end_matches(',').to_string());
            }
            value = format!("[{}]", items.join(", "));
        }
        let key = k.trim();
        let dotted = if section.is_empty() {
            key.to_string()
        } else {
            format!("{section}.{key}")
        };
        let assignment = format!("{key} = {value}");
        match describe(&dotted) {
            Some((unit, meaning)) => {
                let unit = if unit.is_empty() { "no unit" } else { unit };
                let pad = COMMENT_COLUMN
                    .saturating_sub(assignment.chars().count())
                    .max(1);
                out.push_str(&format!("{assignment}{:pad$}# {unit} — {meaning}\n", ""));
            }
            None => missing.push(dotted),
        }
    }
    if missing.is_empty() {
        Ok(out)
    } else {
        Err(format!(
            "scenario keys without a description: {}",
            missing.join(", ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use helinav_actuation::ActuationParams;
    use helinav_control::ControllerParams;
    use helinav_core::param_table::{ParamSection, Range};
    use helinav_core::rig_spec::{CameraParams, DisturbanceParams, FaultSpec};
    use helinav_core::robot::RobotParams;
    use helinav_planning::iapf::IapfParams;
    use helinav_scenario::Scenario;
    use helinav_scenario::metrics_spec::MetricsSpec;
    use helinav_scenario::navigation::NavigationSpec;
    use helinav_scenario::scenario::{PlannerSpec, SupervisorSpec};
    use helinav_vision::VisionParams;
    use std::path::Path;

    fn printed() -> String {
        commented(&Scenario::defaults_toml().unwrap()).unwrap()
    }

    #[test]
    fn the_commented_defaults_parse_back_to_the_defaults() {
        let text = printed();
        let sc = Scenario::parse(&text, "<defaults>", Path::new(".")).expect("parses");
        let d = Scenario::default();
        // Every section as the loader applied it (the base folder aside).
        let strip = |s: &Scenario| {
            let mut s = s.clone();
            s.base_dir = Default::default();
            s.task.reference = None;
            format!("{s:?}")
        };
        assert_eq!(strip(&sc), strip(&d));
    }

    #[test]
    fn every_key_line_has_a_unit_and_meaning_comment() {
        let text = printed();
        let mut n = 0;
        for line in text
            .lines()
            .filter(|l| !l.starts_with('#') && l.contains(" = "))
        {
            let (_, comment) = line.split_once("# ").unwrap_or_else(|| panic!("{line}"));
            let (unit, meaning) = comment
                .split_once(" — ")
                .unwrap_or_else(|| panic!("{line}"));
            assert!(!unit.is_empty() && meaning.len() > 3, "{line}");
            n += 1;
        }
        // Every key described is printed (none stale), each once: the declared keys that
        // have a default and every other entry.
        let declared = declared_keys();
        let with_default = declared.iter().filter(|p| p.default != "None").count();
        assert_eq!(n, with_default + OTHER_KEYS.len());
        let mut keys: Vec<&str> = declared.iter().map(|p| p.key).collect();
        keys.extend(OTHER_KEYS.iter().map(|k| k.0));
        let all = keys.len();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), all);
    }

    /// The table at the dotted `path` of `doc`.
    fn table_at<'a>(doc: &'a toml::Table, path: &str) -> &'a toml::Table {
        path.split('.').fold(doc, |t, k| {
            t.get(k)
                .and_then(toml::Value::as_table)
                .unwrap_or_else(|| panic!("no table {path}"))
        })
    }

    /// The printed defaults of section `T` are `T::default()`, key for key, and they are
    /// exactly the keys `T` declares (those with a default value; sub-tables recursively).
    fn printed_section_is_declared<T: ParamSection + serde::Serialize>(doc: &toml::Table) {
        let printed = table_at(doc, T::SECTION);
        let expected = toml::Table::try_from(T::default()).unwrap();
        assert_eq!(printed, &expected, "[{}]", T::SECTION);
        fn keys(specs: &[ParamSpec], t: &toml::Table) {
            let declared: Vec<&str> = specs
                .iter()
                .filter(|p| p.default != "None")
                .map(ParamSpec::name)
                .collect();
            let printed: Vec<&str> = t.keys().map(String::as_str).collect();
            let mut d = declared.clone();
            d.sort();
            let mut p = printed.clone();
            p.sort();
            assert_eq!(d, p, "{declared:?}");
            for s in specs {
                if let Some(sub) = s.table {
                    keys(sub, t[s.name()].as_table().unwrap());
                }
            }
        }
        keys(T::PARAMS, printed);
    }

    #[test]
    fn each_declared_section_prints_its_declared_defaults() {
        let doc: toml::Table = printed().parse().unwrap();
        printed_section_is_declared::<RobotParams>(&doc);
        printed_section_is_declared::<ActuationParams>(&doc);
        printed_section_is_declared::<ControllerParams>(&doc);
        printed_section_is_declared::<VisionParams>(&doc);
        printed_section_is_declared::<CameraParams>(&doc);
        printed_section_is_declared::<DisturbanceParams>(&doc);
        printed_section_is_declared::<PlannerSpec>(&doc);
        printed_section_is_declared::<SupervisorSpec>(&doc);
        printed_section_is_declared::<NavigationSpec>(&doc);
        printed_section_is_declared::<IapfParams>(&doc);
        printed_section_is_declared::<MetricsSpec>(&doc);
        printed_section_is_declared::<FaultSpec>(&doc);
    }

    /// Values just inside and just outside `range` for a key whose default is `default`
    /// (integer keys step by 1, float keys by one ulp; floats also try NaN and ±∞).
    fn probes(
        range: &Range,
        default: Option<&toml::Value>,
    ) -> (Vec<toml::Value>, Vec<toml::Value>) {
        use toml::Value::{Float, Integer};
        let (mut inside, mut outside) = (Vec::new(), Vec::new());
        let integer = matches!(default, Some(Integer(_)));
        let lo = range.lo > f64::NEG_INFINITY;
        let hi = range.hi < f64::INFINITY;
        if integer {
            let step = |b: f64, open: bool, up: bool| {
                let b = b as i64;
                let d = if up { 1 } else { -1 };
                if open { (b + d, b) } else { (b, b - d) }
            };
            if lo {
                let (i, o) = step(range.lo, range.lo_open, true);
                inside.push(Integer(i));
                outside.push(Integer(o));
            }
            if hi {
                let (i, o) = step(range.hi, range.hi_open, false);
                inside.push(Integer(i));
                outside.push(Integer(o));
            }
        } else {
            if lo {
                let b = range.lo;
                let (i, o) = if range.lo_open {
                    (b.next_up(), b)
                } else {
                    (b, b.next_down())
                };
                inside.push(Float(i));
                outside.push(Float(o));
            }
            if hi {
                let b = range.hi;
                let (i, o) = if range.hi_open {
                    (b.next_down(), b)
                } else {
                    (b, b.next_up())
                };
                inside.push(Float(i));
                outside.push(Float(o));
            }
            if !lo && !hi {
                inside.push(Float(-1e300));
                inside.push(Float(1e300));
            }
            outside.extend([
                Float(f64::NAN),
                Float(f64::INFINITY),
                Float(f64::NEG_INFINITY),
            ]);
        }
        (inside, outside)
    }

    /// `doc` with the dotted `key` set to `v` (every element of an array key).
    fn with_value(doc: &toml::Table, key: &str, v: &toml::Value) -> toml::Table {
        let mut doc = doc.clone();
        let (path, name) = key.rsplit_once('.').unwrap();
        let mut t = &mut doc;
        for k in path.split('.') {
            t = t.get_mut(k).and_then(toml::Value::as_table_mut).unwrap();
        }
        let value = match t.get(name) {
            Some(toml::Value::Array(a)) => toml::Value::Array(vec![v.clone(); a.len()]),
            _ => v.clone(),
        };
        t.insert(name.to_string(), value);
        doc
    }

    /// `doc` without the dotted `key`.
    fn remove_key(doc: &mut toml::Table, key: &str) {
        let (path, name) = key.rsplit_once('.').unwrap();
        let mut t = doc;
        for k in path.split('.') {
            t = t.get_mut(k).and_then(toml::Value::as_table_mut).unwrap();
        }
        t.remove(name);
    }

    /// Every declared range of section `T` accepts the values just inside it (`T`'s range
    /// check, the rest at the defaults) and the scenario loader rejects the values just
    /// outside it, naming the key.
    fn ranges_hold<T: ParamSection + serde::Serialize + serde::de::DeserializeOwned>(
        doc: &toml::Table,
    ) {
        let mut n = 0;
        let mut specs = Vec::new();
        ParamSpec::for_each_key(T::PARAMS, &mut |p| specs.push(p));
        for spec in specs {
            let Some(range) = spec.range else { continue };
            let section = T::SECTION;
            let path = &spec.key[section.len() + 1..];
            let defaults = toml::Table::try_from(T::default()).unwrap();
            let (_, name) = spec.key.rsplit_once('.').unwrap();
            let parent = path
                .rsplit_once('.')
                .map_or(&defaults, |(p, _)| table_at(&defaults, p));
            let default = match parent.get(name) {
                Some(toml::Value::Array(a)) => a.first(),
                other => other,
            };
            let (inside, outside) = probes(&range, default);
            for v in inside {
                let sub = table_at(&with_value(doc, spec.key, &v), section).clone();
                let p: T = toml::Value::Table(sub)
                    .try_into()
                    .unwrap_or_else(|e| panic!("{} = {v}: {e}", spec.key));
                assert_eq!(
                    p.check_ranges(),
                    Ok(()),
                    "{} = {v} is inside {range}",
                    spec.key
                );
                n += 1;
            }
            for v in outside {
                // The file writes the key and not the keys that default to it (else a key
                // that must agree with it, controller.nominal_hz, would be refused first).
                let mut file = with_value(doc, spec.key, &v);
                for derived in declared_keys() {
                    if derived.default_from == Some(spec.key) {
                        remove_key(&mut file, derived.key);
                    }
                }
                let text = toml::to_string(&file).unwrap();
                let e = Scenario::parse(&text, "<probe>", Path::new("."))
                    .err()
                    .unwrap_or_else(|| panic!("{} = {v} is outside {range}", spec.key));
                // The key itself, or one element of an array key.
                let named = e.key.as_deref().unwrap_or_default();
                let element = named.strip_prefix(spec.key).unwrap_or("-");
                assert!(
                    element.is_empty() || element.starts_with('['),
                    "{} = {v}: {e}",
                    spec.key
                );
                n += 1;
            }
        }
        assert!(n > 0, "[{}] declares no range", T::SECTION);
    }

    #[test]
    fn each_declared_range_accepts_just_inside_and_rejects_just_outside() {
        let doc: toml::Table = printed().parse().unwrap();
        ranges_hold::<RobotParams>(&doc);
        ranges_hold::<ActuationParams>(&doc);
        ranges_hold::<ControllerParams>(&doc);
        ranges_hold::<VisionParams>(&doc);
        ranges_hold::<CameraParams>(&doc);
        ranges_hold::<DisturbanceParams>(&doc);
        ranges_hold::<PlannerSpec>(&doc);
        ranges_hold::<SupervisorSpec>(&doc);
        ranges_hold::<NavigationSpec>(&doc);
        ranges_hold::<IapfParams>(&doc);
        ranges_hold::<MetricsSpec>(&doc);
        ranges_hold::<FaultSpec>(&doc);
    }

    /// The value at the dotted `key` of `doc`.
    fn value_at<'a>(doc: &'a toml::Table, key: &str) -> &'a toml::Value {
        let (path, name) = key.rsplit_once('.').unwrap();
        &table_at(doc, path)[name]
    }

    #[test]
    fn each_declared_default_from_is_what_the_scenario_derives() {
        let doc: toml::Table = printed().parse().unwrap();
        let derived: Vec<_> = declared_keys()
            .into_iter()
            .filter_map(|p| p.default_from.map(|from| (p.key, from)))
            .collect();
        assert_eq!(derived.len(), 6, "{derived:?}");
        for (key, from) in derived {
            // The file writes `from` (changed from its default) and not `key`.
            let changed = match value_at(&doc, from) {
                toml::Value::Float(v) => toml::Value::Float(v * 1.0625),
                toml::Value::Integer(v) => toml::Value::Integer(v + 1),
                other => panic!("{from} = {other}"),
            };
            let mut file = with_value(&doc, from, &changed);
            remove_key(&mut file, key);
            let text = toml::to_string(&file).unwrap();
            let sc = Scenario::parse(&text, "<derived>", Path::new("."))
                .unwrap_or_else(|e| panic!("{from} = {changed}: {e}"));
            let loaded = toml::Table::try_from(&sc).unwrap();
            assert_eq!(value_at(&loaded, key), &changed, "{key} from {from}");
        }
    }

    #[test]
    fn a_key_without_a_description_is_reported() {
        let err = commented("[robot]\nno_such_key = 1\n").unwrap_err();
        assert!(err.contains("robot.no_such_key"), "{err}");
    }
}
