// From a parsed .tgvis structure (web/tgvis.js) to the flat Float32 arrays the GPU draws.
// Pure module (no three.js): node tests check the conversion, and the structure modules
// wrap the results in three.js BufferAttributes.
//
// Positions arrive as f64 and may be far from the origin (survey data, CAD coordinates):
// the viewer subtracts the scene centre in double precision first and converts to float32
// afterwards, so what the GPU sees is small numbers near zero (docs/tgvis.md §3).

// Axis-aligned bounds of every position in the scene, in f64: {min, max, centre, diagonal,
// empty}. Non-finite coordinates (the format forbids them in positions, but be defensive)
// are skipped. A heatmap contributes its four plane corners.
export function sceneBounds(structures) {
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  const add = (x, y, z) => {
    if (!(Number.isFinite(x) && Number.isFinite(y) && Number.isFinite(z))) return;
    if (x < min[0]) min[0] = x; if (x > max[0]) max[0] = x;
    if (y < min[1]) min[1] = y; if (y > max[1]) max[1] = y;
    if (z < min[2]) min[2] = z; if (z > max[2]) max[2] = z;
  };
  for (const s of structures) {
    const p = positionsOf(s);
    if (p) for (let i = 0; i + 2 < p.length; i += 3) add(p[i], p[i + 1], p[i + 2]);
    else if (s.kind === 'heatmap') for (const c of heatmapCorners(s)) add(c[0], c[1], c[2]);
  }
  const empty = min[0] === Infinity;
  if (empty) return { min: [-1, -1, -1], max: [1, 1, 1], centre: [0, 0, 0], diagonal: Math.sqrt(12), empty };
  const centre = [0, 1, 2].map((k) => (min[k] + max[k]) / 2);
  const diagonal = Math.hypot(max[0] - min[0], max[1] - min[1], max[2] - min[2]);
  return { min, max, centre, diagonal, empty };
}

// The vertex/point/node positions of a structure (f64 or f32 view), or null for a heatmap.
export function positionsOf(s) {
  if (s.kind === 'surfaceMesh') return s.vertices;
  if (s.kind === 'pointCloud') return s.points;
  if (s.kind === 'curveNetwork') return s.nodes;
  return null;
}

// positions (x, y, z per element, any float array) minus centre, as a new Float32Array.
export function centredFloat32(positions, centre) {
  const out = new Float32Array(positions.length);
  const [cx, cy, cz] = centre;
  for (let i = 0; i < positions.length; i += 3) {
    out[i] = positions[i] - cx;
    out[i + 1] = positions[i + 1] - cy;
    out[i + 2] = positions[i + 2] - cz;
  }
  return out;
}

// World point of plane coordinates (s, t) on a heatmap's plane.
export function planePoint(plane, s, t) {
  return [0, 1, 2].map((k) => plane.origin[k] + s * plane.u[k] + t * plane.v[k]);
}

// The heatmap's rectangle corners in world coordinates: (s0,t0), (s0+w,t0), (s0+w,t0+h), (s0,t0+h).
export function heatmapCorners(s) {
  const [s0, t0] = s.extent.origin;
  const [w, h] = s.extent.size;
  return [[s0, t0], [s0 + w, t0], [s0 + w, t0 + h], [s0, t0 + h]].map(([a, b]) => planePoint(s.plane, a, b));
}

// ---------------------------------------------------------------- surface meshes
// Triangles of a surface mesh: {triangles: Uint32Array (3 vertex indices each), triangleFace:
// Uint32Array (the face each triangle came from)}. Triangle meshes pass through (no copy);
// polygon faces (CSR offsets/indices) become fans from their first corner, as the format
// says the viewer does (faces are planar and convex or nearly so).
export function meshTriangles(s) {
  if (s.faces.kind === 'triangles') {
    const n = s.faces.indices.length / 3;
    const triangleFace = new Uint32Array(n);
    for (let i = 0; i < n; i++) triangleFace[i] = i;
    return { triangles: s.faces.indices, triangleFace };
  }
  return triangulatePolygons(s.faces.offsets, s.faces.indices);
}

export function triangulatePolygons(offsets, indices) {
  const faceCount = offsets.length - 1;
  let count = 0;
  for (let f = 0; f < faceCount; f++) count += offsets[f + 1] - offsets[f] - 2;
  const triangles = new Uint32Array(3 * count);
  const triangleFace = new Uint32Array(count);
  let t = 0;
  for (let f = 0; f < faceCount; f++) {
    const begin = offsets[f];
    const end = offsets[f + 1];
    for (let k = begin + 1; k + 1 < end; k++) {
      triangles[3 * t] = indices[begin];
      triangles[3 * t + 1] = indices[k];
      triangles[3 * t + 2] = indices[k + 1];
      triangleFace[t++] = f;
    }
  }
  return { triangles, triangleFace };
}

// One unit normal per face (Float32Array, 3 each). Polygons use Newell's method, which
// averages over every corner and so tolerates slightly non-planar faces; a degenerate face
// gets (0, 0, 0).
export function faceNormals(s) {
  const p = s.vertices;
  const out = new Float32Array(3 * s.faceCount);
  const corners = faceCorners(s);
  for (let f = 0; f < s.faceCount; f++) {
    const [begin, end] = corners.range(f);
    let nx = 0, ny = 0, nz = 0;
    for (let k = begin; k < end; k++) {
      const a = 3 * corners.indices[k];
      const b = 3 * corners.indices[k + 1 < end ? k + 1 : begin];
      // Relative to the first corner, so far-from-origin meshes keep their precision.
      const o = 3 * corners.indices[begin];
      const ax = p[a] - p[o], ay = p[a + 1] - p[o + 1], az = p[a + 2] - p[o + 2];
      const bx = p[b] - p[o], by = p[b + 1] - p[o + 1], bz = p[b + 2] - p[o + 2];
      nx += ay * bz - az * by;
      ny += az * bx - ax * bz;
      nz += ax * by - ay * bx;
    }
    const len = Math.hypot(nx, ny, nz);
    if (len > 0) { out[3 * f] = nx / len; out[3 * f + 1] = ny / len; out[3 * f + 2] = nz / len; }
  }
  return out;
}

// Area-weighted vertex normals (Float32Array, 3 per vertex): each face adds its Newell
// vector (the normal scaled by twice the face's area) to each of its corners once. Per face
// rather than per display triangle, so a polygon's fan triangulation does not weigh the
// corner it fans from more than the others.
export function vertexNormals(positions, s) {
  const acc = new Float64Array(3 * s.vertexCount);
  const corners = faceCorners(s);
  const idx = corners.indices;
  for (let f = 0; f < s.faceCount; f++) {
    const [begin, end] = corners.range(f);
    let nx = 0, ny = 0, nz = 0;
    const o = 3 * idx[begin];
    for (let k = begin; k < end; k++) {
      const a = 3 * idx[k];
      const b = 3 * idx[k + 1 < end ? k + 1 : begin];
      const ax = positions[a] - positions[o], ay = positions[a + 1] - positions[o + 1], az = positions[a + 2] - positions[o + 2];
      const bx = positions[b] - positions[o], by = positions[b + 1] - positions[o + 1], bz = positions[b + 2] - positions[o + 2];
      nx += ay * bz - az * by;
      ny += az * bx - ax * bz;
      nz += ax * by - ay * bx;
    }
    for (let k = begin; k < end; k++) {
      const v = 3 * idx[k];
      acc[v] += nx; acc[v + 1] += ny; acc[v + 2] += nz;
    }
  }
  const out = new Float32Array(3 * s.vertexCount);
  for (let i = 0; i < out.length; i += 3) {
    const len = Math.hypot(acc[i], acc[i + 1], acc[i + 2]);
    if (len > 0) { out[i] = acc[i] / len; out[i + 1] = acc[i + 1] / len; out[i + 2] = acc[i + 2] / len; }
  }
  return out;
}

// Uniform access to faces' corner lists for both face kinds.
export function faceCorners(s) {
  if (s.faces.kind === 'triangles') {
    return { indices: s.faces.indices, range: (f) => [3 * f, 3 * f + 3] };
  }
  const { offsets, indices } = s.faces;
  return { indices, range: (f) => [offsets[f], offsets[f + 1]] };
}

// Face centroids (mean of the corners) in f64, relative to `centre`: Float64Array, 3 per face.
export function faceCentroids(s, centre = [0, 0, 0]) {
  const p = s.vertices;
  const corners = faceCorners(s);
  const out = new Float64Array(3 * s.faceCount);
  for (let f = 0; f < s.faceCount; f++) {
    const [begin, end] = corners.range(f);
    for (let k = begin; k < end; k++) {
      const v = 3 * corners.indices[k];
      for (let c = 0; c < 3; c++) out[3 * f + c] += p[v + c];
    }
    for (let c = 0; c < 3; c++) out[3 * f + c] = out[3 * f + c] / (end - begin) - centre[c];
  }
  return out;
}

// The arrays one surface mesh is drawn from. Every triangle corner is its own GPU vertex
// (non-indexed), because face quantities and flat normals are per face: a shared vertex
// would need a different colour or normal in each face around it (Polyscope does the same).
//   centre: subtracted in f64 before the float32 conversion
//   shading: 'smooth' (area-weighted vertex normals) or 'flat' (one normal per face)
//   colors: null, or {on: 'vertex'|'face', rgb: Float32Array (3 per element, linear light)}
// Returns {position, normal, color (or null), triangleFace, triangles}; triangle t's
// corners are GPU vertices 3t, 3t+1, 3t+2, which is how id-buffer picking finds the face.
export function meshDisplayBuffers(s, centre, { shading = 'smooth', colors = null, triangulation = null } = {}) {
  const { triangles, triangleFace } = triangulation || meshTriangles(s);
  const corners = triangles.length;
  const local = centredFloat32(s.vertices, centre);
  const position = new Float32Array(3 * corners);
  const normal = new Float32Array(3 * corners);
  const color = colors ? new Float32Array(3 * corners) : null;
  const perVertex = shading === 'flat' ? null : vertexNormals(local, s);
  const perFace = shading === 'flat' ? faceNormals(s) : null;
  for (let c = 0; c < corners; c++) {
    const v = triangles[c];
    const f = triangleFace[(c / 3) | 0];
    const o = 3 * c;
    position[o] = local[3 * v]; position[o + 1] = local[3 * v + 1]; position[o + 2] = local[3 * v + 2];
    const nSrc = perFace ? perFace : perVertex;
    const ni = perFace ? 3 * f : 3 * v;
    normal[o] = nSrc[ni]; normal[o + 1] = nSrc[ni + 1]; normal[o + 2] = nSrc[ni + 2];
  }
  if (color) cornerColors(triangles, triangleFace, colors, color);
  return { position, normal, color, triangleFace, triangles };
}

// Per-corner colours of a non-indexed triangle list (see meshDisplayBuffers) from per-vertex
// or per-face colours {on, rgb}: a colour change rewrites only this attribute.
export function cornerColors(triangles, triangleFace, colors, out = new Float32Array(3 * triangles.length)) {
  const rgb = colors.rgb;
  const byFace = colors.on === 'face';
  for (let c = 0; c < triangles.length; c++) {
    const i = 3 * (byFace ? triangleFace[(c / 3) | 0] : triangles[c]);
    out[3 * c] = rgb[i]; out[3 * c + 1] = rgb[i + 1]; out[3 * c + 2] = rgb[i + 2];
  }
  return out;
}

// Each undirected edge of the faces once (Uint32Array, 2 vertex indices each, smaller
// first), for the edge overlay: polygon sides only, not the fan diagonals added for display.
// Sorting packed keys instead of a Map keeps a million-face mesh under a second.
export function meshEdges(s) {
  const corners = faceCorners(s);
  const total = corners.indices.length;
  const keys = new Float64Array(total);
  const V = Math.max(1, s.vertexCount);
  let n = 0;
  for (let f = 0; f < s.faceCount; f++) {
    const [begin, end] = corners.range(f);
    for (let k = begin; k < end; k++) {
      const a = corners.indices[k];
      const b = corners.indices[k + 1 < end ? k + 1 : begin];
      if (a === b) continue;
      keys[n++] = a < b ? a * V + b : b * V + a;  // exact: V^2 < 2^53 for V < 9.4e7
    }
  }
  const sorted = keys.subarray(0, n).sort();
  const out = [];
  for (let i = 0; i < n; i++) if (i === 0 || sorted[i] !== sorted[i - 1]) out.push(sorted[i]);
  const edges = new Uint32Array(2 * out.length);
  out.forEach((key, i) => { edges[2 * i] = Math.floor(key / V); edges[2 * i + 1] = key % V; });
  return edges;
}

// ---------------------------------------------------------------- quantities
// The quantity shown when a structure opens: the last enabled scalar or colour quantity
// (docs/tgvis.md §4: "the viewer shows the last one"), or null.
export function initialColorQuantity(s) {
  let shown = null;
  for (const q of s.quantities || []) if (q.enabled && (q.kind === 'scalar' || q.kind === 'color')) shown = q;
  return shown;
}

// ---------------------------------------------------------------- vectors as arrows
// Instance matrices (Float32Array, 16 per arrow, column-major as three.js stores them) that
// map a unit arrow along +Y with its base at the origin onto each vector: base at bases[i]
// (already centred), direction v[i], length scale*|v[i]|, thickness `radius`. Zero vectors
// get a zero matrix (nothing drawn). Returns {matrices, count}.
export function arrowInstanceMatrices(bases, vectors, scale, radius) {
  const n = vectors.length / 3;
  const m = new Float32Array(16 * n);
  for (let i = 0; i < n; i++) {
    const vx = vectors[3 * i], vy = vectors[3 * i + 1], vz = vectors[3 * i + 2];
    const len = Math.hypot(vx, vy, vz);
    const o = 16 * i;
    if (!(len > 0)) continue;
    // Y axis of the instance: the vector itself (length scale*|v|); X and Z: any unit
    // vectors orthogonal to it, scaled to the arrow's radius.
    const dx = vx / len, dy = vy / len, dz = vz / len;
    // Pick the coordinate axis least aligned with d for a stable cross product.
    let ax = 0, ay = 0, az = 0;
    if (Math.abs(dx) <= Math.abs(dy) && Math.abs(dx) <= Math.abs(dz)) ax = 1;
    else if (Math.abs(dy) <= Math.abs(dz)) ay = 1;
    else az = 1;
    let xx = ay * dz - az * dy, xy = az * dx - ax * dz, xz = ax * dy - ay * dx;
    const xl = Math.hypot(xx, xy, xz);
    xx /= xl; xy /= xl; xz /= xl;
    const zx = xy * dz - xz * dy, zy = xz * dx - xx * dz, zz = xx * dy - xy * dx;
    const L = scale * len;
    m[o] = xx * radius; m[o + 1] = xy * radius; m[o + 2] = xz * radius;
    m[o + 4] = dx * L; m[o + 5] = dy * L; m[o + 6] = dz * L;
    m[o + 8] = zx * radius; m[o + 9] = zy * radius; m[o + 10] = zz * radius;
    m[o + 12] = bases[3 * i]; m[o + 13] = bases[3 * i + 1]; m[o + 14] = bases[3 * i + 2]; m[o + 15] = 1;
  }
  return { matrices: m, count: n };
}

// Arrow length scale when the file gives none: the longest arrow is 5 % of the scene's
// bounding-box diagonal (docs/tgvis.md §4.2).
export function automaticLengthScale(vectors, diagonal) {
  let longest = 0;
  for (let i = 0; i < vectors.length; i += 3) {
    const l = Math.hypot(vectors[i], vectors[i + 1], vectors[i + 2]);
    if (l > longest) longest = l;
  }
  return longest > 0 ? (0.05 * diagonal) / longest : 1;
}

// Instance matrices for cylinders along each edge (unit cylinder along +Y, height 1, base
// at y = 0, radius 1): the same construction as arrows with the edge as the vector.
export function edgeCylinderMatrices(nodesLocal, edges, radius) {
  const n = edges.length / 2;
  const bases = new Float32Array(3 * n);
  const dirs = new Float32Array(3 * n);
  for (let e = 0; e < n; e++) {
    const a = 3 * edges[2 * e], b = 3 * edges[2 * e + 1];
    for (let k = 0; k < 3; k++) {
      bases[3 * e + k] = nodesLocal[a + k];
      dirs[3 * e + k] = nodesLocal[b + k] - nodesLocal[a + k];
    }
  }
  return arrowInstanceMatrices(bases, dirs, 1, radius).matrices;
}

// ---------------------------------------------------------------- curve networks
// Colours of a curve network's node spheres and edge tubes (linear, 3 each) from a node or
// edge colour source {on, rgb}. Node colours colour each edge with the mean of its two
// ends; edge colours colour each node with the mean of its edges, so joints blend in.
// Nodes without edges keep baseRgb.
export function curveInstanceColors(edges, nodeCount, colors, baseRgb) {
  const edgeCount = edges.length / 2;
  const nodeRgb = new Float32Array(3 * nodeCount);
  const edgeRgb = new Float32Array(3 * edgeCount);
  if (!colors) {
    for (let i = 0; i < nodeCount; i++) nodeRgb.set(baseRgb, 3 * i);
    for (let e = 0; e < edgeCount; e++) edgeRgb.set(baseRgb, 3 * e);
    return { nodeRgb, edgeRgb };
  }
  const rgb = colors.rgb;
  if (colors.on === 'node') {
    nodeRgb.set(rgb.subarray ? rgb.subarray(0, 3 * nodeCount) : rgb.slice(0, 3 * nodeCount));
    for (let e = 0; e < edgeCount; e++) {
      const a = 3 * edges[2 * e], b = 3 * edges[2 * e + 1];
      for (let k = 0; k < 3; k++) edgeRgb[3 * e + k] = 0.5 * (rgb[a + k] + rgb[b + k]);
    }
  } else {
    edgeRgb.set(rgb.subarray ? rgb.subarray(0, 3 * edgeCount) : rgb.slice(0, 3 * edgeCount));
    const sum = new Float64Array(3 * nodeCount);
    const count = new Uint32Array(nodeCount);
    for (let e = 0; e < edgeCount; e++) {
      for (const n of [edges[2 * e], edges[2 * e + 1]]) {
        count[n]++;
        for (let k = 0; k < 3; k++) sum[3 * n + k] += rgb[3 * e + k];
      }
    }
    for (let i = 0; i < nodeCount; i++) {
      for (let k = 0; k < 3; k++) nodeRgb[3 * i + k] = count[i] ? sum[3 * i + k] / count[i] : baseRgb[k];
    }
  }
  return { nodeRgb, edgeRgb };
}

// Instance matrices (16 each) for node spheres: a unit sphere moved to each node and
// scaled to the radius.
export function nodeSphereMatrices(nodesLocal, radius) {
  const n = nodesLocal.length / 3;
  const m = new Float32Array(16 * n);
  for (let i = 0; i < n; i++) {
    const o = 16 * i;
    m[o] = radius; m[o + 5] = radius; m[o + 10] = radius; m[o + 15] = 1;
    m[o + 12] = nodesLocal[3 * i]; m[o + 13] = nodesLocal[3 * i + 1]; m[o + 14] = nodesLocal[3 * i + 2];
  }
  return m;
}

// ---------------------------------------------------------------- level of detail
// An ordering of 0..n-1 whose every prefix is spread evenly over the whole range: index
// i*stride mod n with stride near n/golden ratio and coprime to n (so it is a permutation).
// Drawing the first m of these indices shows an even m/n sample of a point cloud whatever
// order the file lists its points in (files are often sorted spatially, so the first m
// points alone would show one corner).
export function spreadOrder(n) {
  const order = new Uint32Array(n);
  if (n === 0) return order;
  const gcd = (a, b) => { while (b) [a, b] = [b, a % b]; return a; };
  let stride = Math.max(1, Math.round(n * 0.6180339887498949));
  while (gcd(stride, n) !== 1) stride++;
  let k = 0;
  for (let i = 0; i < n; i++) {
    order[i] = k;
    k += stride;
    if (k >= n) k -= n;
  }
  return order;
}
