//! The replay page in a real browser: a navigation run on `scenarios/popup.toml` writes
//! `replay.html`; headless Chromium (driven by playwright-core, `tests/browser/replay_probe.mjs`)
//! opens it from file:// and this test checks what the page showed against the run's `log.csv`:
//! no console errors and no network request, the animation advances (the drawn robot moves
//! between two probes and the pixel under it has the robot's colour), the camera's capture
//! windows contain the true robot, the slider and
//! `helinav.seek` show the frame of the time asked for with that frame's mode, E_d and E_θ, and
//! at the end the page stays on the last frame (no loop back to 0).
//!
//! Needs `chromium` and playwright-core under `target/browser-test/` (`.ci/setup-browser.sh`):
//! skipped with a loud message when absent, failed when `CI=true`.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The browser, node and playwright-core, or why not.
fn tools() -> Result<(PathBuf, PathBuf), String> {
    let chromium = std::env::var_os("HELINAV_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    if !chromium.is_file() {
        return Err(format!("no browser at {}", chromium.display()));
    }
    let pw = std::env::var_os("HELINAV_PLAYWRIGHT_CORE")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("target/browser-test/node_modules/playwright-core"));
    if !pw.join("package.json").is_file() {
        return Err(format!("no playwright-core at {}", pw.display()));
    }
    match Command::new("node").arg("--version").output() {
        Ok(o) if o.status.success() => Ok((chromium, pw)),
        _ => Err("no node".into()),
    }
}

/// One `log.csv` row: time, mode, E_d, E_θ (NaN for an empty cell).
struct Row {
    t_s: f64,
    mode: String,
    e_d_um: f64,
    e_theta_rad: f64,
}

fn read_log(path: &Path) -> Vec<Row> {
    let text = std::fs::read_to_string(path).expect("log.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (ct, cm, cd, ce) = (col("t_s"), col("mode"), col("e_d_um"), col("e_theta_rad"));
    let num = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            Row {
                t_s: num(v[ct]),
                mode: v[cm].to_string(),
                e_d_um: num(v[cd]),
                e_theta_rad: num(v[ce]),
            }
        })
        .collect()
}

/// The row the page shows for a frame time (kept frames are log rows, time rounded to 1 ms).
fn row_at(log: &[Row], frame_t: f64) -> &Row {
    log.iter()
        .find(|r| (r.t_s - frame_t).abs() < 6e-4)
        .unwrap_or_else(|| panic!("no log row at the page's frame time {frame_t} s"))
}

/// The DOM text of a number as shown (`—` when undefined).
fn shown(v: &Value) -> f64 {
    v.as_str()
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or(f64::NAN)
}

fn same(page: f64, log: f64, tol: f64) -> bool {
    (page.is_nan() && log.is_nan()) || (page - log).abs() <= tol
}

/// The page at a seek shows the frame at or just before the time asked for, with that row's
/// mode, E_d (2 decimals) and E_θ (4 decimals).
fn check_frame(log: &[Row], probe: &Value, asked_s: f64, what: &str) {
    let st = &probe["state"];
    let t = st["t"].as_f64().expect("state().t");
    assert!(
        (t - asked_s).abs() < 1e-3,
        "{what}: the page is at t = {t} s, asked {asked_s} s"
    );
    let ft = st["frame_t"].as_f64().expect("state().frame_t");
    let row = row_at(log, ft);
    // The frame is the last kept one at or before t: no later log row within the page's
    // decimation step (15 fps of simulated time, every 2nd frame at 30 fps) was skipped.
    assert!(
        ft <= t + 1e-6 && t - ft < 0.1,
        "{what}: frame {ft} s for t = {t} s"
    );
    assert_eq!(
        probe["mode"].as_str(),
        Some(row.mode.as_str()),
        "{what}: mode at {ft} s"
    );
    assert_eq!(
        st["mode"].as_str(),
        Some(row.mode.as_str()),
        "{what}: state().mode"
    );
    let e_d = shown(&probe["e_d"]);
    assert!(
        same(e_d, row.e_d_um, 0.0051),
        "{what}: E_d shown {e_d}, log {} at {ft} s",
        row.e_d_um
    );
    let e_th = shown(&probe["e_theta"]);
    assert!(
        same(e_th, row.e_theta_rad, 0.000051),
        "{what}: E_θ shown {e_th}, log {} at {ft} s",
        row.e_theta_rad
    );
}

/// The tools, or `None` after a loud skip message (a panic under `CI=true`).
fn tools_or_skip() -> Option<(PathBuf, PathBuf)> {
    match tools() {
        Ok(t) => Some(t),
        Err(why) => {
            let msg = format!(
                "BROWSER TEST NOT RUN: {why} (run .ci/setup-browser.sh to install chromium and \
                 playwright-core)"
            );
            if std::env::var("CI").as_deref() == Ok("true") {
                panic!("{msg}; CI=true needs it");
            }
            eprintln!("\n!!!!! {msg} !!!!!\n");
            None
        }
    }
}

/// What a probe script printed, as JSON (its failure shown with its stderr).
fn probe_json(o: std::io::Result<std::process::Output>) -> Value {
    let o = o.expect("node runs");
    assert!(
        o.status.success(),
        "the probe failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("the probe's JSON")
}

/// A TOML basic string.
fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[test]
fn hostile_scenario_names_are_shown_as_text_and_run_nothing_in_headless_chromium() {
    let Some((chromium, pw)) = tools_or_skip() else {
        return;
    };
    // Names a scenario file may carry (no path separators or control characters), each
    // aimed at one way out of its context: the placeholders the page is filled from, markup
    // in the title and heading, comment and script openers inside the data's <script>, quotes
    // for attributes, the JavaScript line separators.
    let names = [
        "__DATA__<img src=x onerror=document.title=1337>",
        "<!--<script>",
        "__SCRIPT__ __TITLE__ __DATA__",
        "<svg onload=window.pwned=1> & \"q\" 'a'",
        "<img src=x onerror=window.pwned=2>",
        "x\u{2028}y\u{2029}z <script>window.pwned=3<!--",
        "&lt;b&gt; &amp; <b>bold<b>",
    ];
    let base = std::fs::read_to_string(repo().join("scenarios/line.toml")).expect("line.toml");
    let dir = std::env::temp_dir().join(format!("helinav-replay-hostile-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut pages = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let text: String = base
            .lines()
            .map(|l| {
                if l.starts_with("name = ") {
                    format!("name = {}", toml_string(name))
                } else if l.starts_with("duration_s = ") {
                    "duration_s = 2.0".to_string()
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        let file = dir.join(format!("hostile-{k}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = dir.join(format!("run-{k}"));
        let o = Command::new(env!("CARGO_BIN_EXE_helinav"))
            .arg("simulate")
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .output()
            .expect("helinav runs");
        // A 2 s run does not reach the end of the line (exit 1, "task failed"); its outputs
        // are written all the same.
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{name:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let html = std::fs::read_to_string(out.join("replay.html")).unwrap();
        // Exactly one data element, and the data's <script> holds no markup at all.
        let open = "<script type=\"application/json\" id=\"data\">";
        assert_eq!(html.matches(open).count(), 1, "{name:?}");
        let data = &html[html.find(open).unwrap() + open.len()..];
        let data = &data[..data.find("</script>").unwrap()];
        assert!(
            !data.contains('<') && !data.contains('>'),
            "{name:?}: {data:.200}"
        );
        pages.push(out.join("replay.html"));
    }
    let o = Command::new("node")
        .arg(repo().join("crates/helinav/tests/browser/hostile_probe.mjs"))
        .arg(&pw)
        .arg(&chromium)
        .arg(dir.join("profile"))
        .args(&pages)
        .output();
    let r = probe_json(o);
    let r = r.as_array().unwrap();
    assert_eq!(r.len(), names.len());
    for (p, name) in r.iter().zip(names) {
        let want = format!("helinav replay: {name}");
        assert_eq!(
            p["alive"],
            Value::Bool(true),
            "{name:?}: the page did not start: {p}"
        );
        assert_eq!(p["console_errors"], Value::Array(vec![]), "{name:?}: {p}");
        assert_eq!(p["dialogs"], Value::Array(vec![]), "{name:?}: {p}");
        assert_eq!(p["requests"], Value::Array(vec![]), "{name:?}: {p}");
        assert_eq!(
            p["pwned"],
            Value::Null,
            "{name:?}: injected script ran: {p}"
        );
        assert_eq!(
            p["images"].as_u64(),
            Some(0),
            "{name:?}: markup was parsed: {p}"
        );
        // The title as the browser normalises it (ASCII whitespace collapsed).
        let norm = |s: &str| s.split_ascii_whitespace().collect::<Vec<_>>().join(" ");
        assert_eq!(
            p["title"].as_str().map(norm),
            Some(norm(&want)),
            "{name:?}: {p}"
        );
        assert_eq!(p["h1"].as_str(), Some(want.as_str()), "{name:?}: {p}");
        assert_eq!(p["data_name"].as_str(), Some(name), "{name:?}: {p}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn replay_page_plays_seeks_and_shows_the_logged_frame_in_headless_chromium() {
    let Some((chromium, pw)) = tools_or_skip() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("helinav-replay-browser-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("run");
    let o = Command::new(env!("CARGO_BIN_EXE_helinav"))
        .args(["simulate", "scenarios/popup.toml", "--out"])
        .arg(&out)
        .current_dir(repo())
        .output()
        .expect("helinav runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let log = read_log(&out.join("log.csv"));
    let t_end = log.last().expect("rows").t_s;
    // Seeks: the slider at 10 %, 35 %, 60 %, 85 %, and the API at the middle of the first
    // emergency and of the first rejoin, and at a time between two kept frames.
    let sliders = [100, 350, 600, 850];
    let mut api: Vec<f64> = ["emergency", "rejoin"]
        .iter()
        .filter_map(|m| {
            let run: Vec<&Row> = log.iter().filter(|r| r.mode == *m).collect();
            run.get(run.len() / 2).map(|r| r.t_s)
        })
        .collect();
    assert!(!api.is_empty(), "popup has an emergency");
    api.push(30.05);
    let list = |v: &[String]| v.join(",");
    let o = Command::new("node")
        .arg(repo().join("crates/helinav/tests/browser/replay_probe.mjs"))
        .arg(&pw)
        .arg(&chromium)
        .arg(out.join("replay.html"))
        .arg(dir.join("profile"))
        .arg(list(
            &sliders.iter().map(|v| v.to_string()).collect::<Vec<_>>(),
        ))
        .arg(list(&api.iter().map(|v| v.to_string()).collect::<Vec<_>>()))
        .output();
    let r = probe_json(o);
    assert_eq!(r["console_errors"], Value::Array(vec![]), "console errors");
    assert_eq!(r["requests"], Value::Array(vec![]), "network requests");
    // The animation advances: time goes on and the drawn robot moves.
    let (p0, p1) = (&r["probes"][0], &r["probes"][1]);
    let (t0, t1) = (p0["t"].as_f64().unwrap(), p1["t"].as_f64().unwrap());
    assert!(t1 >= 6.0 && t1 > t0, "t {t0} → {t1}");
    let px = |p: &Value, k: usize| p["robot_px"][k].as_f64().unwrap();
    let moved = (px(p1, 0) - px(p0, 0)).hypot(px(p1, 1) - px(p0, 1));
    assert!(
        moved > 2.0,
        "the drawn robot moved {moved} px between t = {t0} and {t1} s"
    );
    // The pixel under the drawn robot is the robot's colour, not the background.
    let rgba: Vec<u64> = r["pixel"]["rgba"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    let colour = r["pixel"]["colour"].as_str().unwrap();
    let want: Vec<u64> = colour
        .trim_start_matches("rgb(")
        .trim_end_matches(')')
        .split(',')
        .map(|s| s.trim().parse().unwrap())
        .collect();
    let dist = (0..3).map(|k| rgba[k].abs_diff(want[k])).max().unwrap();
    assert!(
        dist <= 40,
        "pixel {rgba:?} under the robot, its colour {colour}"
    );
    // The camera's capture windows (a vision run): every kept frame has one; the windows
    // smaller than the whole frame are around the robot (pixel → µm with y up, design.md §2).
    let cap = &r["cap"];
    let n = |k: &str| cap[k].as_u64().unwrap();
    assert_eq!(n("windows"), n("frames"), "{cap}");
    assert!(n("partial") > n("frames") / 2, "{cap}");
    assert!(n("containing") * 100 >= n("partial") * 95, "{cap}");
    // Seeks.
    for (probe, v) in r["slider"].as_array().unwrap().iter().zip(sliders) {
        let asked = t_end * v as f64 / 1000.0;
        check_frame(&log, probe, asked, &format!("slider {v}"));
    }
    let mut modes = Vec::new();
    for (probe, t) in r["api"].as_array().unwrap().iter().zip(&api) {
        check_frame(&log, probe, *t, &format!("seek({t})"));
        modes.push(probe["mode"].as_str().unwrap().to_string());
    }
    assert!(modes.iter().any(|m| m == "emergency"), "{modes:?}");
    // The end: the last frame, paused; space then replays from 0.
    let end = &r["end"];
    assert_eq!(end["playing"], Value::Bool(false), "{end}");
    assert!((end["t"].as_f64().unwrap() - end["duration"].as_f64().unwrap()).abs() < 1e-9);
    assert!((end["duration"].as_f64().unwrap() - t_end).abs() < 1e-3);
    // '−' to the slowest speed (1×), '+' one step up (2×); then space replays from 0 at 1×.
    assert_eq!(r["speed_after_plus"].as_f64(), Some(2.0));
    let again = &r["after_space"];
    assert_eq!(again["playing"], Value::Bool(true), "{again}");
    assert_eq!(again["speed"].as_f64(), Some(1.0), "{again}");
    // Back at the start: at 1× it is far from the end it was at.
    assert!(again["t"].as_f64().unwrap() < 0.5 * t_end, "{again}");
    let _ = std::fs::remove_dir_all(&dir);
}
