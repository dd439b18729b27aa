// Production build of tgLang Studio into build/web (static files, any server that sends
// COOP/COEP headers can serve it; scripts/serve.mjs is ours).
//
//   node scripts/build_web.mjs            (npm run build:web)
//
// Bundles (esbuild, ES modules with code splitting):
//   app.js              the page shell: toolbar, files, terminal, engine client (loads first)
//   monaco_editor.js    Monaco + the tgLang language, imported by app.js after first paint
//   editor.worker.js    Monaco's own worker
//   engine.worker.js    the tgLang engine's worker (wasm/engine.mjs bundled in; loads engine/tglang_engine.mjs)
//   viewer/viewer.js    the three.js viewer, only when web/viewer/viewer.js exists
// and copies index.html, the engine module (build/wasm/tglang_engine.{mjs,wasm})
// and the examples gallery (examples/*.tg and the data they load) as examples.json.
import { build } from 'esbuild';
import fs from 'node:fs';
import zlib from 'node:zlib';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const out = path.join(root, 'build/web');
const watch = process.argv.includes('--dev');

const engineFiles = ['build/wasm/tglang_engine.mjs', 'build/wasm/tglang_engine.wasm'];
for (const f of engineFiles) {
  if (!fs.existsSync(path.join(root, f))) {
    console.error(`build_web: ${f} is missing: build the engine first (scripts/build.sh --wasm, or scripts/start.sh)`);
    process.exit(1);
  }
}

fs.rmSync(out, { recursive: true, force: true });
fs.mkdirSync(path.join(out, 'engine'), { recursive: true });

const entryPoints = {
  app: 'web/src/app.js',
  monaco_editor: 'web/src/monaco_editor.js',
  'editor.worker': 'node_modules/monaco-editor/esm/vs/editor/editor.worker.js',
  'engine.worker': 'web/src/engine.worker.js',
};
const hasViewer = fs.existsSync(path.join(root, 'web/viewer/viewer.js'));
if (hasViewer) entryPoints['viewer/viewer'] = 'web/viewer/viewer.js';

const t0 = Date.now();
await build({
  absWorkingDir: root,
  entryPoints,
  outdir: out,
  bundle: true,
  format: 'esm',
  splitting: true,
  minify: !watch,
  sourcemap: watch ? 'inline' : false,
  target: ['chrome110', 'firefox115', 'safari16'],
  loader: { '.ttf': 'file' },
  chunkNames: 'chunks/[name]-[hash]',
  assetNames: 'assets/[name]-[hash]',
  logLevel: 'warning',
  legalComments: 'none',
  external: ['node:*'],   // engine.mjs imports these only under Node
});

// The engine's Emscripten module (wasm/engine.mjs itself is bundled into engine.worker.js,
// which passes this folder as moduleUrl).
for (const f of engineFiles) fs.copyFileSync(path.join(root, f), path.join(out, 'engine', path.basename(f)));
fs.copyFileSync(path.join(root, 'web/index.html'), path.join(out, 'index.html'));

// Examples gallery: every examples/NAME.tg (each is also a ctest test, example/NAME) with
// its first comment lines as the description and the data files it loads.
const examples = [];
const exDir = path.join(root, 'examples');
for (const name of fs.readdirSync(exDir).filter((f) => f.endsWith('.tg')).sort()) {
  const source = fs.readFileSync(path.join(exDir, name), 'utf8');
  // the file's leading comment block says what the example shows
  const lines = source.split('\n');
  const lead = lines.slice(0, Math.max(0, lines.findIndex((l) => !l.startsWith('//'))));
  const description = lead.map((l) => l.replace(/^\/\/\s?/, '')).join(' ');
  // string literals naming a file under examples/ (data/manga.stl), not module names (data/array)
  const data = [...source.matchAll(/"(data\/[^"]+)"/g)].map((m) => m[1])
    .filter((p, i, a) => a.indexOf(p) === i && fs.existsSync(path.join(exDir, p)) && fs.statSync(path.join(exDir, p)).isFile());
  const kinds = ['surfaceMesh', 'pointCloud', 'curveNetwork', 'plot'].filter((k) => new RegExp(`\\b${k}\\b`).test(source));
  examples.push({ name: name.replace(/\.tg$/, ''), file: name, description, kinds, source, data });
  for (const d of data) {
    fs.mkdirSync(path.join(out, 'examples', path.dirname(d)), { recursive: true });
    fs.copyFileSync(path.join(exDir, d), path.join(out, 'examples', d));
  }
}
fs.writeFileSync(path.join(out, 'examples.json'), JSON.stringify(examples));
fs.writeFileSync(path.join(out, 'build-info.json'), JSON.stringify({ hasViewer, builtAt: new Date().toISOString() }));
console.log(`build_web: build/web in ${Date.now() - t0} ms (${examples.length} examples, viewer: ${hasViewer ? 'web/viewer/viewer.js' : 'placeholder'})`);

// The load budget, in the order the page fetches things (gzip -9, what a compressing server
// sends): stage 1 makes the page usable, the engine loads in its worker in parallel,
// Monaco follows as stage 2.
const gz = (f) => zlib.gzipSync(fs.readFileSync(path.join(out, f)), { level: 9 }).length;
const chunksOf = (f) => [...fs.readFileSync(path.join(out, f), 'utf8').matchAll(/chunks\/chunk-[A-Z0-9]+\.js/g)].map((m) => m[0]);
const stages = {
  'page (index.html, app.js, app.css)': ['index.html', 'app.js', 'app.css', ...chunksOf('app.js')],
  'engine (worker, tglang_engine.mjs + .wasm)': ['engine.worker.js', 'engine/tglang_engine.mjs', 'engine/tglang_engine.wasm'],
  'editor (Monaco, its CSS and worker)': ['monaco_editor.js', 'monaco_editor.css', 'editor.worker.js',
    ...new Set([...chunksOf('monaco_editor.js'), ...chunksOf('editor.worker.js')].filter((c) => !chunksOf('app.js').includes(c)))],
};
if (hasViewer) stages['viewer (three.js)'] = ['viewer/viewer.js', ...chunksOf('viewer/viewer.js')];
const kB = (n) => `${(n / 1000).toFixed(1)} kB`;
const budget = {};
for (const [stage, files] of Object.entries(stages)) {
  const raw = files.reduce((a, f) => a + fs.statSync(path.join(out, f)).size, 0);
  const zipped = files.reduce((a, f) => a + gz(f), 0);
  budget[stage] = { raw, gzip: zipped };
  console.log(`  ${stage.padEnd(46)} ${kB(raw).padStart(10)} raw ${kB(zipped).padStart(10)} gzip`);
}
fs.writeFileSync(path.join(out, 'load-budget.json'), JSON.stringify(budget, null, 1));
