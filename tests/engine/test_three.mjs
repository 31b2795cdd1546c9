// Drives three_view.html in Debian's chromium (headless, WebGL2 on SwiftShader) through
// playwright-core and writes each render as a float PFM.
//
//   node test_three.mjs PAGE_DIR WORK_DIR JOBS.json
//
// JOBS.json: [{ "out": "three_x.pfm", "spec": { ...three_view.mjs's spec, "map": "sky.ktx2" } }]
// Files are served from a loopback HTTP server: /node_modules/ from this folder, the page
// from PAGE_DIR, maps from WORK_DIR.
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const [pageDir, workDir, jobsFile] = process.argv.slice(2);
const here = path.dirname(fileURLToPath(import.meta.url));
const types = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript' };
const server = http.createServer((req, res) => {
  const url = decodeURIComponent(new URL(req.url, 'http://x').pathname);
  const file = url.startsWith('/node_modules/') ? path.join(here, url)
    : fs.existsSync(path.join(pageDir, url)) ? path.join(pageDir, url) : path.join(workDir, url);
  fs.readFile(file, (err, data) => {
    if (err) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream' });
    res.end(data);
  });
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const port = server.address().port;

const browser = await chromium.launch({
  executablePath: process.env.ENVMAP_CHROMIUM || '/usr/bin/chromium',
  // SwiftShader for WebGL2 without a GPU; no sandbox (tests run as root); /tmp instead of
  // /dev/shm, which a fresh chroot does not mount.
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox', '--disable-dev-shm-usage'],
});
let status = 0;
try {
  const page = await browser.newPage();
  const logs = [];
  page.on('console', (m) => logs.push(m.text()));
  page.on('pageerror', (e) => logs.push('page error: ' + e.message));
  await page.goto(`http://127.0.0.1:${port}/three_view.html`);
  await page.waitForFunction(() => window.envmapReady === true, null, { timeout: 60000 });
  const gl = await page.evaluate(() => {
    const c = document.createElement('canvas').getContext('webgl2');
    return c ? c.getParameter(c.VERSION) + ' / ' + c.getParameter(c.RENDERER) : null;
  });
  console.log('chromium ' + browser.version() + ', ' + gl);
  for (const job of JSON.parse(fs.readFileSync(jobsFile, 'utf8'))) {
    const px = await page.evaluate((spec) => window.envmapRender(spec), job.spec);
    const { width: w, height: h } = job.spec;
    // PFM: "PF", size, -1 (little-endian), then RGB floats bottom row first, as WebGL reads.
    const body = Buffer.alloc(w * h * 12);
    for (let t = 0; t < w * h; t++) for (let c = 0; c < 3; c++) body.writeFloatLE(px[4 * t + c], 12 * t + 4 * c);
    fs.writeFileSync(path.join(workDir, job.out), Buffer.concat([Buffer.from(`PF\n${w} ${h}\n-1\n`), body]));
    console.log('rendered ' + job.out);
  }
  for (const l of logs) if (/error|warn/i.test(l)) console.log('page: ' + l);
} catch (e) {
  console.log('FAIL ' + e.message);
  status = 1;
} finally {
  await browser.close();
  server.close();
}
process.exit(status);
