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
/// title `name`.
pub fn replay_html(runs: &[&RunResult], name: &str) -> String {
    let data = replay_data(runs, name).to_string().replace("</", "<\\/");
    PAGE_HTML
        .replace("__TITLE__", &html_escape(name))
        .replace("__SCRIPT__", &PAGE_JS.replace("</", "<\\/"))
        .replace("__DATA__", &data)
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

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
