// Opens a replay.html from file:// in headless Chromium (playwright-core, the system browser)
// and prints what it saw as one JSON document: console errors, non-file requests, two probes of
// the playing animation, the drawn pixel under the robot, slider and API seeks, the End key.
// Usage: node replay_probe.mjs PLAYWRIGHT_CORE_DIR CHROMIUM HTML USER_DATA_DIR SLIDER_VALUES API_TIMES
// (values comma-separated). The assertions are made by the Rust test against log.csv.
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';
const [pwDir, exe, html, userDir, sliderArg, apiArg] = process.argv.slice(2);
const require = createRequire(pwDir + '/');
const { chromium } = require(pwDir);
const list = s => (s ? s.split(',').filter(x => x !== '').map(Number) : []);
const out = { console_errors: [], requests: [], probes: [], slider: [], api: [] };
const ctx = await chromium.launchPersistentContext(userDir, {
  executablePath: exe,
  headless: true,
  viewport: { width: 1360, height: 900 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync'],
});
try {
  const page = ctx.pages()[0] || (await ctx.newPage());
  page.on('console', m => { if (m.type() === 'error') out.console_errors.push(m.text()); });
  page.on('pageerror', e => out.console_errors.push(String(e)));
  page.on('request', r => { if (!r.url().startsWith('file:')) out.requests.push(r.url()); });
  await page.goto(pathToFileURL(html).href);
  await page.waitForFunction(() => window.helinav && window.helinav.state, null, { timeout: 60000 });
  const st = () => page.evaluate(() => window.helinav.state());
  // The first probe at the start of the run, whatever the page has already played (a loaded
  // machine may take a while to get here): pause, seek to 0, probe, play on.
  out.probes.push(await page.evaluate(() => {
    window.helinav.pause();
    window.helinav.seek(0);
    const s = window.helinav.state();
    window.helinav.play();
    return s;
  }));
  // Let it play (10× by default) until 6 s of the run have gone by; then a second probe.
  await page.waitForFunction(() => window.helinav.state().t >= 6, null, { timeout: 120000 });
  out.probes.push(await st());
  // The drawn robot: the pixel under robot_px, with the animation paused.
  out.pixel = await page.evaluate(() => {
    window.helinav.pause();
    const s = window.helinav.state(), c = document.getElementById('world').getContext('2d');
    const d = c.getImageData(Math.round(s.robot_px[0]), Math.round(s.robot_px[1]), 1, 1).data;
    return { state: s, rgba: Array.from(d), colour: window.helinav.data.runs[0].colour };
  });
  // The capture windows against the true centroid, frame by frame (from the embedded data).
  out.cap = await page.evaluate(() => {
    const r = window.helinav.data.runs[0];
    let frames = 0, windows = 0, partial = 0, containing = 0;
    r.cap.forEach((b, k) => {
      frames++;
      if (!b) return;
      windows++;
      const full = b[0] <= 0 && b[1] <= 0 && b[2] >= window.helinav.data.w - 1 && b[3] >= window.helinav.data.h - 1;
      if (full) return;
      partial++;
      if (b[0] <= r.x[k] && r.x[k] <= b[2] && b[1] <= r.y[k] && r.y[k] <= b[3]) containing++;
    });
    return { frames, windows, partial, containing };
  });
  const dom = () => page.evaluate(() => ({
    t: document.getElementById('t').textContent, mode: document.getElementById('mode').textContent,
    e_d: document.getElementById('e_d').textContent, e_theta: document.getElementById('e_theta').textContent,
    state: window.helinav.state(),
  }));
  for (const v of list(sliderArg)) {
    await page.evaluate(v => {
      const s = document.getElementById('slider');
      s.value = String(v); s.dispatchEvent(new Event('input', { bubbles: true }));
    }, v);
    out.slider.push({ value: v, ...(await dom()) });
  }
  for (const t of list(apiArg)) {
    await page.evaluate(t => window.helinav.seek(t), t);
    out.api.push({ time: t, ...(await dom()) });
  }
  // End: the last frame, paused (no loop back to 0); a frame later it is still there.
  await page.evaluate(() => { window.helinav.seek(0); window.helinav.play(); });
  await page.keyboard.press('End');
  await page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
  out.end = await st();
  // '−' five times: the slowest speed; '+' once more and back. Space at the end starts again
  // from 0 (an explicit replay).
  for (let k = 0; k < 5; k++) await page.keyboard.press('-');
  await page.keyboard.press('+');
  out.speed_after_plus = (await st()).speed;
  await page.keyboard.press('-');
  await page.keyboard.press(' ');
  out.after_space = await st();
} finally {
  await ctx.close();
}
process.stdout.write(JSON.stringify(out) + '\n');
