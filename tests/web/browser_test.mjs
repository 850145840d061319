// The viewer in a real browser: serves dist/ (built by `trunk build --release`) on
// 127.0.0.1, opens it in headless Chromium through playwright-core (software WebGL via
// SwiftShader), and checks what a student opening the link would see:
//   - the page starts without a page error, and the viewer reports its state;
//   - four shaded, labelled panels (Flat, Gouraud, Phong and the exact surface), each
//     showing the mesh, the three methods each different from the others: drawn by the
//     CPU rasterizer, as SwiftShader is a software rasterizer, with the status line saying
//     so, and with `#renderer=gpu` on the page's GPU;
//   - a key (W: wireframe) changes the picture;
//   - `#lesson=1` opens lesson 1 with its fourth panel, `#scene=teapot` the teapot;
//   - an OBJ dropped on the page opens (the bunny's 3,674 triangles), and Export PNG
//     (Ctrl+S) offers a PNG download of the panels with their labels;
//   - the settings survive a reload (a dropped OBJ is asked for again), and a new
//     `#lesson=2` in the address opens lesson 2;
//   - full local storage: the error line says the settings were not saved, and with room
//     again they are;
//   - `#exercise=2` opens the Shader lab with its "My shader" panel showing the mesh; a
//     keystroke that breaks the shader shows its error and keeps the last program, and
//     undoing it compiles a new one;
//   - `#renderer=cpu`: the CPU rasterizer draws, and dragging the camera draws frames
//     (their time printed, with the page's own pass for them).
// Screenshots go to $OUT (default target/web-test) so that a failure can be looked at.
// Usage: node tests/web/browser_test.mjs DIST_DIR
// Needs: npm's playwright-core (NODE_PATH may point at its node_modules) and Chromium at
// $CHROMIUM (default /usr/bin/chromium).

import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const { chromium } = require('playwright-core');

const dist = path.resolve(process.argv[2] ?? 'dist');
const out = path.resolve(process.env.OUT ?? 'target/web-test');
fs.mkdirSync(out, { recursive: true });

const types = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript',
  '.wasm': 'application/wasm',
  '.css': 'text/css',
  '.png': 'image/png',
};
const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://127.0.0.1');
  const file = path.join(dist, url.pathname === '/' ? 'index.html' : url.pathname);
  if (!file.startsWith(dist) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
    res.writeHead(url.pathname === '/favicon.ico' ? 204 : 404);
    res.end();
    return;
  }
  res.writeHead(200, { 'Content-Type': types[path.extname(file)] ?? 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const base = `http://127.0.0.1:${server.address().port}`;

// The PNG Paeth predictor.
function paeth(a, b, c) {
  const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

// A PNG decoder for Chromium's screenshots (8-bit RGB or RGBA, not interlaced).
function decodePng(buffer) {
  let offset = 8;
  let width = 0, height = 0, channels = 0;
  const idat = [];
  while (offset < buffer.length) {
    const length = buffer.readUInt32BE(offset);
    const type = buffer.toString('ascii', offset + 4, offset + 8);
    const data = buffer.subarray(offset + 8, offset + 8 + length);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[12] !== 0) throw new Error('unsupported PNG');
      channels = { 2: 3, 6: 4 }[data[9]];
    } else if (type === 'IDAT') {
      idat.push(data);
    }
    offset += 12 + length;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const pixels = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? pixels[y * stride + x - channels] : 0;
      const b = y > 0 ? pixels[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? pixels[(y - 1) * stride + x - channels] : 0;
      const predictor = [0, a, b, (a + b) >> 1, paeth(a, b, c)][filter];
      pixels[y * stride + x] = (line[x] + predictor) & 0xff;
    }
  }
  return { width, height, channels, pixels };
}

function region(image, r) {
  const list = [];
  for (let y = Math.round(r.y); y < Math.round(r.y + r.h) && y < image.height; y++) {
    for (let x = Math.round(r.x); x < Math.round(r.x + r.w) && x < image.width; x++) {
      const i = (y * image.width + x) * image.channels;
      list.push([image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]]);
    }
  }
  return list;
}

const failures = [];
function check(condition, message) {
  console.log(`${condition ? 'ok  ' : 'FAIL'} ${message}`);
  if (!condition) failures.push(message);
}

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  args: [
    '--no-sandbox', '--disable-background-networking', '--disable-component-update',
    '--disable-sync', '--no-first-run', '--disable-quic',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  ],
});

async function open(fragment, name) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(`console error: ${m.text()}`);
  });
  const started = Date.now();
  await page.goto(`${base}/index.html${fragment}`);
  let state = null;
  try {
    await page.waitForFunction(() => {
      const s = document.getElementById('shadelab_state');
      return s && JSON.parse(s.textContent).panels.length >= 3;
    }, null, { timeout: 180000 });
    state = JSON.parse(await page.textContent('#shadelab_state'));
  } catch (e) {
    const loading = await page.textContent('#loading').catch(() => '');
    errors.push(`the viewer did not start: ${e.message} ${loading ?? ''}`);
  }
  console.log(`${name}: started in ${((Date.now() - started) / 1000).toFixed(1)} s`);
  await page.screenshot({ path: path.join(out, `${name}.png`) });
  return { page, errors, state };
}

const readState = async (page) => JSON.parse(await page.textContent('#shadelab_state'));
const shot = async (page, name) => {
  const file = path.join(out, `${name}.png`);
  await page.screenshot({ path: file });
  return decodePng(fs.readFileSync(file));
};
// egui repaints only on input: moving the pointer over a panel draws frames.
const wiggle = async (page, panel, moves) => {
  for (let k = 0; k < moves; k++) {
    await page.mouse.move(panel.x + panel.w * (0.45 + 0.1 * (k % 2)), panel.y + 5);
    await page.waitForTimeout(20);
  }
};
const waitFrames = async (page, panel, n) => {
  const start = (await readState(page)).frames;
  for (let tries = 0; tries < 200; tries++) {
    if ((await readState(page)).frames >= start + n) return;
    await wiggle(page, panel, 2);
  }
};

// Three labelled, shaded, distinct panels and the exact surface, on `opened` (a page).
async function checkPanels(opened, name) {
  const titles = opened.state.panels.map((p) => p.title);
  check(JSON.stringify(titles) === JSON.stringify(['Flat', 'Gouraud', 'Phong', 'Reference']),
    `${name}: panels titled Flat, Gouraud, Phong, Reference (got ${JSON.stringify(titles)})`);
  const image = await shot(opened.page, name);
  const contents = opened.state.panels.map((p) => region(image, p));
  opened.state.panels.forEach((p, k) => {
    const pixels = contents[k];
    const background = pixels[0];
    const lit = pixels.filter((c) => Math.abs(c[0] - background[0]) + Math.abs(c[1] - background[1]) + Math.abs(c[2] - background[2]) > 30).length;
    check(lit * 10 > pixels.length, `${name}, ${p.title}: the mesh covers ${lit} of ${pixels.length} pixels`);
  });
  // The three methods differ from each other.
  for (let i = 0; i < 3; i++) {
    for (let j = i + 1; j < 3; j++) {
      const n = Math.min(contents[i].length, contents[j].length);
      let differing = 0;
      for (let k = 0; k < n; k++) {
        const a = contents[i][k], b = contents[j][k];
        if (a[0] !== b[0] || a[1] !== b[1] || a[2] !== b[2]) differing++;
      }
      check(differing > 500, `${name}: ${titles[i]} and ${titles[j]} differ in ${differing} pixels`);
    }
  }
  return image;
}

// The default page. Its WebGL here is SwiftShader, a software rasterizer: the page draws
// the window with WebGL and the panels with the CPU rasterizer, and says why.
const first = await open('', 'default');
check(first.state !== null, 'the viewer starts and reports its state');
if (first.state) {
  console.log(`renderer: ${first.state.renderer}`);
  check(/^CPU rasterizer/.test(first.state.renderer) && /SwiftShader/.test(first.state.renderer),
    `on SwiftShader the CPU rasterizer draws the panels, and the status line says why (${first.state.renderer})`);
  const image = await checkPanels(first, 'default');
  // Frame time: frames drawn while the pointer keeps moving (each move asks for one).
  const t0 = Date.now();
  const f0 = (await readState(first.page)).frames;
  while (Date.now() - t0 < 8000) await wiggle(first.page, first.state.panels[0], 5);
  const frames = (await readState(first.page)).frames - f0;
  console.log(`frame time in headless Chromium (pointer moving): ${frames > 0 ? ((Date.now() - t0) / frames).toFixed(1) : 'n/a'} ms a frame over ${frames} frames`);

  // A key changes the picture: W toggles the wireframe overlay.
  const panel = first.state.panels[2];
  await first.page.mouse.move(panel.x + panel.w / 2, panel.y + panel.h / 2);
  await first.page.keyboard.press('w');
  await waitFrames(first.page, panel, 3);
  const after = await shot(first.page, 'default-after-w');
  const before = region(image, panel), now = region(after, panel);
  let changed = 0;
  for (let k = 0; k < Math.min(before.length, now.length); k++) {
    if (before[k][0] !== now[k][0] || before[k][1] !== now[k][1] || before[k][2] !== now[k][2]) changed++;
  }
  check(changed > 200, `the W key changes ${changed} pixels of the Phong panel`);

  // Explain a pixel: Alt+click on a panel pins it and the explain window answers.
  await first.page.keyboard.down('Alt');
  await first.page.mouse.click(panel.x + panel.w / 2, panel.y + panel.h / 2);
  await first.page.keyboard.up('Alt');
  let explained = null;
  for (let tries = 0; tries < 100 && !explained; tries++) {
    await wiggle(first.page, first.state.panels[0], 2);
    explained = (await readState(first.page)).explained;
  }
  check(Array.isArray(explained), `Alt+click explains a pixel (${JSON.stringify(explained)})`);
  await shot(first.page, 'explained');
}

// `#renderer=gpu`: the panels on the page's GPU, a software one too (wgpu on WebGL2 here).
const gpu = await open('#renderer=gpu', 'gpu-panels');
check(gpu.state !== null && /^GPU: .*SwiftShader/.test(gpu.state?.renderer ?? ''),
  `#renderer=gpu draws the panels on the page's GPU (${gpu.state?.renderer})`);
if (gpu.state) await checkPanels(gpu, 'gpu-panels');
check(gpu.errors.length === 0, `no page errors with #renderer=gpu (${gpu.errors.join(' | ')})`);
await gpu.page.close();
if (first.state) {
  // Drop an OBJ on the canvas, as a student drags a file onto the page.
  const obj = fs.readFileSync(path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../assets/bunny.obj'), 'utf8');
  await first.page.evaluate((text) => {
    const canvas = document.getElementById('shadelab_canvas');
    const data = new DataTransfer();
    data.items.add(new File([text], 'bunny.obj', { type: 'text/plain' }));
    for (const type of ['dragenter', 'dragover', 'drop']) {
      canvas.dispatchEvent(new DragEvent(type, { dataTransfer: data, bubbles: true, cancelable: true }));
    }
  }, obj);
  let dropped = null;
  for (let tries = 0; tries < 100; tries++) {
    await wiggle(first.page, first.state.panels[0], 2);
    dropped = await readState(first.page);
    if (dropped.mesh === 'obj') break;
  }
  check(dropped.mesh === 'obj' && dropped.triangles === 3674,
    `a dropped OBJ opens (mesh ${dropped.mesh}, ${dropped.triangles} triangles, status ${dropped.status}, error ${dropped.error})`);
  await shot(first.page, 'dropped-bunny');

  // Export PNG: Ctrl+S offers the comparison as a download (rfd's download link).
  await first.page.keyboard.press('Control+s');
  await wiggle(first.page, first.state.panels[0], 4);
  let downloaded = null;
  try {
    await first.page.waitForSelector('#rfd-output', { timeout: 120000 });
    const [download] = await Promise.all([
      first.page.waitForEvent('download', { timeout: 60000 }),
      first.page.click('#rfd-output'),
    ]);
    const file = path.join(out, download.suggestedFilename());
    await download.saveAs(file);
    downloaded = { name: download.suggestedFilename(), png: decodePng(fs.readFileSync(file)) };
  } catch (e) {
    console.log(`export: ${e.message}`);
  }
  check(downloaded !== null && downloaded.name === 'shadelab-compare.png'
      && downloaded.png.width > 600 && downloaded.png.height > 200,
    `Export PNG downloads ${downloaded ? `${downloaded.name}, ${downloaded.png.width}x${downloaded.png.height}` : 'nothing'}`);
}
if (first.state) {
  // Settings live in the browser's storage: the wireframe (W, above) survives a reload.
  const t0 = Date.now();
  while (Date.now() - t0 < 5000) await wiggle(first.page, first.state.panels[0], 5);
  await first.page.reload();
  let reloaded = null;
  try {
    await first.page.waitForFunction(() => {
      const s = document.getElementById('shadelab_state');
      return s && JSON.parse(s.textContent).panels.length >= 3;
    }, null, { timeout: 120000 });
    reloaded = await readState(first.page);
  } catch (e) {
    console.log(`reload: ${e.message}`);
  }
  check(reloaded !== null && reloaded.wireframe === true,
    `the settings survive a reload (wireframe ${reloaded?.wireframe})`);
  // The dropped bunny is not kept by the browser: the page says to drop it again.
  check(reloaded !== null && reloaded.mesh !== 'obj' && (reloaded.error ?? '').includes('drop it again'),
    `after a reload the dropped OBJ is asked for again (mesh ${reloaded?.mesh}, error ${reloaded?.error})`);

  // A link followed while the viewer is open: the fragment changes, the lesson opens.
  await first.page.evaluate(() => { window.location.hash = '#lesson=2'; });
  let linked = null;
  for (let tries = 0; tries < 100; tries++) {
    await wiggle(first.page, { x: 400, y: 100, w: 400, h: 100 }, 2);
    linked = await readState(first.page);
    if ((linked.lesson ?? '').startsWith('2.')) break;
  }
  check((linked?.lesson ?? '').startsWith('2.'), `a new #lesson=2 opens lesson 2 (got ${linked?.lesson})`);
  await shot(first.page, 'lesson-2-by-link');

  // Full local storage: the settings are not saved (eframe only logs the failed write),
  // and the error line says so; with room again they are saved and the message goes.
  // The settings' own item is removed first, so that no save of them can fit.
  const filled = await first.page.evaluate(() => {
    localStorage.removeItem('app');
    let chunk = 'x'.repeat(1 << 20);
    let bytes = 0;
    for (let k = 0; chunk.length > 0;) {
      try {
        localStorage.setItem(`shadelab-test-fill-${k}`, chunk);
        bytes += chunk.length;
        k++;
      } catch (e) {
        chunk = chunk.slice(0, chunk.length >> 1);
      }
    }
    return bytes;
  });
  console.log(`local storage filled with ${(filled / 1048576).toFixed(1)} MiB`);
  // The page saves every 3 s, on frames.
  const waitFor = async (test) => {
    let state = null;
    const t0 = Date.now();
    while (Date.now() - t0 < 20000) {
      await wiggle(first.page, first.state.panels[0], 5);
      state = await readState(first.page);
      if (test(state)) break;
    }
    return state;
  };
  const full = await waitFor((s) => (s.error ?? '').startsWith('Settings not saved'));
  check((full.error ?? '').includes("storage for this page is full")
      && await first.page.evaluate(() => localStorage.getItem('app') === null),
    `full local storage says the settings were not saved (error ${full.error})`);
  await shot(first.page, 'storage-full');
  await first.page.evaluate(() => {
    for (const key of Object.keys(localStorage)) {
      if (key.startsWith('shadelab-test-fill-')) localStorage.removeItem(key);
    }
  });
  const room = await waitFor((s) => s.status === 'settings saved');
  check(room.status === 'settings saved' && !(room.error ?? '').startsWith('Settings not saved')
      && await first.page.evaluate(() => localStorage.getItem('app') !== null),
    `with room again the settings are saved (status ${room.status}, error ${room.error})`);
}
check(first.errors.length === 0, `no page errors (${first.errors.join(' | ')})`);
await first.page.close();

// A link to a built-in scene.
const teapot = await open('#scene=teapot', 'scene-teapot');
check(teapot.state !== null && teapot.state.mesh === 'teapot',
  `#scene=teapot opens the teapot (got ${teapot.state?.mesh}, ${teapot.state?.triangles} triangles)`);
check(teapot.errors.length === 0, `no page errors with the teapot (${teapot.errors.join(' | ')})`);
await teapot.page.close();

// A link to lesson 1.
const lesson = await open('#lesson=1', 'lesson-1');
if (lesson.state) {
  check((lesson.state.lesson ?? '').startsWith('1.'), `#lesson=1 opens lesson 1 (got ${lesson.state.lesson})`);
  check(lesson.state.panels.length === 4, `lesson 1 shows four panels (got ${lesson.state.panels.length})`);
} else {
  check(false, '#lesson=1: the viewer starts');
}
check(lesson.errors.length === 0, `no page errors in lesson 1 (${lesson.errors.join(' | ')})`);

// The Shader lab: an exercise by link, then an edit that breaks the shader and its undo.
const lab = await open('#exercise=2', 'shader-lab');
if (lab.state) {
  const mine = lab.state.panels.find((p) => p.title === 'My shader');
  check(lab.state.lab.open && lab.state.lab.exercise === 2 && mine !== undefined,
    `#exercise=2 opens the lab with a My shader panel (${JSON.stringify(lab.state.lab)}, panels ${JSON.stringify(lab.state.panels.map((p) => p.title))})`);
  let compiled = null;
  for (let tries = 0; tries < 100 && compiled === null; tries++) {
    await wiggle(lab.page, lab.state.panels[0], 2);
    compiled = (await readState(lab.page)).lab.program;
  }
  check(compiled !== null, `the starter compiles in the browser (program ${compiled})`);
  if (mine) {
    await waitFrames(lab.page, mine, 3);
    const image = await shot(lab.page, 'shader-lab');
    const pixels = region(image, mine);
    const background = pixels[0];
    const lit = pixels.filter((c) => Math.abs(c[0] - background[0]) + Math.abs(c[1] - background[1]) + Math.abs(c[2] - background[2]) > 30).length;
    check(lit * 10 > pixels.length, `My shader shows the mesh (${lit} of ${pixels.length} pixels; ${mine.subtitle})`);
  }
  // Type into the vertex shader's editor (the window's lower part), then take it back.
  const editor = { x: 400, y: 600 };
  await lab.page.mouse.click(editor.x, editor.y);
  await lab.page.keyboard.type('@@@');
  let broken = null;
  for (let tries = 0; tries < 100; tries++) {
    await wiggle(lab.page, { x: 900, y: 100, w: 300, h: 100 }, 2);
    broken = await readState(lab.page);
    if ((broken.status ?? '').startsWith('Shader lab:')) break;
  }
  check((broken.status ?? '').includes('line') && broken.lab.program === compiled,
    `a broken edit shows its error and keeps the last program (status ${broken.status}, program ${broken.lab.program})`);
  await shot(lab.page, 'shader-lab-broken');
  for (let k = 0; k < 3; k++) await lab.page.keyboard.press('Backspace');
  let fixed = null;
  for (let tries = 0; tries < 100; tries++) {
    await wiggle(lab.page, { x: 900, y: 100, w: 300, h: 100 }, 2);
    fixed = await readState(lab.page);
    if (fixed.lab.program !== compiled) break;
  }
  check(fixed.lab.program !== null && fixed.lab.program > compiled,
    `undoing the edit compiles a new program (${compiled} -> ${fixed.lab.program})`);
} else {
  check(false, '#exercise=2: the viewer starts');
}
check(lab.errors.length === 0, `no page errors in the shader lab (${lab.errors.join(' | ')})`);

// The CPU rasterizer in the page (#renderer=cpu): frames while the camera is dragged round,
// each of which redraws every panel.
const cpu = await open('#renderer=cpu', 'cpu-panels');
check(cpu.state !== null && /CPU/.test(cpu.state?.renderer ?? ''),
  `#renderer=cpu draws the panels with the CPU rasterizer (${cpu.state?.renderer})`);
if (cpu.state) {
  const p = cpu.state.panels[2];
  const [cx, cy] = [p.x + p.w / 2, p.y + p.h / 2];
  await cpu.page.mouse.move(cx, cy);
  await cpu.page.mouse.down();
  const t0 = Date.now();
  const f0 = (await readState(cpu.page)).frames;
  // The page's own pass for a frame (`ui_ms`, the CPU panels included), sampled as the
  // camera moves: the frame-to-frame time also holds the browser's compositing and waiting.
  const passes = [];
  for (let k = 0; Date.now() - t0 < 8000; k++) {
    await cpu.page.mouse.move(cx + 60 * Math.sin(k / 6), cy);
    await cpu.page.waitForTimeout(10);
    if (k % 4 === 3) passes.push((await readState(cpu.page)).ui_ms);
  }
  const frames = (await readState(cpu.page)).frames - f0;
  await cpu.page.mouse.up();
  passes.sort((a, b) => a - b);
  const pass = passes.length > 0 ? passes[Math.floor(passes.length / 2)].toFixed(1) : 'n/a';
  console.log(`CPU-panel frame in headless Chromium (camera dragged): ${frames > 0 ? ((Date.now() - t0) / frames).toFixed(1) : 'n/a'} ms a frame over ${frames} frames, the page's own pass a median ${pass} ms`);
  check(frames > 0, 'dragging the camera draws frames');
}
check(cpu.errors.length === 0, `no page errors with the CPU rasterizer (${cpu.errors.join(' | ')})`);

await browser.close();
server.close();
console.log(failures.length === 0 ? 'browser test: all passed' : `browser test: ${failures.length} failed`);
process.exit(failures.length === 0 ? 0 : 1);
