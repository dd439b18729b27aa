// node --test wasm/test/: the engine API (wasm/engine.mjs) on build/wasm/tglang_engine.*
// Every call and every error path of wasm/README.md; TGLANG_ENGINE_MODULE=URL tests
// another build of the module.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createEngine, EngineError } from '../engine.mjs';
import { parseTgvis } from '../../web/tgvis.js';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const moduleUrl = process.env.TGLANG_ENGINE_MODULE;
// One engine for most tests, as a worker keeps one: reuse across runs is part of the test.
const engine = await createEngine({ moduleUrl });

// Runs src as main.tg, collecting its output.
async function runSource(src, args = [], opts = {}) {
  engine.writeFile('main.tg', src);
  let stdout = '', stderr = '';
  const r = await engine.run('main.tg', args, {
    ...opts,
    onStdout: (s) => { stdout += s; opts.onStdout?.(s); },
    onStderr: (s) => { stderr += s; },
  });
  return { ...r, stdout, stderr };
}

// Starts src and asks it to stop after delayMs; resolves to the result and the latency
// from when the request was due (a timer, like a worker's Stop message, only runs between
// slices: the wait for the slice in progress is part of the latency).
async function stopAfter(eng, src, delayMs) {
  eng.writeFile('spin.tg', src);
  const running = eng.run('spin.tg', []);
  const due = performance.now() + delayMs;
  setTimeout(() => eng.stop(), delayMs);
  const r = await running;
  return { r, latencyMs: performance.now() - due };
}

test('files: write, read, list, remove', () => {
  engine.writeFile('notes/a.txt', 'héllo');
  engine.writeFile('notes/b.bin', new Uint8Array([0, 1, 255]));
  engine.writeFile('/project/notes/c.bin', new Uint8Array([7, 8]).buffer);
  assert.equal(engine.readFile('notes/a.txt', { encoding: 'utf8' }), 'héllo');
  assert.deepEqual([...engine.readFile('notes/b.bin')], [0, 1, 255]);
  assert.deepEqual(engine.listFiles('notes'), [
    { path: 'notes/a.txt', size: 6 }, { path: 'notes/b.bin', size: 3 }, { path: 'notes/c.bin', size: 2 }]);
  engine.removeFile('notes/b.bin');
  assert.deepEqual(engine.listFiles('notes').map((f) => f.path), ['notes/a.txt', 'notes/c.bin']);
});

test('files: errors name the call and the path', () => {
  assert.throws(() => engine.readFile('missing.tg'), (e) => e instanceof EngineError &&
    e.message === "readFile: 'missing.tg': no such file or folder");
  assert.throws(() => engine.removeFile('missing.tg'), /removeFile: 'missing.tg': no such file/);
  assert.throws(() => engine.listFiles('missing'), /listFiles: 'missing': no such file/);
  engine.writeFile('d/x.txt', 'x');
  assert.throws(() => engine.readFile('d'), /readFile: 'd' is a folder/);
  assert.throws(() => engine.writeFile('x.txt', 42), TypeError);
  assert.throws(() => engine.readFile('d/x.txt', { encoding: 'latin1' }), RangeError);
});

test('check: diagnostics exactly as `tglang check --json`', () => {
  engine.writeFile('ok.tg', 'int x = 1;\nprint(x);\n');
  assert.deepEqual(engine.check('ok.tg'), []);
  engine.writeFile('typo.tg', 'int x = "one";\n');
  assert.deepEqual(engine.check('typo.tg'), [{
    category: 'Type error', message: "cannot use string as int for 'x'",
    file: 'typo.tg', line: 1, column: 9, endLine: 1, endColumn: 13 }]);
  engine.writeFile('syntax.tg', 'print(1)\n');
  const [d] = engine.check('syntax.tg');
  assert.equal(d.category, 'Syntax error');
  assert.equal(`${d.file}:${d.line}:${d.column}`, 'syntax.tg:1:8');
  assert.deepEqual(engine.check('nothing.tg'), [{ category: 'IO error', message: "cannot read 'nothing.tg'",
    file: 'nothing.tg', line: 0, column: 0, endLine: 0, endColumn: 0 }]);
});

test('services: completion, hover, signature help and definition from the compiler', () => {
  engine.writeFile('lib/shapes.tg', 'func area(double w, double h) -> double {\n    return w * h;\n}\n');
  engine.writeFile('svc.tg', [
    'import "geometry/surface_mesh" as sm;',
    'import "lib/shapes.tg" as shapes;',
    'surfaceMesh m = sm::box(1.0, 2.0, 3.0);',
    'double a = shapes::area(2.0, 3.0);',
    'm.',  // incomplete: completion must still list the mesh's methods
  ].join('\n') + '\n');
  const items = engine.services('complete', 'svc.tg', 5, 3).items.map((i) => i.label);
  assert.ok(items.includes('vertexCount') && items.includes('edgeSplit'), items.join(' '));
  assert.deepEqual(engine.services('completion', 'svc.tg', 5, 3).items.map((i) => i.label), items);
  const hover = engine.services('hover', 'svc.tg', 4, 8).contents.map((c) => c.value).join('\n');
  assert.match(hover, /double a/);
  const sig = engine.services('signature', 'svc.tg', 4, 29);
  assert.match(sig.signatures[0].label, /area\(double w, double h\)/);
  assert.equal(sig.activeParameter, 1);
  const def = engine.services('definition', 'svc.tg', 4, 20).locations[0];
  assert.equal(def.file, 'lib/shapes.tg');
  assert.equal(def.range.startLineNumber, 1);
  // bad input: an empty answer or a clear error, never a crash
  assert.deepEqual(engine.services('hover', 'svc.tg', 0, 1), { contents: [] });
  assert.deepEqual(engine.services('complete', 'missing.tg', 1, 1), { items: [] });
  assert.throws(() => engine.services('rename', 'svc.tg', 1, 1), EngineError);
  assert.throws(() => engine.services('hover', 'svc.tg', 1.5, 1), EngineError);
});

// The native CLI, when built, is the reference for check's output.
const nativeCli = new URL('../../build/native/tglang', import.meta.url).pathname;
test('check: the same JSON as the native `tglang check --json`', { skip: !existsSync(nativeCli) && 'build/native/tglang not built' }, () => {
  const files = {
    'a.tg': 'import "b.tg" as b;\nint x = b::f();\nstring s = x;\nprint(y);\n',
    'b.tg': 'func f() -> int { return 1 }\n',
    'c.tg': 'print("fine");\n',
  };
  const dir = mkdtempSync(join(tmpdir(), 'tg-engine-'));
  try {
    for (const [name, text] of Object.entries(files)) {
      writeFileSync(join(dir, name), text);
      engine.writeFile(`cmp/${name}`, text);
    }
    for (const name of Object.keys(files)) {
      let native;
      try {
        native = execFileSync(nativeCli, ['check', '--json', name], { cwd: dir, encoding: 'utf8' });
      } catch (e) {
        native = e.stdout;  // exit 2 with diagnostics
      }
      const expected = JSON.parse(native).map((d) => ({ ...d, file: d.file && `cmp/${d.file}` }));
      assert.deepEqual(engine.check(`cmp/${name}`), expected, name);
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('check and run: imports between project files', async () => {
  engine.writeFile('geo/lib.tg', 'func twice(int x) -> int { return 2 * x; }\nfunc broken() -> int { return "s"; }\n');
  engine.writeFile('geo/main.tg', 'import "lib.tg" as lib;\nprint(lib::twice(21));\n');
  const ds = engine.check('geo/main.tg');
  assert.equal(ds.length, 1);
  assert.equal(ds[0].file, 'geo/lib.tg');  // the error is in the imported file
  assert.equal(ds[0].line, 2);
  engine.writeFile('geo/lib.tg', 'func twice(int x) -> int { return 2 * x; }\n');
  assert.deepEqual(engine.check('geo/main.tg'), []);
  let out = '';
  const r = await engine.run('geo/main.tg', [], { onStdout: (s) => { out += s; } });
  assert.equal(r.exitCode, 0);
  assert.equal(out, '42\n');
  engine.writeFile('geo/lonely.tg', 'import "gone.tg" as g;\n');
  assert.equal(engine.check('geo/lonely.tg')[0].category, 'Import error');
});

test('run: args, exit code from main, result fields', async () => {
  const r = await runSource('func main(collection args) -> int {\n  print(args);\n  return 7;\n}\n', ['a', 'b c']);
  assert.equal(r.stdout, '["main.tg", "a", "b c"]\n');
  assert.equal(r.exitCode, 7);
  assert.equal(r.error, null);
  assert.equal(r.stopped, false);
  assert.ok(r.elapsedMs >= 0 && r.memoryBytes > 0 && r.heapBytes >= r.memoryBytes);
  engine.writeFile('sub/here.tg', 'print(args0());\nfunc args0() -> string { return "in sub"; }\n');
  let out = '';
  assert.equal((await engine.run('here.tg', [], { cwd: 'sub', onStdout: (s) => { out += s; } })).exitCode, 0);
  assert.equal(out, 'in sub\n');
  await assert.rejects(engine.run('here.tg', [], { cwd: 'nowhere' }), /run: 'nowhere': no such file or folder/);
  await assert.rejects(engine.run('here.tg', [], { cwd: 'sub/here.tg' }), /is not a folder/);
  const bad = await runSource('func main() -> int { return 300; }\n');
  assert.equal(bad.exitCode, 1);
  assert.match(bad.stderr, /main returned 300, but an exit code must be in 0\.\.255/);
});

test('run: a compile error is exit code 2 with diagnostics and the CLI text', async () => {
  const r = await runSource('int x = 1;\nx = "no";\n');
  assert.equal(r.exitCode, 2);
  assert.equal(r.diagnostics.length, 1);
  assert.equal(r.diagnostics[0].category, 'Type error');
  assert.match(r.stderr, /^main\.tg:2:5: Type error/);
  const missing = await engine.run('absent.tg');
  assert.equal(missing.exitCode, 2);
  assert.equal(missing.diagnostics[0].category, 'IO error');
});

test('run: output streams slice by slice, with progress', async () => {
  const seenAt = [];  // progress reports so far when each chunk of output arrived
  const progress = [];
  const r = await runSource(
    'print("first");\nint s = 0;\nfor i from 0 to 20000000 { s = s + i % 7; }\nprint("last", s > 0);\n', [],
    { sliceMs: 5, onStdout: (s) => seenAt.push([s, progress.length]), onProgress: (p) => progress.push(p) });
  assert.equal(r.exitCode, 0);
  assert.equal(r.stdout, 'first\nlast true\n');
  assert.ok(progress.length >= 3, `several slices (${progress.length})`);
  assert.equal(seenAt[0][0], 'first\n');
  assert.ok(seenAt[0][1] < seenAt.at(-1)[1], 'the first line came before the program ended');
  for (const p of progress) assert.ok(p.elapsedMs >= 0 && p.memoryBytes > 0 && p.heapBytes > 0 && p.ticks >= 0);
  assert.ok(progress.at(-1).ticks > progress[0].ticks, 'ticks grow');
  assert.equal(r.ticks, progress.at(-1).ticks);
});

test('run: a fixed sliceBudget and its validation', async () => {
  let slices = 0;
  const r = await runSource('int s = 0;\nfor i from 0 to 1000000 { s = s + 1; }\nprint(s);\n', [],
    { sliceBudget: 1 << 16, onProgress: () => { slices++; } });
  assert.equal(r.stdout, '1000000\n');
  assert.ok(slices >= 10, `1M ticks in 64k-tick slices (${slices})`);
  await assert.rejects(engine.run('main.tg', [], { sliceBudget: 0 }), RangeError);
  await assert.rejects(engine.run('main.tg', [], { sliceMs: -1 }), RangeError);
  assert.equal((await runSource('print("unaffected");\n')).stdout, 'unaffected\n');
});

test('run: a runtime error comes back with file:line:col, the engine stays usable', async () => {
  const r = await runSource('print("before");\ncollection c = [1, 2];\nprint(c[5]);\n');
  assert.equal(r.exitCode, 1);
  assert.equal(r.stdout, 'before\n');
  assert.equal(r.error.category, 'tgBoundsError');
  assert.equal(`${r.error.file}:${r.error.line}`, 'main.tg:3');
  assert.ok(r.error.column > 0);
  assert.ok(r.stderr.startsWith(`main.tg:3:${r.error.column}: tgBoundsError: `), r.stderr);
  assert.equal(r.error.text, r.stderr);
  const again = await runSource('print(1 + 1);\n');
  assert.equal(again.stdout, '2\n');
});

test('run: stack overflow is the runtime error, the engine stays usable', async () => {
  const r = await runSource('func down(int n) -> int {\n  return down(n - 1) - 1;\n}\nprint(down(0));\n');
  assert.equal(r.exitCode, 1);
  assert.equal(r.error.category, 'tgRuntimeError');
  assert.match(r.error.message, /^stack overflow/);
  assert.equal(`${r.error.file}:${r.error.line}`, 'main.tg:2');
  assert.equal((await runSource('print("fine");\n')).stdout, 'fine\n');
  // through a native that calls back (each level nests the VM on V8's own stack, ~1 MB)
  const viaNative = await runSource([
    'import "parallel" as par;',
    'func deeper(int x) -> int {',
    '  collection next = [[x + 1]];',
    '  collection r = par::map("deeper", next);',
    '  return r[0];',
    '}',
    'print(deeper(0));', ''].join('\n'));
  assert.equal(viaNative.exitCode, 1);
  assert.match(viaNative.error.message, /^stack overflow/);
  assert.equal(`${viaNative.error.file}:${viaNative.error.line}`, 'main.tg:4');
  assert.equal((await runSource('print("still fine");\n')).stdout, 'still fine\n');
});

test('deep nesting: printing past the engine\'s limit is the runtime error, not a failed instance', async () => {
  const nested = (n) => `collection p;\nfor i from 0 to ${n} { collection d; d.append(p); p = d; }\n`;
  const under = await runSource(nested(3990) + 'print(p);\n');
  assert.equal(under.exitCode, 0, under.stderr);
  assert.ok(under.stdout.startsWith('[[[[') && under.stdout.endsWith(']]]]\n'));
  const over = await runSource(nested(20000) + 'print(p);\n');
  assert.equal(over.exitCode, 1);
  assert.equal(over.error.message, 'nesting too deep to print (more than 4000 levels)');
  assert.equal(`${over.error.file}:${over.error.line}`, 'main.tg:3');
  const key = await runSource(nested(20000) + 'func cached depth(collection c) -> int { return 1; }\nprint(depth(p));\n');
  assert.equal(key.error.message, "nesting too deep for a cached function's argument (more than 4000 levels)");
  assert.equal((await runSource('print("still here");\n')).stdout, 'still here\n');
});

test('stop: `while true {}` ends within 200 ms and the next run works', async () => {
  const { r, latencyMs } = await stopAfter(engine, 'int i = 0;\nwhile true {\n  i = i + 1;\n}\n', 150);
  console.log(`# stop latency: ${latencyMs.toFixed(1)} ms`);
  assert.ok(latencyMs < 200, `stopped after ${latencyMs} ms`);
  assert.equal(r.stopped, true);
  assert.equal(r.exitCode, 1);
  assert.equal(r.error.category, 'tgInterrupt');
  assert.equal(`${r.error.file}:${r.error.line}`, 'spin.tg:2', 'reported at the loop');
  const empty = await stopAfter(engine, 'while true {}\n', 50);
  assert.ok(empty.latencyMs < 200 && empty.r.stopped);
  assert.equal((await runSource('print("after stop");\n')).stdout, 'after stop\n');
});

test('stop: a shared Int32Array flag', async () => {
  const flag = new Int32Array(new SharedArrayBuffer(4));
  Atomics.store(flag, 0, 1);  // run() clears it when it starts
  engine.writeFile('spin.tg', 'while true {}\n');
  const running = engine.run('spin.tg', [], { interruptFlag: flag });
  setTimeout(() => Atomics.store(flag, 0, 1), 50);
  const r = await running;
  assert.equal(r.stopped, true);
  assert.ok(r.elapsedMs > 40, 'ran until the flag was set');
  await assert.rejects(engine.run('spin.tg', [], { interruptFlag: [0] }), TypeError);
});

test('one run at a time', async () => {
  engine.writeFile('spin.tg', 'while true {}\n');
  const first = engine.run('spin.tg');
  await assert.rejects(engine.run('spin.tg'), /busy with a run/);
  engine.stop();
  assert.equal((await first).stopped, true);
});

test('out of memory under the heap cap, then the engine runs again', async () => {
  const small = await createEngine({ moduleUrl, maxMemoryMB: 128 });
  small.writeFile('oom.tg', [
    'import "data/array" as arrays;',
    'try {',
    '  array<double,1> big = arrays::zeros("double", [100000000]);',
    '} catch tgRuntimeError as e { print("caught:", e.message()); }',
    'string s = "x";',
    'for i from 0 to 40 { s = s + s; }',
    ''].join('\n'));
  let out = '';
  const r = await small.run('oom.tg', [], { onStdout: (s) => { out += s; } });
  assert.match(out, /^caught: out of memory/);
  assert.equal(r.exitCode, 1);
  assert.equal(r.error.category, 'tgRuntimeError');
  assert.match(r.error.message, /^out of memory/);
  assert.equal(`${r.error.file}:${r.error.line}`, 'oom.tg:6');
  assert.ok(r.heapBytes <= 128 << 20);
  small.writeFile('ok.tg', 'import "data/array" as arrays;\nprint(arrays::zeros("double", [1000000]).size());\n');
  out = '';
  assert.equal((await small.run('ok.tg', [], { onStdout: (s) => { out += s; } })).exitCode, 0);
  assert.equal(out, '1000000\n');
  await assert.rejects(createEngine({ moduleUrl, maxMemoryMB: 4096 }), RangeError);
});

test('geometry: a generated mesh saved to the project and read back', async () => {
  const r = await runSource([
    'import "geometry/surface_mesh" as sm;',
    'surfaceMesh m = sm::icosphere(1.0, 1);',
    'print(m.vertexCount(), m.faceCount());',
    'print(m.save("sphere.off"));', ''].join('\n'));
  assert.equal(r.exitCode, 0, r.stderr);
  assert.equal(r.stdout, '42 80\ntrue\n');
  const off = engine.readFile('sphere.off', { encoding: 'utf8' }).split('\n');
  assert.equal(off[0], 'OFF');
  assert.equal(off[1].split(/\s+/).slice(0, 2).join(' '), '42 80');
});

test('plot: a .tgvis scene written by a program parses with web/tgvis.js', async () => {
  engine.writeFile('scenes/README', 'scenes the programs save');  // programs make no folders
  const r = await runSource([
    'import "geometry/surface_mesh" as sm;',
    'surfaceMesh m = sm::icosphere(1.0, 2);',
    'plot p("engine scene");',
    'p.addMesh("sphere", m);',
    'p.addScalar("sphere", "area", "face", m.faceAreas());',
    'print(p.save("scenes/sphere.tgvis"));', ''].join('\n'));
  assert.equal(r.stdout, 'true\n', r.stderr);
  assert.ok(engine.listFiles().some((f) => f.path === 'scenes/sphere.tgvis' && f.size > 0));
  const bytes = engine.readFile('scenes/sphere.tgvis');
  const scene = parseTgvis(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
  assert.equal(scene.title, 'engine scene');
  assert.equal(scene.structures.length, 1);
  const [mesh] = scene.structures;
  assert.equal(mesh.kind, 'surfaceMesh');
  assert.equal(mesh.vertexCount, 162);
  assert.equal(mesh.faceCount, 320);
  assert.equal(mesh.quantities[0].name, 'area');
});

test('repl: inputs share state; :help, :modules, :types as in `tglang repl`', async () => {
  const repl = engine.repl();
  repl.reset();
  assert.deepEqual(await repl.eval('int a = 5;'), { ok: true, stdout: '', stderr: '', stopped: false });
  assert.equal((await repl.eval('a * 2')).stdout, '10\n');
  assert.equal((await repl.eval('func sq(int x) -> int { return x * x; }')).ok, true);
  assert.equal((await repl.eval('sq(a)')).stdout, '25\n');
  assert.match((await repl.eval(':help')).stdout, /:modules {3}library modules/);
  assert.match((await repl.eval(':modules')).stdout, /module "geometry\/surface_mesh"/);
  assert.match((await repl.eval(':types')).stdout, /^built-in: int double/);
  assert.equal((await repl.eval(':q')).stdout, 'unknown command :q (try :help)\n');
  assert.equal(repl.isComplete('func f() {'), false);
  assert.equal(repl.isComplete('func f() { }'), true);
});

test('repl: errors and stops leave the session usable', async () => {
  const repl = engine.repl();
  repl.reset();
  await repl.eval('int n = 3;');
  const syntax = await repl.eval('n +');
  assert.equal(syntax.ok, false);
  assert.match(syntax.stderr, /^Syntax error at line 1/);
  const runtime = await repl.eval('[1][4]');
  assert.equal(runtime.ok, false);
  assert.match(runtime.stderr, /^<repl>:1:\d+: tgBoundsError/);
  const spinning = repl.eval('while true { n = n + 1; }');
  setTimeout(() => repl.stop(), 50);
  const stopped = await spinning;
  assert.equal(stopped.stopped, true);
  assert.match(stopped.stderr, /tgInterrupt: interrupted/);
  assert.equal((await repl.eval('n > 3')).stdout, 'true\n');
  repl.reset();
  assert.match((await repl.eval('n')).stderr, /Name error/);
});
