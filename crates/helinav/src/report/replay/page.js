'use strict';
// helinav replay: plain JavaScript on canvases, the data embedded in #data. Units: µm, s, rad,
// Hz, A. World y points up. window.helinav: seek(t), play(), pause(), state().
const D = JSON.parse(document.getElementById('data').textContent);
const $ = id => document.getElementById(id);
const TAU = 2 * Math.PI;
const MODE_COLOUR = {
  survey: '#a0a0a0', plan: '#a0a0a0', track: '#2878dc', emergency: '#e63c1e', rejoin: '#f0aa00',
  replan: '#963cc8', yield: '#c878c8', coast: '#78c8dc', watchdog: '#000000', arrived: '#00a046',
  'safe-stop': '#780000', failed: '#780000',
};
const T = Math.max(D.t_end, 1e-9);
let t = 0, playing = true, lastWall = null, focus = 0, drawnPx = [[0, 0]];

// ---------- helpers ----------
function niceStep(range, n) {
  const raw = range / Math.max(n, 1), p = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
  return 10 * p;
}
function fmt(v, d) { return v === null || v === undefined || !isFinite(v) ? '—' : Number(v).toFixed(d); }
function frameAt(run, tt) { // last kept frame with t ≤ tt
  const ts = run.t; let lo = 0, hi = ts.length - 1;
  if (hi < 0) return -1;
  if (tt < ts[0]) return 0;
  while (lo < hi) { const m = (lo + hi + 1) >> 1; if (ts[m] <= tt) lo = m; else hi = m - 1; }
  return lo;
}
function shapeAt(ev, tt) { // an event's shape at tt (null before it appears)
  if (tt < ev.t) return null;
  const dx = ev.v[0] * (tt - ev.t), dy = ev.v[1] * (tt - ev.t);
  if (ev.s.c) return { c: [ev.s.c[0] + dx, ev.s.c[1] + dy], r: ev.s.r };
  return { p: ev.s.p.map(q => [q[0] + dx, q[1] + dy]) };
}

// ---------- the world canvas ----------
const W = $('world'), g = W.getContext('2d');
const M = { l: 58, r: 12, t: 12, b: 44 };
const S = Math.min((W.width - M.l - M.r) / D.w, (W.height - M.t - M.b) / D.h);
W.height = Math.ceil(D.h * S + M.t + M.b);
const X = x => M.l + x * S, Y = y => M.t + (D.h - y) * S;
function pathShape(c, s) {
  c.beginPath();
  if (s.c) c.arc(X(s.c[0]), Y(s.c[1]), s.r * S, 0, TAU);
  else { s.p.forEach((q, k) => k ? c.lineTo(X(q[0]), Y(q[1])) : c.moveTo(X(q[0]), Y(q[1]))); c.closePath(); }
}
function polyline(c, pts) {
  c.beginPath(); pts.forEach((q, k) => k ? c.lineTo(X(q[0]), Y(q[1])) : c.moveTo(X(q[0]), Y(q[1]))); c.stroke();
}
function rects(c, list) { for (const b of list) c.fillRect(X(b[0]), Y(b[3]), (b[2] - b[0]) * S, (b[3] - b[1]) * S); }

const base = document.createElement('canvas'); base.width = W.width; base.height = W.height;
function drawBase() {
  const c = base.getContext('2d');
  c.fillStyle = '#fff'; c.fillRect(0, 0, base.width, base.height);
  // Grid and µm ticks.
  const step = niceStep(Math.max(D.w, D.h), 8);
  c.strokeStyle = '#eee'; c.lineWidth = 1; c.fillStyle = '#333'; c.font = '12px sans-serif';
  c.textAlign = 'center'; c.textBaseline = 'top';
  for (let x = 0; x <= D.w + 1e-9; x += step) {
    c.beginPath(); c.moveTo(X(x), Y(0)); c.lineTo(X(x), Y(D.h)); c.stroke();
    c.fillText(String(Math.round(x)), X(x), Y(0) + 5);
  }
  c.textAlign = 'right'; c.textBaseline = 'middle';
  for (let y = 0; y <= D.h + 1e-9; y += step) {
    c.beginPath(); c.moveTo(X(0), Y(y)); c.lineTo(X(D.w), Y(y)); c.stroke();
    c.fillText(String(Math.round(y)), X(0) - 5, Y(y));
  }
  c.textAlign = 'center'; c.textBaseline = 'bottom'; c.fillText('x (µm)', X(D.w / 2), base.height - 2);
  c.save(); c.translate(12, Y(D.h / 2)); c.rotate(-Math.PI / 2); c.textBaseline = 'top'; c.fillText('y (µm)', 0, -8); c.restore();
  // The world model at the end of the run: inflation and the cells the camera showed.
  const nav = D.nav;
  if (nav && nav.model && $('model').checked) {
    c.fillStyle = 'rgba(255,200,140,0.55)'; rects(c, nav.model.inflated);
    c.fillStyle = 'rgba(150,150,150,0.55)'; rects(c, nav.model.blocked);
  }
  // The true world: map cells and static obstacles.
  c.fillStyle = 'rgba(60,60,60,0.85)';
  if (D.true_map) rects(c, D.true_map);
  for (const s of D.obstacles) { pathShape(c, s); c.fill(); }
  // Reference path (follow runs).
  if (D.reference.length > 1 && !(nav && nav.plans.length)) {
    c.strokeStyle = '#000'; c.lineWidth = 1.2; c.setLineDash([6, 4]); polyline(c, D.reference); c.setLineDash([]);
  }
  // Start and goal.
  c.fillStyle = '#009600'; c.beginPath(); c.arc(X(D.start[0]), Y(D.start[1]), 6, 0, TAU); c.fill();
  if (D.goal) {
    const gx = X(D.goal[0]), gy = Y(D.goal[1]);
    c.strokeStyle = '#000'; c.lineWidth = 3; c.beginPath();
    c.moveTo(gx - 7, gy - 7); c.lineTo(gx + 7, gy + 7); c.moveTo(gx + 7, gy - 7); c.lineTo(gx - 7, gy + 7); c.stroke();
  }
  // Frame and scale bar.
  c.strokeStyle = '#333'; c.lineWidth = 1; c.strokeRect(X(0), Y(D.h), D.w * S, D.h * S);
  const bar = niceStep(D.w, 6) / 2, bx = X(D.w) - bar * S - 14, by = Y(0) - 14;
  c.fillStyle = 'rgba(255,255,255,0.8)'; c.fillRect(bx - 6, by - 20, bar * S + 12, 28);
  c.strokeStyle = '#000'; c.lineWidth = 3; c.beginPath(); c.moveTo(bx, by); c.lineTo(bx + bar * S, by); c.stroke();
  c.fillStyle = '#000'; c.textAlign = 'center'; c.textBaseline = 'bottom'; c.fillText(bar + ' µm', bx + bar * S / 2, by - 3);
}
drawBase();

function ellipse(c, x, y, th, fill) {
  c.save(); c.translate(X(x), Y(y)); c.rotate(-th);
  c.beginPath(); c.ellipse(0, 0, D.robot[0] / 2 * S, D.robot[1] / 2 * S, 0, 0, TAU);
  if (fill) c.fill(); else c.stroke();
  c.beginPath(); c.moveTo(D.robot[0] / 4 * S, 0); c.lineTo(D.robot[0] / 2 * S + 5, 0); c.stroke(); // the nose
  c.restore();
}

function drawWorld() {
  g.drawImage(base, 0, 0);
  const nav = D.nav;
  // Obstacles that appeared (true), at their current place.
  g.fillStyle = 'rgba(200,0,120,0.55)'; g.strokeStyle = 'rgb(200,0,120)'; g.lineWidth = 1.5;
  for (const ev of D.events) { const s = shapeAt(ev, t); if (s) { pathShape(g, s); g.fill(); g.stroke(); } }
  if (nav) {
    // Tracked obstacles while confirmed (the vision's estimate).
    g.strokeStyle = 'rgb(0,90,200)'; g.lineWidth = 1.5; g.setLineDash([4, 3]);
    for (const k of nav.tracks) if (t >= k.t && t < k.until) { pathShape(g, k.s); g.stroke(); }
    g.setLineDash([]);
    // Plans from their adoption: the current one with its corridors, earlier ones faded.
    let cur = -1; nav.plans.forEach((p, k) => { if (p.t <= t) cur = k; });
    nav.plans.forEach((p, k) => {
      if (k >= cur || p.t > t) return;
      g.strokeStyle = 'rgba(150,60,200,0.35)'; g.lineWidth = 1.2; polyline(g, p.traj);
    });
    if (cur >= 0) {
      const p = nav.plans[cur];
      g.fillStyle = 'rgba(90,150,230,0.12)'; g.strokeStyle = 'rgba(90,150,230,0.6)'; g.lineWidth = 1;
      for (const b of p.boxes) { g.fillRect(X(b[0]), Y(b[3]), (b[2] - b[0]) * S, (b[3] - b[1]) * S); g.strokeRect(X(b[0]), Y(b[3]), (b[2] - b[0]) * S, (b[3] - b[1]) * S); }
      g.strokeStyle = cur === 0 ? 'rgb(20,80,200)' : 'rgb(150,60,200)'; g.lineWidth = 2; polyline(g, p.traj);
    }
    // The IAPF local path while it is followed.
    g.strokeStyle = 'rgb(0,160,70)'; g.lineWidth = 3;
    for (const l of nav.local) if (t >= l.t && t < l.until) polyline(g, l.path);
  }
  drawnPx = [];
  D.runs.forEach((run, ri) => {
    const i = frameAt(run, t); if (i < 0) { drawnPx.push(null); return; }
    // Trail.
    g.strokeStyle = run.colour; g.lineWidth = 1.5; g.globalAlpha = 0.8; g.beginPath();
    for (let j = 0; j <= i; j++) j ? g.lineTo(X(run.x[j]), Y(run.y[j])) : g.moveTo(X(run.x[j]), Y(run.y[j]));
    g.stroke(); g.globalAlpha = 1;
    // Camera capture window (the focused robot's).
    if (ri === focus && run.cap[i]) {
      const b = run.cap[i]; g.strokeStyle = 'rgb(0,170,200)'; g.lineWidth = 1.5; g.setLineDash([5, 4]);
      g.strokeRect(X(b[0]), Y(b[3]), (b[2] - b[0]) * S, (b[3] - b[1]) * S); g.setLineDash([]);
    }
    // Robot: true ellipse (filled), estimate (outline).
    g.fillStyle = run.colour; g.strokeStyle = run.colour; g.lineWidth = 1.5;
    ellipse(g, run.x[i], run.y[i], run.th[i], true);
    if (run.ex[i] !== null) {
      g.strokeStyle = '#000'; g.lineWidth = 1.2; g.setLineDash([3, 2]);
      ellipse(g, run.ex[i], run.ey[i], run.eth[i] === null ? run.th[i] : run.eth[i], false); g.setLineDash([]);
    }
    drawnPx.push([Math.round(X(run.x[i]) * 10) / 10, Math.round(Y(run.y[i]) * 10) / 10]);
    // First contact, once it has happened.
    if (run.contact && t >= run.contact.t) {
      const cx = X(run.contact.p[0]), cy = Y(run.contact.p[1]);
      g.strokeStyle = '#e00'; g.lineWidth = 3; g.beginPath(); g.arc(cx, cy, 14, 0, TAU); g.stroke();
      g.fillStyle = '#e00'; g.font = 'bold 12px sans-serif'; g.textAlign = 'left'; g.textBaseline = 'bottom';
      g.fillText('contact ' + run.contact.t.toFixed(2) + ' s', cx + 16, cy - 4);
    }
  });
  g.fillStyle = '#000'; g.font = '13px sans-serif'; g.textAlign = 'left'; g.textBaseline = 'top';
  g.fillText('t = ' + t.toFixed(2) + ' s', X(0) + 6, Y(D.h) + 6);
}

// ---------- time plots ----------
const PM = { l: 58, r: 50, t: 16, b: 20 };
function timeAxes(c, cv, lo, hi, label, rightLabel, noY) {
  const w = cv.width - PM.l - PM.r, h = cv.height - PM.t - PM.b;
  const TX = x => PM.l + x / T * w, TY = v => PM.t + (hi - v) / (hi - lo) * h;
  c.fillStyle = '#fff'; c.fillRect(0, 0, cv.width, cv.height);
  c.strokeStyle = '#ccc'; c.lineWidth = 1; c.strokeRect(PM.l, PM.t, w, h);
  c.fillStyle = '#333'; c.font = '11px sans-serif';
  const ts = niceStep(T, 8); c.textAlign = 'center'; c.textBaseline = 'top';
  for (let x = 0; x <= T + 1e-9; x += ts) { c.fillText(String(Math.round(x)), TX(x), PM.t + h + 3); c.strokeStyle = '#f0f0f0'; c.beginPath(); c.moveTo(TX(x), PM.t); c.lineTo(TX(x), PM.t + h); c.stroke(); }
  const vs = niceStep(hi - lo, 4), d = vs < 1 ? Math.min(3, Math.ceil(-Math.log10(vs))) : 0;
  c.textAlign = 'right'; c.textBaseline = 'middle';
  if (!noY) for (let v = Math.ceil(lo / vs) * vs; v <= hi + 1e-9; v += vs) { c.fillText(v.toFixed(d), PM.l - 4, TY(v)); c.strokeStyle = '#f0f0f0'; c.beginPath(); c.moveTo(PM.l, TY(v)); c.lineTo(PM.l + w, TY(v)); c.stroke(); }
  c.textAlign = 'left'; c.textBaseline = 'top'; c.font = 'bold 12px sans-serif'; c.fillText(label, PM.l + 4, 1);
  if (rightLabel) { c.textAlign = 'right'; c.fillText(rightLabel, cv.width - 2, 1); }
  return { TX, TY, w, h };
}
function series(c, ax, run, key, colour, lo, hi, scaleTo) {
  c.strokeStyle = colour; c.lineWidth = 1.2; c.beginPath(); let pen = false;
  const m = scaleTo ? v => scaleTo[0] + (v - lo) / (hi - lo) * (scaleTo[1] - scaleTo[0]) : v => v;
  for (let k = 0; k < run.t.length; k++) {
    const v = run[key][k];
    if (v === null) { pen = false; continue; }
    const px = ax.TX(run.t[k]), py = ax.TY(m(Math.max(lo, Math.min(hi, v))));
    pen ? c.lineTo(px, py) : c.moveTo(px, py); pen = true;
  }
  c.stroke();
}
function range(key, sym) {
  let hi = 0, lo = 0;
  for (const r of D.runs) for (const v of r[key]) if (v !== null) { hi = Math.max(hi, v); lo = Math.min(lo, v); }
  if (sym) { const a = Math.max(hi, -lo, 1e-3) * 1.05; return [-a, a]; }
  return [lo, Math.max(hi * 1.05, lo + 1e-3)];
}
const plots = {};
function buildPlots() {
  for (const [id, key, label] of [['plot_ed', 'ed', 'E_d (µm)'], ['plot_et', 'et', 'E_θ (rad)']]) {
    const cv = $(id), off = document.createElement('canvas'); off.width = cv.width; off.height = cv.height;
    const c = off.getContext('2d'), [lo, hi] = range(key, true), ax = timeAxes(c, off, lo, hi, label, 't (s)');
    D.runs.forEach(r => series(c, ax, r, key, r.colour, lo, hi));
    plots[id] = { cv, off, ax, key, lo, hi };
  }
  { // Mode timeline, one lane per robot.
    const cv = $('plot_modes'); cv.height = 50 + 16 * D.runs.length;
    const off = document.createElement('canvas'); off.width = cv.width; off.height = cv.height;
    const c = off.getContext('2d'), ax = timeAxes(c, off, 0, 1, 'mode', null, true);
    const seen = new Set(), lane = ax.h / D.runs.length;
    D.runs.forEach((r, k) => {
      for (const s of r.seg) {
        const m = D.modes[s[2]]; seen.add(m); c.fillStyle = MODE_COLOUR[m] || '#888';
        c.fillRect(ax.TX(s[0]), PM.t + k * lane + 2, Math.max(ax.TX(s[1]) - ax.TX(s[0]), 1), lane - 4);
      }
      for (const iv of r.contacts) { c.fillStyle = '#e00'; c.fillRect(ax.TX(iv[0]) - 1, PM.t, Math.max(ax.TX(iv[1]) - ax.TX(iv[0]), 2), 4); }
      c.fillStyle = '#333'; c.font = '10px sans-serif'; c.textAlign = 'right'; c.textBaseline = 'middle';
      c.fillText(D.runs.length > 1 ? r.name : '', PM.l - 4, PM.t + (k + 0.5) * lane);
    });
    let x = PM.l + 50; c.font = '11px sans-serif'; c.textAlign = 'left'; c.textBaseline = 'top';
    for (const m of seen) { c.fillStyle = MODE_COLOUR[m] || '#888'; c.fillRect(x, 3, 10, 9); c.fillStyle = '#333'; c.fillText(m, x + 13, 2); x += c.measureText(m).width + 24; }
    plots.plot_modes = { cv, off, ax };
  }
  buildCmd();
}
function buildCmd() { // Commanded field heading (rad, left) and frequency (Hz, right) of the focused robot.
  const cv = $('plot_cmd'), off = document.createElement('canvas'); off.width = cv.width; off.height = cv.height;
  const c = off.getContext('2d'), r = D.runs[focus];
  const ax = timeAxes(c, off, -Math.PI, Math.PI, 'field heading θ_C (rad, blue)', 'f (Hz, orange)');
  let fmax = 1; for (const v of r.f) if (v !== null) fmax = Math.max(fmax, v); fmax = niceStep(fmax, 4) * Math.ceil(fmax / niceStep(fmax, 4));
  c.fillStyle = '#333'; c.font = '11px sans-serif'; c.textAlign = 'left'; c.textBaseline = 'middle';
  for (const f of [0, fmax / 2, fmax]) c.fillText(String(Math.round(f * 10) / 10), PM.l + ax.w + 4, ax.TY(-Math.PI + f / fmax * TAU));
  series(c, ax, r, 'ch', 'rgb(0,90,200)', -Math.PI, Math.PI);
  series(c, ax, r, 'f', 'rgb(230,120,0)', 0, fmax, [-Math.PI, Math.PI]);
  plots.plot_cmd = { cv, off, ax };
}
function drawPlots(i) {
  for (const id of ['plot_ed', 'plot_et', 'plot_modes', 'plot_cmd']) {
    const p = plots[id], c = p.cv.getContext('2d');
    c.drawImage(p.off, 0, 0);
    const x = p.ax.TX(t); c.strokeStyle = '#000'; c.lineWidth = 1; c.beginPath(); c.moveTo(x, PM.t); c.lineTo(x, PM.t + p.ax.h); c.stroke();
    if (p.key) D.runs.forEach(r => {
      const k = frameAt(r, t), v = k < 0 ? null : r[p.key][k];
      if (v === null) return; c.fillStyle = r.colour; c.beginPath();
      c.arc(p.ax.TX(r.t[k]), p.ax.TY(Math.max(p.lo, Math.min(p.hi, v))), 3, 0, TAU); c.fill();
    });
  }
  // Coil currents of the focused robot against ±limit.
  const cv = $('plot_coils'), c = cv.getContext('2d'), r = D.runs[focus], cur = i < 0 ? [] : r.i[i];
  c.fillStyle = '#fff'; c.fillRect(0, 0, cv.width, cv.height);
  const l = PM.l, top = 18, h = cv.height - top - 22, w = cv.width - PM.l - PM.r, mid = top + h / 2, lim = D.imax || 1;
  c.fillStyle = '#333'; c.font = 'bold 12px sans-serif'; c.textAlign = 'left'; c.textBaseline = 'top';
  c.fillText('coil currents (A), limit ±' + lim + ' A', l + 4, 1);
  c.font = '11px sans-serif'; c.textAlign = 'right'; c.textBaseline = 'middle';
  for (const v of [-lim, 0, lim]) c.fillText(String(v), l - 4, mid - v / lim * h / 2);
  c.strokeStyle = '#c00'; c.setLineDash([5, 4]); c.lineWidth = 1;
  for (const v of [-lim, lim]) { c.beginPath(); c.moveTo(l, mid - v / lim * h / 2); c.lineTo(l + w, mid - v / lim * h / 2); c.stroke(); }
  c.setLineDash([]); c.strokeStyle = '#999'; c.beginPath(); c.moveTo(l, mid); c.lineTo(l + w, mid); c.stroke();
  const n = Math.max(cur.length, 1), bw = w / n;
  cur.forEach((a, k) => {
    const v = Math.max(-lim, Math.min(lim, a)); c.fillStyle = Math.abs(a) >= 0.99 * lim ? '#e00' : '#2878dc';
    c.fillRect(l + k * bw + bw * 0.2, Math.min(mid, mid - v / lim * h / 2), bw * 0.6, Math.abs(v / lim * h / 2));
    c.fillStyle = '#333'; c.textAlign = 'center'; c.textBaseline = 'top'; c.fillText('i' + (k + 1), l + (k + 0.5) * bw, top + h + 4);
  });
}

// ---------- state, DOM, controls ----------
function state() {
  const r = D.runs[focus], i = frameAt(r, t);
  return {
    t, frame_t: i < 0 ? null : r.t[i], playing, speed: Number($('speed').value), focus: r.name,
    mode: i < 0 ? '—' : D.modes[r.m[i]], e_d_um: i < 0 ? null : r.ed[i], e_theta_rad: i < 0 ? null : r.et[i],
    robot_px: drawnPx[focus], robots_px: drawnPx, duration: T,
  };
}
function drawAll() {
  const r = D.runs[focus], i = frameAt(r, t);
  drawWorld(); drawPlots(i);
  const s = state();
  $('t').textContent = t.toFixed(2); $('mode').textContent = s.mode;
  $('mode').style.color = MODE_COLOUR[s.mode] || '#222';
  $('e_d').textContent = fmt(s.e_d_um, 2); $('e_theta').textContent = fmt(s.e_theta_rad, 4);
  $('cmd_heading').textContent = i < 0 ? '—' : fmt(r.ch[i], 3); $('cmd_freq').textContent = i < 0 ? '—' : fmt(r.f[i], 2);
  const inContact = r.contacts.some(iv => t >= iv[0] && t <= iv[1] + 1e-9);
  $('contact').textContent = r.contact && t >= r.contact.t
    ? (inContact ? 'IN CONTACT — ' : '') + 'contact began at t = ' + r.contact.t.toFixed(2) + ' s at (' + r.contact.p[0].toFixed(1) + ', ' + r.contact.p[1].toFixed(1) + ') µm; ' + r.contact_frames + ' frames in contact'
    : (r.contact ? '' : '');
  $('slider').value = String(Math.round(1000 * t / T));
  $('play').textContent = playing ? 'pause' : (t >= T ? 'replay' : 'play');
}
function seek(tt) { t = Math.max(0, Math.min(T, Number(tt) || 0)); drawAll(); return state(); }
function play() { if (t >= T) t = 0; playing = true; lastWall = null; drawAll(); }
function pause() { playing = false; drawAll(); }
function tick(now) {
  if (playing && lastWall !== null) {
    t += Math.min((now - lastWall) / 1000, 0.25) * Number($('speed').value);
    if (t >= T) { t = T; playing = false; } // stop at the end, no loop
  }
  lastWall = now; drawAll(); requestAnimationFrame(tick);
}
function stepSpeed(d) { const s = $('speed'); s.selectedIndex = Math.max(0, Math.min(s.options.length - 1, s.selectedIndex + d)); }
$('play').onclick = () => (playing ? pause() : play());
$('slider').addEventListener('input', e => seek(T * Number(e.target.value) / 1000));
document.addEventListener('keydown', e => {
  const k = e.key;
  if (k === ' ') { e.preventDefault(); playing ? pause() : play(); }
  else if (k === 'ArrowRight' || k === 'ArrowLeft') { e.preventDefault(); seek(t + (k === 'ArrowRight' ? 1 : -1) * (e.shiftKey ? 10 : 1)); }
  else if (k === '+' || k === '=') stepSpeed(1);
  else if (k === '-' || k === '_') stepSpeed(-1);
  else if (k === 'Home') seek(0);
  else if (k === 'End') seek(T);
});
const sel = $('focus');
D.runs.forEach((r, k) => { const o = document.createElement('option'); o.value = String(k); o.textContent = r.name; sel.appendChild(o); });
sel.onchange = () => { focus = Number(sel.value); buildCmd(); drawAll(); };
if (D.runs.length < 2) $('focusbox').style.display = 'none';
if (!(D.nav && D.nav.model)) $('modelbox').style.display = 'none';
$('model').onchange = () => { drawBase(); drawAll(); };
// Legend.
(function legend() {
  // Built as DOM nodes, the text as textContent: a run's name is data, never markup.
  const items = [];
  const sw = (css, text) => {
    const span = document.createElement('span'), i = document.createElement('i');
    i.className = 'sw'; i.style.cssText = css; span.appendChild(i);
    span.appendChild(document.createTextNode(text)); items.push(span);
  };
  D.runs.forEach(r => sw('background:' + r.colour + ';border-radius:5px', r.name + (D.runs.length > 1 ? '' : ' (true pose)')));
  sw('border:1.5px dashed #000;border-radius:5px;height:6px', 'estimated pose');
  sw('background:rgba(60,60,60,.85)', 'obstacles (true)');
  if (D.events.length) sw('background:rgba(200,0,120,.55)', 'appearing / moving obstacles (true)');
  if (D.nav) {
    sw('border:1.5px dashed rgb(0,90,200);height:6px', 'tracked by the vision');
    if (D.nav.model) { sw('background:rgba(255,200,140,.8)', 'inflation (world model, end)'); sw('background:rgba(150,150,150,.55)', 'map cells seen (end)'); }
    sw('background:rgba(90,150,230,.35)', 'corridors'); sw('background:rgb(20,80,200);height:3px', 'global trajectory');
    sw('background:rgb(150,60,200);height:3px', 'replan'); sw('background:rgb(0,160,70);height:3px', 'IAPF local path');
  } else if (D.reference.length > 1) sw('border-top:2px dashed #000;height:0', 'reference path');
  sw('border:1.5px dashed rgb(0,170,200);height:6px', 'camera capture window');
  sw('background:#009600;border-radius:5px', 'start'); if (D.goal) sw('background:#000;height:3px', 'goal (×)');
  sw('border:2px solid #e00;border-radius:6px', 'first contact');
  $('legend').replaceChildren(...items);
})();
window.helinav = { seek, play, pause, state, data: D };
buildPlots();
// replay.html#t=50 opens paused at t = 50 s.
const hashT = /(?:^#|&)t=([0-9.]+)/.exec(location.hash);
if (hashT) { t = Math.min(T, Number(hashT[1])); playing = false; }
drawAll();
requestAnimationFrame(tick);
