// The Studio's project helpers (web/src/project.js): share links, project zips, path and
// input-mesh checks. project.js uses fflate (npm); without node_modules the test is skipped.
import { test } from 'node:test';
import assert from 'node:assert/strict';

let project = null;
try { project = await import('../src/project.js'); } catch { /* fflate not installed */ }
const skip = !project && 'node_modules (fflate) not installed: npm ci';

test('share link round trip: text files, main, active, camera; binary files stay out', { skip }, () => {
  const files = new Map([['main.tg', 'import "lib.tg" as lib;\nprint(lib::f());\n'], ['lib.tg', 'func f() -> int { return 1; }\n'],
    ['data/m.stl', new Uint8Array([1, 2, 3])], ['notes/ü.txt', 'größe 🌍']]);
  const camera = { position: [1, 2, 3], target: [0, 0, 0], up: [0, 0, 1], fov: 45 };
  const fragment = project.shareFragment({ files, main: 'main.tg', active: 'lib.tg', camera });
  assert.match(fragment, /^share=[A-Za-z0-9_-]+$/);
  const back = project.parseShareFragment('#' + fragment);
  assert.deepEqual([...back.files.keys()].sort(), ['lib.tg', 'main.tg', 'notes/ü.txt']);
  assert.equal(back.files.get('notes/ü.txt'), 'größe 🌍');
  assert.equal(back.main, 'main.tg');
  assert.equal(back.active, 'lib.tg');
  assert.deepEqual(back.camera, camera);
});

test('damaged or foreign share links are refused with a message', { skip }, () => {
  assert.equal(project.parseShareFragment('#other=1'), null);
  assert.throws(() => project.parseShareFragment('#share=AAAA-not-a-project'), /damaged/);
  const foreign = project.shareFragment({ files: new Map([['a.tg', '']]) }).replace(/^share=/, '');
  assert.doesNotThrow(() => project.parseShareFragment('#share=' + foreign));
  assert.throws(() => project.parseShareFragment('#share=' + foreign.slice(0, -4)), /damaged/);
  const big = new Map([['big.tg', Array.from({ length: 200000 }, (_, i) => `print(${i * 7919 % 100003});`).join('\n')]]);
  assert.throws(() => project.shareFragment({ files: big }), /too large for a link/);
});

test('project zip round trip; garbage and unsafe names are refused', { skip }, () => {
  const files = new Map([['main.tg', 'print(1);\n'], ['data/m.stl', new Uint8Array([0, 255, 7])]]);
  const back = project.readProjectZip(project.projectZip(files));
  assert.equal(back.get('main.tg'), 'print(1);\n');
  assert.deepEqual([...back.get('data/m.stl')], [0, 255, 7]);
  assert.throws(() => project.readProjectZip(new TextEncoder().encode('hello, not a zip at all')), /not a zip/);
  assert.throws(() => project.readProjectZip(new Uint8Array([0x50, 0x4b, ...new Array(40).fill(1)])), /cannot be read/);
  for (const bad of ['../x.tg', 'a//b.tg', '', 'a/./b.tg', 'x\u0001.tg']) assert.throws(() => project.checkPath(bad), project.UserError, bad);
  assert.equal(project.checkPath('/lib/util.tg'), 'lib/util.tg');
});

test('input meshes: a quick look refuses what is obviously not that format', { skip }, () => {
  const stl = new Uint8Array(84 + 50);
  new DataView(stl.buffer).setUint32(80, 1, true);
  assert.equal(project.checkMeshFile('a.stl', stl), null);
  assert.equal(project.checkMeshFile('b.stl', new TextEncoder().encode('solid x\nendsolid x\n')), null);
  assert.match(project.checkMeshFile('c.stl', new Uint8Array(100)), /neither a binary STL/);
  assert.match(project.checkMeshFile('d.ply', new TextEncoder().encode('PK..')), /not a PLY/);
  assert.equal(project.checkMeshFile('e.off', new TextEncoder().encode('OFF\n3 1 0\n')), null);
  assert.match(project.checkMeshFile('f.obj', new Uint8Array([118, 32, 0, 0])), /not a text OBJ/);
  assert.match(project.checkMeshFile('g.exe', new Uint8Array([1])), /not an input mesh/);
  assert.match(project.checkMeshFile('h.xyz', new Uint8Array(0)), /empty/);
});

test('a rename rewrites the imports that name the file, relative to each importer; the moved file keeps its own', { skip }, () => {
  const files = new Map([
    ['main.tg', 'import "lib.tg" as lib;\nimport "math" as math;\n// import "lib.tg" as old;\nprint(lib::f());\n'],
    ['sub/use.tg', 'import "../lib.tg" as l;\n  import "other.tg" as o;\n'],
    ['sub/other.tg', 'func g() -> int { return 2; }\n'],
    ['lib.tg', 'import "sub/other.tg" as o;\nfunc f() -> int { return o::g(); }\n'],
    ['data/m.stl', new Uint8Array([1])],
  ]);
  // lib.tg -> tools/lib2.tg, as renameFile leaves the map (the new name holds the text)
  files.set('tools/lib2.tg', files.get('lib.tg'));
  files.delete('lib.tg');
  const updates = new Map(project.importUpdates(files, 'lib.tg', 'tools/lib2.tg').map((u) => [u.path, u]));
  assert.deepEqual([...updates.keys()].sort(), ['main.tg', 'sub/use.tg', 'tools/lib2.tg']);
  assert.equal(updates.get('main.tg').text, 'import "tools/lib2.tg" as lib;\nimport "math" as math;\n// import "lib.tg" as old;\nprint(lib::f());\n');
  assert.equal(updates.get('main.tg').lines, 1);
  assert.equal(updates.get('sub/use.tg').text, 'import "../tools/lib2.tg" as l;\n  import "other.tg" as o;\n');
  assert.equal(updates.get('tools/lib2.tg').text, 'import "../sub/other.tg" as o;\nfunc f() -> int { return o::g(); }\n');
  // nothing imports it: nothing to do
  assert.deepEqual(project.importUpdates(new Map([['a.tg', 'print(1);\n'], ['b.tg', '']]), 'c.tg', 'd.tg'), []);
});

test('run outputs are kept for the autosave up to the bound, in the order written; the rest are marked', { skip }, () => {
  const mb = (n) => new Uint8Array(n << 20);
  const outputs = [{ path: 'a.tgvis', size: 40 << 20, data: mb(40) }, { path: 'b.off', size: 30 << 20, data: mb(30) },
    { path: 'c.txt', size: 20 << 20, data: mb(20) }, { path: 'd.tgvis', size: 5, data: new Uint8Array(5) }];
  const kept = project.outputsToSave(outputs);
  assert.deepEqual(kept.map((o) => o.path), ['a.tgvis', 'c.txt', 'd.tgvis']);
  assert.ok(kept.reduce((n, o) => n + o.data.byteLength, 0) <= project.MAX_SAVED_OUTPUT_BYTES);
  assert.deepEqual(outputs.map((o) => o.kept), [true, false, true, true]);
  assert.equal(project.MAX_SAVED_OUTPUT_BYTES, 64 << 20);
});
