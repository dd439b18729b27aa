#!/usr/bin/env node
// tgLang Studio in the browser: the measurements the Studio issue's closing note asks for,
// on localhost, in Debian's headless Chromium (playwright-core, WebGL2 on SwiftShader).
//
//   node bench/studio.mjs [--runs N] [--only load,size,stop,ratio,viewer,kernels] [--out FILE]
//                         [--warm-ms MS] [--orbit-s S] [--timeout-s S] [--keep DIR]
//                         [--data DIR] [--kernel-reps N] [--kernel-runs N]
//
//   load    cold load to the first output of print("hello") (Run action), a fresh browser
//           context (empty cache and storage) per run; shell / Monaco / engine-ready stages
//   size    gzip -9 of the engine: tglang_engine.wasm, tglang_engine.mjs, engine.worker.js
//   stop    `while true {}`, Stop button and Esc: keypress/click to the UI saying "stopped";
//           then the next run (same engine, no reload) to its output
//   ratio   CPU-bound programs (int loop, double-array loop, array expression, bunny mesh
//           kernel) run in the Studio's worker and by build/native/tglang run --threads 1
//   viewer  a 1M-triangle mesh and a 1M-point cloud (.tgvis written by the native CLI)
//           uploaded into the Studio, shown with "view", orbited for S seconds in rAF
//   kernels (not in the default set: --only kernels) the geometry kernels knn_1m,
//           normals_1m, stl_load_1m (bench/workloads) on bench/data/make_inputs.py's 36-50 MB
//           inputs, uploaded into the Studio (its upload input), against build/native/tglang
//           run --threads 1; --kernel-reps Runs/processes of --kernel-runs timed runs each
//           (5 x 3), after the --warm-ms warm-up; inputs from --data DIR (default
//           bench/.build/data, else make_inputs.py writes them into the scratch directory)
//
// Prints a Markdown table (and the machine's load average at start and end). Nothing is
// written into the repository; --out FILE writes the report there (FILE.json: the raw
// numbers as JSON). Scratch files go to a temporary directory, removed at the end
// (--keep DIR keeps them in DIR). Every wait has a timeout, and a watchdog (--timeout-s,
// default 900, 2700 with kernels) ends the whole run; the browser and the server are always closed.
// Needs: build/web (node scripts/build_web.mjs), build/wasm/tglang_engine.{mjs,wasm},
// build/native/tglang (ratio, viewer, kernels), /usr/bin/chromium (or CHROMIUM=path), playwright-core.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import crypto from 'node:crypto';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const argv = process.argv.slice(2);
const opt = (name, dflt) => { const i = argv.indexOf(name); return i >= 0 && i + 1 < argv.length ? argv[i + 1] : dflt; };
if (argv.includes('--help') || argv.includes('-h')) {
  console.log(fs.readFileSync(fileURLToPath(import.meta.url), 'utf8').split('\n').slice(1).filter((l, i, a) => a.slice(0, i + 1).every((x) => x.startsWith('//'))).map((l) => l.replace(/^\/\/ ?/, '')).join('\n'));
  process.exit(0);
}
const RUNS = Math.max(1, Number(opt('--runs', 5)));
const WARM_MS = Number(opt('--warm-ms', 1500));
const ORBIT_S = Number(opt('--orbit-s', 5));
const OUT = opt('--out', null);
const KEEP = opt('--keep', null);
const ALL = ['size', 'load', 'stop', 'ratio', 'viewer', 'kernels'];
const DEFAULT = ['size', 'load', 'stop', 'ratio', 'viewer'];   // kernels: several minutes more, --only
const ONLY = opt('--only', DEFAULT.join(',')).split(',').map((s) => s.trim()).filter(Boolean);
for (const s of ONLY) if (!ALL.includes(s)) fail(`--only: unknown section '${s}' (sections: ${ALL.join(', ')})`);
const TIMEOUT_S = Number(opt('--timeout-s', ONLY.includes('kernels') ? 2700 : 900));
const DATA = opt('--data', null);
const KERNEL_REPS = Math.max(1, Number(opt('--kernel-reps', 5)));
const KERNEL_RUNS = Math.max(1, Number(opt('--kernel-runs', 3)));
for (const [name, v] of [['--runs', RUNS], ['--warm-ms', WARM_MS], ['--timeout-s', TIMEOUT_S], ['--kernel-reps', KERNEL_REPS], ['--kernel-runs', KERNEL_RUNS]])
  if (!Number.isFinite(v) || v < 0) fail(`${name}: not a number`);
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const NATIVE = path.join(root, 'build/native/tglang');

function fail(msg) { console.error(`bench/studio.mjs: ${msg}`); process.exit(2); }
const rel = (p) => path.relative(root, p);

// ---------------------------------------------------------------- preflight
const need = (file, how) => { if (!fs.existsSync(path.join(root, file))) fail(`${file} is missing: ${how}`); };
need('build/web/index.html', 'build the Studio with `node scripts/build_web.mjs`');
need('build/web/engine/tglang_engine.wasm', 'build the Studio with `node scripts/build_web.mjs` (after `scripts/build.sh --engine`)');
need('build/web/engine.worker.js', 'build the Studio with `node scripts/build_web.mjs`');
if (ONLY.includes('size')) {
  need('build/wasm/tglang_engine.wasm', 'build the engine with `bash scripts/build.sh --engine`');
  need('build/wasm/tglang_engine.mjs', 'build the engine with `bash scripts/build.sh --engine`');
}
if (ONLY.some((s) => s === 'ratio' || s === 'viewer' || s === 'kernels')) {
  try { fs.accessSync(NATIVE, fs.constants.X_OK); } catch { fail('build/native/tglang is missing: build it with `bash scripts/build.sh --native` (or leave out --only ratio,viewer,kernels)'); }
}
if (ONLY.includes('kernels') && DATA && !fs.existsSync(DATA)) fail(`--data ${DATA}: no such folder (bench/data/make_inputs.py DIR writes the inputs)`);
const browserSections = ONLY.filter((s) => s !== 'size');
let chromium = null;
if (browserSections.length) {
  try { fs.accessSync(CHROMIUM, fs.constants.X_OK); } catch { fail(`no Chromium at ${CHROMIUM}: apt-get install chromium, or set CHROMIUM=/path/to/chromium`); }
  try { ({ chromium } = await import('playwright-core')); } catch (e) { fail(`playwright-core cannot be imported (${e.message}): run npm ci`); }
  if (!fs.existsSync(path.join(root, 'build/web/viewer/viewer.js')) && ONLY.includes('viewer')) fail('build/web/viewer/viewer.js is missing: this Studio build has no 3-D viewer (node scripts/build_web.mjs)');
}

// ---------------------------------------------------------------- helpers
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); const n = s.length; return n ? (n % 2 ? s[n >> 1] : (s[n / 2 - 1] + s[n / 2]) / 2) : NaN; };
const stats = (xs) => ({ median: median(xs), min: Math.min(...xs), max: Math.max(...xs), n: xs.length, all: xs });
const fmt = (x, d) => {
  if (x === undefined || x === null || Number.isNaN(x)) return '—';
  if (d !== undefined) return x.toFixed(d);
  const a = Math.abs(x);
  return a >= 100 ? x.toFixed(0) : a >= 10 ? x.toFixed(1) : a >= 1 ? x.toFixed(2) : x.toFixed(3);
};
const loadavg = () => os.loadavg().map((x) => x.toFixed(2)).join(' ');
const log = (...a) => console.error('#', ...a);
const withTimeout = (p, ms, what) => {
  let t;
  return Promise.race([p, new Promise((_, rej) => { t = setTimeout(() => rej(new Error(`${what}: no answer within ${ms / 1000} s`)), ms); })]).finally(() => clearTimeout(t));
};

// Children and the browser, ended by their handles on every exit path.
let browser = null;
let server = null;
let scratch = null;
let cleaned = false;
async function cleanup() {
  if (cleaned) return;
  cleaned = true;
  if (browser) await withTimeout(browser.close(), 15000, 'closing the browser').catch((e) => log(e.message));
  if (server && server.exitCode === null) server.kill();
  if (scratch && !KEEP) fs.rmSync(scratch, { recursive: true, force: true });
}
for (const sig of ['SIGINT', 'SIGTERM']) process.on(sig, () => { log(`${sig}: stopping`); cleanup().finally(() => process.exit(130)); });
const watchdog = setTimeout(() => {
  console.error(`bench/studio.mjs: not finished after ${TIMEOUT_S} s (--timeout-s); giving up`);
  cleanup().finally(() => process.exit(3));
}, TIMEOUT_S * 1000);

function startServer() {
  return withTimeout(new Promise((resolve, reject) => {
    server = spawn(process.execPath, [path.join(root, 'scripts/serve.mjs'), '--port', '0'], { cwd: root, stdio: ['ignore', 'pipe', 'inherit'] });
    server.stdout.on('data', (d) => { const m = /http:\/\/\S+/.exec(String(d)); if (m) resolve(m[0].replace(/\/?$/, '/')); });
    server.on('error', reject);
    server.on('exit', (c) => reject(new Error(`scripts/serve.mjs exited with ${c}`)));
  }), 15000, 'starting scripts/serve.mjs');
}

const CHROMIUM_ARGS = ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader'];

// Opens the Studio in a fresh context and waits for Run (engine) and Monaco.
async function openStudio(base, ctxOptions = {}) {
  const ctx = await browser.newContext(ctxOptions);
  const page = await ctx.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.setDefaultTimeout(60000);
  await page.goto(base);
  await page.waitForFunction(() => window.studio && !document.getElementById('run').disabled && window.studio.monacoLoaded, null, { timeout: 60000 });
  return { ctx, page, errors };
}
const setSource = (page, text) => page.evaluate((t) => window.studio.editor.editor.getModel().setValue(t), text);
async function runAndWait(page, timeout = 120000) {
  await page.evaluate(() => { window.studio.lastRun = null; });
  await page.click('#run');
  await page.waitForFunction(() => window.studio.lastRun, null, { timeout, polling: 20 });
  return page.evaluate(() => window.studio.lastRun);
}

// ---------------------------------------------------------------- results
const R = { sections: {}, errors: {} };
const rows = [];   // [section, measurement, median, min, max, unit/notes]
const addRow = (section, what, s, unit, note = '') => rows.push({ section, what, s, unit, note });

// ---------------------------------------------------------------- 2. engine size
function gzip9(file) {
  const g = spawnSync('gzip', ['-9', '-c', file], { maxBuffer: 64 << 20, timeout: 60000 });
  if (g.status === 0) return { bytes: g.stdout.length, tool: 'gzip -9' };
  return { bytes: zlib.gzipSync(fs.readFileSync(file), { level: 9 }).length, tool: 'zlib level 9' };
}
function measureSize() {
  const sha = (f) => crypto.createHash('sha256').update(fs.readFileSync(f)).digest('hex');
  const files = [
    ['tglang_engine.wasm', path.join(root, 'build/wasm/tglang_engine.wasm'), path.join(root, 'build/web/engine/tglang_engine.wasm')],
    ['tglang_engine.mjs', path.join(root, 'build/wasm/tglang_engine.mjs'), path.join(root, 'build/web/engine/tglang_engine.mjs')],
    ['engine.worker.js (bundled worker)', path.join(root, 'build/web/engine.worker.js'), null],
  ];
  const out = [];
  let raw = 0, gz = 0;
  for (const [name, file, served] of files) {
    const g = gzip9(file);
    const size = fs.statSync(file).size;
    raw += size; gz += g.bytes;
    const same = served ? (fs.existsSync(served) && sha(served) === sha(file)) : true;
    out.push({ name, file: rel(file), raw: size, gzip: g.bytes, tool: g.tool, servedCopyIdentical: same });
    addRow('size', `gzip -9 ${name}`, { median: g.bytes / 1000 }, 'kB', `${(size / 1000).toFixed(0)} kB raw${same ? '' : '; build/web/engine copy DIFFERS'}`);
  }
  addRow('size', 'gzip -9 engine total (wasm + mjs + worker)', { median: gz / 1000 }, 'kB',
    `${(raw / 1e6).toFixed(2)} MB raw; goal < 1500 kB: ${gz < 1.5e6 ? 'met' : 'NOT met'}`);
  R.sections.size = { files: out, rawTotal: raw, gzipTotal: gz, goalBytes: 1.5e6, met: gz < 1.5e6 };
}

// ---------------------------------------------------------------- 1. cold load
// In the measured page, from document start: as soon as Run is enabled, click it; note when
// the terminal shows "hello" (performance.now() counts from the navigation's start).
const COLD_INIT = () => {
  if (!location.hash.startsWith('#share=')) return;
  const b = window.__bench = {};
  const tick = () => {
    const s = window.studio;
    const run = document.getElementById('run');
    if (b.clicked === undefined) {
      if (s && run && !run.disabled) { b.clicked = performance.now(); run.click(); }
    } else if (/^hello$/m.test(s.terminalText())) {
      b.output = performance.now();
      return;
    }
    setTimeout(tick, 2);
  };
  tick();
};
async function measureColdLoad(base) {
  // a share link carries the hello-world project into a fresh context (the Studio's own
  // encoder makes it); this first load is a warm-up (server gzip cache, OS file cache)
  let link;
  {
    const { ctx, page } = await openStudio(base);
    await setSource(page, 'print("hello");\n');
    await page.click('#share');
    link = await page.inputValue('#share-link');
    await ctx.close();
    if (!/#share=/.test(link)) throw new Error(`no share link (got '${link}')`);
  }
  const runs = [];
  for (let i = 0; i < RUNS; i++) {
    const ctx = await browser.newContext();   // own cache, storage and compiled-wasm cache
    try {
      await ctx.addInitScript(COLD_INIT);
      const page = await ctx.newPage();
      const errors = [];
      page.on('pageerror', (e) => errors.push(e.message));
      // bytes on the wire (encoded bodies + headers), the worker's requests included
      const sizes = [];
      ctx.on('requestfinished', (req) => sizes.push(req.sizes().then((s) => s.responseBodySize + s.responseHeadersSize).catch(() => 0)));
      await page.goto(link, { waitUntil: 'commit', timeout: 60000 });
      await page.waitForFunction(() => window.__bench?.output, null, { timeout: 60000, polling: 50 });
      await page.waitForFunction(() => window.studio.monacoLoaded && window.studio.timings.monaco, null, { timeout: 60000, polling: 50 });
      const r = await page.evaluate(() => {
        const nav = performance.getEntriesByType('navigation')[0];
        const t = window.studio.timings;
        return {
          shell: t.shell, engine: t.engine, monaco: t.monaco, clicked: window.__bench.clicked, output: window.__bench.output,
          dcl: nav?.domContentLoadedEventEnd, load: nav?.loadEventEnd,
          runWallMs: window.studio.lastRun?.wallMs, runElapsedMs: window.studio.lastRun?.elapsedMs,
          stdout: window.studio.lastRun?.stdout, isolated: self.crossOriginIsolated,
        };
      });
      r.transferred = (await withTimeout(Promise.all(sizes), 10000, 'request sizes')).reduce((a, b) => a + b, 0);
      r.requests = sizes.length;
      if (r.stdout !== 'hello\n') throw new Error(`the hello run printed ${JSON.stringify(r.stdout)}`);
      if (errors.length) r.pageErrors = errors;
      runs.push(r);
      log(`cold load ${i + 1}/${RUNS}: shell ${r.shell.toFixed(0)} ms, engine ${r.engine.toFixed(0)} ms, output ${r.output.toFixed(0)} ms, Monaco ${r.monaco.toFixed(0)} ms`);
    } finally {
      await ctx.close();
    }
  }
  const col = (k) => stats(runs.map((r) => r[k]));
  R.sections.load = { runs, link: link.replace(/#.*/, '#share=…') };
  addRow('load', 'page usable: shell with plain editor (timings.shell)', col('shell'), 'ms', 'from navigation start');
  addRow('load', 'DOMContentLoaded', col('dcl'), 'ms', '');
  addRow('load', 'engine ready: Run enabled (timings.engine)', col('engine'), 'ms', 'wasm compiled + instantiated in the worker');
  addRow('load', 'first output: terminal shows "hello" (Run clicked when enabled)', col('output'), 'ms', `hello run itself ${fmt(col('runWallMs').median)} ms (Run to result)`);
  addRow('load', 'Monaco editor loaded (timings.monaco)', col('monaco'), 'ms', 'stage 2, after the shell');
  addRow('load', 'bytes transferred until Monaco loaded (gzip, worker included)', stats(runs.map((r) => r.transferred / 1000)), 'kB',
    `${median(runs.map((r) => r.requests))} requests; cross-origin isolated: ${runs.every((r) => r.isolated)}`);
}

// ---------------------------------------------------------------- 3. stop latency
const STOP_INIT = () => {
  const b = window.__stopBench = { t0: null, t1: null };
  addEventListener('keydown', (e) => { if (e.key === 'Escape' && b.t0 === null) b.t0 = e.timeStamp; }, true);
  addEventListener('click', (e) => { if (e.target.closest?.('#stop') && b.t0 === null) b.t0 = e.timeStamp; }, true);
  const status = document.getElementById('status');
  new MutationObserver(() => {
    if (b.t0 !== null && b.t1 === null && /^stopped/.test(status.textContent)) b.t1 = performance.now();
  }).observe(status, { childList: true, characterData: true, subtree: true });
};
async function measureStop(base) {
  const { ctx, page, errors } = await openStudio(base);
  try {
    await page.evaluate(STOP_INIT);
    const swaps0 = await page.evaluate(() => window.studio.client.replacements);
    const stopMode = await page.evaluate(() => window.studio.client.stopMode);
    const out = { button: [], esc: [], nextRun: [], appLatency: [], killed: 0 };
    let afterCount = 0;
    for (let i = 0; i < RUNS; i++) {
      for (const how of ['button', 'esc']) {
        await setSource(page, 'while true {}\n');
        await page.evaluate(() => { window.studio.lastRun = null; window.__stopBench.t0 = null; window.__stopBench.t1 = null; });
        await page.click('#run');
        await page.waitForFunction(() => !document.getElementById('stop').disabled, null, { timeout: 30000 });
        await page.waitForTimeout(300);
        if (how === 'button') await page.click('#stop');
        else await page.keyboard.press('Escape');
        await page.waitForFunction(() => window.studio.lastRun && window.__stopBench.t1 !== null, null, { timeout: 10000, polling: 20 });
        const r = await page.evaluate(() => ({ t0: window.__stopBench.t0, t1: window.__stopBench.t1, app: window.studio.stopLatencyMs, run: window.studio.lastRun }));
        if (!r.run.stopped) throw new Error(`the run was not reported stopped (${JSON.stringify(r.run).slice(0, 200)})`);
        if (r.run.killed) out.killed++;
        out[how].push(r.t1 - r.t0);
        out.appLatency.push(r.app);
        // the next run, on the same engine: Run click to the terminal showing its output
        await setSource(page, 'print("after stop");\n');
        afterCount++;
        const ms = await page.evaluate((want) => new Promise((resolve, reject) => {
          const count = () => (window.studio.terminalText().match(/^after stop$/gm) ?? []).length;
          window.studio.lastRun = null;
          const t0 = performance.now();
          document.getElementById('run').click();
          const tick = () => {
            if (count() >= want && window.studio.lastRun) resolve(performance.now() - t0);
            else if (performance.now() - t0 > 20000) reject(new Error('the run after Stop showed no output in 20 s'));
            else setTimeout(tick, 2);
          };
          tick();
        }), afterCount);
        const next = await page.evaluate(() => window.studio.lastRun);
        if (next.exitCode !== 0 || next.stdout !== 'after stop\n') throw new Error(`the run after Stop failed: ${JSON.stringify(next).slice(0, 200)}`);
        out.nextRun.push(ms);
      }
      log(`stop ${i + 1}/${RUNS}: button ${out.button.at(-1).toFixed(1)} ms, Esc ${out.esc.at(-1).toFixed(1)} ms, next run ${out.nextRun.at(-1).toFixed(1)} ms`);
    }
    const swaps = (await page.evaluate(() => window.studio.client.replacements)) - swaps0;
    R.sections.stop = { ...out, stopMode, workerReplacements: swaps, pageErrors: errors };
    const reuse = swaps === 0 && out.killed === 0 ? 'engine reused (0 worker replacements)' : `${swaps} worker replacement(s), ${out.killed} killed`;
    addRow('stop', 'Stop button: click to status "stopped"', stats(out.button), 'ms', `stop via ${stopMode}`);
    addRow('stop', 'Esc: keydown to status "stopped"', stats(out.esc), 'ms', `app's own stopLatencyMs median ${fmt(median(out.appLatency))} ms`);
    addRow('stop', 'next run after Stop: Run click to its output', stats(out.nextRun), 'ms', reuse);
  } finally {
    await ctx.close();
  }
}

// ---------------------------------------------------------------- 4. wasm / native
const MESH_TG = `// mesh_kernel: the bunny (examples/data/bunny.obj) Loop-subdivided 3 times (235k
// triangles), then vertex normals, mean and Gaussian curvature (time_ms per timed run).
import "utils/time" as chrono;
import "geometry/surface_mesh" as sm;

func kernel(surfaceMesh base) -> double {
    surfaceMesh m = base.copy();
    m.subdivideLoop(3);
    array H = m.meanCurvature();
    array K = m.gaussianCurvature();
    array N = m.vertexNormals();
    return H.sum() + K.sum() + N.sum() + m.faceCount() * 1.0;
}

func main(collection args) -> int {
    surfaceMesh base = sm::load("bunny.obj");
    int warmMs = 250;
    if args.size() > 2 { warmMs = args[2].toInt(); }
    int w0 = chrono::nowUs();
    double r = kernel(base);
    while chrono::nowUs() - w0 < warmMs * 1000 { r = kernel(base); }
    int runs = 1;
    if args.size() > 3 { runs = args[3].toInt(); }
    for run from 0 to runs {
        int t0 = chrono::nowUs();
        r = kernel(base);
        int t1 = chrono::nowUs();
        print("time_ms=" + (t1 - t0) / 1000.0);
    }
    print("result=" + r);
    return 0;
}
`;
const WORKLOADS = [
  { name: 'int_loop', what: 'int loop, 1e7 steps (bench/workloads/int_loop.tg)', file: 'bench/workloads/int_loop.tg', n: '10000000' },
  { name: 'scalar_madd', what: 'double-array loop, 5e6 (bench/workloads/scalar_madd.tg)', file: 'bench/workloads/scalar_madd.tg', n: '5000000' },
  { name: 'array_expr', what: '(a * b).sum(), 5e6 (bench/workloads/array_expr.tg)', file: 'bench/workloads/array_expr.tg', n: '5000000' },
  { name: 'mesh_kernel', what: 'bunny: subdivideLoop(3) + curvatures + normals (235k tris)', text: MESH_TG, n: '0' },
];
const parseRun = (stdout) => ({
  times: [...stdout.matchAll(/^time_ms=([0-9.eE+-]+)$/gm)].map((m) => Number(m[1])),
  result: /^result=(.*)$/m.exec(stdout)?.[1],
});
async function measureRatio(base, dir) {
  const bunny = path.join(dir, 'bunny.obj');
  fs.copyFileSync(path.join(root, 'examples/data/bunny.obj'), bunny);
  for (const w of WORKLOADS) {
    w.source = w.text ?? fs.readFileSync(path.join(root, w.file), 'utf8');
    w.path = path.join(dir, `${w.name}.tg`);
    fs.writeFileSync(w.path, w.source);
    w.args = [w.n, String(WARM_MS), '1'];   // n, warm-up ms, one timed run per process / Run
  }
  const out = {};
  // native: one process per repetition, one thread (the wasm engine has one)
  const native = (w, o) => {
    const t0 = process.hrtime.bigint();
    const r = spawnSync(NATIVE, ['run', '--threads', '1', path.basename(w.path), ...w.args], { cwd: dir, encoding: 'utf8', timeout: 120000 });
    const wall = Number(process.hrtime.bigint() - t0) / 1e6;
    if (r.status !== 0) throw new Error(`native ${w.name}: exit ${r.status ?? r.signal}: ${(r.stderr || r.error?.message || '').slice(0, 300)}`);
    const p = parseRun(r.stdout);
    if (p.times.length !== 1) throw new Error(`native ${w.name}: no time_ms line in ${JSON.stringify(r.stdout.slice(0, 200))}`);
    o.native.push(p.times[0]);
    o.nativeWall.push(wall);
    o.nativeResult = p.result;
  };
  // the Studio: the same program text in main.tg, the same arguments in the args field;
  // native and Studio runs alternate, so both see the same phases of the machine's load
  const { ctx, page } = await openStudio(base);
  try {
    await page.setInputFiles('#upload-input', bunny);
    await page.waitForFunction(() => window.studio.state.files.has('bunny.obj'), null, { timeout: 30000 });
    for (const w of WORKLOADS) {
      const o = out[w.name] = { native: [], nativeWall: [], wasm: [], wasmElapsed: [], wasmWall: [] };
      await setSource(page, w.source);
      await page.fill('#args', w.args.join(' '));
      for (let i = 0; i < RUNS; i++) {
        native(w, o);
        const r = await runAndWait(page, 180000);
        if (r.exitCode !== 0) throw new Error(`Studio ${w.name}: ${JSON.stringify(r.error ?? r.diagnostics).slice(0, 300)}`);
        const p = parseRun(r.stdout);
        if (p.times.length !== 1) throw new Error(`Studio ${w.name}: no time_ms line in ${JSON.stringify(r.stdout.slice(0, 200))}`);
        if (p.result !== o.nativeResult) throw new Error(`Studio ${w.name}: result ${p.result}, native ${o.nativeResult}`);
        o.wasm.push(p.times[0]);
        o.wasmElapsed.push(r.elapsedMs);
        o.wasmWall.push(r.wallMs);
      }
      log(`${w.name}: native ${o.native.map((x) => x.toFixed(1)).join(' ')} ms; Studio ${o.wasm.map((x) => x.toFixed(1)).join(' ')} ms`);
    }
    await page.fill('#args', '');
  } finally {
    await ctx.close();
  }
  R.sections.ratio = { warmMs: WARM_MS, workloads: WORKLOADS.map((w) => ({ name: w.name, what: w.what, args: w.args, ...out[w.name] })) };
  for (const w of WORKLOADS) {
    const o = out[w.name];
    const ratio = median(o.wasm) / median(o.native);
    o.ratio = ratio;
    addRow('ratio', `${w.name}: ${w.what}`, { median: ratio, min: Math.min(...o.wasm) / Math.max(...o.native), max: Math.max(...o.wasm) / Math.min(...o.native) }, 'wasm/native',
      `kernel ${fmt(median(o.wasm))} ms in the worker vs ${fmt(median(o.native))} ms native; whole Run ${fmt(median(o.wasmElapsed))} ms (engine elapsedMs) vs process ${fmt(median(o.nativeWall))} ms, both with the ${WARM_MS} ms warm-up; same result`);
  }
}

// ---------------------------------------------------------------- 6. geometry kernels
// bench/workloads' kernel programs, unchanged (args: 0, warm-up ms, timed runs, data folder),
// on bench/data/make_inputs.py's inputs. In the Studio the inputs are uploaded into the
// project with the upload button's file input (as a user adds them: the project root of the
// engine's file system, /project), the program is main.tg, the data folder argument ".";
// natively the program runs in a scratch folder holding links to the same files, with the
// same arguments. Native processes and Studio Runs alternate; the medians are over every
// time_ms line (--kernel-reps x --kernel-runs on each side).
const KERNELS = [
  { name: 'knn_1m', what: 'kNN, k = 16, 1M points (kD-tree + knnAll(16))', file: 'bench/workloads/knn_1m.tg', inputs: ['points_1m.xyz'] },
  { name: 'normals_1m', what: 'PCA normals, k = 16, 1M points (tree included, unoriented)', file: 'bench/workloads/normals_1m.tg', inputs: ['points_1m.xyz'] },
  { name: 'stl_load_1m', what: 'sm::load of a 1M-triangle binary STL (welded half-edge mesh)', file: 'bench/workloads/stl_load_1m.tg', inputs: ['torus_1m.stl'] },
];
const KERNEL_RUN_TIMEOUT_MS = 600000;   // one native process or one Studio Run
function kernelInputs(dir) {
  const names = [...new Set(KERNELS.flatMap((k) => k.inputs))];
  const has = (d) => names.every((n) => fs.existsSync(path.join(d, n)));
  const script = path.join(root, 'bench/data/make_inputs.py');
  if (DATA) {
    if (!has(DATA)) throw new Error(`--data ${DATA} lacks ${names.filter((n) => !fs.existsSync(path.join(DATA, n))).join(', ')} (python3 bench/data/make_inputs.py ${DATA} writes them)`);
    return { dir: path.resolve(DATA), names, how: `--data ${DATA}` };
  }
  // bench/run's folder, if its stamp says it was written by this make_inputs.py
  const dflt = path.join(root, 'bench/.build/data');
  const stamp = path.join(dflt, 'inputs.stamp');
  if (has(dflt) && fs.existsSync(stamp) && fs.readFileSync(stamp).equals(fs.readFileSync(script))) return { dir: dflt, names, how: 'bench/.build/data' };
  const out = path.join(dir, 'data');
  log(`writing the kernel inputs with bench/data/make_inputs.py into ${out} (not into the repository; --data DIR reuses a folder)`);
  const g = spawnSync('python3', [script, out], { encoding: 'utf8', timeout: 900000 });
  if (g.status !== 0) throw new Error(`bench/data/make_inputs.py: exit ${g.status ?? g.signal}: ${(g.stderr || g.error?.message || '').slice(-400)}`);
  if (!has(out)) throw new Error(`bench/data/make_inputs.py wrote no ${names.join(', ')} into ${out}`);
  return { dir: out, names, how: 'make_inputs.py into the scratch folder' };
}
// One Studio Run, waiting for its result or for the Run button to come back without one
// (the Studio reports a failed run in the terminal and the status line, not in lastRun).
async function studioRun(page, what, timeout) {
  await page.evaluate(() => { window.studio.lastRun = null; });
  await page.click('#run');
  await page.waitForFunction(() => window.studio.lastRun || !document.getElementById('run').disabled, null, { timeout, polling: 50 })
    .catch((e) => { throw new Error(`${what}: no result within ${timeout / 1000} s (${e.message.split('\n')[0]})`); });
  const r = await page.evaluate(() => window.studio.lastRun);
  if (!r) {
    const why = await page.evaluate(() => ({ status: document.getElementById('status')?.textContent, tail: window.studio.terminalText().slice(-400) }));
    throw new Error(`${what}: the Run ended without a result: ${why.status} | ${why.tail.replace(/\s+/g, ' ')}`);
  }
  return r;
}
async function measureKernels(base, dir) {
  const inputs = kernelInputs(dir);
  const work = path.join(dir, 'kernels');
  fs.mkdirSync(work, { recursive: true });
  const bytes = {};
  for (const n of inputs.names) {
    const src = path.join(inputs.dir, n);
    bytes[n] = fs.statSync(src).size;
    fs.rmSync(path.join(work, n), { force: true });
    fs.symlinkSync(src, path.join(work, n));
  }
  const args = ['0', String(WARM_MS), String(KERNEL_RUNS), '.'];
  for (const k of KERNELS) {
    k.source = fs.readFileSync(path.join(root, k.file), 'utf8');
    fs.writeFileSync(path.join(work, `${k.name}.tg`), k.source);
  }
  const check = (who, k, stdout) => {
    const p = parseRun(stdout);
    if (p.times.length !== KERNEL_RUNS) throw new Error(`${who} ${k.name}: ${p.times.length} time_ms lines, not ${KERNEL_RUNS}: ${JSON.stringify(stdout.slice(0, 300))}`);
    if (p.result === undefined) throw new Error(`${who} ${k.name}: no result= line in ${JSON.stringify(stdout.slice(0, 300))}`);
    return p;
  };
  const native = (k, o) => {
    const t0 = process.hrtime.bigint();
    const r = spawnSync(NATIVE, ['run', '--threads', '1', `${k.name}.tg`, ...args], { cwd: work, encoding: 'utf8', timeout: KERNEL_RUN_TIMEOUT_MS });
    const wall = Number(process.hrtime.bigint() - t0) / 1e6;
    if (r.status !== 0) throw new Error(`native ${k.name}: exit ${r.status ?? r.signal}${r.error ? ` (${r.error.message})` : ''}: ${(r.stderr || '').slice(0, 300)}`);
    const p = check('native', k, r.stdout);
    o.native.push(...p.times);
    o.nativeWall.push(wall);
    o.nativeResults.push(p.result);
  };
  const out = {};
  const uploads = [];
  const { ctx, page, errors } = await openStudio(base);
  try {
    // the inputs into the project, one upload each (the Studio reads the File, checks it
    // as an input mesh and keeps its bytes; the worker gets them with the first Run)
    for (const n of inputs.names) {
      const t0 = Date.now();
      await page.setInputFiles('#upload-input', path.join(work, n));
      await page.waitForFunction((name) => window.studio.state.files.has(name), n, { timeout: 120000, polling: 50 }).catch(async () => {
        const tail = await page.evaluate(() => window.studio.terminalText().slice(-300)).catch(() => '?');
        throw new Error(`uploading ${n} (${(bytes[n] / 1e6).toFixed(1)} MB): not in the project after 120 s; terminal: ${tail.replace(/\s+/g, ' ')}`);
      });
      const got = await page.evaluate((name) => window.studio.state.files.get(name)?.byteLength, n);
      if (got !== bytes[n]) throw new Error(`uploading ${n}: the project holds ${got} bytes, the file has ${bytes[n]}`);
      uploads.push({ name: n, bytes: bytes[n], ms: Date.now() - t0 });
      log(`uploaded ${n} (${(bytes[n] / 1e6).toFixed(1)} MB) in ${Date.now() - t0} ms`);
    }
    for (const k of KERNELS) {
      const o = out[k.name] = { native: [], nativeWall: [], nativeResults: [], wasm: [], wasmElapsed: [], wasmWall: [], wasmResults: [], loadStart: loadavg() };
      await setSource(page, k.source);
      await page.fill('#args', args.join(' '));
      for (let i = 0; i < KERNEL_REPS; i++) {
        native(k, o);
        const r = await studioRun(page, `Studio ${k.name}`, KERNEL_RUN_TIMEOUT_MS);
        if (r.exitCode !== 0 || r.error) throw new Error(`Studio ${k.name}: exit ${r.exitCode}: ${JSON.stringify(r.error ?? r.diagnostics ?? r.stdout).slice(0, 300)}`);
        const p = check('Studio', k, r.stdout);
        o.wasm.push(...p.times);
        o.wasmElapsed.push(r.elapsedMs);
        o.wasmWall.push(r.wallMs);
        o.wasmResults.push(p.result);
        log(`${k.name} ${i + 1}/${KERNEL_REPS}: native ${o.native.slice(-KERNEL_RUNS).map((x) => x.toFixed(0)).join(' ')} ms; Studio ${p.times.map((x) => x.toFixed(0)).join(' ')} ms; load ${loadavg()}`);
      }
      o.loadEnd = loadavg();
      const same = (xs) => xs.every((x) => x === xs[0]);
      o.nativeResult = o.nativeResults[0];
      o.wasmResult = o.wasmResults[0];
      o.stable = same(o.nativeResults) && same(o.wasmResults);
      o.agree = o.stable && o.nativeResult === o.wasmResult;
      if (!o.agree && o.stable) {
        const a = Number(o.nativeResult), b = Number(o.wasmResult);
        if (Number.isFinite(a) && Number.isFinite(b)) o.relDiff = Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), Number.MIN_VALUE);
      }
      o.ratio = median(o.wasm) / median(o.native);
    }
    await page.fill('#args', '');
  } finally {
    await ctx.close();
  }
  R.sections.kernels = {
    warmMs: WARM_MS, reps: KERNEL_REPS, timedRuns: KERNEL_RUNS, args, inputs: { dir: inputs.dir, how: inputs.how, bytes }, uploads, pageErrors: errors,
    kernels: KERNELS.map((k) => ({ name: k.name, what: k.what, file: k.file, inputs: k.inputs, ...out[k.name] })),
  };
  const up = uploads.map((u) => `${u.name} ${(u.bytes / 1e6).toFixed(0)} MB uploaded in ${fmt(u.ms / 1000, 1)} s`).join(', ');
  for (const k of KERNELS) {
    const o = out[k.name];
    const res = o.agree ? `same result (${o.nativeResult})` : !o.stable ? `results NOT stable: native ${[...new Set(o.nativeResults)].join('/')}, worker ${[...new Set(o.wasmResults)].join('/')}`
      : `results DIFFER: native ${o.nativeResult}, worker ${o.wasmResult}${o.relDiff !== undefined ? ` (relative ${o.relDiff.toExponential(1)})` : ''}`;
    addRow('kernels', `${k.name}: ${k.what}`, { median: o.ratio, min: Math.min(...o.wasm) / Math.max(...o.native), max: Math.max(...o.wasm) / Math.min(...o.native) }, 'wasm/native',
      `kernel ${fmt(median(o.wasm))} ms in the worker vs ${fmt(median(o.native))} ms native (medians of ${o.wasm.length} and ${o.native.length} time_ms); whole Run ${fmt(median(o.wasmElapsed))} ms vs process ${fmt(median(o.nativeWall))} ms; ${res}; load ${o.loadStart} -> ${o.loadEnd}`);
  }
  R.sections.kernels.uploadNote = up;
}

// ---------------------------------------------------------------- 5. viewer
const GEN_TG = `// 1M-triangle mesh and 1M-point cloud scenes for bench/studio.mjs
import "geometry/surface_mesh" as sm;
import "geometry/pointcloud" as pct;
surfaceMesh m = sm::torus(1.0, 0.35, 1000, 500);
m.triangulate();
print("mesh", m.vertexCount(), m.faceCount());
plot p("torus, 1M triangles");
p.addMesh("torus", m);
p.save("mesh_1m.tgvis");
pointCloud pc = pct::sampleSurface(m, 1000000, 7);
print("points", pc.size());
plot q("torus, 1M points");
q.addPointCloud("samples", pc);
q.save("points_1m.tgvis");
`;
async function measureViewer(base, dir) {
  fs.writeFileSync(path.join(dir, 'gen_scenes.tg'), GEN_TG);
  const g = spawnSync(NATIVE, ['run', 'gen_scenes.tg'], { cwd: dir, encoding: 'utf8', timeout: 180000 });
  if (g.status !== 0) throw new Error(`writing the scenes: exit ${g.status ?? g.signal}: ${(g.stderr || g.error?.message || '').slice(0, 300)}`);
  if (!/mesh 500000 1000000/.test(g.stdout) || !/points 1000000/.test(g.stdout)) throw new Error(`scene generator printed ${g.stdout}`);
  const scenes = [
    { name: 'mesh_1m.tgvis', what: 'surface mesh, 1,000,000 triangles (500k vertices)' },
    { name: 'points_1m.tgvis', what: 'point cloud, 1,000,000 points' },
  ];
  const { ctx, page, errors } = await openStudio(base, { viewport: { width: 1280, height: 800 } });
  const out = [];
  try {
    // the Studio's own viewer instance (viewer/viewer.js, the module the page imported):
    // remembered when it shows a scene, and the time showScene takes
    await page.evaluate(async () => {
      const m = await import(new URL('viewer/viewer.js', document.baseURI).href);
      const proto = m.TgvisViewer.prototype;
      const show = proto.showScene;
      proto.showScene = function (...a) {
        window.__viewer = this;
        const t0 = performance.now();
        const r = show.apply(this, a);
        window.__showScene = { ms: performance.now() - t0, ok: r?.ok, error: r?.error, at: performance.now() };
        return r;
      };
    });
    for (const s of scenes) {
      const file = path.join(dir, s.name);
      await page.setInputFiles('#upload-input', file);
      await page.waitForSelector(`#file-list li[data-path="${s.name}"] .view`, { timeout: 60000 });
      const r = await page.evaluate(async ({ name, orbitMs }) => {
        window.__showScene = null;
        const t0 = performance.now();
        document.querySelector(`#file-list li[data-path="${name}"] .view`).click();
        await new Promise((ok, bad) => {
          const tick = () => (window.__showScene ? ok() : performance.now() - t0 > 120000 ? bad(new Error('not shown in 120 s')) : setTimeout(tick, 2));
          tick();
        });
        if (!window.__showScene.ok) throw new Error(`viewer: ${window.__showScene.error}`);
        const shown = window.__showScene.at - t0;
        const v = window.__viewer;
        const gl = v.renderer.getContext();
        const px = new Uint8Array(4);
        // the viewer draws in its requestAnimationFrame (asked for by showScene); ours runs
        // after it, then a one-pixel read waits for the GPU (SwiftShader) to finish the frame
        await new Promise((ok) => requestAnimationFrame(() => { gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px); ok(); }));
        const firstFrame = performance.now() - t0;
        await new Promise((ok) => setTimeout(ok, 400));   // past the viewer's rest timer
        // orbit: each animation frame turns the camera about the target (as a drag does:
        // OrbitControls' change event, so the viewer's moving-camera path, LOD included)
        let renders = 0;
        const render = v.renderNow;
        v.renderNow = function () { renders++; return render.call(this); };
        // frame time: between successive callbacks (performance.now() when each runs; the
        // first callback only starts the clock)
        const dts = [];
        let start = null;
        let last = null;
        await new Promise((ok) => {
          const step = () => {
            const now = performance.now();
            if (start === null) start = now; else dts.push(now - last);
            last = now;
            const t = v.controls.target;
            v.camera.position.sub(t).applyAxisAngle(v.camera.up, (2 * Math.PI) / 360).add(t);
            v.controls.update();
            if (now - start < orbitMs) requestAnimationFrame(step); else ok();
          };
          requestAnimationFrame(step);
        });
        // and the frames still queued: wait for the GPU, so frames / elapsed is what got drawn
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
        const elapsed = performance.now() - start;
        v.renderNow = render;
        await new Promise((ok) => setTimeout(ok, 400));
        // the viewer's own diagnostic: GPU-synchronised frames, full and while moving
        const full = v.measureFrameTime({ frames: 5, moving: false });
        const moving = v.measureFrameTime({ frames: 5, moving: true });
        return {
          shown, firstFrame, frames: dts.length, renders, elapsed, fps: (renders / elapsed) * 1000,
          frameMs: dts, fullFrameMs: v.fullFrameMs, syncedFull: full, syncedMoving: moving,
          canvas: [gl.drawingBufferWidth, gl.drawingBufferHeight], showSceneMs: window.__showScene.ms,
          bytes: window.studio.state.files.get(name).byteLength,
        };
      }, { name: s.name, orbitMs: ORBIT_S * 1000 });
      out.push({ ...s, ...r });
      log(`viewer ${s.name}: shown ${r.shown.toFixed(0)} ms, first frame ${r.firstFrame.toFixed(0)} ms, ${r.fps.toFixed(1)} fps (${r.renders} renders in ${(r.elapsed / 1000).toFixed(1)} s)`);
    }
    const renderer = await page.evaluate(() => {
      const gl = window.__viewer.renderer.getContext();
      const ext = gl.getExtension('WEBGL_debug_renderer_info');
      return ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
    });
    R.sections.viewer = { renderer, scenes: out, pageErrors: errors };
    for (const s of out) {
      const ft = stats(s.frameMs);
      const short = s.name.replace('.tgvis', '');
      addRow('viewer', `${short}: load (view click to shown / to first frame drawn)`, { median: s.firstFrame }, 'ms',
        `${(s.bytes / 1e6).toFixed(1)} MB .tgvis; parse + GPU buffers ${fmt(s.shown)} ms, then the first frame`);
      addRow('viewer', `${short}: orbit ${ORBIT_S} s in rAF, frames per second`, { median: s.fps }, 'fps',
        `${s.renders} frames drawn in ${fmt(s.elapsed / 1000, 1)} s (GPU finished), ${fmt(1000 / s.fps)} ms each on average; canvas ${s.canvas.join('x')}`);
      addRow('viewer', `${short}: orbit frame time (rAF callback interval)`, ft, 'ms',
        `GPU-synced: full frame ${fmt(s.syncedFull.medianMs)} ms, moving ${fmt(s.syncedMoving.medianMs)} ms${s.fullFrameMs > 50 ? ' (points: LOD sample while moving)' : ''}`);
    }
  } finally {
    await ctx.close();
  }
}

// ---------------------------------------------------------------- main
const started = new Date();
const loadStart = loadavg();
R.started = started.toISOString();
R.loadavgStart = loadStart;
R.machine = `${os.cpus().length} cores, ${os.cpus()[0]?.model ?? '?'}, ${(os.totalmem() / 2 ** 30).toFixed(0)} GB, Linux ${os.release()}`;
try { R.commit = spawnSync('git', ['-C', root, 'rev-parse', '--short', 'HEAD'], { encoding: 'utf8' }).stdout.trim(); } catch { /* no git */ }
try { R.webBuild = JSON.parse(fs.readFileSync(path.join(root, 'build/web/build-info.json'), 'utf8')).builtAt; } catch { /* older build */ }
let failed = 0;
try {
  scratch = KEEP ? (fs.mkdirSync(KEEP, { recursive: true }), path.resolve(KEEP)) : fs.mkdtempSync(path.join(os.tmpdir(), 'tglang-studio-bench-'));
  if (ONLY.includes('size')) measureSize();
  if (browserSections.length) {
    const base = await startServer();
    browser = await withTimeout(chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS, timeout: 60000 }), 90000, 'launching Chromium');
    R.browser = `Chromium ${browser.version()} headless (playwright-core), SwiftShader WebGL2`;
    log(`${R.browser}; Studio at ${base}; load ${loadStart}`);
    const sections = { load: measureColdLoad, stop: measureStop, ratio: measureRatio, viewer: measureViewer, kernels: measureKernels };
    for (const name of ['load', 'stop', 'ratio', 'viewer', 'kernels']) {
      if (!ONLY.includes(name)) continue;
      const t0 = Date.now();
      try {
        await withTimeout(sections[name](base, scratch), name === 'kernels' ? 2400000 : 600000, `section ${name}`);
      } catch (e) {
        failed++;
        R.errors[name] = e.message;
        log(`section ${name} FAILED: ${e.message}`);
        addRow(name, `${name}: FAILED`, {}, '', e.message.split('\n')[0].slice(0, 200));
      }
      log(`section ${name}: ${((Date.now() - t0) / 1000).toFixed(0)} s`);
    }
  }
} catch (e) {
  failed++;
  R.errors.setup = e.message;
  console.error(`bench/studio.mjs: ${e.message}`);
} finally {
  await cleanup();
  clearTimeout(watchdog);
}
R.loadavgEnd = loadavg();
R.seconds = (Date.now() - started) / 1000;

// ---------------------------------------------------------------- report
const TITLES = { size: '2. engine download size', load: '1. cold load (fresh context per run)', stop: '3. Stop latency', ratio: '4. wasm (Studio worker) / native', viewer: '5. viewer under SwiftShader', kernels: '6. geometry kernels, worker / native' };
const lines = [];
lines.push(`- Date: ${started.toISOString().replace('T', ' ').slice(0, 16)} UTC; ${R.seconds.toFixed(0)} s in all`);
lines.push(`- Machine: ${R.machine}`);
lines.push(`- Load average (1, 5, 15 min) at start: ${R.loadavgStart}; at the end: ${R.loadavgEnd}`);
if (R.browser) lines.push(`- Browser: ${R.browser}${R.sections.viewer ? ` (renderer "${R.sections.viewer.renderer}")` : ''}`);
lines.push(`- tgLang: ${R.commit ?? '?'}; build/web built ${R.webBuild ?? '?'}; ${RUNS} run(s) per measurement (median, min, max)`);
lines.push('');
lines.push('| section | measurement | median | min | max | unit | notes |');
lines.push('|---|---|---:|---:|---:|---|---|');
for (const name of ALL) {
  for (const r of rows.filter((x) => x.section === name)) {
    const one = r.s.min === undefined || r.s.n === 1;
    lines.push(`| ${TITLES[name]} | ${r.what} | ${fmt(r.s.median)} | ${one ? '' : fmt(r.s.min)} | ${one ? '' : fmt(r.s.max)} | ${r.unit} | ${r.note.replace(/\|/g, '\\|')} |`);
  }
}
const K = R.sections.kernels;
if (K) {
  lines.push('');
  lines.push(`Geometry kernels (bench/workloads, args \`${K.args.join(' ')}\`: ${K.warmMs} ms warm-up, then ${K.timedRuns} timed runs; ${K.reps} native processes (\`--threads 1\`) and ${K.reps} Studio Runs, alternating; medians of every time_ms line). Inputs: ${K.inputs.how}; ${K.uploadNote}.`);
  lines.push('');
  lines.push('| kernel | native ms | worker ms | worker / native | result native | result worker | agree | load (1 min) start -> end |');
  lines.push('|---|---:|---:|---:|---|---|---|---|');
  for (const k of K.kernels) {
    lines.push(`| ${k.name} | ${fmt(median(k.native))} | ${fmt(median(k.wasm))} | ${fmt(k.ratio, 2)} | ${k.nativeResult} | ${k.wasmResult} | ${k.agree ? 'yes' : k.stable ? 'NO' : 'NO (unstable)'} | ${k.loadStart.split(' ')[0]} -> ${k.loadEnd.split(' ')[0]} |`);
  }
}
const report = lines.join('\n') + '\n';
process.stdout.write(report);
if (OUT) {
  fs.mkdirSync(path.dirname(path.resolve(OUT)), { recursive: true });
  fs.writeFileSync(OUT, OUT.endsWith('.json') ? JSON.stringify({ ...R, rows }, null, 1) : report);
  log(`wrote ${OUT}`);
}
process.exit(failed ? 1 : 0);
