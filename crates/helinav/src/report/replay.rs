//! `replay.html`: the run(s) animated in one self-contained page.

use super::outputs::create_dir;
use super::plots::colour;
use crate::error::CliError;
use helinav_core::Shape;
use helinav_supervisor::RunResult;
use std::path::Path;

/// Writes `replay.html`: one self-contained page (no network, no scripts from elsewhere) that
/// animates the run(s): the reference path, obstacles, each controller's true trajectory and
/// the robot's 75 × 31 µm body along its true heading, with time and E_d. Every 2nd frame is
/// kept (15 fps of simulated time) to keep the file small.
pub fn write_replay(dir: &Path, runs: &[&RunResult], name: &str) -> Result<(), CliError> {
    create_dir(dir)?;
    let sc = &runs[0].scenario;
    let shapes: Vec<serde_json::Value> = sc
        .world
        .obstacles
        .iter()
        .map(|s| match s {
            Shape::Circle { center, radius } => serde_json::json!({"c": center, "r": radius}),
            Shape::Rect { min, max } => serde_json::json!({"p": [[min[0], min[1]], [max[0], min[1]], [max[0], max[1]], [min[0], max[1]]]}),
            Shape::Polygon { vertices } => serde_json::json!({"p": vertices}),
        })
        .collect();
    let round = |x: f64| (x * 100.0).round() / 100.0;
    let tracks: Vec<serde_json::Value> = runs
        .iter()
        .map(|r| {
            let rows: Vec<[f64; 5]> = r
                .outcome
                .log
                .iter()
                .step_by(2)
                .map(|row| {
                    [
                        round(row.t_s),
                        round(row.true_um[0]),
                        round(row.true_um[1]),
                        (row.true_heading_rad * 1000.0).round() / 1000.0,
                        round(row.e_d_um),
                    ]
                })
                .collect();
            let c = colour(&r.outcome.metrics.controller);
            serde_json::json!({
                "name": r.outcome.metrics.controller,
                "colour": format!("rgb({},{},{})", c.0, c.1, c.2),
                "rows": rows,
            })
        })
        .collect();
    let reference: Vec<[f64; 2]> = runs[0]
        .reference
        .iter()
        .map(|p| [round(p[0]), round(p[1])])
        .collect();
    let [w, h] = sc.workspace_um();
    let data = serde_json::json!({
        "name": name,
        "width": w,
        "height": h,
        "robot": [sc.robot.length_um, sc.robot.width_um],
        "reference": reference,
        "obstacles": shapes,
        "tracks": tracks,
    });
    let html = REPLAY_TEMPLATE
        .replace("__TITLE__", &html_escape(name))
        .replace("__DATA__", &data.to_string().replace("</", "<\\/"));
    let path = dir.join("replay.html");
    std::fs::write(&path, html)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", path.display())))
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

const REPLAY_TEMPLATE: &str = r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>helinav replay: __TITLE__</title>
<style>body{font-family:sans-serif;margin:12px}canvas{border:1px solid #888}#info{margin:6px 0}</style>
</head><body>
<h3>helinav replay: __TITLE__</h3>
<div><button id="play">pause</button> speed <select id="speed"><option>1</option><option>4</option><option selected>10</option><option>30</option></select>
<input id="seek" type="range" min="0" max="1000" value="0" style="width:400px"> <span id="info"></span></div>
<canvas id="c" width="1000" height="750"></canvas>
<div id="legend"></div>
<script>
const D = __DATA__;
const cv = document.getElementById('c'), g = cv.getContext('2d');
const s = Math.min(cv.width / D.width, cv.height / D.height);
const X = x => x * s, Y = y => cv.height - y * s;
const T = Math.max(...D.tracks.map(t => t.rows.length ? t.rows[t.rows.length - 1][0] : 0));
let t = 0, playing = true, last = null;
document.getElementById('legend').innerHTML = D.tracks.map(k => `<span style="color:${k.colour}">&#9632; ${k.name}</span>`).join(' &nbsp; ') + ' &nbsp; <span>&#9632; reference</span>';
function at(rows, t) { let lo = 0, hi = rows.length - 1; if (hi < 0) return null; while (lo < hi) { const m = (lo + hi + 1) >> 1; if (rows[m][0] <= t) lo = m; else hi = m - 1; } return lo; }
function draw() {
  g.fillStyle = '#fff'; g.fillRect(0, 0, cv.width, cv.height);
  g.fillStyle = '#666';
  for (const o of D.obstacles) { g.beginPath(); if (o.c) g.arc(X(o.c[0]), Y(o.c[1]), o.r * s, 0, 2 * Math.PI); else { o.p.forEach((p, i) => i ? g.lineTo(X(p[0]), Y(p[1])) : g.moveTo(X(p[0]), Y(p[1]))); g.closePath(); } g.fill(); }
  g.strokeStyle = '#000'; g.lineWidth = 1.5; g.beginPath(); D.reference.forEach((p, i) => i ? g.lineTo(X(p[0]), Y(p[1])) : g.moveTo(X(p[0]), Y(p[1]))); g.stroke();
  let info = `t = ${t.toFixed(1)} s`;
  for (const k of D.tracks) {
    const i = at(k.rows, t); if (i === null) continue;
    g.strokeStyle = k.colour; g.lineWidth = 1; g.beginPath();
    for (let j = 0; j <= i; j++) { const r = k.rows[j]; j ? g.lineTo(X(r[1]), Y(r[2])) : g.moveTo(X(r[1]), Y(r[2])); } g.stroke();
    const r = k.rows[i];
    g.save(); g.translate(X(r[1]), Y(r[2])); g.rotate(-r[3]); g.fillStyle = k.colour; g.globalAlpha = 0.6;
    g.beginPath(); g.ellipse(0, 0, D.robot[0] / 2 * s, D.robot[1] / 2 * s, 0, 0, 2 * Math.PI); g.fill(); g.restore();
    info += ` &nbsp; ${k.name}: E_d = ${r[4].toFixed(2)} µm`;
  }
  document.getElementById('info').innerHTML = info;
  document.getElementById('seek').value = Math.round(1000 * t / Math.max(T, 1e-9));
}
function tick(now) { if (last !== null && playing) { t += (now - last) / 1000 * Number(document.getElementById('speed').value); if (t > T) t = 0; } last = now; draw(); requestAnimationFrame(tick); }
document.getElementById('play').onclick = e => { playing = !playing; e.target.textContent = playing ? 'pause' : 'play'; };
document.getElementById('seek').oninput = e => { t = T * e.target.value / 1000; draw(); };
requestAnimationFrame(tick);
</script></body></html>
"#;
