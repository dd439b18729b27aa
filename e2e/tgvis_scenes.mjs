// .tgvis files for the viewer's browser test and its measurements, written here in
// JavaScript so the test needs no native build (the C++ writer's fixtures are loaded too
// when TGVIS_FIXTURES names them). encodeTgvis lays buffers out as docs/tgvis.md says:
// 16-byte aligned, manifest padded so that 24 + J is a multiple of 16.
const enc = new TextEncoder();
const DTYPE_OF = new Map([[Float64Array, 'f64'], [Float32Array, 'f32'], [Uint32Array, 'u32']]);

// scene: a manifest in which every buffer-valued key holds {shape, data: TypedArray}
// instead of a buffer index. Returns a Uint8Array of the whole file.
export function encodeTgvis(scene) {
  const buffers = [];
  const parts = [];
  let offset = 0;
  const place = (v) => {
    if (v && typeof v === 'object' && ArrayBuffer.isView(v.data)) {
      const bytes = new Uint8Array(v.data.buffer, v.data.byteOffset, v.data.byteLength);
      buffers.push({ dtype: DTYPE_OF.get(v.data.constructor), shape: v.shape, offset, length: bytes.length });
      parts.push({ offset, bytes });
      offset += Math.ceil(bytes.length / 16) * 16;
      return buffers.length - 1;
    }
    if (Array.isArray(v)) return v.map(place);
    if (v && typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, place(x)]));
    return v;
  };
  const structures = place(scene.structures);
  let text = JSON.stringify({ generator: 'e2e/tgvis_scenes.mjs', ...scene, buffers, structures });
  while ((24 + enc.encode(text).length) % 16 !== 0) text += ' ';
  const json = enc.encode(text);
  const out = new Uint8Array(24 + json.length + offset);
  const dv = new DataView(out.buffer);
  out.set(enc.encode('TGVS'), 0);
  dv.setUint16(4, 1, true);
  dv.setUint16(6, 0, true);
  dv.setBigUint64(8, BigInt(json.length), true);
  dv.setBigUint64(16, BigInt(offset), true);
  out.set(json, 24);
  for (const p of parts) out.set(p.bytes, 24 + json.length + p.offset);
  return out;
}

const f64 = (shape, data) => ({ shape, data: Float64Array.from(data) });
const f32 = (shape, data) => ({ shape, data: Float32Array.from(data) });
const u32 = (shape, data) => ({ shape, data: Uint32Array.from(data) });

// Every structure kind with every quantity kind, laid out so a surface covers the view's
// centre: a (n x n) height-field quad mesh as polygons in the middle, a point cloud ring
// around it, a helix curve network, and a heatmap under it. Far from the origin on purpose
// (x + 1e6): the viewer must recentre before float32.
export function mixedScene({ n = 24, offset = [1e6, 0, 0] } = {}) {
  const [ox, oy, oz] = offset;
  const verts = [];
  const height = [];
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const x = -1 + (2 * i) / (n - 1), y = -1 + (2 * j) / (n - 1);
      const z = 0.25 * Math.sin(3 * x) * Math.cos(2 * y);
      verts.push(ox + x, oy + y, oz + z);
      height.push(z);
    }
  }
  const offsets = [0];
  const corners = [];
  const faceArea = [];
  const faceColor = [];
  for (let j = 0; j + 1 < n; j++) {
    for (let i = 0; i + 1 < n; i++) {
      const a = j * n + i;
      corners.push(a, a + 1, a + n + 1, a + n);
      offsets.push(corners.length);
      faceArea.push((2 / (n - 1)) ** 2);
      faceColor.push(i / (n - 2), 0.4, j / (n - 2));
    }
  }
  const V = n * n;
  const normals = [];
  for (let k = 0; k < V; k++) normals.push(0, 0, 1);
  const P = 400;
  const pts = [];
  const dist = [];
  for (let k = 0; k < P; k++) {
    const t = (2 * Math.PI * k) / P;
    const r = 1.6 + 0.1 * Math.sin(7 * t);
    pts.push(ox + r * Math.cos(t), oy + r * Math.sin(t), oz + 0.2 * Math.sin(5 * t));
    dist.push(r);
  }
  const nodes = [];
  const edges = [];
  for (let k = 0; k < 40; k++) {
    const t = k * 0.3;
    nodes.push(ox + 0.5 * Math.cos(t), oy + 0.5 * Math.sin(t), oz + 0.3 + 0.05 * t);
    if (k) edges.push(k - 1, k);
  }
  const hx = 16, hy = 12;
  const field = [];
  for (let j = 0; j < hy; j++) for (let i = 0; i < hx; i++) field.push(Math.sin(i / 3) * Math.cos(j / 4));
  field[5] = NaN;
  return {
    title: 'viewer e2e scene',
    structures: [
      {
        kind: 'surfaceMesh', name: 'terrain', vertices: f64([V, 3], verts),
        faces: { kind: 'polygons', offsets: u32([offsets.length], offsets), indices: u32([corners.length], corners) },
        options: { edges: true },
        quantities: [
          { kind: 'scalar', name: 'height', on: 'vertex', values: f64([V], height), enabled: true, colormap: 'coolwarm' },
          { kind: 'scalar', name: 'area', on: 'face', values: f64([faceArea.length], faceArea) },
          { kind: 'color', name: 'tint', on: 'face', values: f32([faceArea.length, 3], faceColor) },
          { kind: 'vector', name: 'normal', on: 'vertex', values: f64([V, 3], normals), enabled: true, lengthScale: 0.15 },
        ],
      },
      {
        kind: 'pointCloud', name: 'ring', points: f64([P, 3], pts), options: { radius: 0.03 },
        quantities: [{ kind: 'scalar', name: 'r', on: 'point', values: f64([P], dist), colormap: 'blues', enabled: true }],
      },
      {
        kind: 'curveNetwork', name: 'helix', nodes: f64([40, 3], nodes), edges: u32([39, 2], edges), options: { radius: 0.02, color: [0.9, 0.6, 0.1] },
        quantities: [{ kind: 'scalar', name: 'k', on: 'node', values: f64([40], nodes.filter((_, i) => i % 3 === 2)), colormap: 'reds' }],
      },
      {
        kind: 'heatmap', name: 'field', values: f64([hy, hx], field),
        extent: { origin: [-2, -2], size: [4, 4] }, plane: { origin: [ox, oy, oz - 0.6], u: [1, 0, 0], v: [0, 1, 0] },
        colormap: 'viridis',
      },
    ],
  };
}

// n points on a noisy sphere of radius 1, with a scalar (height) enabled: the 1M-point
// interactivity measurement.
export function pointCloudScene(n) {
  const pts = new Float64Array(3 * n);
  const z = new Float64Array(n);
  let seed = 12345;
  const rand = () => ((seed = (seed * 1103515245 + 12345) >>> 0) / 2 ** 32);
  const golden = Math.PI * (3 - Math.sqrt(5));
  for (let i = 0; i < n; i++) {
    const y = 1 - (2 * (i + 0.5)) / n;
    const r = Math.sqrt(1 - y * y) * (1 + 0.02 * (rand() - 0.5));
    const t = golden * i;
    pts[3 * i] = r * Math.cos(t);
    pts[3 * i + 1] = r * Math.sin(t);
    pts[3 * i + 2] = y;
    z[i] = y;
  }
  return {
    title: `${n} points`,
    structures: [{
      kind: 'pointCloud', name: 'sphere', points: { shape: [n, 3], data: pts }, options: { radius: 0.002 },
      quantities: [{ kind: 'scalar', name: 'z', on: 'point', values: { shape: [n], data: z }, enabled: true }],
    }],
  };
}
