// Browser test of the 3-D viewer (web/viewer/, issue 11) in headless Chromium:
//   npm run test:e2e:viewer      (node e2e/viewer.e2e.mjs [--points N] [--keep DIR])
// Serves web/ (e2e/serve.mjs), opens viewer/demo.html, loads scenes through the page's
// file picker and checks: the structure tree lists the structures, a click at the canvas
// centre picks an element and reports its quantities, toggling visibility changes the
// pixels, the clipping plane changes them, the camera survives a re-run with keepCamera,
// screenshot() and exportGLB() give non-empty PNG / glTF blobs, a truncated file shows a
// clear error in the panel without breaking the page, the C++ writer's fixtures load
// (when TGVIS_FIXTURES names them), and 1M points stay interactive (frame and pick time).
// Prints one summary line; exit status 1 if any check failed.
//
// Chromium: Debian's /usr/bin/chromium through playwright-core, WebGL2 on SwiftShader (CPU)
// since the machine has no GPU (../shared/notes/toolchain.md).
import { mkdtempSync, readFileSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { startServer } from './serve.mjs';
import { encodeTgvis, mixedScene, pointCloudScene } from './tgvis_scenes.mjs';

const args = process.argv.slice(2);
const argValue = (name, dflt) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : dflt; };
const POINTS = Number(argValue('--points', 1_000_000));
const keepDir = argValue('--keep', null);

const dir = keepDir || mkdtempSync(join(tmpdir(), 'tgvis-viewer-e2e-'));
const mixedBytes = encodeTgvis(mixedScene());
writeFileSync(join(dir, 'mixed.tgvis'), mixedBytes);
writeFileSync(join(dir, 'truncated.tgvis'), mixedBytes.subarray(0, mixedBytes.length - 100));
writeFileSync(join(dir, 'points.tgvis'), encodeTgvis(pointCloudScene(POINTS)));

const results = [];
const measurements = {};
async function check(name, fn) {
  const t0 = Date.now();
  try {
    const note = await fn();
    results.push({ name, ok: true });
    console.log(`ok   ${name}${note ? ` (${note})` : ''} [${Date.now() - t0} ms]`);
  } catch (e) {
    results.push({ name, ok: false });
    console.log(`FAIL ${name}: ${e && e.stack ? e.stack.split('\n').slice(0, 3).join(' | ') : e}`);
  }
}
function assert(cond, message) {
  if (!cond) throw new Error(message);
}

const { server, port } = await startServer({ scenesDir: dir });
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
const pageErrors = [];
page.on('pageerror', (e) => pageErrors.push(e.message));
page.on('console', (m) => { if (m.type() === 'error' && !/favicon|404/.test(m.text())) pageErrors.push(m.text()); });

// Loads a file through the demo page's file input (the path a user takes) and waits for
// the viewer to have drawn it.
async function openThroughPicker(path) {
  await page.setInputFiles('#file', path);
  await page.waitForFunction((name) => document.getElementById('status').textContent.startsWith(name), path.split('/').pop(), { timeout: 120000 });
  await settle();
}
// Waits for two animation frames: the viewer draws on demand in requestAnimationFrame.
const settle = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
// The WebGL picture alone, drawn now and read back (RGBA rows from the bottom), in the page:
// window.e2ePicture() -> {px, w, h}.
await page.addInitScript(() => {
  window.e2ePicture = () => {
    const v = window.tgvisViewer;
    v.renderNow();
    const gl = v.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(4 * w * h);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    return { px, w, h };
  };
});
// A hash of the WebGL picture, so the panel's own look (a focused checkbox) does not count
// as a change of the rendered pixels.
const canvasShot = () => page.evaluate(() => {
  const { px } = window.e2ePicture();
  let hash = 2166136261;
  for (let i = 0; i < px.length; i++) hash = Math.imul(hash ^ px[i], 16777619);
  return (hash >>> 0).toString(16);
});
// Where the fitted scene's centre is drawn: the middle of the area the toolbar and the open
// structure panel leave free.
const canvasCentre = () => page.evaluate(() => window.tgvisViewer.viewCentre());
// The rectangle (CSS pixels, client coordinates) of the pixels that differ from the
// background, i.e. where the model is drawn; and the rectangles of the overlays.
const modelBox = () => page.evaluate(() => {
  const v = window.tgvisViewer;
  const { px, w, h } = window.e2ePicture();
  const bg = v.scene.background;
  const ref = [bg.r, bg.g, bg.b].map((c) => Math.round(255 * (c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055)));
  let x0 = w, y0 = h, x1 = -1, y1 = -1;
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
    const i = 4 * (y * w + x);
    if (Math.abs(px[i] - ref[0]) + Math.abs(px[i + 1] - ref[1]) + Math.abs(px[i + 2] - ref[2]) > 12) {
      if (x < x0) x0 = x; if (x > x1) x1 = x; if (y < y0) y0 = y; if (y > y1) y1 = y;
    }
  }
  const r = v.canvas.getBoundingClientRect();
  const k = w / r.width;
  const rect = (sel) => { const e = document.querySelector(sel); if (!e || !e.offsetParent) return null; const b = e.getBoundingClientRect(); return { left: b.left, top: b.top, right: b.right, bottom: b.bottom }; };
  return {
    model: x1 < 0 ? null : { left: r.left + x0 / k, right: r.left + (x1 + 1) / k, top: r.top + (h - 1 - y1) / k, bottom: r.top + (h - y0) / k },
    panel: rect('.tgv-panel'), toolbar: rect('.tgv-toolbar'), canvas: { left: r.left, top: r.top, right: r.right, bottom: r.bottom },
  };
});
const overlaps = (a, b) => !!(a && b) && a.left < b.right - 0.5 && b.left < a.right - 0.5 && a.top < b.bottom - 0.5 && b.top < a.bottom - 0.5;

try {
  await page.goto(`http://127.0.0.1:${port}/viewer/demo.html`);
  await page.waitForFunction(() => window.tgvisViewer !== undefined, null, { timeout: 30000 });
  measurements.renderer = await page.evaluate(() => {
    const gl = window.tgvisViewer.renderer.getContext();
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    return ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  });

  await check('a scene opened through the file picker lists its structures in the tree', async () => {
    await openThroughPicker(join(dir, 'mixed.tgvis'));
    const names = await page.$$eval('.tgv-structure .tgv-name', (els) => els.map((e) => e.textContent));
    assert(JSON.stringify(names) === JSON.stringify(['terrain', 'ring', 'helix', 'field']), `tree lists ${JSON.stringify(names)}`);
    const bars = await page.$$eval('.tgv-colorbar', (els) => els.length);
    assert(bars === 3, `expected 3 colour bars (terrain height, ring r, field), got ${bars}`);
    return names.join(', ');
  });

  await check('a click at the canvas centre picks a mesh face with every quantity there', async () => {
    const picked = page.evaluate(() => new Promise((r) => {
      const off = window.tgvisViewer.onPick((info) => { off(); r(info); });
    }));
    const c = await canvasCentre();
    await page.mouse.click(c.x, c.y);
    const info = await picked;
    assert(info && info.structure === 'terrain' && info.element === 'face', `picked ${JSON.stringify(info)}`);
    assert(Number.isInteger(info.index) && info.index >= 0 && info.index < 23 * 23, `face index ${info.index}`);
    assert(Math.abs(info.position[0] - 1e6) < 1.01, `position ${info.position} is in world coordinates (x near 1e6)`);
    const names = info.quantities.map((q) => q.name).sort().join(',');
    assert(names === 'area,height,normal,tint', `quantities ${names}`);
    const shown = await page.textContent('.tgv-pickinfo');
    assert(shown.includes('terrain') && shown.includes('height'), 'the pick read-out shows it');
    return `face ${info.index}, vertex ${info.vertex.index}`;
  });

  await check('toggling a structure\'s visibility changes the rendered pixels', async () => {
    const before = await canvasShot();
    await page.click('.tgv-structure[data-name="terrain"] .tgv-visible');
    await settle();
    const hidden = await canvasShot();
    await page.click('.tgv-structure[data-name="terrain"] .tgv-visible');
    await settle();
    const again = await canvasShot();
    assert(before !== hidden, 'hiding the mesh left the picture unchanged');
    assert(before === again, 'showing it again did not restore the picture');
    const c = await canvasCentre();
    await page.click('.tgv-structure[data-name="terrain"] .tgv-visible');
    await settle();
    const info = await page.evaluate(({ x, y }) => window.tgvisViewer.pickAt(x, y), c);
    await page.click('.tgv-structure[data-name="terrain"] .tgv-visible');
    await settle();
    assert(!info || info.structure !== 'terrain', 'a hidden mesh is not pickable');
    return `under the hidden mesh: ${info ? `${info.structure} ${info.element} ${info.index}` : 'nothing'}`;
  });

  await check('options and quantities re-colour the view (colour by, colormap, shading)', async () => {
    const before = await canvasShot();
    await page.click('.tgv-structure[data-name="terrain"] summary');
    await page.selectOption('.tgv-structure[data-name="terrain"] .tgv-colormap', 'viridis');
    await settle();
    const viridis = await canvasShot();
    await page.selectOption('.tgv-structure[data-name="terrain"] .tgv-color-by', 'tint');
    await settle();
    const tint = await canvasShot();
    await page.selectOption('.tgv-structure[data-name="terrain"] .tgv-opt-shading', 'flat');
    await settle();
    const flat = await canvasShot();
    assert(new Set([before, viridis, tint, flat]).size === 4, 'some change left the picture as it was');
  });

  await check('the clipping plane cuts the scene', async () => {
    const before = await canvasShot();
    await page.selectOption('.tgv-clip-axis', 'x');
    await settle();
    const clipped = await canvasShot();
    await page.selectOption('.tgv-clip-axis', 'off');
    await settle();
    assert(before !== clipped, 'clipping at x changed nothing');
  });

  await check('the structure panel never covers the fitted model; in a narrow view it folds into a button', async () => {
    // wide: the panel is open and Fit frames the scene beside it and below the toolbar
    assert(await page.isVisible('.tgv-panel'), 'the panel is open in a 1000 px view');
    await page.click('.tgv-fit');
    await settle();
    let b = await modelBox();
    assert(b.model, 'the model is drawn');
    assert(!overlaps(b.model, b.panel), `model ${JSON.stringify(b.model)} under the panel ${JSON.stringify(b.panel)}`);
    assert(b.model.top >= b.toolbar.bottom - 0.5, `model top ${b.model.top} under the toolbar (bottom ${b.toolbar.bottom})`);
    const wide = `model x ${b.model.left.toFixed(0)}-${b.model.right.toFixed(0)}, panel right ${b.panel.right.toFixed(0)}`;
    // narrow (a Studio pane): folded by default, the model still clear of the toolbar
    await page.setViewportSize({ width: 460, height: 700 });
    await page.waitForFunction(() => document.querySelector('.tgv-panel-toggle').getAttribute('aria-expanded') === 'false');
    await settle();
    assert(!(await page.isVisible('.tgv-panel')), 'the panel is folded in a 460 px view');
    assert((await page.textContent('.tgv-panel-toggle')).includes('4'), 'the button counts the structures');
    await page.click('.tgv-fit');
    await settle();
    b = await modelBox();
    assert(b.model && b.model.top >= b.toolbar.bottom - 0.5, `narrow: model ${JSON.stringify(b.model)}, toolbar bottom ${b.toolbar.bottom}`);
    assert(b.model.left >= b.canvas.left - 0.5 && b.model.right <= b.canvas.right + 0.5, 'narrow: the model fits the width');
    // the button unfolds it (over the view: it is the user's choice) and folds it again
    await page.click('.tgv-panel-toggle');
    assert(await page.isVisible('.tgv-panel .tgv-structure[data-name="terrain"]'), 'the button unfolds the panel');
    await page.click('.tgv-panel-toggle');
    assert(!(await page.isVisible('.tgv-panel')), 'and folds it');
    await page.setViewportSize({ width: 1000, height: 700 });
    await page.click('.tgv-panel-toggle');   // the user folded it: it stays folded until unfolded
    await settle();
    assert(await page.isVisible('.tgv-panel'), 'unfolded again');
    await page.click('.tgv-fit');
    await settle();
    return wide;
  });

  await check('keepCamera keeps the view across a re-run; without it the view is reset', async () => {
    const c = await canvasCentre();
    await page.mouse.move(c.x, c.y);
    await page.mouse.down();
    await page.mouse.move(c.x + 120, c.y + 40, { steps: 6 });
    await page.mouse.up();
    await settle();
    const moved = await page.evaluate(() => window.tgvisViewer.cameraWorld());
    await openThroughPicker(join(dir, 'mixed.tgvis'));  // the demo's "keep camera" is checked
    const kept = await page.evaluate(() => window.tgvisViewer.cameraWorld());
    const same = moved.position.every((v, i) => Math.abs(v - kept.position[i]) < 1e-6);
    assert(same, `camera moved from ${moved.position} to ${kept.position}`);
    const reset = await page.evaluate(async () => {
      const buf = await (await fetch('/scenes/mixed.tgvis')).arrayBuffer();
      window.tgvisViewer.showScene(buf, { keepCamera: false });
      return window.tgvisViewer.cameraWorld();
    });
    assert(!reset.position.every((v, i) => Math.abs(v - moved.position[i]) < 1e-6), 'keepCamera false kept the camera');
  });

  await check('screenshot() gives a PNG and exportGLB() a glTF binary', async () => {
    const out = await page.evaluate(async () => {
      const v = window.tgvisViewer;
      const png = await v.screenshot();
      const glb = await v.exportGLB();
      const head = (b) => b.slice(0, 4).arrayBuffer().then((a) => Array.from(new Uint8Array(a)));
      return { png: png.size, pngType: png.type, pngHead: await head(png), glb: glb.size, glbHead: await head(glb) };
    });
    assert(out.png > 1000 && out.pngType === 'image/png' && out.pngHead[1] === 0x50, `PNG ${JSON.stringify(out)}`);
    assert(out.glb > 1000 && String.fromCharCode(...out.glbHead) === 'glTF', `GLB ${JSON.stringify(out)}`);
    return `PNG ${out.png} B, GLB ${out.glb} B`;
  });

  await check('a truncated file shows the reader\'s message in the panel, and the page still works', async () => {
    await openThroughPicker(join(dir, 'truncated.tgvis'));
    const message = await page.textContent('.tgv-message.tgv-error');
    assert(/truncated/.test(message), `message: ${message}`);
    const structures = await page.$$eval('.tgv-structure', (els) => els.length);
    assert(structures === 0, 'the tree should be empty');
    await openThroughPicker(join(dir, 'mixed.tgvis'));
    assert(await page.$$eval('.tgv-structure', (els) => els.length) === 4, 'a good file after the bad one shows again');
    assert(!(await page.$('.tgv-message.tgv-error')), 'the error went away');
    return message.trim();
  });

  const fixtures = process.env.TGVIS_FIXTURES;
  if (fixtures && existsSync(join(fixtures, 'fixtures.json'))) {
    await check('the C++ writer\'s fixture scenes load and draw', async () => {
      const names = JSON.parse(readFileSync(join(fixtures, 'fixtures.json'), 'utf8'));
      const shown = [];
      for (const name of names) {
        const bytes = readFileSync(join(fixtures, `${name}.tgvis`)).toString('base64');
        const r = await page.evaluate(async (b64) => {
          const bin = Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0));
          const res = window.tgvisViewer.showScene(bin.buffer, { keepCamera: false });
          await new Promise((ok) => requestAnimationFrame(() => requestAnimationFrame(ok)));
          return { ok: res.ok, error: res.error, count: document.querySelectorAll('.tgv-structure').length };
        }, bytes);
        assert(r.ok, `${name}: ${r.error}`);
        shown.push(`${name}: ${r.count}`);
      }
      return shown.join(', ');
    });
  }

  await check(`${POINTS.toLocaleString('en')} points: loads, draws and picks interactively`, async () => {
    // Another scene: let it frame itself rather than keep the previous scene's camera.
    await page.uncheck('#keep-camera');
    const t0 = Date.now();
    await openThroughPicker(join(dir, 'points.tgvis'));
    measurements.loadMs = Date.now() - t0;
    const frame = await page.evaluate(() => window.tgvisViewer.measureFrameTime({ frames: 6 }));
    measurements.frame = frame;
    const moving = await page.evaluate(() => window.tgvisViewer.measureFrameTime({ frames: 20, moving: true }));
    measurements.moving = moving;
    const c = await canvasCentre();
    const pick = await page.evaluate(({ x, y }) => {
      const t = performance.now();
      const info = window.tgvisViewer.pickAt(x, y);
      return { info, ms: performance.now() - t };
    }, c);
    measurements.pickMs = pick.ms;
    assert(pick.info && pick.info.element === 'point' && pick.info.index >= 0 && pick.info.index < POINTS,
      `pick gave ${JSON.stringify(pick.info)}`);
    assert(pick.info.quantities.length === 1 && pick.info.quantities[0].name === 'z', 'the z scalar is reported');
    return `load ${measurements.loadMs} ms, full frame median ${frame.medianMs.toFixed(1)} ms, ` +
      `while orbiting ${moving.medianMs.toFixed(1)} ms, pick ${pick.ms.toFixed(0)} ms, point ${pick.info.index}`;
  });

  await check('no errors on the page', async () => {
    assert(pageErrors.length === 0, pageErrors.join(' | '));
  });
} finally {
  await browser.close();
  server.close();
  if (!keepDir) rmSync(dir, { recursive: true, force: true });
}

const failed = results.filter((r) => !r.ok).length;
const f = measurements.frame;
console.log(`viewer e2e: ${results.length - failed} passed, ${failed} failed; ` +
  `${POINTS.toLocaleString('en')} points: ${f ? `full frame ${f.medianMs.toFixed(1)} ms median (${f.minMs.toFixed(1)}-${f.maxMs.toFixed(1)}), ` +
    `orbiting ${measurements.moving.medianMs.toFixed(1)} ms/frame` : 'n/a'}, ` +
  `pick ${measurements.pickMs !== undefined ? `${measurements.pickMs.toFixed(0)} ms` : 'n/a'}; renderer: ${measurements.renderer}`);
process.exit(failed ? 1 : 0);
