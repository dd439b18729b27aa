// web/tgvis.js against files the C++ writer wrote (TGVIS_FIXTURES=DIR, written by the
// tgvis_fixtures target; ctest web/node sets it), and against malformed files built here.
//   node --test web/test/                      (fixture tests skipped without TGVIS_FIXTURES)
//   TGVIS_FIXTURES=build/native/tgvis-fixtures node --test web/test/
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseTgvis, TgvisError, TGVIS_MAJOR } from '../tgvis.js';

const DTYPE_NAMES = new Map([
  [Float64Array, 'f64'], [Float32Array, 'f32'], [Int32Array, 'i32'], [Uint32Array, 'u32'],
  [Int16Array, 'i16'], [Uint16Array, 'u16'], [Int8Array, 'i8'], [Uint8Array, 'u8'],
]);

// Typed arrays as {dtype, data} with NaN as null: the form of the *.expected.json files.
function normalise(v) {
  if (ArrayBuffer.isView(v)) {
    return { dtype: DTYPE_NAMES.get(v.constructor), data: Array.from(v, (x) => (Number.isNaN(x) ? null : x)) };
  }
  if (Array.isArray(v)) return v.map(normalise);
  if (v !== null && typeof v === 'object') {
    return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, normalise(x)]));
  }
  return v;
}

function typedArrays(v, out = []) {
  if (ArrayBuffer.isView(v)) out.push(v);
  else if (v !== null && typeof v === 'object') Object.values(v).forEach((x) => typedArrays(x, out));
  return out;
}

// An exact ArrayBuffer holding a file (a Node Buffer may be a slice of a shared pool).
function fileArrayBuffer(path) {
  const b = readFileSync(path);
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
}

// ---------------------------------------------------------------- C++-written fixtures
const FIXTURES = process.env.TGVIS_FIXTURES;

describe('files written by the C++ writer', {
  skip: FIXTURES ? false : 'TGVIS_FIXTURES is not set (build the tgvis_fixtures target and run it, or use ctest -R web/)',
}, () => {
  const list = FIXTURES ? join(FIXTURES, 'fixtures.json') : null;
  test('the fixture list exists', () => {
    assert.ok(existsSync(list), `${list} missing: run tgvis_fixtures ${FIXTURES}`);
  });
  const names = list && existsSync(list) ? JSON.parse(readFileSync(list, 'utf8')) : [];
  for (const name of names) {
    test(`${name}.tgvis: every structure and quantity as the writer wrote it`, () => {
      const ab = fileArrayBuffer(join(FIXTURES, `${name}.tgvis`));
      const expected = JSON.parse(readFileSync(join(FIXTURES, `${name}.expected.json`), 'utf8'));
      const scene = parseTgvis(ab);
      const got = normalise(scene);
      // Structure by structure first, for a readable failure.
      assert.equal(got.structures.length, expected.structures.length);
      got.structures.forEach((s, i) => assert.deepStrictEqual(s, expected.structures[i], `structure ${i} (${s.name})`));
      assert.deepStrictEqual(got, expected);
    });
    test(`${name}.tgvis: arrays are views into the file, not copies`, () => {
      const ab = fileArrayBuffer(join(FIXTURES, `${name}.tgvis`));
      for (const a of typedArrays(parseTgvis(ab))) {
        assert.equal(a.buffer, ab);
        assert.equal(a.byteOffset % 16, 0, 'every buffer is 16-byte aligned in the file');
      }
    });
    test(`${name}.tgvis: a Node Buffer (any byteOffset) reads the same`, () => {
      const path = join(FIXTURES, `${name}.tgvis`);
      const buf = readFileSync(path);
      const shifted = Buffer.alloc(buf.length + 3);
      buf.copy(shifted, 3);
      const expected = normalise(parseTgvis(fileArrayBuffer(path)));
      assert.deepStrictEqual(normalise(parseTgvis(buf)), expected);
      assert.deepStrictEqual(normalise(parseTgvis(shifted.subarray(3))), expected);
    });
  }
  if (names.includes('full')) {
    test('full.tgvis: f64 keeps what the program computed; colours are f32', () => {
      const s = parseTgvis(fileArrayBuffer(join(FIXTURES, 'full.tgvis')));
      const tet = s.structures[0];
      assert.ok(tet.vertices instanceof Float64Array);
      assert.equal(tet.vertices[0], 0.1);
      assert.equal(tet.vertices[3], 1 / 3);
      assert.equal(tet.vertices[9], 9007199254740994);
      assert.ok(tet.faces.indices instanceof Uint32Array);
      const tint = tet.quantities.find((q) => q.name === 'tint');
      assert.ok(tint.values instanceof Float32Array);
      assert.equal(tint.values[9], Math.fround(0.1));
      assert.equal(s.title, 'Every structure ∂Ω "quoted"');
      assert.deepEqual(s.structures.map((x) => x.kind),
        ['surfaceMesh', 'surfaceMesh', 'pointCloud', 'curveNetwork', 'heatmap', 'heatmap', 'surfaceMesh']);
    });
  }
});

// ---------------------------------------------------------------- files built here
const enc = new TextEncoder();

// A .tgvis file from a manifest (object or text) and a binary section; pad: as the writer does.
function makeFile(manifest, bin = new Uint8Array(0), { major = 1, minor = 0, pad = true } = {}) {
  let text = typeof manifest === 'string' ? manifest : JSON.stringify(manifest);
  if (pad) while ((24 + enc.encode(text).length) % 16 !== 0) text += ' ';
  const json = enc.encode(text);
  const out = new Uint8Array(24 + json.length + bin.length);
  const dv = new DataView(out.buffer);
  out.set(enc.encode('TGVS'), 0);
  dv.setUint16(4, major, true);
  dv.setUint16(6, minor, true);
  dv.setBigUint64(8, BigInt(json.length), true);
  dv.setBigUint64(16, BigInt(bin.length), true);
  out.set(json, 24);
  out.set(bin, 24 + json.length);
  return out.buffer;
}

// Buffers laid out 16-byte aligned: [{dtype, shape, data: TypedArray}] -> {buffers, bin}.
function layout(arrays) {
  const buffers = [];
  const parts = [];
  let offset = 0;
  for (const a of arrays) {
    const bytes = new Uint8Array(a.data.buffer, a.data.byteOffset, a.data.byteLength);
    buffers.push({ dtype: a.dtype, shape: a.shape, offset, length: bytes.length });
    parts.push({ offset, bytes });
    offset += Math.ceil(bytes.length / 16) * 16;
  }
  const bin = new Uint8Array(offset);
  for (const p of parts) bin.set(p.bytes, p.offset);
  return { buffers, bin };
}

// A small valid scene: one of each structure kind, one quantity of each kind.
function baseScene() {
  const { buffers, bin } = layout([
    { dtype: 'f64', shape: [4, 3], data: new Float64Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]) },  // 0 vertices
    { dtype: 'u32', shape: [2, 3], data: new Uint32Array([0, 1, 2, 0, 2, 3]) },                      // 1 triangles
    { dtype: 'f64', shape: [4], data: new Float64Array([1, 2, 3, NaN]) },                           // 2 vertex scalar
    { dtype: 'f32', shape: [2, 3], data: new Float32Array([1, 0, 0, 0, 1, 0]) },                     // 3 face colours
    { dtype: 'f64', shape: [3, 3], data: new Float64Array([0, 0, 0, 1, 1, 1, 2, 2, 2]) },            // 4 points / nodes
    { dtype: 'f64', shape: [3, 3], data: new Float64Array([0, 0, 1, 0, 1, 0, 1, 0, 0]) },            // 5 point vectors
    { dtype: 'u32', shape: [2, 2], data: new Uint32Array([0, 1, 1, 2]) },                            // 6 edges
    { dtype: 'f64', shape: [2, 3], data: new Float64Array([1, 2, 3, 4, 5, 6]) },                     // 7 heatmap
    { dtype: 'u32', shape: [2], data: new Uint32Array([0, 4]) },                                     // 8 polygon offsets
    { dtype: 'u32', shape: [4], data: new Uint32Array([0, 1, 2, 3]) },                               // 9 polygon indices
  ]);
  const manifest = {
    title: 'base',
    camera: { position: [1, 2, 3], target: [0, 0, 0] },
    buffers,
    structures: [
      { kind: 'surfaceMesh', name: 'mesh', options: { color: [1, 0, 0], shading: 'flat' }, vertices: 0,
        faces: { kind: 'triangles', indices: 1 },
        quantities: [
          { kind: 'scalar', name: 'h', on: 'vertex', values: 2, enabled: true, range: [0, 3] },
          { kind: 'color', name: 'c', on: 'face', values: 3 },
        ] },
      { kind: 'surfaceMesh', name: 'quad', vertices: 0, faces: { kind: 'polygons', offsets: 8, indices: 9 } },
      { kind: 'pointCloud', name: 'pts', options: { radius: 0.1 }, points: 4,
        quantities: [{ kind: 'vector', name: 'v', on: 'point', values: 5, lengthScale: 2 }] },
      { kind: 'curveNetwork', name: 'curve', nodes: 4, edges: 6 },
      { kind: 'heatmap', name: 'heat', values: 7, extent: { origin: [0, 0], size: [3, 2] } },
    ],
  };
  return { manifest, bin };
}

const clone = (x) => JSON.parse(JSON.stringify(x));

function expectBad(ab, fragment) {
  assert.throws(() => parseTgvis(ab), (e) => {
    assert.ok(e instanceof TgvisError, `expected a TgvisError, got ${e}`);
    assert.ok(e.message.includes(fragment), `message "${e.message}" does not contain "${fragment}"`);
    return true;
  });
}

function edited(edit, opts) {
  const { manifest, bin } = baseScene();
  const m = clone(manifest);
  edit(m, bin);
  return makeFile(m, bin, opts);
}

describe('a file built by hand', () => {
  test('reads with defaults filled in', () => {
    const { manifest, bin } = baseScene();
    const ab = makeFile(manifest, bin);
    const s = parseTgvis(ab);
    assert.deepEqual(s.version, { major: TGVIS_MAJOR, minor: 0 });
    assert.equal(s.title, 'base');
    assert.deepEqual(s.camera, { position: [1, 2, 3], target: [0, 0, 0], up: [0, 0, 1], fov: 45 });
    assert.deepEqual(s.warnings, []);
    const [mesh, quad, pts, curve, heat] = s.structures;
    assert.deepEqual(mesh.options, { visible: true, color: [1, 0, 0], shading: 'flat', edges: false, edgeColor: null, radius: null });
    assert.equal(mesh.vertexCount, 4);
    assert.equal(mesh.faceCount, 2);
    assert.deepEqual(Array.from(mesh.faces.indices), [0, 1, 2, 0, 2, 3]);
    assert.deepEqual(mesh.quantities[0].range, [0, 3]);
    assert.equal(mesh.quantities[0].colormap, 'viridis');
    assert.ok(Number.isNaN(mesh.quantities[0].values[3]));
    assert.ok(mesh.quantities[1].values instanceof Float32Array);
    assert.equal(quad.faces.kind, 'polygons');
    assert.equal(quad.faceCount, 1);
    assert.equal(pts.options.radius, 0.1);
    assert.equal(pts.quantities[0].lengthScale, 2);
    assert.equal(curve.edgeCount, 2);
    assert.deepEqual([heat.ny, heat.nx], [2, 3]);
    assert.deepEqual(heat.plane, { origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0] });
    assert.equal(heat.colormap, 'viridis');
    for (const a of typedArrays(s)) assert.equal(a.buffer, ab);
  });

  test('a later minor version, unknown keys and unknown kinds are accepted', () => {
    const ab = edited((m) => {
      m.future = { deep: [1, 2] };
      m.buffers[0].compression = 'none';
      m.structures[0].options.opacity = 0.3;
      m.structures[0].options.shading = 'toon';
      m.structures[0].quantities.push({ kind: 'tensor', name: 't', on: 'vertex', values: 0 });
      m.structures[0].quantities.push({ kind: 'scalar', name: 'k', on: 'corner', values: 2 });
      m.structures.push({ kind: 'volume', name: 'vol' });
    }, { minor: 9 });
    const s = parseTgvis(ab);
    assert.equal(s.version.minor, 9);
    assert.equal(s.structures.length, 5);
    assert.equal(s.structures[0].quantities.length, 2);
    assert.equal(s.structures[0].options.shading, 'smooth');
    assert.equal(s.warnings.length, 3);
    assert.match(s.warnings[0], /unknown kind 'tensor' skipped/);
    assert.match(s.warnings[1], /on 'corner' is not known for a surfaceMesh/);
    assert.match(s.warnings[2], /structure 5: unknown kind 'volume' skipped/);
  });

  test('f32 positions are accepted (as a Float32Array)', () => {
    const { buffers, bin } = layout([{ dtype: 'f32', shape: [2, 3], data: new Float32Array([0.5, 1, 2, 3, 4, 5]) }]);
    const s = parseTgvis(makeFile({ buffers, structures: [{ kind: 'pointCloud', name: 'p', points: 0 }] }, bin));
    assert.ok(s.structures[0].points instanceof Float32Array);
    assert.deepEqual(Array.from(s.structures[0].points), [0.5, 1, 2, 3, 4, 5]);
    assert.equal(s.title, '');
    assert.equal(s.camera, null);
    assert.deepEqual(s.structures[0].quantities, []);
  });

  test('an empty scene', () => {
    const s = parseTgvis(makeFile({ buffers: [], structures: [] }));
    assert.deepEqual(s.structures, []);
  });
});

describe('malformed files are rejected with a message that says what is wrong', () => {
  const good = () => { const { manifest, bin } = baseScene(); return makeFile(manifest, bin); };

  test('container', () => {
    expectBad(new ArrayBuffer(0), 'truncated: 0 bytes');
    const bad = new Uint8Array(good().slice(0));
    bad[0] = 0x47;
    expectBad(bad.buffer, 'bad magic');
    expectBad(edited(() => {}, { major: 2 }), 'unknown major version 2.0');
    expectBad(edited(() => {}, { major: 0 }), 'unknown major version 0');
    const g = new Uint8Array(good());
    const longer = new Uint8Array(g.length + 5);
    longer.set(g);
    expectBad(longer.buffer, '5 bytes after the end of the binary section');
    for (let n = 0; n < g.length; n++) {
      assert.throws(() => parseTgvis(g.slice(0, n).buffer), (e) => e instanceof TgvisError && /truncated/.test(e.message),
        `truncation to ${n} bytes`);
    }
    const huge = new Uint8Array(good());
    new DataView(huge.buffer).setBigUint64(8, 0xffffffffffffffffn, true);
    expectBad(huge.buffer, 'truncated: the manifest is 18446744073709551615 bytes');
    const { manifest, bin } = baseScene();
    let text = JSON.stringify(manifest);
    while ((24 + text.length) % 16 !== 4) text += ' ';
    expectBad(makeFile(text, bin, { pad: false }), 'not a multiple of 16');
    assert.throws(() => parseTgvis('TGVS'), TypeError);
  });

  test('manifest', () => {
    expectBad(makeFile('{"buffers": [}'), 'manifest is not valid JSON');
    expectBad(makeFile('[1,2]'), 'top level must be a JSON object');
    expectBad(makeFile('['.repeat(100) + ']'.repeat(100)), 'nested deeper than 64');
    const invalidUtf8 = new Uint8Array(makeFile('{"title":"xx","buffers":[],"structures":[]}'));
    invalidUtf8[24 + 10] = 0xff;
    expectBad(invalidUtf8.buffer, 'not valid UTF-8');
    expectBad(makeFile({ structures: [] }), 'manifest: missing "buffers"');
    expectBad(makeFile({ buffers: [], structures: {} }), 'structures must be an array');
    expectBad(makeFile({ title: 3, buffers: [], structures: [] }), 'title must be a string');
    assert.equal(parseTgvis(makeFile({ title: '['.repeat(100), buffers: [], structures: [] })).title, '['.repeat(100));
  });

  const cases = [
    ['offset out of range', (m, bin) => { m.buffers[0].offset = bin.length; }, 'buffer 0: bytes'],
    ['far out of range', (m) => { m.buffers[0].offset = 2 ** 52; }, 'out of range'],
    ['unaligned offset', (m) => { m.buffers[0].offset = 8; }, 'offset 8 is not a multiple of 16'],
    ['length', (m) => { m.buffers[0].length = 95; }, 'length 95 does not match shape [4,3] of f64'],
    ['shape overflow', (m) => { m.buffers[0].shape = [2 ** 32, 2 ** 32]; }, 'too many elements'],
    ['negative', (m) => { m.buffers[0].offset = -16; }, 'offset must be an integer'],
    ['fraction', (m) => { m.buffers[0].offset = 16.5; }, 'offset must be an integer'],
    ['unsafe integer', (m) => { m.buffers[0].offset = 2 ** 60; }, 'offset must be an integer in [0, 2^53 - 1]'],
    ['dtype', (m) => { m.buffers[0].dtype = 'f16'; }, "unknown dtype 'f16'"],
    ['dtype from the prototype', (m) => { m.buffers[0].dtype = 'constructor'; }, "unknown dtype 'constructor'"],
    ['empty shape', (m) => { m.buffers[0].shape = []; }, 'shape must be a non-empty array'],
    ['missing buffer', (m) => { m.structures[0].vertices = 99; }, "structure 0 ('mesh'): vertices: buffer 99 does not exist"],
    ['float role', (m) => { m.structures[0].vertices = 1; }, 'vertices: buffer 1 has dtype u32, expected f64 or f32'],
    ['index role', (m) => { m.structures[0].faces.indices = 0; }, 'faces: indices: buffer 0 has dtype f64, expected u32'],
    ['shape', (m) => { m.buffers[1].shape = [3, 2]; }, 'has shape [3,2], expected [F,3]'],
    ['faces kind', (m) => { m.structures[0].faces.kind = 'quads'; }, "faces.kind 'quads' is not triangles or polygons"],
    ['no faces', (m) => { delete m.structures[0].faces; }, "structure 0 ('mesh'): missing \"faces\""],
    ['quantity count', (m) => { m.structures[0].quantities[0].values = 7; }, "quantity 0 ('h'): values: buffer 7 has shape [2,3], expected [4]"],
    ['quantity length', (m) => { m.structures[2].quantities[0].values = 0; }, 'has shape [4,3], expected [3,3]'],
    ['options', (m) => { m.structures[0].options.color = [1, 2, 3]; }, 'options.color must have components in [0, 1]'],
    ['visible', (m) => { m.structures[0].options.visible = 1; }, 'options.visible must be true or false'],
    ['radius', (m) => { m.structures[2].options.radius = 0; }, 'options.radius must be > 0'],
    ['names', (m) => { m.structures[1].name = 'mesh'; }, "two structures are named 'mesh'"],
    ['empty name', (m) => { m.structures[1].name = ''; }, 'structure 1: name must not be empty'],
    ['quantity names', (m) => { m.structures[0].quantities[1].name = 'h'; }, "two quantities are named 'h'"],
    ['camera', (m) => { m.camera.target = m.camera.position; }, 'camera: position and target are the same point'],
    ['fov', (m) => { m.camera.fov = 180; }, 'camera: fov must be in (0, 180)'],
    ['heatmap extent', (m) => { m.structures[4].extent.size = [1, -1]; }, 'extent.size must be > 0'],
    ['heatmap shape', (m) => { m.structures[4].values = 2; }, 'expected [ny,nx]'],
    ['heatmap plane', (m) => { m.structures[4].plane = { origin: [0, 0, 0], u: [1, 0, 0], v: [2, 0, 0] }; }, 'u and v must be non-zero and not parallel'],
    ['range', (m) => { m.structures[0].quantities[0].range = [3, 0]; }, 'range has min > max'],
    ['radius as a string', (m) => { m.structures[2].options.radius = '0.1'; }, 'options.radius must be a number'],
  ];
  for (const [what, edit, fragment] of cases) {
    test(what, () => expectBad(edited(edit), fragment));
  }

  test('stored indices out of range', () => {
    const patch = (buffer, element, value) => edited((m, bin) => {
      new DataView(bin.buffer).setUint32(m.buffers[buffer].offset + 4 * element, value, true);
    });
    expectBad(patch(1, 4, 4), "structure 0 ('mesh'): faces: face 1 refers to index 4 (there are 4)");
    expectBad(patch(9, 3, 0xffffffff), 'faces: corner 3 refers to index 4294967295');
    expectBad(patch(8, 0, 1), 'offsets[0] is 1, expected 0');
    expectBad(patch(8, 1, 2), 'face 0 spans offsets 0 to 2');
    expectBad(patch(8, 1, 5), 'offsets end at 5 but there are 4 indices');
    expectBad(patch(6, 3, 3), "structure 3 ('curve'): edges: edge 1 refers to index 3 (there are 3)");
  });

  test('random corruption gives a scene or a TgvisError, nothing else', () => {
    const g = new Uint8Array(good());
    let seed = 12345;
    const rand = (n) => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed % n; };
    let rejected = 0;
    for (let i = 0; i < 3000; i++) {
      const b = g.slice();
      for (let k = 0; k <= rand(4); k++) b[rand(b.length)] = rand(256);
      try {
        parseTgvis(b.buffer);
      } catch (e) {
        if (!(e instanceof TgvisError)) throw e;
        rejected++;
      }
    }
    assert.ok(rejected > 0);
  });
});
