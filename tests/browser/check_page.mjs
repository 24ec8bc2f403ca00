// One HTML page in headless Chromium (Debian's, driven by playwright-core): prints one JSON
// line {"problems": [...], "sections": N, "images": N, "links": N} and exits 1 when there is
// a problem: a console error or an uncaught exception, a request that failed, an image that
// did not load (or has no size), a link to a file that is not there or to an id the page
// lacks, or a <section> without a loaded plot image.
//   node check_page.mjs PLAYWRIGHT_DIR CHROMIUM PAGE.html
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [dir, chromiumPath, page] = process.argv.slice(2, 5);
const { chromium } = await import(pathToFileURL(path.join(dir, 'node_modules/playwright-core/index.mjs')));
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'texel-browser-'));
const problems = [];
const ctx = await chromium.launchPersistentContext(profile, {
  executablePath: chromiumPath, headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync'],
});
let found = {};
try {
  const tab = ctx.pages()[0] || await ctx.newPage();
  tab.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  tab.on('pageerror', (e) => problems.push(`uncaught: ${e.message}`));
  tab.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));
  await tab.goto(pathToFileURL(path.resolve(page)).href, { waitUntil: 'load' });
  found = await tab.evaluate(() => {
    const images = [...document.images].map((i) => ({
      src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0 && i.naturalHeight > 0 }));
    const links = [...document.querySelectorAll('a[href]')].map((a) => a.getAttribute('href'));
    const ids = [...document.querySelectorAll('[id]')].map((e) => e.id);
    const sections = [...document.querySelectorAll('section')].map((s) => ({
      id: s.id, plots: [...s.querySelectorAll('img')].filter((i) => i.complete && i.naturalWidth > 0).length }));
    return { images, links, ids, sections };
  });
} finally {
  await ctx.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
for (const i of found.images) if (!i.ok) problems.push(`image not loaded: ${i.src}`);
const base = path.dirname(path.resolve(page));
for (const href of found.links) {
  if (href.startsWith('#')) {
    if (!found.ids.includes(href.slice(1))) problems.push(`link to a missing id: ${href}`);
  } else if (!/^[a-z]+:/.test(href)) {
    const target = path.join(base, decodeURIComponent(href.split('#')[0]));
    if (!fs.existsSync(target)) problems.push(`link to a missing file: ${href}`);
  }
}
for (const s of found.sections) if (s.plots === 0) problems.push(`section without a plot: ${s.id}`);
if (found.sections.length === 0) problems.push('no sections');
console.log(JSON.stringify({ problems, sections: found.sections.length, images: found.images.length,
  links: found.links.length }));
process.exit(problems.length ? 1 : 0);
