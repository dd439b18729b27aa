// Scene-to-buffer conversion (web/viewer/geometry_buffers.js): recentring before float32,
// CSR polygon triangulation, normals, per-corner layout for face quantities, edge overlay,
// curve colours, arrow and tube instance matrices. Scenes come from web/tgvis.js reading
// files built here, so the conversion is tested on exactly what the viewer gets.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import {
  arrowInstanceMatrices, automaticLengthScale, centredFloat32, cornerColors, curveInstanceColors, edgeCylinderMatrices,
  faceCentroids, faceNormals, heatmapCorners, initialColorQuantity, meshDisplayBuffers, meshEdges, meshTriangles,
  nodeSphereMatrices, sceneBounds, triangulatePolygons, vertexNormals,
} from '../geometry_buffers.js';
import { parseTgvis } from '../../tgvis.js';

const enc = new TextEncoder();
// A minimal .tgvis writer for these tests: arrays given as {dtype, shape, data}.
function tgvis(structures, extra = {}) {
  const buffers = [];
  const parts = [];
  let offset = 0;
  const place = (v) => {
    if (v && ArrayBuffer.isView(v.data)) {
      const bytes = new Uint8Array(v.data.buffer, v.data.byteOffset, v.data.byteLength);
      buffers.push({ dtype: v.dtype, shape: v.shape, offset, length: bytes.length });
      parts.push([offset, bytes]);
      offset += Math.ceil(bytes.length / 16) * 16;
      return buffers.length - 1;
    }
    if (Array.isArray(v)) return v.map(place);
    if (v && typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, place(x)]));
    return v;
  };
  const s = place(structures);
  let text = JSON.stringify({ ...extra, buffers, structures: s });
  while ((24 + enc.encode(text).length) % 16) text += ' ';
  const json = enc.encode(text);
  const out = new Uint8Array(24 + json.length + offset);
  const dv = new DataView(out.buffer);
  out.set(enc.encode('TGVS'));
  dv.setUint16(4, 1, true);
  dv.setBigUint64(8, BigInt(json.length), true);
  dv.setBigUint64(16, BigInt(offset), true);
  out.set(json, 24);
  for (const [o, b] of parts) out.set(b, 24 + json.length + o);
  return parseTgvis(out.buffer);
}
const f64 = (shape, a) => ({ dtype: 'f64', shape, data: Float64Array.from(a) });
const f32 = (shape, a) => ({ dtype: 'f32', shape, data: Float32Array.from(a) });
const u32 = (shape, a) => ({ dtype: 'u32', shape, data: Uint32Array.from(a) });

// A unit cube's six quads far from the origin (x + 1e8): float32 alone would lose the unit
// coordinates there (its spacing at 1e8 is 8).
const FAR = 1e8;
const cubeVerts = [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1].map((v, i) => (i % 3 === 0 ? v + FAR : v));
const cubeQuads = [0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7];
function cube() {
  return tgvis([{
    kind: 'surfaceMesh', name: 'cube', vertices: f64([8, 3], cubeVerts),
    faces: { kind: 'polygons', offsets: u32([7], [0, 4, 8, 12, 16, 20, 24]), indices: u32([24], cubeQuads) },
    quantities: [
      { kind: 'scalar', name: 'faceId', on: 'face', values: f64([6], [0, 1, 2, 3, 4, 5]) },
      { kind: 'color', name: 'c', on: 'vertex', values: f32([8, 3], Array(24).fill(0.5)), enabled: true },
    ],
  }]).structures[0];
}

describe('bounds and recentring', () => {
  test('sceneBounds spans every structure in f64, including heatmap corners', () => {
    const scene = tgvis([
      { kind: 'pointCloud', name: 'p', points: f64([2, 3], [FAR, 0, 0, FAR + 2, 4, -6]) },
      { kind: 'heatmap', name: 'h', values: f64([1, 1], [0]), extent: { origin: [0, 0], size: [1, 1] },
        plane: { origin: [FAR, 10, 0], u: [1, 0, 0], v: [0, 0, 1] } },
    ]);
    const b = sceneBounds(scene.structures);
    assert.deepEqual(b.min, [FAR, 0, -6]);
    assert.deepEqual(b.max, [FAR + 2, 10, 1]);
    assert.deepEqual(b.centre, [FAR + 1, 5, -2.5]);
    assert.ok(Math.abs(b.diagonal - Math.hypot(2, 10, 7)) < 1e-9);
    assert.equal(sceneBounds([]).empty, true);
  });

  test('centredFloat32 keeps unit detail far from the origin', () => {
    const s = cube();
    const local = centredFloat32(s.vertices, [FAR + 0.5, 0.5, 0.5]);
    assert.ok(local instanceof Float32Array);
    assert.deepEqual(Array.from(local.subarray(0, 6)), [-0.5, -0.5, -0.5, 0.5, -0.5, -0.5]);
    // The naive way loses it: Math.fround(1e8 + 1) === 1e8.
    assert.equal(Math.fround(FAR + 1), FAR);
  });

  test('heatmapCorners follow the plane and extent', () => {
    const s = tgvis([{ kind: 'heatmap', name: 'h', values: f64([2, 2], [1, 2, 3, 4]), extent: { origin: [-1, 2], size: [3, 1] } }]).structures[0];
    assert.deepEqual(heatmapCorners(s), [[-1, 2, 0], [2, 2, 0], [2, 3, 0], [-1, 3, 0]]);
  });
});

describe('triangulation of CSR polygons', () => {
  test('fans from the first corner, remembering each triangle\'s face', () => {
    // A triangle, a quad and a pentagon.
    const offsets = Uint32Array.from([0, 3, 7, 12]);
    const indices = Uint32Array.from([0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]);
    const { triangles, triangleFace } = triangulatePolygons(offsets, indices);
    assert.deepEqual(Array.from(triangles), [0, 1, 2, 3, 4, 5, 3, 5, 6, 7, 8, 9, 7, 9, 10, 7, 10, 11]);
    assert.deepEqual(Array.from(triangleFace), [0, 1, 1, 2, 2, 2]);
  });

  test('no faces gives no triangles; triangle meshes pass through', () => {
    const r = triangulatePolygons(Uint32Array.from([0]), new Uint32Array(0));
    assert.equal(r.triangles.length, 0);
    const tri = tgvis([{ kind: 'surfaceMesh', name: 't', vertices: f64([3, 3], [0, 0, 0, 1, 0, 0, 0, 1, 0]),
      faces: { kind: 'triangles', indices: u32([1, 3], [0, 1, 2]) } }]).structures[0];
    const m = meshTriangles(tri);
    assert.equal(m.triangles, tri.faces.indices, 'no copy of triangle indices');
    assert.deepEqual(Array.from(m.triangleFace), [0]);
  });

  test('the cube: 12 triangles, outward face normals (Newell), centroids', () => {
    const s = cube();
    const { triangles, triangleFace } = meshTriangles(s);
    assert.equal(triangles.length, 36);
    assert.deepEqual(Array.from(triangleFace), [0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5]);
    const n = Array.from(faceNormals(s));
    assert.deepEqual(n, [0, 0, -1, 0, 0, 1, 0, -1, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0]);
    const c = faceCentroids(s, [FAR, 0, 0]);
    assert.deepEqual(Array.from(c.subarray(0, 3)), [0.5, 0.5, 0]);
  });
});

describe('display buffers', () => {
  test('every triangle corner its own vertex; flat normals per face; smooth per vertex', () => {
    const s = cube();
    const centre = [FAR + 0.5, 0.5, 0.5];
    const flat = meshDisplayBuffers(s, centre, { shading: 'flat' });
    assert.equal(flat.position.length, 36 * 3);
    assert.equal(flat.color, null);
    // Corners 0..5 are face 0 (bottom): normal (0, 0, -1) for all six.
    for (let c = 0; c < 6; c++) assert.deepEqual(Array.from(flat.normal.subarray(3 * c, 3 * c + 3)), [0, 0, -1]);
    const smooth = meshDisplayBuffers(s, centre, { shading: 'smooth' });
    // Vertex 0 is a corner of three faces: its normal points along (-1, -1, -1).
    const k = 1 / Math.sqrt(3);
    Array.from(smooth.normal.subarray(0, 3)).forEach((x) => assert.ok(Math.abs(x + k) < 1e-6));
    assert.deepEqual(Array.from(smooth.position.subarray(0, 3)), [-0.5, -0.5, -0.5]);
  });

  test('face colours go to all corners of the face; vertex colours to the vertex\'s corners', () => {
    const s = cube();
    const { triangles, triangleFace } = meshTriangles(s);
    const faceRgb = new Float32Array(18).map((_, i) => Math.floor(i / 3) / 10);  // face f: (f/10, f/10, f/10)
    const byFace = cornerColors(triangles, triangleFace, { on: 'face', rgb: faceRgb });
    for (let c = 0; c < 36; c++) assert.ok(Math.abs(byFace[3 * c] - Math.floor(c / 6) / 10) < 1e-7, `corner ${c}`);
    const vRgb = new Float32Array(24).map((_, i) => Math.floor(i / 3));
    const byVertex = cornerColors(triangles, triangleFace, { on: 'vertex', rgb: vRgb });
    for (let c = 0; c < 36; c++) assert.equal(byVertex[3 * c], triangles[c]);
  });

  test('vertexNormals weigh by area', () => {
    // Two triangles sharing vertex 0: a big one in z = 0 and a small one in x = 0.
    const p = Float32Array.from([0, 0, 0, 4, 0, 0, 0, 4, 0, 0, 0, 1, 0, 1, 0]);
    const s = { vertexCount: 5, faceCount: 2, faces: { kind: 'triangles', indices: Uint32Array.from([0, 1, 2, 0, 4, 3]) } };
    const n = vertexNormals(p, s);
    assert.ok(n[2] > 0.9 && n[0] > 0, `normal ${Array.from(n.subarray(0, 3))}`);
  });

  test('the edge overlay lists each polygon side once, not the fan diagonals', () => {
    const e = meshEdges(cube());
    assert.equal(e.length / 2, 12);
    const set = new Set();
    for (let i = 0; i < e.length; i += 2) {
      assert.ok(e[i] < e[i + 1]);
      set.add(`${e[i]}-${e[i + 1]}`);
    }
    assert.equal(set.size, 12);
    assert.ok(!set.has('0-2'), 'the bottom quad\'s diagonal is not an edge');
  });

  test('initialColorQuantity: the last enabled scalar or colour', () => {
    assert.equal(initialColorQuantity(cube()).name, 'c');
  });
});

describe('instances', () => {
  const apply = (m, o, p) => [0, 1, 2].map((r) => m[o + r] * p[0] + m[o + 4 + r] * p[1] + m[o + 8 + r] * p[2] + m[o + 12 + r]);

  test('an arrow matrix takes the unit +Y arrow onto the vector', () => {
    const { matrices, count } = arrowInstanceMatrices(Float32Array.from([1, 2, 3, 0, 0, 0]), Float64Array.from([0, 0, 2, 0, 0, 0]), 0.5, 0.1);
    assert.equal(count, 2);
    assert.deepEqual(apply(matrices, 0, [0, 0, 0]), [1, 2, 3]);
    apply(matrices, 0, [0, 1, 0]).forEach((x, i) => assert.ok(Math.abs(x - [1, 2, 4][i]) < 1e-6));  // length 0.5 * 2
    // The side axes have the radius's length and are orthogonal to the vector.
    assert.ok(Math.abs(Math.hypot(matrices[0], matrices[1], matrices[2]) - 0.1) < 1e-7);
    assert.ok(Math.abs(matrices[2]) < 1e-7);
    assert.ok(matrices.subarray(16).every((x) => x === 0), 'a zero vector draws nothing');
  });

  test('tubes run from an edge\'s first node to its second; spheres sit on nodes', () => {
    const nodes = Float32Array.from([0, 0, 0, 3, 4, 0]);
    const m = edgeCylinderMatrices(nodes, Uint32Array.from([0, 1]), 0.2);
    apply(m, 0, [0, 1, 0]).forEach((x, i) => assert.ok(Math.abs(x - [3, 4, 0][i]) < 1e-6));
    const s = nodeSphereMatrices(nodes, 0.2);
    apply(s, 16, [1, 0, 0]).forEach((x, i) => assert.ok(Math.abs(x - [3.2, 4, 0][i]) < 1e-6));
  });

  test('automatic arrow scale: the longest arrow is 5 % of the diagonal', () => {
    assert.ok(Math.abs(automaticLengthScale([0, 0, 2, 1, 0, 0], 10) * 2 - 0.5) < 1e-12);
    assert.equal(automaticLengthScale([0, 0, 0], 10), 1);
  });

  test('curve colours: node colours average onto edges, edge colours onto nodes', () => {
    const edges = Uint32Array.from([0, 1, 1, 2]);
    const byNode = curveInstanceColors(edges, 4, { on: 'node', rgb: Float32Array.from([0, 0, 0, 1, 1, 1, 0, 0, 1, 5, 5, 5]) }, [9, 9, 9]);
    assert.deepEqual(Array.from(byNode.edgeRgb), [0.5, 0.5, 0.5, 0.5, 0.5, 1]);
    const byEdge = curveInstanceColors(edges, 4, { on: 'edge', rgb: Float32Array.from([1, 0, 0, 0, 0, 1]) }, [9, 9, 9]);
    assert.deepEqual(Array.from(byEdge.nodeRgb), [1, 0, 0, 0.5, 0, 0.5, 0, 0, 1, 9, 9, 9]);
    const base = curveInstanceColors(edges, 3, null, [0.1, 0.2, 0.3]);
    assert.ok(Math.abs(base.edgeRgb[4] - 0.2) < 1e-7);
  });
});

describe('level of detail', () => {
  test('spreadOrder is a permutation whose prefixes cover the range evenly', async () => {
    const { spreadOrder } = await import('../geometry_buffers.js');
    for (const n of [1, 2, 10, 1000, 1_000_000]) {
      const o = spreadOrder(n);
      const seen = new Uint8Array(n);
      for (const i of o) seen[i]++;
      assert.ok(seen.every((c) => c === 1), `n = ${n}: not a permutation`);
    }
    // The first 1 % of a million lands in every tenth of the range, about equally.
    const o = spreadOrder(1_000_000);
    const buckets = new Array(10).fill(0);
    for (let i = 0; i < 10_000; i++) buckets[Math.floor(o[i] / 100_000)]++;
    assert.ok(buckets.every((b) => b > 900 && b < 1100), `buckets ${buckets}`);
  });
});
