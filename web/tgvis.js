// Reader of .tgvis scene files (docs/tgvis.md), an ES module with no dependencies.
//
//   import { parseTgvis } from './tgvis.js';
//   const scene = parseTgvis(await (await fetch('x.tgvis')).arrayBuffer());
//
// Every array comes back as a typed-array view into the file's own ArrayBuffer (no copy):
// the format puts each buffer at a file offset that is a multiple of 16. The file is
// untrusted, so everything is checked first (header, JSON, every buffer's dtype, shape,
// offset and length, every reference and every stored index); a malformed file throws a
// TgvisError whose message says what is wrong and where. The result:
//
//   { version: {major, minor}, title, generator, camera: {position, target, up, fov} | null,
//     structures: [...], warnings: [...] }
//
// with each structure one of
//
//   {kind: 'surfaceMesh', name, options, vertexCount, faceCount,
//    vertices: Float64Array (x,y,z per vertex),
//    faces: {kind: 'triangles', indices: Uint32Array (3 per face)}
//         | {kind: 'polygons', offsets: Uint32Array (F+1), indices: Uint32Array},
//    quantities}
//   {kind: 'pointCloud', name, options, pointCount, points: Float64Array, quantities}
//   {kind: 'curveNetwork', name, options, nodeCount, edgeCount, nodes: Float64Array,
//    edges: Uint32Array (2 per edge), quantities}
//   {kind: 'heatmap', name, options, nx, ny, values: Float64Array (row-major [ny][nx]),
//    extent: {origin: [s0, t0], size: [w, h]}, plane: {origin, u, v}, colormap, range}
//
// options = {visible, color, shading, edges, edgeColor, radius} with the spec's defaults
// (color, edgeColor, radius: null when the file leaves them to the viewer), and each
// quantity {kind: 'scalar'|'vector'|'color', name, on, count, values, enabled, colormap,
// range, lengthScale, color}. Float arrays are Float64Array, or Float32Array where the file
// stores f32 (colour quantities, as the 1.0 writer writes them). Structures and quantities
// of kinds this reader does not know are skipped and listed in `warnings`.

export const TGVIS_MAJOR = 1;
export const TGVIS_MINOR = 0;
const HEADER = 24;
const ALIGN = 16;
const MAX_DEPTH = 64;

export class TgvisError extends Error {
  constructor(message) {
    super(message);
    this.name = 'TgvisError';
  }
}

function bad(message) {
  throw new TgvisError(message);
}

const DTYPES = {
  f64: Float64Array, f32: Float32Array, i32: Int32Array, u32: Uint32Array,
  i16: Int16Array, u16: Uint16Array, i8: Int8Array, u8: Uint8Array,
};

const STRUCTURE_KINDS = ['surfaceMesh', 'pointCloud', 'curveNetwork', 'heatmap'];
// Where each quantity kind may go, per structure kind (docs/tgvis.md, section 4).
const LOCATIONS = {
  surfaceMesh: ['vertex', 'face'],
  pointCloud: ['point'],
  curveNetwork: ['node', 'edge'],
  heatmap: [],
};
const PLURAL = { vertex: 'vertices', face: 'faces', point: 'points', node: 'nodes', edge: 'edges' };

export const COLORMAPS = Object.freeze(['viridis', 'plasma', 'magma', 'inferno', 'coolwarm', 'blues',
  'reds', 'greens', 'greys', 'jet', 'turbo']);

const has = (obj, key) => Object.prototype.hasOwnProperty.call(obj, key);
const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

function shapeText(shape) {
  return `[${shape.join(',')}]`;
}

// JSON.parse copes with deep nesting, but the spec caps it (the C++ reader's parser recurses).
function checkDepth(text) {
  let depth = 0;
  let inString = false;
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    if (inString) {
      if (c === 0x5c) i++;
      else if (c === 0x22) inString = false;
    } else if (c === 0x22) {
      inString = true;
    } else if (c === 0x5b || c === 0x7b) {
      if (++depth > MAX_DEPTH) bad(`manifest: JSON nested deeper than ${MAX_DEPTH} levels`);
    } else if (c === 0x5d || c === 0x7d) {
      depth--;
    }
  }
}

// ---------------------------------------------------------------- JSON values
function req(obj, key, where) {
  if (!has(obj, key)) bad(`${where}: missing "${key}"`);
  return obj[key];
}
function object(v, where) {
  if (!isObject(v)) bad(`${where} must be an object`);
  return v;
}
function str(v, where) {
  if (typeof v !== 'string') bad(`${where} must be a string`);
  return v;
}
function bool(v, where) {
  if (typeof v !== 'boolean') bad(`${where} must be true or false`);
  return v;
}
function number(v, where) {
  if (typeof v !== 'number') bad(`${where} must be a number`);
  if (!Number.isFinite(v)) bad(`${where} must be finite`);
  return v;
}
function positive(v, where) {
  if (!(number(v, where) > 0)) bad(`${where} must be > 0`);
  return v;
}
function integer(v, where) {
  if (!Number.isSafeInteger(v) || v < 0) bad(`${where} must be an integer in [0, 2^53 - 1]`);
  return v;
}
function numbers(v, n, where) {
  if (!Array.isArray(v) || v.length !== n) bad(`${where} must be an array of ${n} numbers`);
  return v.map((x, i) => number(x, `${where}[${i}]`));
}
function rgb(v, where) {
  const c = numbers(v, 3, where);
  if (c.some((x) => x < 0 || x > 1)) bad(`${where} must have components in [0, 1]`);
  return c;
}
function range(v, where) {
  const r = numbers(v, 2, where);
  if (r[0] > r[1]) bad(`${where} has min > max`);
  return r;
}
function independent(a, b) {
  const n = (v) => Math.hypot(v[0], v[1], v[2]);
  const c = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  return n(a) > 0 && n(b) > 0 && n(c) > 1e-12 * n(a) * n(b);
}

// ---------------------------------------------------------------- the reader
class Reader {
  constructor(arrayBuffer, binStart, binLength) {
    this.ab = arrayBuffer;
    this.binStart = binStart;   // byte offset of the binary section in arrayBuffer
    this.binLength = binLength;
    this.buffers = [];
    this.warnings = [];
  }

  buffer(j, i) {
    const where = `buffer ${i}`;
    object(j, where);
    const dtype = str(req(j, 'dtype', where), `${where}: dtype`);
    if (!has(DTYPES, dtype)) bad(`${where}: unknown dtype '${dtype}'`);
    const Type = DTYPES[dtype];
    const shape = req(j, 'shape', where);
    if (!Array.isArray(shape) || shape.length === 0) bad(`${where}: shape must be a non-empty array of integers`);
    let count = 1;
    const dims = [];
    shape.forEach((d, k) => {
      const n = integer(d, `${where}: shape[${k}]`);
      dims.push(n);
      count *= n;
      if (!Number.isSafeInteger(count)) bad(`${where}: shape ${shapeText(dims)}... has too many elements`);
    });
    const offset = integer(req(j, 'offset', where), `${where}: offset`);
    const length = integer(req(j, 'length', where), `${where}: length`);
    if (offset % ALIGN !== 0) bad(`${where}: offset ${offset} is not a multiple of 16`);
    if (length !== count * Type.BYTES_PER_ELEMENT) {
      bad(`${where}: length ${length} does not match shape ${shapeText(dims)} of ${dtype} ` +
          `(${count} x ${Type.BYTES_PER_ELEMENT} bytes)`);
    }
    if (offset > this.binLength || length > this.binLength - offset) {
      bad(`${where}: bytes ${offset}..${offset + length} out of range (the binary section has ${this.binLength} bytes)`);
    }
    return { dtype, Type, shape: dims, offset, length, count, view: null };
  }

  view(b) {
    if (!b.view) b.view = new b.Type(this.ab, this.binStart + b.offset, b.count);
    return b.view;
  }

  // The buffer obj[key] refers to: a float (f64/f32) or index (u32) role, `cols` columns
  // (0: one-dimensional), `rows` rows if known (else rowName names the count).
  ref(obj, key, where, role, cols, rows, rowName = 'n') {
    const w = `${where}: ${key}`;
    const idx = integer(req(obj, key, where), `${w} (a buffer index)`);
    if (idx >= this.buffers.length) bad(`${w}: buffer ${idx} does not exist (there are ${this.buffers.length})`);
    const b = this.buffers[idx];
    const bw = `${w}: buffer ${idx}`;
    if (role === 'float' && b.dtype !== 'f64' && b.dtype !== 'f32') bad(`${bw} has dtype ${b.dtype}, expected f64 or f32`);
    if (role === 'index' && b.dtype !== 'u32') bad(`${bw} has dtype ${b.dtype}, expected u32`);
    const ok = b.shape.length === (cols ? 2 : 1) && (!cols || b.shape[1] === cols) &&
               (rows === undefined || b.shape[0] === rows);
    if (!ok) {
      const expected = `[${rows === undefined ? rowName : rows}${cols ? `,${cols}` : ''}]`;
      bad(`${bw} has shape ${shapeText(b.shape)}, expected ${expected}`);
    }
    return b;
  }

  static indicesBelow(idx, n, where, what, per) {
    for (let i = 0; i < idx.length; i++) {
      if (idx[i] >= n) bad(`${where}: ${what} ${Math.floor(i / per)} refers to index ${idx[i]} (there are ${n})`);
    }
  }

  camera(j) {
    object(j, 'camera');
    const c = {
      position: numbers(req(j, 'position', 'camera'), 3, 'camera: position'),
      target: numbers(req(j, 'target', 'camera'), 3, 'camera: target'),
      up: has(j, 'up') ? numbers(j.up, 3, 'camera: up') : [0, 0, 1],
      fov: has(j, 'fov') ? number(j.fov, 'camera: fov') : 45,
    };
    const dir = c.target.map((t, i) => t - c.position[i]);
    if (dir.every((x) => x === 0)) bad('camera: position and target are the same point');
    if (!independent(dir, c.up)) bad('camera: up must be non-zero and not parallel to the view direction');
    if (!(c.fov > 0 && c.fov < 180)) bad('camera: fov must be in (0, 180) degrees');
    return c;
  }

  options(j, kind, where) {
    const o = { visible: true, color: null, shading: 'smooth', edges: false, edgeColor: null, radius: null };
    if (j === undefined) return o;
    const w = `${where}: options`;
    object(j, w);
    if (has(j, 'visible')) o.visible = bool(j.visible, `${w}.visible`);
    if (kind === 'heatmap') return o;
    if (has(j, 'color')) o.color = rgb(j.color, `${w}.color`);
    if (kind === 'surfaceMesh') {
      if (has(j, 'shading')) o.shading = str(j.shading, `${w}.shading`) === 'flat' ? 'flat' : 'smooth';
      if (has(j, 'edges')) o.edges = bool(j.edges, `${w}.edges`);
      if (has(j, 'edgeColor')) o.edgeColor = rgb(j.edgeColor, `${w}.edgeColor`);
    } else if (has(j, 'radius')) {
      o.radius = positive(j.radius, `${w}.radius`);
    }
    return o;
  }

  structure(j, i) {
    let where = `structure ${i}`;
    object(j, where);
    const kind = str(req(j, 'kind', where), `${where}: kind`);
    if (!STRUCTURE_KINDS.includes(kind)) {
      this.warnings.push(`${where}: unknown kind '${kind}' skipped`);
      return null;
    }
    const name = str(req(j, 'name', where), `${where}: name`);
    if (name === '') bad(`${where}: name must not be empty`);
    where += ` ('${name}')`;
    const s = { kind, name, options: this.options(j.options, kind, where) };
    const counts = {};
    if (kind === 'surfaceMesh') {
      const vb = this.ref(j, 'vertices', where, 'float', 3, undefined, 'V');
      s.vertexCount = counts.vertex = vb.shape[0];
      s.vertices = this.view(vb);
      const fw = `${where}: faces`;
      const f = object(req(j, 'faces', where), fw);
      const fk = str(req(f, 'kind', fw), `${fw}.kind`);
      if (fk === 'triangles') {
        const indices = this.view(this.ref(f, 'indices', fw, 'index', 3, undefined, 'F'));
        Reader.indicesBelow(indices, s.vertexCount, fw, 'face', 3);
        s.faces = { kind: 'triangles', indices };
        s.faceCount = indices.length / 3;
      } else if (fk === 'polygons') {
        const ob = this.ref(f, 'offsets', fw, 'index', 0, undefined, 'F+1');
        if (ob.count === 0) bad(`${fw}: offsets has no entries (it needs F + 1, the first 0)`);
        const offsets = this.view(ob);
        const indices = this.view(this.ref(f, 'indices', fw, 'index', 0, undefined, 'K'));
        if (offsets[0] !== 0) bad(`${fw}: offsets[0] is ${offsets[0]}, expected 0`);
        for (let k = 0; k + 1 < offsets.length; k++) {
          if (offsets[k + 1] < offsets[k] || offsets[k + 1] - offsets[k] < 3) {
            bad(`${fw}: face ${k} spans offsets ${offsets[k]} to ${offsets[k + 1]} (a face needs at least 3 corners)`);
          }
        }
        if (offsets[offsets.length - 1] !== indices.length) {
          bad(`${fw}: offsets end at ${offsets[offsets.length - 1]} but there are ${indices.length} indices`);
        }
        Reader.indicesBelow(indices, s.vertexCount, fw, 'corner', 1);
        s.faces = { kind: 'polygons', offsets, indices };
        s.faceCount = offsets.length - 1;
      } else {
        bad(`${fw}.kind '${fk}' is not triangles or polygons`);
      }
      counts.face = s.faceCount;
    } else if (kind === 'pointCloud') {
      const pb = this.ref(j, 'points', where, 'float', 3, undefined, 'N');
      s.pointCount = counts.point = pb.shape[0];
      s.points = this.view(pb);
    } else if (kind === 'curveNetwork') {
      const nb = this.ref(j, 'nodes', where, 'float', 3, undefined, 'N');
      s.nodeCount = counts.node = nb.shape[0];
      s.nodes = this.view(nb);
      s.edges = this.view(this.ref(j, 'edges', where, 'index', 2, undefined, 'E'));
      Reader.indicesBelow(s.edges, s.nodeCount, `${where}: edges`, 'edge', 2);
      s.edgeCount = counts.edge = s.edges.length / 2;
    } else {
      this.heatmap(j, s, where);
      s.quantities = [];  // a heatmap has none in 1.0
      return s;
    }
    s.quantities = [];
    if (has(j, 'quantities')) {
      if (!Array.isArray(j.quantities)) bad(`${where}: quantities must be an array`);
      const names = new Set();
      j.quantities.forEach((qj, k) => {
        const q = this.quantity(qj, s, counts, `${where}: quantity ${k}`);
        if (!q) return;
        if (names.has(q.name)) bad(`${where}: two quantities are named '${q.name}'`);
        names.add(q.name);
        s.quantities.push(q);
      });
    }
    return s;
  }

  heatmap(j, s, where) {
    const vw = `${where}: values`;
    const idx = integer(req(j, 'values', where), `${vw} (a buffer index)`);
    if (idx >= this.buffers.length) bad(`${vw}: buffer ${idx} does not exist (there are ${this.buffers.length})`);
    const b = this.buffers[idx];
    if (b.shape.length !== 2 || b.shape[0] === 0 || b.shape[1] === 0) {
      bad(`${vw}: buffer ${idx} has shape ${shapeText(b.shape)}, expected [ny,nx] with ny, nx >= 1`);
    }
    if (b.dtype !== 'f64' && b.dtype !== 'f32') bad(`${vw}: buffer ${idx} has dtype ${b.dtype}, expected f64 or f32`);
    s.ny = b.shape[0];
    s.nx = b.shape[1];
    s.values = this.view(b);
    const ew = `${where}: extent`;
    const e = object(req(j, 'extent', where), ew);
    s.extent = { origin: numbers(req(e, 'origin', ew), 2, `${ew}.origin`), size: numbers(req(e, 'size', ew), 2, `${ew}.size`) };
    if (!(s.extent.size[0] > 0 && s.extent.size[1] > 0)) bad(`${ew}.size must be > 0 in both directions`);
    s.plane = { origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0] };
    if (has(j, 'plane')) {
      const pw = `${where}: plane`;
      const p = object(j.plane, pw);
      s.plane = {
        origin: numbers(req(p, 'origin', pw), 3, `${pw}.origin`),
        u: numbers(req(p, 'u', pw), 3, `${pw}.u`),
        v: numbers(req(p, 'v', pw), 3, `${pw}.v`),
      };
      if (!independent(s.plane.u, s.plane.v)) bad(`${pw}: u and v must be non-zero and not parallel`);
    }
    s.colormap = has(j, 'colormap') ? str(j.colormap, `${where}: colormap`) : 'viridis';
    s.range = has(j, 'range') ? range(j.range, `${where}: range`) : null;
  }

  quantity(j, s, counts, where) {
    object(j, where);
    const kind = str(req(j, 'kind', where), `${where}: kind`);
    const on = str(req(j, 'on', where), `${where}: on`);
    if (!['scalar', 'vector', 'color'].includes(kind)) {
      this.warnings.push(`${where}: unknown kind '${kind}' skipped`);
      return null;
    }
    if (!LOCATIONS[s.kind].includes(on) || (kind === 'vector' && on === 'edge')) {
      this.warnings.push(`${where}: ${kind} quantity on '${on}' is not known for a ${s.kind}, skipped`);
      return null;
    }
    const name = str(req(j, 'name', where), `${where}: name`);
    if (name === '') bad(`${where}: name must not be empty`);
    where += ` ('${name}')`;
    const count = counts[on];
    const q = {
      kind, name, on, count,
      values: this.view(this.ref(j, 'values', where, 'float', kind === 'scalar' ? 0 : 3, count)),
      enabled: has(j, 'enabled') ? bool(j.enabled, `${where}: enabled`) : false,
      colormap: null, range: null, lengthScale: null, color: null,
    };
    if (kind === 'scalar') {
      q.colormap = has(j, 'colormap') ? str(j.colormap, `${where}: colormap`) : 'viridis';
      if (has(j, 'range')) q.range = range(j.range, `${where}: range`);
    } else if (kind === 'vector') {
      if (has(j, 'lengthScale')) q.lengthScale = positive(j.lengthScale, `${where}: lengthScale`);
      if (has(j, 'color')) q.color = rgb(j.color, `${where}: color`);
    }
    return q;
  }
}

// input: an ArrayBuffer, or a view of one (Uint8Array, Node Buffer, DataView). A view that
// does not start at a multiple of 8 bytes (Node's pooled Buffers may not) is copied once so
// that the Float64Array views are aligned.
export function parseTgvis(input) {
  let ab;
  let base = 0;
  let size;
  if (input instanceof ArrayBuffer) {
    ab = input;
    size = ab.byteLength;
  } else if (ArrayBuffer.isView(input)) {
    size = input.byteLength;
    if (input.byteOffset % 8 === 0 && input.buffer instanceof ArrayBuffer) {
      ab = input.buffer;
      base = input.byteOffset;
    } else {
      ab = new ArrayBuffer(size);
      new Uint8Array(ab).set(new Uint8Array(input.buffer, input.byteOffset, size));
    }
  } else {
    throw new TypeError('parseTgvis: expected an ArrayBuffer or a typed-array view of one');
  }
  if (size < HEADER) bad(`truncated: ${size} bytes, shorter than the 24-byte header`);
  const dv = new DataView(ab, base, size);
  if (dv.getUint32(0, false) !== 0x54475653) bad('bad magic: not a .tgvis file (it must start with "TGVS")');
  const major = dv.getUint16(4, true);
  const minor = dv.getUint16(6, true);
  if (major !== TGVIS_MAJOR) bad(`unknown major version ${major}.${minor} (this reader knows ${TGVIS_MAJOR}.x)`);
  const J64 = dv.getBigUint64(8, true);
  const B64 = dv.getBigUint64(16, true);
  const rest = BigInt(size - HEADER);
  if (J64 > rest) bad(`truncated: the manifest is ${J64} bytes but only ${rest} follow the header`);
  if (B64 > rest - J64) bad(`truncated: the binary section is ${B64} bytes but only ${rest - J64} follow the manifest`);
  if (B64 < rest - J64) bad(`${rest - J64 - B64} bytes after the end of the binary section`);
  const J = Number(J64);
  const B = Number(B64);
  if ((HEADER + J) % ALIGN !== 0) {
    bad(`manifest length ${J} leaves the binary section at offset ${HEADER + J}, not a multiple of 16`);
  }
  let text;
  try {
    text = new TextDecoder('utf-8', { fatal: true }).decode(new Uint8Array(ab, base + HEADER, J));
  } catch {
    bad('manifest is not valid UTF-8');
  }
  checkDepth(text);
  let m;
  try {
    m = JSON.parse(text);
  } catch (e) {
    bad(`manifest is not valid JSON: ${e.message}`);
  }
  if (!isObject(m)) bad('manifest: the top level must be a JSON object');

  const r = new Reader(ab, base + HEADER + J, B);
  const scene = {
    version: { major, minor },
    title: has(m, 'title') ? str(m.title, 'manifest: title') : '',
    generator: has(m, 'generator') ? str(m.generator, 'manifest: generator') : null,
    camera: has(m, 'camera') ? r.camera(m.camera) : null,
    structures: [],
    warnings: r.warnings,
  };
  const buffers = req(m, 'buffers', 'manifest');
  if (!Array.isArray(buffers)) bad('manifest: buffers must be an array');
  buffers.forEach((b, i) => r.buffers.push(r.buffer(b, i)));
  const structures = req(m, 'structures', 'manifest');
  if (!Array.isArray(structures)) bad('manifest: structures must be an array');
  const names = new Set();
  structures.forEach((sj, i) => {
    const s = r.structure(sj, i);
    if (!s) return;
    if (names.has(s.name)) bad(`structure ${i}: two structures are named '${s.name}'`);
    names.add(s.name);
    scene.structures.push(s);
  });
  return scene;
}
