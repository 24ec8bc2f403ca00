// KTX2 files loaded by three.js's KTX2Loader in headless Chromium (Debian's, WebGL2 on
// SwiftShader), each level drawn with texelFetch into a float target and read back.
// Prints one JSON line: per file {ok, format, type, colorSpace, levels: [{w, h, px}]} or
// {ok: false, error}, and the WebGL extensions the block formats need.
//   node ktx2_three.mjs NODE_MODULES CHROMIUM FOLDER FILE...
import fs from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [modules, chromiumPath, folder, ...files] = process.argv.slice(2);
const { chromium } = await import(pathToFileURL(path.join(modules, 'playwright-core/index.mjs')));

const page = `<!doctype html><html><body>
<script type="importmap">{"imports": {"three": "/three/build/three.module.js"}}</script>
<script type="module">
import * as THREE from '/three/build/three.module.js';
import { KTX2Loader } from '/three/examples/jsm/loaders/KTX2Loader.js';
const files = ${JSON.stringify(files)};
const renderer = new THREE.WebGLRenderer({ antialias: false });
const loader = new KTX2Loader().setTranscoderPath('/three/examples/jsm/libs/basis/').detectSupport(renderer);
const camera = new THREE.Camera();
const out = { files: {}, bptc: renderer.extensions.has('EXT_texture_compression_bptc'),
              float_target: renderer.extensions.has('EXT_color_buffer_float') };
for (const f of files) {
  try {
    const tex = await loader.loadAsync('/files/' + f);
    const count = Math.max(1, tex.mipmaps ? tex.mipmaps.length : 1);
    tex.magFilter = THREE.NearestFilter;
    tex.minFilter = count > 1 ? THREE.NearestMipmapNearestFilter : THREE.NearestFilter;
    tex.generateMipmaps = false;
    const levels = [];
    for (let l = 0; l < count; ++l) {
      const w = Math.max(1, tex.image.width >> l), h = Math.max(1, tex.image.height >> l);
      const target = new THREE.WebGLRenderTarget(w, h, { type: THREE.FloatType });
      const material = new THREE.RawShaderMaterial({
        glslVersion: THREE.GLSL3, uniforms: { t: { value: tex }, lod: { value: l } },
        vertexShader: 'in vec3 position; void main() { gl_Position = vec4(position.xy * 2.0, 0.0, 1.0); }',
        fragmentShader: 'precision highp float; precision highp sampler2D; uniform sampler2D t; ' +
          'uniform int lod; out vec4 c; void main() { c = texelFetch(t, ivec2(gl_FragCoord.xy), lod); }' });
      const scene = new THREE.Scene();
      scene.add(new THREE.Mesh(new THREE.PlaneGeometry(1, 1), material));
      renderer.setRenderTarget(target);
      renderer.render(scene, camera);
      const px = new Float32Array(w * h * 4);
      renderer.readRenderTargetPixels(target, 0, 0, w, h, px);
      levels.push({ w, h, px: Array.from(px) });
    }
    out.files[f] = { ok: true, format: tex.format, type: tex.type, colorSpace: tex.colorSpace, levels };
  } catch (e) {
    out.files[f] = { ok: false, error: String(e && e.message || e) };
  }
}
window.__result = out;
</script></body></html>`;

const types = { '.js': 'text/javascript', '.html': 'text/html', '.wasm': 'application/wasm' };
const server = http.createServer((req, res) => {
  const url = decodeURIComponent(req.url.split('?')[0]);
  let file = null;
  if (url === '/') {
    res.writeHead(200, { 'content-type': 'text/html' });
    res.end(page);
    return;
  }
  if (url === '/favicon.ico') {
    res.writeHead(204);
    res.end();
    return;
  }
  if (url.startsWith('/three/')) file = path.join(modules, url.slice(1));
  if (url.startsWith('/files/')) file = path.join(folder, path.basename(url));
  if (!file || !fs.existsSync(file)) {
    res.writeHead(404);
    res.end();
    return;
  }
  res.writeHead(200, { 'content-type': types[path.extname(file)] || 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'texel-ktx2-'));
const ctx = await chromium.launchPersistentContext(profile, {
  executablePath: chromiumPath, headless: true,
  args: ['--no-sandbox', '--no-first-run', '--disable-background-networking', '--disable-component-update',
    '--disable-sync', '--use-gl=angle', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
const problems = [];
try {
  const tab = ctx.pages()[0] || await ctx.newPage();
  tab.on('pageerror', (e) => problems.push(`uncaught: ${e.message}`));
  // ReadPixels stalls are SwiftShader's performance notes, not problems.
  tab.on('console', (m) => {
    if ((m.type() === 'error' || m.type() === 'warning') && !m.text().includes('GPU stall due to ReadPixels')) {
      problems.push(`console ${m.type()}: ${m.text()}`);
    }
  });
  await tab.goto(`http://127.0.0.1:${server.address().port}/`);
  let result = { files: {} };
  try {
    await tab.waitForFunction(() => window.__result !== undefined, null, { timeout: 120000, polling: 100 });
    result = await tab.evaluate(() => window.__result);
  } catch (e) {
    problems.push(`the page did not finish: ${e.message.split('\n')[0]}`);
  }
  result.problems = problems;
  console.log(JSON.stringify(result));
} finally {
  await ctx.close();
  server.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
