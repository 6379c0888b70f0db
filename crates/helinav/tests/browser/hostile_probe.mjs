// Opens replay pages made from hostile scenario names in headless Chromium and prints, per
// page, what the page shows of the name and whether anything ran that the page did not ship:
// the title, the <h1> text, the legend, console errors, dialogs, and the flags the hostile names
// try to set (window.pwned, document.title = "1337").
// Usage: node hostile_probe.mjs PLAYWRIGHT_CORE_DIR CHROMIUM USER_DATA_DIR HTML...
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';
const [pwDir, exe, userDir, ...pages] = process.argv.slice(2);
const require = createRequire(pwDir + '/');
const { chromium } = require(pwDir);
const ctx = await chromium.launchPersistentContext(userDir, {
  executablePath: exe,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync'],
});
const out = [];
try {
  for (const html of pages) {
    const page = await ctx.newPage();
    const r = { html, console_errors: [], dialogs: [], requests: [] };
    page.on('console', m => { if (m.type() === 'error') r.console_errors.push(m.text()); });
    page.on('pageerror', e => r.console_errors.push(String(e)));
    page.on('dialog', d => { r.dialogs.push(d.message()); d.dismiss(); });
    page.on('request', q => { if (!q.url().startsWith('file:')) r.requests.push(q.url()); });
    await page.goto(pathToFileURL(html).href);
    r.alive = await page.waitForFunction(() => window.helinav && window.helinav.state, null, { timeout: 30000 })
      .then(() => true, () => false);
    // Give injected handlers (onerror of a broken image, onload) time to fire.
    await page.waitForTimeout(300);
    Object.assign(r, await page.evaluate(() => ({
      title: document.title,
      h1: (document.querySelector('h1') || {}).textContent || null,
      legend: (document.getElementById('legend') || {}).textContent || null,
      data_name: window.helinav && window.helinav.data ? window.helinav.data.name : null,
      pwned: window.pwned === undefined ? null : String(window.pwned),
      images: document.images.length,
    })));
    out.push(r);
    await page.close();
  }
} finally {
  await ctx.close();
}
process.stdout.write(JSON.stringify(out));
