// Picking math, pure (no three.js) so node tests cover it.
//
// The viewer picks through an id buffer: every pickable element (a mesh triangle, a point,
// a curve node or edge, a heatmap) is drawn once more into an offscreen RGBA8 target with
// its id as colour, and the pixel under the cursor says what is there. That is exact for
// screen-space point sprites and costs one draw however many points there are, where
// raycasting a million points would test each of them on the CPU. The CPU then refines the
// hit inside the one element found (the ray against that face's triangles, the closest
// point of that edge, the heatmap cell under the ray).

// ---------------------------------------------------------------- ids in pixels
// A pixel holds id + 1 as a little-endian 32-bit number over R, G, B, A; 0 is "nothing".
export const NO_HIT = -1;
export const MAX_PICK_IDS = 2 ** 32 - 2;

export function encodePickId(id, out = new Uint8Array(4)) {
  const v = id + 1;
  out[0] = v & 255;
  out[1] = (v >>> 8) & 255;
  out[2] = (v >>> 16) & 255;
  out[3] = (v >>> 24) & 255;
  return out;
}

export function decodePickPixel(pixels, offset = 0) {
  const v = (pixels[offset] | (pixels[offset + 1] << 8) | (pixels[offset + 2] << 16)) + pixels[offset + 3] * 2 ** 24;
  return v === 0 ? NO_HIT : v - 1;
}

// The id nearest the centre of a w x h window of RGBA pixels (read around the cursor), so a
// click that lands a pixel or two beside a thin curve or a small point still finds it.
// Ties go to the first in row order. Returns {id, dx, dy} (offset from the centre) or null.
export function nearestPickInWindow(pixels, w, h) {
  const cx = (w - 1) / 2;
  const cy = (h - 1) / 2;
  let best = null;
  let bestD = Infinity;
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const id = decodePickPixel(pixels, 4 * (y * w + x));
      if (id === NO_HIT) continue;
      const d = (x - cx) ** 2 + (y - cy) ** 2;
      if (d < bestD) { bestD = d; best = { id, dx: x - cx, dy: y - cy }; }
    }
  }
  return best;
}

// Contiguous id ranges, one per pickable element set (a structure's triangles, its nodes,
// its edges ...). allocate(count, owner) returns the range's first id; find(id) returns
// {owner, index} with index relative to that range, or null.
export class PickIdRanges {
  constructor() {
    this.bases = [];
    this.counts = [];
    this.owners = [];
    this.next = 0;
  }

  allocate(count, owner) {
    if (this.next + count > MAX_PICK_IDS) throw new RangeError(`more than ${MAX_PICK_IDS} pickable elements`);
    const base = this.next;
    this.bases.push(base);
    this.counts.push(count);
    this.owners.push(owner);
    this.next += count;
    return base;
  }

  find(id) {
    let lo = 0;
    let hi = this.bases.length - 1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (id < this.bases[mid]) hi = mid - 1;
      else if (id >= this.bases[mid] + this.counts[mid]) lo = mid + 1;
      else return { owner: this.owners[mid], index: id - this.bases[mid] };
    }
    return null;
  }

  clear() {
    this.bases.length = 0;
    this.counts.length = 0;
    this.owners.length = 0;
    this.next = 0;
  }
}

// ---------------------------------------------------------------- rays
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const along = (o, d, t) => [o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]];
export const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

// Ray origin + t*dir against triangle (a, b, c), both sides (Moller-Trumbore): t >= 0 of the
// hit, or null. Degenerate triangles miss.
export function rayTriangle(origin, dir, a, b, c) {
  const e1 = sub(b, a);
  const e2 = sub(c, a);
  const p = cross(dir, e2);
  const det = dot(e1, p);
  const scale = Math.abs(dot(e1, e1) * dot(dir, dir)) || 1;
  if (Math.abs(det) <= 1e-14 * scale) return null;
  const inv = 1 / det;
  const s = sub(origin, a);
  const u = dot(s, p) * inv;
  if (u < -1e-9 || u > 1 + 1e-9) return null;
  const q = cross(s, e1);
  const v = dot(dir, q) * inv;
  if (v < -1e-9 || u + v > 1 + 1e-9) return null;
  const t = dot(e2, q) * inv;
  return t >= 0 ? t : null;
}

// The point of segment [a, b] closest to the ray origin + t*dir: {point, fraction (0 at a,
// 1 at b), rayT}. Used for a picked curve edge, which the id buffer already identified.
export function closestPointOnSegmentToRay(origin, dir, a, b) {
  const u = sub(b, a);
  const w = sub(a, origin);
  const A = dot(u, u), B = dot(u, dir), C = dot(dir, dir), D = dot(u, w), E = dot(dir, w);
  const den = A * C - B * B;
  let f = den > 1e-18 * A * C ? (B * E - C * D) / den : 0;
  if (!(A > 0)) f = 0;
  f = Math.min(1, Math.max(0, f));
  const point = along(a, u, f);
  const rayT = dot(sub(point, origin), dir) / (C || 1);
  return { point, fraction: f, rayT };
}

// Plane coordinates where the ray meets the plane origin + s*u + t*v: {s, t, point, rayT},
// or null when the ray is parallel to it. Solves origin + k*dir = o + s*u + t*v (Cramer).
export function rayPlaneCoordinates(origin, dir, plane) {
  const rhs = sub(origin, plane.origin);
  const m = [plane.u, plane.v, [-dir[0], -dir[1], -dir[2]]];
  const det = dot(m[0], cross(m[1], m[2]));
  if (Math.abs(det) < 1e-14 * Math.hypot(...plane.u) * Math.hypot(...plane.v) * Math.hypot(...dir)) return null;
  const s = dot(rhs, cross(m[1], m[2])) / det;
  const t = dot(m[0], cross(rhs, m[2])) / det;
  const k = dot(m[0], cross(m[1], rhs)) / det;
  return { s, t, rayT: k, point: along(origin, dir, k) };
}

// The heatmap cell (i column, j row) containing plane coordinates (s, t), or null outside
// the extent. Row 0 is at t0 (docs/tgvis.md §3.4).
export function heatmapCell(extent, nx, ny, s, t) {
  const fi = ((s - extent.origin[0]) / extent.size[0]) * nx;
  const fj = ((t - extent.origin[1]) / extent.size[1]) * ny;
  if (!(fi >= 0 && fj >= 0 && fi <= nx && fj <= ny)) return null;
  return { i: Math.min(nx - 1, Math.floor(fi)), j: Math.min(ny - 1, Math.floor(fj)) };
}

// The corner of a face nearest to a point: {vertex, distance}.
export function nearestCorner(point, cornerIndices, positions) {
  let best = null;
  for (const v of cornerIndices) {
    const d = distance(point, [positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]]);
    if (!best || d < best.distance) best = { vertex: v, distance: d };
  }
  return best;
}

// ---------------------------------------------------------------- what was hit
// The value of every quantity of a structure at the picked elements. `at` maps locations
// to element indices, e.g. {face: 12, vertex: 40} for a mesh pick: a quantity whose location
// is not in `at` is left out. Values are the file's numbers (f64 as written): a number for
// scalars, [x, y, z] for vectors and [r, g, b] for colours.
export function quantityValuesAt(structure, at) {
  const out = [];
  for (const q of structure.quantities || []) {
    const index = at[q.on];
    if (index === undefined || index === null || index < 0 || index >= q.count) continue;
    const value = q.kind === 'scalar' ? q.values[index]
      : [q.values[3 * index], q.values[3 * index + 1], q.values[3 * index + 2]];
    out.push({ name: q.name, kind: q.kind, on: q.on, index, value });
  }
  return out;
}

export function pointAt(positions, i) {
  return [positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]];
}

// ---------------------------------------------------------------- points on the CPU
// Picking a large point cloud without the id pass: project every point with the camera's
// view-projection matrix (column-major, as three.js stores it) and test its sprite disk
// against the cursor, as the sprite shader would draw it. One tight loop over a million
// points takes milliseconds, where a software rasteriser needs seconds for the id pass.
//   positions: centred float32 (3 per point); cursor (px, py) in drawing-buffer pixels
//   from the bottom-left; radiusPx(w): sprite radius in pixels at clip w; tolerance: how
//   many pixels beside a sprite still count (as the id pass's read window does);
//   keep(x, y, z): false for points the clipping plane cuts away (or null).
// Returns {index, depth (clip w, the view distance), screenDistance} or null. A point whose
// disk covers the cursor beats one that only comes within the tolerance; among those the
// nearest to the camera wins (what the depth test does), among the others the nearest on
// screen.
export function pickPointOnCpu(positions, viewProjection, width, height, px, py, radiusPx, tolerance, keep = null) {
  const m = viewProjection;
  const cx = px + 0.5;
  const cy = py + 0.5;
  let covering = null;
  let near = null;
  for (let i = 0, n = positions.length / 3; i < n; i++) {
    const x = positions[3 * i], y = positions[3 * i + 1], z = positions[3 * i + 2];
    const w = m[3] * x + m[7] * y + m[11] * z + m[15];
    if (!(w > 0)) continue;
    const sx = ((m[0] * x + m[4] * y + m[8] * z + m[12]) / w * 0.5 + 0.5) * width;
    const r = radiusPx(w);
    const dx = sx - cx;
    if (dx > r + tolerance || dx < -r - tolerance) continue;
    const sy = ((m[1] * x + m[5] * y + m[9] * z + m[13]) / w * 0.5 + 0.5) * height;
    const dy = sy - cy;
    const d = Math.hypot(dx, dy);
    if (d > r + tolerance) continue;
    const zc = (m[2] * x + m[6] * y + m[10] * z + m[14]) / w;
    if (zc < -1 || zc > 1) continue;  // outside the near/far planes, as the GPU clips it
    if (keep && !keep(x, y, z)) continue;
    if (d <= r) {
      if (!covering || w < covering.depth) covering = { index: i, depth: w, screenDistance: d };
    } else if (!near || d < near.screenDistance) {
      near = { index: i, depth: w, screenDistance: d };
    }
  }
  return covering || near;
}
