//! `replay.html`: the run(s) animated in one self-contained page (no network, no scripts or
//! fonts from elsewhere, the data embedded as JSON; plain JavaScript on a canvas, opens from
//! the file system). The page ([`page.html`](./page.html), [`page.js`](./page.js)) draws the
//! world with µm axes and a scale bar, the map and its inflation, the obstacles as they appear
//! and move (true, and as the vision tracked them), the corridors and trajectory of each plan
//! from its adoption, the IAPF local path while it is followed, each robot as its true ellipse
//! and as the estimate, the camera's capture window, start, goal and the first contact; beside
//! it E_d and E_θ over time with a cursor, the mode timeline, the commanded field heading and
//! frequency, and the eight coil currents against their limit. `window.helinav` exposes
//! `seek(t)`, `play()`, `pause()` and `state()` for tests.

pub mod data;

pub use data::replay_data;

use super::outputs::create_dir;
use crate::error::CliError;
use helinav_harness::RunResult;
use std::path::Path;

const PAGE_HTML: &str = include_str!("page.html");
const PAGE_JS: &str = include_str!("page.js");

/// The page for `runs` (one scenario; several runs are drawn at once, one robot each), with
/// title `name`. Every string reaches the page escaped for where it lands: the title as HTML
/// text, the data as JSON inside `<script>` (see [`json_for_script`]); the template's
/// placeholders are filled in one pass, so a value is never scanned for placeholders again.
pub fn replay_html(runs: &[&RunResult], name: &str) -> String {
    let data = json_for_script(&replay_data(runs, name).to_string());
    let script = PAGE_JS.replace("</", "<\\/");
    fill_template(
        PAGE_HTML,
        &[
            ("__TITLE__", &html_escape(name)),
            ("__SCRIPT__", &script),
            ("__DATA__", &data),
        ],
    )
}

/// Writes `replay.html` for `runs` into `dir` (see [`replay_html`]).
pub fn write_replay(dir: &Path, runs: &[&RunResult], name: &str) -> Result<(), CliError> {
    create_dir(dir)?;
    if runs.is_empty() {
        return Err(CliError::failed("replay: no run to show"));
    }
    let path = dir.join("replay.html");
    std::fs::write(&path, replay_html(runs, name))
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", path.display())))
}

/// `template` with each placeholder replaced by its value, in a single left-to-right pass over
/// the template only (the values are copied, never searched).
pub fn fill_template(template: &str, values: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    loop {
        let next = values
            .iter()
            .filter_map(|(k, v)| rest.find(k).map(|i| (i, *k, *v)))
            .min_by_key(|(i, _, _)| *i);
        let Some((i, k, v)) = next else {
            out.push_str(rest);
            return out;
        };
        out.push_str(&rest[..i]);
        out.push_str(v);
        rest = &rest[i + k.len()..];
    }
}

/// JSON text made safe inside an HTML `<script>` element: `<`, `>` and `&` become `\u003c`,
/// `\u003e`, `\u0026` (no `</script>`, `<!--` or `<script` can form) and the line separators
/// U+2028/U+2029 their escapes. These characters occur only inside JSON strings, where the
/// escapes mean the same characters, so the data parse to the same value.
pub fn json_for_script(json: &str) -> String {
    let mut out = String::with_capacity(json.len());
    for c in json.chars() {
        match c {
            '<' => out.push_str("\\u003c"),
            '>' => out.push_str("\\u003e"),
            '&' => out.push_str("\\u0026"),
            '\u{2028}' => out.push_str("\\u2028"),
            '\u{2029}' => out.push_str("\\u2029"),
            c => out.push(c),
        }
    }
    out
}

/// Text escaped for HTML text and quoted attribute values.
pub fn html_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placeholders_in_values_are_not_filled_again() {
        let t = "<title>__TITLE__</title><script>__DATA__</script>";
        let got = fill_template(t, &[("__TITLE__", "__DATA__ x"), ("__DATA__", "{}")]);
        assert_eq!(got, "<title>__DATA__ x</title><script>{}</script>");
        // A placeholder twice, and one missing from the values, are handled.
        let got = fill_template("a__A__b__A__c__B__", &[("__A__", "1")]);
        assert_eq!(got, "a1b1c__B__");
    }

    #[test]
    fn json_for_script_leaves_no_markup_and_parses_back() {
        let hostile = "</script><!--<script>&amp;\u{2028}\u{2029}\"'>";
        let json = serde_json::json!({ "name": hostile }).to_string();
        let safe = json_for_script(&json);
        for bad in ['<', '>', '&', '\u{2028}', '\u{2029}'] {
            assert!(!safe.contains(bad), "{bad:?} left in {safe}");
        }
        let back: serde_json::Value = serde_json::from_str(&safe).unwrap();
        assert_eq!(back["name"].as_str(), Some(hostile));
    }

    #[test]
    fn html_escape_covers_text_and_attributes() {
        assert_eq!(
            html_escape("<img src=x onerror=\"a('1')\">&"),
            "&lt;img src=x onerror=&quot;a(&#39;1&#39;)&quot;&gt;&amp;"
        );
    }
}
