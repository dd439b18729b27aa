// End-to-end tests of tgLang Studio in headless Chromium (Debian's /usr/bin/chromium driven
// by playwright-core), against the production build in build/web served with COOP/COEP by
// scripts/serve.mjs. Run: node e2e/run.mjs (npm run test:e2e; stage e2e of scripts/test.sh).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';
import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';
import fs from 'node:fs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
let base;
const servers = [];
let browser;
let context;
let page;
const pageErrors = [];

async function openStudio(url = base) {
  page = await context.newPage();
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(url);
  await page.waitForFunction(() => !document.getElementById('run').disabled, null, { timeout: 30000 });
  await page.waitForFunction(() => window.studio.monacoLoaded, null, { timeout: 30000 });
  return page;
}

// Replaces the active file's text through Monaco (as typing would: a content change).
async function setSource(text) {
  await page.evaluate((t) => window.studio.editor.editor.getModel().setValue(t), text);
}

async function runAndWait(timeout = 30000) {
  await page.evaluate(() => { window.studio.lastRun = null; });
  await page.click('#run');
  await page.waitForFunction(() => window.studio.lastRun, null, { timeout });
  return page.evaluate(() => window.studio.lastRun);
}

const terminalText = () => page.evaluate(() => window.studio.terminalText());

before(async () => {
  for (const f of ['build/web/index.html', 'build/web/engine/tglang_engine.wasm'])
    if (!fs.existsSync(path.join(root, f))) throw new Error(`${f} is missing: run npm run build:web first`);
  base = await startServer();
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  context = await browser.newContext({ acceptDownloads: true });
});

after(async () => {
  await browser?.close();
  for (const s of servers) s.kill();
});

async function startServer(...extra) {
  const s = spawn(process.execPath, ['scripts/serve.mjs', '--port', '0', ...extra], { cwd: root, stdio: ['ignore', 'pipe', 'inherit'] });
  servers.push(s);
  return new Promise((resolve, reject) => {
    s.stdout.on('data', (d) => { const m = /http:\/\/\S+/.exec(String(d)); if (m) resolve(m[0]); });
    s.on('exit', (c) => reject(new Error(`server exited ${c}`)));
  });
}

test('the page loads in stages, cross-origin isolated, without errors', async () => {
  const t0 = Date.now();
  await openStudio();
  const t = await page.evaluate(() => ({ ...window.studio.timings, isolated: self.crossOriginIsolated }));
  // performance.now() counts from the navigation's start
  console.log(`# time to interactive: shell ${t.shell.toFixed(0)} ms, Run enabled (engine loaded) ${t.engine.toFixed(0)} ms, ` +
    `Monaco ${t.monaco.toFixed(0)} ms after navigation start (page.goto to Monaco ${Date.now() - t0} ms, browser start-up included)`);
  assert.equal(t.isolated, true);
  assert.ok(t.shell < t.monaco, 'the shell is up before Monaco');
  assert.deepEqual(pageErrors, []);
  assert.match(await page.locator('#status').textContent(), /ready/);
});

test('the page is usable before Monaco arrives: plain editor, Run, then Monaco keeps the text', async () => {
  const ctx = await browser.newContext();
  const early = await ctx.newPage();
  let release;
  const held = new Promise((r) => { release = r; });
  await early.route('**/monaco_editor.js', async (route) => { await held; await route.continue(); });
  early.on('pageerror', (e) => pageErrors.push(e.message));
  await early.goto(base);
  await early.waitForFunction(() => !document.getElementById('run').disabled, null, { timeout: 30000 });
  assert.equal(await early.evaluate(() => window.studio.monacoLoaded), false);
  await early.fill('#plain-editor', 'print("typed before Monaco");\n');
  await early.click('#run');
  await early.waitForFunction(() => window.studio.lastRun, null, { timeout: 30000 });
  assert.equal(await early.evaluate(() => window.studio.lastRun.stdout), 'typed before Monaco\n');
  release();
  await early.waitForFunction(() => window.studio.monacoLoaded, null, { timeout: 30000 });
  assert.equal(await early.evaluate(() => window.studio.editor.editor.getModel().getValue()), 'print("typed before Monaco");\n');
  await ctx.close();
});

test('an engine that cannot load is reported; the page and the editor still work', async () => {
  const ctx = await browser.newContext();
  await ctx.route('**/tglang_engine.wasm', (route) => route.fulfill({ status: 404, body: 'gone' }));
  const p = await ctx.newPage();
  const errors = [];
  p.on('pageerror', (e) => errors.push(e.message));
  await p.goto(base);
  await p.waitForFunction(() => /did not load/.test(document.getElementById('status').textContent), null, { timeout: 30000 });
  await p.waitForFunction(() => window.studio.monacoLoaded, null, { timeout: 30000 });
  assert.equal(await p.locator('#run').isDisabled(), true);
  assert.match(await p.evaluate(() => window.studio.terminalText()), /the engine did not load/);
  assert.equal(await p.evaluate(() => window.studio.client.replacements), 0);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('edit and run: output streams into the terminal, imports between tabs work', async () => {
  await setSource('import "lib.tg" as lib;\nprint("e2e says", lib::square(12));\n');
  // Ctrl+Enter in the editor runs
  await page.evaluate(() => { window.studio.lastRun = null; window.studio.editor.editor.focus(); });
  await page.keyboard.press('Control+Enter');
  await page.waitForFunction(() => window.studio.lastRun, null, { timeout: 30000 });
  const r = await page.evaluate(() => window.studio.lastRun);
  assert.equal(r.exitCode, 0);
  assert.match(await terminalText(), /e2e says 144/);
  // program arguments, quoted as on a command line
  await setSource('func main(collection args) -> int {\n    for (i, a) : enumerate(args) when (i > 0) { print(i, a); }\n    return 0;\n}\n');
  await page.fill('#args', 'one "two words" 3');
  const withArgs = await runAndWait();
  await page.fill('#args', '');
  assert.equal(withArgs.exitCode, 0, JSON.stringify(withArgs.error));
  assert.equal(withArgs.stdout, '1 one\n2 two words\n3 3\n');
  assert.equal(await page.locator('#tabs .tab').count(), 2);
});

test('a syntax error shows a marker while typing', async () => {
  await setSource('int x = ;\nprint(x);\n');
  await page.waitForFunction(() => window.studio.markerCount() > 0, null, { timeout: 10000 });
  await page.waitForSelector('.squiggly-error', { timeout: 5000 });
  const d = await page.evaluate(() => window.studio.diagnostics);
  assert.equal(d[0].line, 1);
  // the marker's message in a hover (Monaco's hover contribution is in the bundle)
  const box = await page.locator('.squiggly-error').first().boundingBox();   // under the text layer: move, not hover()
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.move(box.x + box.width / 2 + 1, box.y + box.height / 2);
  await page.waitForSelector('.monaco-hover:not(.hidden)', { timeout: 10000 });
  assert.match(await page.locator('.monaco-hover').first().textContent(), /Syntax error|expected/i);
  // the completion widget opens (word-based items until the engine has services)
  await page.evaluate(() => { const e = window.studio.editor.editor; e.setPosition({ lineNumber: 2, column: 8 }); e.focus(); });
  await page.keyboard.type('\nprint(x');
  await page.keyboard.press('Control+Space');
  await page.waitForSelector('.suggest-widget.visible', { timeout: 10000 });
  await page.keyboard.press('Escape');
  await setSource('print("fixed");\n');
  await page.waitForFunction(() => window.studio.markerCount() === 0, null, { timeout: 10000 });
});

test('editor services come from the compiler: the methods of a mesh after "m.", hover with the type', async () => {
  assert.equal(await page.evaluate(() => window.studio.client.hasServices), true);
  const file = await page.evaluate(() => window.studio.editor.editor.getModel().uri.path.replace(/^\//, ''));
  await setSource('import "geometry/surface_mesh" as sm;\nsurfaceMesh m = sm::box(1.0, 1.0, 1.0);\nint n = m.vertexCount();\n');
  // the engine's answer, as the providers get it (the worker has the editor's text)
  const labels = await page.evaluate(async (f) => {
    const r = await window.studio.client.services(window.studio.state.files, 'complete', f, 3, 11);
    return (typeof r === 'string' ? JSON.parse(r) : r).items.map((i) => i.label);
  }, file);
  assert.ok(labels.includes('vertexCount') && labels.includes('edgeSplit'), labels.slice(0, 20).join(' '));
  // and in the editor: the suggest widget offers the method while it is being typed
  await page.evaluate(() => { const e = window.studio.editor.editor; e.setPosition({ lineNumber: 4, column: 1 }); e.focus(); });
  await page.keyboard.type('int k = m.vertexC');
  await page.keyboard.press('Control+Space');
  await page.waitForFunction(() => [...document.querySelectorAll('.suggest-widget.visible .monaco-list-row')]
    .some((r) => r.textContent.includes('vertexCount')), null, { timeout: 15000 });
  await page.keyboard.press('Escape');
  const hover = await page.evaluate(async (f) => {
    const r = await window.studio.client.services(window.studio.state.files, 'hover', f, 2, 13);
    return (typeof r === 'string' ? JSON.parse(r) : r).contents.map((c) => c.value).join(' ');
  }, file);
  assert.match(hover, /surfaceMesh/);
});

test('Stop (Esc) ends `while true {}` within 200 ms and a second run works', async () => {
  await setSource('int i = 0;\nwhile true {\n    i = i + 1;\n}\n');
  await page.evaluate(() => { window.studio.lastRun = null; window.studio.stopLatencyMs = undefined; });
  await page.click('#run');
  await page.waitForFunction(() => !document.getElementById('stop').disabled);
  await page.waitForTimeout(400);
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => window.studio.lastRun, null, { timeout: 5000 });
  const { latency, run } = await page.evaluate(() => ({ latency: window.studio.stopLatencyMs, run: window.studio.lastRun }));
  console.log(`# stop latency: ${latency.toFixed(1)} ms (stop via ${await page.evaluate(() => window.studio.client.stopMode)})`);
  assert.equal(run.stopped, true);
  assert.ok(!run.killed, 'stopped by the engine, not by replacing the worker');
  assert.ok(latency < 200, `stopped after ${latency} ms`);
  await setSource('print("second run");\n');
  const r = await runAndWait();
  assert.equal(r.exitCode, 0);
  assert.match(await terminalText(), /second run/);
});

test('an endless print loop: the page stays responsive, Stop within 200 ms, skipped output is noted', async () => {
  await setSource('int i = 0;\nwhile true {\n    print("line", i, "of an endless flood of output");\n    i = i + 1;\n}\n');
  await page.evaluate(() => { window.studio.lastRun = null; });
  await page.click('#run');
  await page.waitForTimeout(2500);
  const frame = await page.evaluate(() => new Promise((r) => { const t = performance.now(); requestAnimationFrame(() => r(performance.now() - t)); }));
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => window.studio.lastRun, null, { timeout: 5000 });
  const latency = await page.evaluate(() => window.studio.stopLatencyMs);
  console.log(`# stop latency under an output flood: ${latency.toFixed(1)} ms; a frame took ${frame.toFixed(0)} ms while it ran`);
  assert.ok(latency < 200, `stopped after ${latency} ms`);
  assert.ok(frame < 500, `the page drew a frame in ${frame} ms`);
  await page.waitForFunction(() => /bytes of output not shown/.test(window.studio.terminalText()), null, { timeout: 5000 });
  assert.deepEqual(pageErrors, []);
});

test('without COOP/COEP (no SharedArrayBuffer) Stop goes by message, still within 200 ms', async () => {
  const plainBase = await startServer('--no-isolation');
  const ctx = await browser.newContext();
  const p = await ctx.newPage();
  p.on('pageerror', (e) => pageErrors.push(e.message));
  await p.goto(plainBase);
  await p.waitForFunction(() => !document.getElementById('run').disabled && window.studio.monacoLoaded, null, { timeout: 30000 });
  assert.equal(await p.evaluate(() => self.crossOriginIsolated), false);
  assert.equal(await p.evaluate(() => window.studio.client.stopMode), 'message');
  await p.evaluate(() => window.studio.editor.editor.getModel().setValue('while true {}\n'));
  await p.click('#run');
  await p.waitForTimeout(400);
  await p.click('#stop');
  await p.waitForFunction(() => window.studio.lastRun, null, { timeout: 5000 });
  const { latency, run } = await p.evaluate(() => ({ latency: window.studio.stopLatencyMs, run: window.studio.lastRun }));
  console.log(`# stop latency by message (not isolated): ${latency.toFixed(1)} ms`);
  assert.equal(run.stopped, true);
  assert.ok(!run.killed);
  assert.ok(latency < 200, `stopped after ${latency} ms`);
  await ctx.close();
});

test('out of memory and stack overflow are runtime errors with a marker; the page survives', async () => {
  await setSource('import "data/array" as arrays;\narray<double,1> big = arrays::zeros("double", [400000000]);\nprint(big.size());\n');
  let r = await runAndWait();
  assert.equal(r.error.category, 'tgRuntimeError');
  assert.match(r.error.message, /out of memory/);
  assert.equal(r.error.line, 2);
  await page.waitForFunction(() => window.studio.markerCount() > 0);
  assert.match(await terminalText(), /out of memory/);
  // the error's main.tg:2:N in the terminal is a link to that line
  await page.evaluate(() => window.studio.editor.editor.setPosition({ lineNumber: 1, column: 1 }));
  const cell = await page.evaluate(() => {
    const lines = window.studio.terminalText().split('\n');
    const row = lines.findLastIndex((l) => /main\.tg:2:\d+: tgRuntimeError/.test(l));
    return window.studio.terminalCell(row, lines[row].indexOf('main.tg') + 2);
  });
  assert.ok(cell.visible);
  await page.mouse.move(cell.x, cell.y);
  await page.waitForTimeout(300);   // xterm finds links on hover
  await page.mouse.click(cell.x, cell.y);
  await page.waitForFunction(() => window.studio.editor.editor.getPosition().lineNumber === 2, null, { timeout: 5000 });
  // out of memory after growing to the 1 GB cap: the worker is swapped to give the memory back
  const swapsBefore = await page.evaluate(() => window.studio.client.replacements);
  await setSource('import "data/array" as arrays;\ncollection keep;\nwhile true {\n    keep.append(arrays::zeros("double", [4000000]));\n}\n');
  r = await runAndWait(60000);
  assert.match(r.error.message, /out of memory/);
  assert.equal(r.error.line, 4);
  assert.ok(r.heapBytes > 512 << 20, `heap ${r.heapBytes}`);
  assert.equal(r.recycled, true);
  assert.equal(await page.evaluate(() => window.studio.client.replacements), swapsBefore + 1);
  await setSource('func down(int n) -> int {\n    return down(n - 1) - 1;\n}\nprint(down(0));\n');
  r = await runAndWait();
  assert.match(r.error.message, /stack overflow/);
  await setSource('print("alive");\n');
  r = await runAndWait();
  assert.equal(r.exitCode, 0);
  assert.match(await terminalText(), /alive/);
  assert.deepEqual(pageErrors, []);
});

test('a .tgvis output is listed, downloadable and reaches the viewer panel', async () => {
  await setSource([
    'curveNetwork c;', 'c.addNode(0.0, 0.0, 0.0);', 'c.addNode(1.0, 0.0, 0.0);', 'c.addNode(1.0, 1.0, 0.0);',
    'c.addEdge(0, 1);', 'c.addEdge(1, 2);', 'plot p("e2e scene");', 'p.addCurveNetwork("path", c);',
    'p.save("scene.tgvis");', ''].join('\n'));
  const r = await runAndWait();
  assert.equal(r.exitCode, 0, JSON.stringify(r.error));
  await page.waitForSelector('#output-list li[data-path="scene.tgvis"]');
  await page.waitForFunction(() => document.querySelector('.viewer-title')?.dataset.scene === 'scene.tgvis');
  const hasViewer = await page.evaluate(() => !!document.querySelector('#viewer canvas'));
  if (!hasViewer) assert.match(await page.locator('#viewer').textContent(), /path.*curveNetwork.*3 nodes, 2 edges/s);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#output-list li[data-path="scene.tgvis"] .download')]);
  assert.equal(download.suggestedFilename(), 'scene.tgvis');
});

test('autosave: an edit survives a reload', async () => {
  await setSource('// kept across reloads\nprint("persisted");\n');
  await page.waitForFunction(() => document.getElementById('save-state').textContent === 'saved');
  await page.reload();
  await page.waitForFunction(() => window.studio?.monacoLoaded && window.studio.timings.engine, null, { timeout: 30000 });
  const t = await page.evaluate(() => window.studio.timings);
  console.log(`# reload (warm cache): shell ${t.shell.toFixed(0)} ms, Run enabled ${t.engine.toFixed(0)} ms, Monaco ${t.monaco.toFixed(0)} ms`);
  const text = await page.evaluate(() => window.studio.editor.editor.getModel().getValue());
  assert.equal(text, '// kept across reloads\nprint("persisted");\n');
  // typed and reloaded at once, before the autosave's delay has passed
  await page.evaluate(() => { const m = window.studio.editor.editor.getModel(); m.setValue(m.getValue() + '// the last keystroke\n'); });
  await page.reload();
  await page.waitForFunction(() => window.studio?.monacoLoaded, null, { timeout: 30000 });
  assert.match(await page.evaluate(() => window.studio.editor.editor.getModel().getValue()), /the last keystroke\n$/);
});

test('share link round trip opens the files and does not run them', async () => {
  await setSource('print("shared program ran");\n');
  await page.click('#share');
  const link = await page.inputValue('#share-link');
  assert.match(link, /#share=[A-Za-z0-9_-]+$/);
  const before = page;
  await openStudio(link);
  const text = await page.evaluate(() => window.studio.editor.editor.getModel().getValue());
  assert.equal(text, 'print("shared program ran");\n');
  const term = await terminalText();
  assert.match(term, /Nothing has run/);
  assert.doesNotMatch(term, /shared program ran/);
  assert.equal(await page.evaluate(() => window.studio.lastRun ?? null), null);
  assert.equal(await page.evaluate(() => location.hash), '');
  await before.close();
  // a damaged link: a clear message, the page works
  await page.goto(`${base}#share=AAAA-not-a-project`);
  await page.waitForFunction(() => !document.getElementById('banner').hidden);
  assert.match(await page.locator('#banner').textContent(), /damaged|not a tgLang/);
  await page.waitForFunction(() => !document.getElementById('run').disabled, null, { timeout: 30000 });
});

test('examples gallery: the mesh example loads its data, runs and shows its scene', async () => {
  await page.waitForFunction(() => window.studio.monacoLoaded, null, { timeout: 30000 });
  await page.click('#examples');
  await page.click('#gallery .example-card[data-example="mesh_curvature"]');
  assert.equal(await page.locator('#gallery').isHidden(), true);
  await page.waitForFunction(() => window.studio.state.active === 'mesh_curvature.tg' && window.studio.state.files.has('data/manga.stl'));
  const r = await runAndWait(60000);
  assert.equal(r.exitCode, 0, JSON.stringify(r.error));
  const expected = fs.readFileSync(path.join(root, 'examples/mesh_curvature.out'), 'utf8').trim().split('\n')[0];
  assert.ok((await terminalText()).includes(expected), `terminal shows "${expected}"`);
  await page.waitForFunction(() => document.querySelector('.viewer-title')?.dataset.scene === 'mesh_curvature.tgvis');
  // the scalar the program added is shown at once: the mesh is coloured, with its colour bar
  await page.waitForFunction(() => [...document.querySelectorAll('.tgv-colorbar')].some((c) => /mean curvature/.test(c.textContent)),
    null, { timeout: 10000 });
});

test('examples gallery: every example prints exactly its .out (as ctest example/NAME does)', async () => {
  const names = await page.evaluate(() => [...document.querySelectorAll('#gallery .example-card')].map((c) => c.dataset.example));
  const onDisk = fs.readdirSync(path.join(root, 'examples')).filter((f) => f.endsWith('.tg')).map((f) => f.slice(0, -3)).sort();
  assert.deepEqual([...names].sort(), onDisk);
  const kinds = await page.evaluate(() => [...document.querySelectorAll('#gallery .badge')].map((b) => b.textContent).join(' '));
  for (const k of ['surfaceMesh', 'pointCloud', 'curveNetwork', 'plot']) assert.match(kinds, new RegExp(k), `an example uses ${k}`);
  for (const name of names) {
    await page.click('#examples');
    await page.click(`#gallery .example-card[data-example="${name}"]`);
    await page.waitForFunction((n) => window.studio.state.active === `${n}.tg`, name);
    const r = await runAndWait(60000);
    const expected = fs.readFileSync(path.join(root, `examples/${name}.out`), 'utf8');
    assert.equal(r.stdout, expected, `${name}: stdout differs from examples/${name}.out`);
    assert.equal(r.exitCode, 0, `${name}: ${JSON.stringify(r.error)}`);
  }
});

test('Stop during a long native call replaces the worker with the warm spare; the next run works', async () => {
  // one native call of about a second (no back-edge to stop at): the watchdog's case
  await setSource('import "geometry/surface_mesh" as sm;\nimport "geometry/pointcloud" as pct;\n' +
    'surfaceMesh m = sm::load("data/manga.stl");\npointCloud pc = pct::sampleSurface(m, 8000000, 1);\nprint(pc.size());\n');
  await page.evaluate(() => { window.studio.lastRun = null; });
  await page.click('#run');
  await page.waitForTimeout(400);
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => window.studio.lastRun, null, { timeout: 10000 });
  const { latency, run } = await page.evaluate(() => ({ latency: window.studio.stopLatencyMs, run: window.studio.lastRun }));
  console.log(`# stop latency with a worker restart: ${latency.toFixed(1)} ms`);
  assert.equal(run.killed, true);
  assert.ok(latency < 500, `ended after ${latency} ms`);
  assert.match(await terminalText(), /did not stop within 300 ms/);
  await setSource('print("after the restart");\n');
  const t0 = Date.now();
  const r = await runAndWait();
  console.log(`# first run on the spare worker: ${Date.now() - t0} ms`);
  assert.equal(r.exitCode, 0);
  assert.match(await terminalText(), /after the restart/);
});

test('REPL mode: inputs see earlier ones, :help answers, history with the up arrow', async () => {
  await page.click('#repl');
  await page.click('#terminal');
  await page.keyboard.type('int k = 20;');
  await page.keyboard.press('Enter');
  await page.keyboard.type('k + 22');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /^42$/m.test(window.studio.terminalText()), null, { timeout: 10000 });
  await page.keyboard.press('ArrowUp');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => (window.studio.terminalText().match(/^42$/gm) ?? []).length === 2, null, { timeout: 10000 });
  await page.keyboard.type(':help');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /:modules/.test(window.studio.terminalText().split(':help').pop()), null, { timeout: 10000 });
  await page.click('#repl');
});

test('files: rename and delete in the panel, a mesh dropped on the page, the project zip round trip', async () => {
  // rename lib.tg -> util.tg (the import in main.tg then reports it missing: a marker)
  await page.click('#file-list li[data-path="lib.tg"] .rename');
  await page.fill('#file-list input.name-input', 'util.tg');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => window.studio.state.files.has('util.tg') && !window.studio.state.files.has('lib.tg'));
  assert.ok(await page.locator('#tabs .tab[data-path="util.tg"]').count() <= 1);
  // delete takes two clicks
  await page.click('#file-list li[data-path="util.tg"] .delete');
  assert.ok(await page.evaluate(() => window.studio.state.files.has('util.tg')));
  await page.click('#file-list li[data-path="util.tg"] .delete');
  await page.waitForFunction(() => !window.studio.state.files.has('util.tg'));
  // drag and drop of an ASCII STL onto the page
  await page.evaluate(() => {
    const dt = new DataTransfer();
    dt.items.add(new File(['solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n'], 'dropped.stl'));
    window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  });
  await page.waitForFunction(() => window.studio.state.files.has('dropped.stl'));
  // download the zip, change the project, upload the zip: the project comes back
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-zip')]);
  const zipPath = await download.path();
  const before = await page.evaluate(() => [...window.studio.state.files.keys()].sort());
  await page.click('#file-list li[data-path="dropped.stl"] .delete');
  await page.click('#file-list li[data-path="dropped.stl"] .delete');
  await page.waitForFunction(() => !window.studio.state.files.has('dropped.stl'));
  assert.equal(download.suggestedFilename(), 'tglang-project.zip');
  await page.setInputFiles('#upload-input', { name: 'tglang-project.zip', mimeType: 'application/zip', buffer: fs.readFileSync(zipPath) });
  await page.waitForFunction(() => window.studio.state.files.has('dropped.stl'));
  assert.deepEqual(await page.evaluate(() => [...window.studio.state.files.keys()].sort()), before);
  assert.ok(await page.evaluate(() => window.studio.state.files.get('dropped.stl') instanceof Uint8Array));
});

test('bad uploads get a clear message', async () => {
  await page.setInputFiles('#upload-input', [
    { name: 'broken.stl', mimeType: 'application/octet-stream', buffer: Buffer.from('this is no mesh') },
    { name: 'project.zip', mimeType: 'application/zip', buffer: Buffer.from('PK garbage garbage garbage') },
    { name: 'good.off', mimeType: 'text/plain', buffer: Buffer.from('OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n') },
    { name: 'fake.tgvis', mimeType: 'application/octet-stream', buffer: Buffer.from('not a scene at all') },
    { name: 'notes.docx', mimeType: 'application/octet-stream', buffer: Buffer.from('PK') },
  ]);
  await page.waitForFunction(() => window.studio.state.files.has('good.off'));
  const term = await terminalText();
  assert.match(term, /broken\.stl' is neither a binary STL/);
  assert.match(term, /zip cannot be read|not a zip/);
  assert.match(term, /notes\.docx': not an input mesh/);
  // the OFF file is usable: a program loads it
  await page.click('#new-file');
  await page.keyboard.type('off_check.tg');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => window.studio.state.active === 'off_check.tg');
  await setSource('import "geometry/surface_mesh" as sm;\nsurfaceMesh m = sm::load("good.off");\nprint(m.faceCount());\n');
  const r = await runAndWait();
  assert.equal(r.stdout, '1\n');
  // a garbage .tgvis from the file list: the viewer says what is wrong, the page stays
  await page.click('#file-list li[data-path="fake.tgvis"] .view');
  await page.waitForSelector('.viewer-error');
  assert.match(await page.locator('.viewer-error').textContent(), /.+/);
  assert.deepEqual(pageErrors, []);
});

// ---------------------------------------------------------------- the new-user probe's findings
const SCENE_SOURCE = [
  'curveNetwork c;', 'c.addNode(0.0, 0.0, 0.0);', 'c.addNode(1.0, 0.0, 0.0);', 'c.addNode(1.0, 1.0, 0.0);',
  'c.addEdge(0, 1);', 'c.addEdge(1, 2);', 'plot p("probe scene");', 'p.addCurveNetwork("path", c);',
  'p.save("scene.tgvis");', ''].join('\n');
// The terminal's lines after the last `$ tglang run` line (what the last run printed).
const lastRunLines = async () => {
  const lines = (await terminalText()).split('\n');
  const at = lines.findLastIndex((l) => l.startsWith('$ tglang run'));
  return lines.slice(at + 1).filter((l) => l.trim() !== '');
};
async function newFileNamed(name, source) {
  await page.click('#new-file');
  await page.keyboard.type(name);
  await page.keyboard.press('Enter');
  await page.waitForFunction((n) => window.studio.state.active === n, name);
  await setSource(source);
}

test('a run that writes no .tgvis empties the viewer with a hint; the Studio pane folds the structure panel', async () => {
  await setSource(SCENE_SOURCE);
  let r = await runAndWait();
  assert.equal(r.exitCode, 0, JSON.stringify(r.error));
  await page.waitForFunction(() => document.querySelector('.viewer-title')?.dataset.scene === 'scene.tgvis');
  assert.equal(await page.locator('.viewer-empty').isVisible(), false);
  // the viewer pane is narrower than 600 px: the panel is a button, not a box over the model
  const paneWidth = await page.evaluate(() => document.getElementById('viewer').clientWidth);
  assert.ok(paneWidth < 600, `viewer pane ${paneWidth} px`);
  assert.equal(await page.getAttribute('.tgv-panel-toggle', 'aria-expanded'), 'false');
  assert.equal(await page.locator('.tgv-panel').isVisible(), false);
  await page.click('.tgv-panel-toggle');
  await page.waitForSelector('.tgv-panel .tgv-structure[data-name="path"]', { state: 'visible' });
  await page.click('.tgv-panel-toggle');
  // a program that plots nothing: the old scene goes, the viewer says why
  await setSource('print("no plot here");\n');
  r = await runAndWait();
  assert.equal(r.exitCode, 0);
  await page.waitForSelector('.viewer-empty[data-reason="no-scene"]', { state: 'visible' });
  const text = await page.locator('.viewer-empty').textContent();
  assert.match(text, /No scene: this run wrote no \.tgvis/);
  assert.match(text, /plot … save\(\.\.\.\)/);
  assert.match(text, /p\.save\("scene\.tgvis"\)/);
  assert.equal(await page.evaluate(() => document.querySelector('.viewer-title').dataset.scene ?? null), null);
  assert.equal(await page.locator('.tgv-structure').count(), 0, 'the previous scene\'s structures are gone');
  // a program that does not compile says so
  await setSource('int x = ;\n');
  await runAndWait();
  await page.waitForSelector('.viewer-empty[data-reason="compile"]', { state: 'visible' });
});

test('a runtime error\'s status line and markers (in every file) go away on an edit; a new run replaces them', async () => {
  await newFileNamed('err_lib.tg', 'func boom() -> int {\n    collection c;\n    return c[3];\n}\n');
  await newFileNamed('err_main.tg', 'import "err_lib.tg" as e;\nprint(e::boom());\n');
  let r = await runAndWait();
  assert.equal(r.error?.file, 'err_lib.tg', JSON.stringify(r.error));
  assert.match(await page.textContent('#status'), /tgBoundsError/);
  await page.waitForFunction(() => window.studio.markerCount() > 0);
  // the user edits err_main.tg (typing): the error is about code that is no longer there
  await page.evaluate(() => { const e = window.studio.editor.editor; e.setPosition({ lineNumber: 3, column: 1 }); e.focus(); });
  await page.keyboard.type('// looking at it\n');
  await page.waitForFunction(() => !/tgBoundsError/.test(document.getElementById('status').textContent), null, { timeout: 5000 });
  await page.waitForFunction(() => window.studio.markerCount() === 0, null, { timeout: 5000 });
  await page.waitForFunction(() => /no problems|edited/.test(document.getElementById('status').textContent), null, { timeout: 5000 });
  // again, then fixed and re-run: the status is the new run's
  r = await runAndWait();
  assert.match(await page.textContent('#status'), /tgBoundsError/);
  await setSource('print("fixed now");\n');
  r = await runAndWait();
  assert.equal(r.exitCode, 0);
  assert.match(await page.textContent('#status'), /^exit code 0/);
  assert.equal(await page.evaluate(() => window.studio.markerCount()), 0);
});

test('typing "." after a value and "::" after a module open completion; accepting a method then "(" gives one pair', async () => {
  await setSource('import "geometry/surface_mesh" as sm;\nsurfaceMesh m = sm::box(1.0, 1.0, 1.0);\n');
  await page.waitForTimeout(500);
  const row = (label) => page.waitForFunction((l) => [...document.querySelectorAll('.suggest-widget.visible .monaco-list-row')]
    .some((r) => r.getAttribute('aria-label')?.startsWith(l) || r.textContent.startsWith(l)), label, { timeout: 15000 });
  const line = (n) => page.evaluate((k) => window.studio.editor.editor.getModel().getLineContent(k), n);
  await page.evaluate(() => { const e = window.studio.editor.editor; e.setPosition({ lineNumber: 3, column: 1 }); e.focus(); });
  await page.keyboard.type('double a = m.');   // no Ctrl+Space
  await row('area');
  await page.keyboard.type('are');
  await row('area');
  await page.keyboard.press('Enter');
  assert.equal(await line(3), 'double a = m.area');
  await page.keyboard.type('()');   // the habitual parentheses: "(" opens a pair, ")" types over its close
  await page.keyboard.type(';');
  assert.equal(await line(3), 'double a = m.area();');
  // "(" while the list is open accepts the method and opens its argument list
  await page.keyboard.press('End');
  await page.keyboard.press('Enter');
  await page.keyboard.type('double b = m.are');
  await row('area');
  await page.keyboard.type('(');
  assert.equal(await line(4), 'double b = m.area()');
  await page.keyboard.press('End');
  await page.keyboard.type(';');
  await page.keyboard.press('Enter');
  await page.keyboard.type('surfaceMesh k = sm::');
  await row('box');
  await page.keyboard.press('Escape');
  assert.deepEqual(pageErrors, []);
});

test('renaming a file offers to update the imports that name it, and does', async () => {
  await newFileNamed('helpers.tg', 'func twice(int x) -> int {\n    return 2 * x;\n}\n');
  await newFileNamed('uses.tg', 'import "helpers.tg" as h;\nprint(h::twice(21));\n');
  await page.click('#file-list li[data-path="helpers.tg"] .rename');
  await page.fill('#file-list input.name-input', 'lib/helpers2.tg');
  await page.keyboard.press('Enter');
  await page.waitForSelector('#confirm-box', { state: 'visible' });
  assert.match(await page.textContent('#confirm-text'), /helpers\.tg was renamed to lib\/helpers2\.tg: 1 import line in uses\.tg/);
  await page.click('#confirm-ok');
  await page.waitForFunction(() => window.studio.state.files.get('uses.tg')?.startsWith('import "lib/helpers2.tg" as h;\n'));
  assert.equal(await page.locator('#confirm-box').isVisible(), false);
  // the open editor shows it (one undoable edit) and the program runs
  assert.equal(await page.evaluate(() => window.studio.editor.editor.getModel().getLineContent(1)), 'import "lib/helpers2.tg" as h;');
  const r = await runAndWait();
  assert.equal(r.stdout, '42\n', JSON.stringify(r.error));
  // declining leaves the importers as they are
  await page.click('#file-list li[data-path="lib/helpers2.tg"] .rename');
  await page.fill('#file-list input.name-input', 'helpers3.tg');
  await page.keyboard.press('Enter');
  await page.waitForSelector('#confirm-box', { state: 'visible' });
  await page.click('#confirm-cancel');
  assert.equal(await page.evaluate(() => window.studio.state.files.get('uses.tg').split('\n')[0]), 'import "lib/helpers2.tg" as h;');
});

test('Stop prints one line: where, after how long, how far (no interrupt trace)', async () => {
  await setSource('int i = 0;\nwhile true {\n    i = i + 1;\n}\n');
  await page.evaluate(() => { window.studio.lastRun = null; });
  await page.click('#run');
  await page.waitForFunction(() => !document.getElementById('stop').disabled);
  await page.waitForTimeout(500);
  await page.click('#stop');
  await page.waitForFunction(() => window.studio.lastRun, null, { timeout: 5000 });
  await page.waitForTimeout(200);
  const lines = await lastRunLines();
  assert.equal(lines.length, 1, lines.join(' | '));
  assert.match(lines[0], /^stopped at \S+\.tg:\d+:\d+ after [\d.]+ (ms|s) \([\d.]+[kMG]? VM ticks\)$/);
  assert.doesNotMatch(await terminalText(), /tgInterrupt/);
});

test('run outputs are autosaved with the project: after a reload they are listed, viewable and downloadable', async () => {
  await setSource(SCENE_SOURCE);
  const r = await runAndWait();
  assert.equal(r.exitCode, 0, JSON.stringify(r.error));
  await page.waitForSelector('#output-list li[data-path="scene.tgvis"]');
  // the outputs' record in IndexedDB holds the scene
  await page.waitForFunction(() => new Promise((resolve) => {
    const rq = indexedDB.open('tglang-studio');
    rq.onsuccess = () => {
      const get = rq.result.transaction('projects').objectStore('projects').get('current-outputs');
      get.onsuccess = () => resolve(!!get.result?.outputs?.some((o) => o.path === 'scene.tgvis' && o.data.byteLength > 100));
      get.onerror = () => resolve(false);
    };
    rq.onerror = () => resolve(false);
  }), null, { timeout: 5000 });
  await page.reload();
  await page.waitForFunction(() => window.studio?.monacoLoaded, null, { timeout: 30000 });
  await page.waitForSelector('#output-list li[data-path="scene.tgvis"]');
  await page.waitForFunction(() => document.querySelector('.viewer-title')?.dataset.scene === 'scene.tgvis', null, { timeout: 10000 });
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#output-list li[data-path="scene.tgvis"] .download')]);
  assert.equal(download.suggestedFilename(), 'scene.tgvis');
  const bytes = fs.readFileSync(await download.path());
  assert.equal(bytes.subarray(0, 4).toString('latin1'), 'TGVS');
});

test('a second Studio tab is read-only and follows the first; "Edit here instead" moves editing without losing an edit', async () => {
  const file = await page.evaluate(() => window.studio.state.active);
  await setSource('print("saved before the second tab opens");\n');
  await page.waitForFunction(() => document.getElementById('save-state').textContent === 'saved');
  const second = await context.newPage();
  second.on('pageerror', (e) => pageErrors.push(e.message));
  await second.goto(base);
  await second.waitForFunction(() => window.studio?.monacoLoaded && !document.getElementById('run').disabled, null, { timeout: 30000 });
  await second.waitForSelector('#tab-lock', { state: 'visible' });
  assert.match(await second.textContent('#tab-lock'), /open for editing in another Studio tab/);
  assert.equal(await second.evaluate(() => window.studio.readOnly), true);
  assert.equal(await page.evaluate(() => window.studio.readOnly), false);
  // the file panel offers no changes there (also after a theme change)
  await second.click('#theme');
  assert.equal(await second.locator('#new-file').isVisible(), false);
  assert.equal(await second.locator('#file-list li .rename').first().isVisible(), false);
  await second.click('#theme');
  // typing in the read-only tab changes nothing
  const before = await second.evaluate((f) => window.studio.state.files.get(f), file);
  await second.evaluate(() => window.studio.editor.editor.focus());
  await second.keyboard.type('lost?');
  assert.equal(await second.evaluate((f) => window.studio.state.files.get(f), file), before);
  // the first tab's saves reach it
  await setSource('print("from the first tab");\n');
  await second.waitForFunction((f) => window.studio.state.files.get(f) === 'print("from the first tab");\n', file, { timeout: 5000 });
  await second.waitForFunction(() => window.studio.editor.editor.getModel()?.getValue() === 'print("from the first tab");\n');
  // an edit in the first tab, not yet autosaved, then the second tab takes over: the edit comes along
  await setSource('print("the last edit of the first tab");\n');
  await second.click('#tab-lock-take');
  await second.waitForFunction(() => !window.studio.readOnly, null, { timeout: 5000 });
  await page.waitForFunction(() => window.studio.readOnly, null, { timeout: 5000 });
  assert.equal(await page.locator('#tab-lock').isVisible(), true);
  assert.equal(await second.evaluate((f) => window.studio.state.files.get(f), file), 'print("the last edit of the first tab");\n');
  // the second tab edits now; closing it hands editing back to the first, with that edit
  await second.evaluate(() => window.studio.editor.editor.getModel().setValue('print("written in the second tab");\n'));
  await second.waitForFunction(() => document.getElementById('save-state').textContent === 'saved');
  await page.waitForFunction((f) => window.studio.state.files.get(f) === 'print("written in the second tab");\n', file, { timeout: 5000 });
  await second.close();
  await page.waitForFunction(() => !window.studio.readOnly, null, { timeout: 5000 });
  assert.equal(await page.evaluate((f) => window.studio.state.files.get(f), file), 'print("written in the second tab");\n');
  assert.equal(await page.locator('#tab-lock').isVisible(), false);
  const r = await runAndWait();
  assert.equal(r.stdout, 'written in the second tab\n');
});

test('the empty viewer before any run: a hint, Run and the gallery, in the Studio\'s light and dark theme', async () => {
  const ctx = await browser.newContext();
  const p = await ctx.newPage();
  p.on('pageerror', (e) => pageErrors.push(e.message));
  await p.goto(base);
  await p.waitForFunction(() => !document.getElementById('run').disabled && window.studio.monacoLoaded, null, { timeout: 30000 });
  await p.waitForSelector('.viewer-empty[data-reason="start"]', { state: 'visible' });
  assert.match(await p.textContent('.viewer-empty'), /No scene yet.*p\.save\("scene\.tgvis"\)/s);
  assert.equal(await p.locator('.tgv-toolbar').isVisible(), false, 'no viewer toolbar over an empty view');
  const colours = () => p.evaluate(() => {
    const e = document.querySelector('.viewer-empty');
    return { bg: getComputedStyle(e).backgroundColor, page: getComputedStyle(document.body).backgroundColor,
      head: getComputedStyle(e.querySelector('h3')).color, fg: getComputedStyle(document.body).color, theme: document.body.classList.contains('light') ? 'light' : 'dark' };
  });
  const dark = await colours();
  assert.equal(dark.theme, 'dark');
  assert.equal(dark.bg, dark.page);
  assert.equal(dark.head, dark.fg);
  await p.click('#theme');
  const light = await colours();
  assert.equal(light.theme, 'light');
  assert.equal(light.bg, light.page);
  assert.equal(light.head, light.fg);
  assert.notEqual(light.bg, dark.bg);
  // its buttons: the gallery, and Run
  await p.click('.viewer-empty .empty-examples');
  await p.waitForSelector('#gallery .example-card', { state: 'visible' });
  await p.keyboard.press('Escape');
  await p.waitForSelector('#gallery', { state: 'hidden' });
  await p.evaluate(() => { window.studio.lastRun = null; });
  await p.click('.viewer-empty .empty-run');
  await p.waitForFunction(() => window.studio.lastRun, null, { timeout: 30000 });
  assert.match(await p.evaluate(() => window.studio.lastRun.stdout), /squared is/);
  await p.waitForSelector('.viewer-empty[data-reason="no-scene"]', { state: 'visible' });
  await ctx.close();
  assert.deepEqual(pageErrors, []);
});
