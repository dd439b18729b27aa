// Picking math (web/viewer/picking.js): id <-> pixel encoding as the pick shaders write it,
// id ranges, the nearest id in a pixel window, ray against triangle / segment / plane,
// heatmap cells, and quantity values at a picked element.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import {
  NO_HIT, PickIdRanges, closestPointOnSegmentToRay, pickPointOnCpu, decodePickPixel, encodePickId, heatmapCell, nearestCorner,
  nearestPickInWindow, quantityValuesAt, rayPlaneCoordinates, rayTriangle,
} from '../picking.js';

// What the pick shader writes for an id: (id+1) split into bytes, each as byte/255, then
// stored by an RGBA8 target as round(value * 255).
function shaderPixel(id) {
  const v = id + 1;
  return [v & 255, (v >>> 8) & 255, (v >>> 16) & 255, Math.floor(v / 2 ** 24) & 255].map((b) => Math.round((b / 255) * 255));
}

describe('ids in pixels', () => {
  test('round trip for small, 24-bit and 32-bit ids; 0 is nothing', () => {
    for (const id of [0, 1, 254, 255, 256, 65535, 999_999, 2 ** 24 - 1, 2 ** 24, 2 ** 31 + 5, 2 ** 32 - 2]) {
      assert.equal(decodePickPixel(encodePickId(id)), id, `id ${id}`);
      assert.equal(decodePickPixel(Uint8Array.from(shaderPixel(id))), id, `shader pixel of ${id}`);
    }
    assert.equal(decodePickPixel(new Uint8Array(4)), NO_HIT);
  });

  test('the nearest id to the window centre wins', () => {
    const w = 5, h = 5;
    const px = new Uint8Array(4 * w * h);
    const put = (x, y, id) => px.set(encodePickId(id), 4 * (y * w + x));
    put(0, 0, 7);
    put(3, 2, 42);  // one pixel right of centre (2, 2)
    assert.deepEqual(nearestPickInWindow(px, w, h), { id: 42, dx: 1, dy: 0 });
    put(2, 2, 5);
    assert.equal(nearestPickInWindow(px, w, h).id, 5);
    assert.equal(nearestPickInWindow(new Uint8Array(4 * 9), 3, 3), null);
  });

  test('ranges map global ids back to their owner and element', () => {
    const r = new PickIdRanges();
    const mesh = { name: 'mesh' };
    const pts = { name: 'pts' };
    assert.equal(r.allocate(12, mesh), 0);
    assert.equal(r.allocate(0, { name: 'empty' }), 12);
    assert.equal(r.allocate(1_000_000, pts), 12);
    assert.deepEqual(r.find(11), { owner: mesh, index: 11 });
    assert.deepEqual(r.find(12), { owner: pts, index: 0 });
    assert.deepEqual(r.find(1_000_011), { owner: pts, index: 999_999 });
    assert.equal(r.find(1_000_012), null);
    r.clear();
    assert.equal(r.find(0), null);
  });
});

describe('rays', () => {
  test('ray against a triangle, both sides, misses outside', () => {
    const a = [0, 0, 0], b = [1, 0, 0], c = [0, 1, 0];
    assert.equal(rayTriangle([0.2, 0.2, 5], [0, 0, -1], a, b, c), 5);
    assert.equal(rayTriangle([0.2, 0.2, -2], [0, 0, 1], a, b, c), 2, 'back side');
    assert.equal(rayTriangle([0.8, 0.8, 5], [0, 0, -1], a, b, c), null, 'outside');
    assert.equal(rayTriangle([0.2, 0.2, 5], [0, 0, 1], a, b, c), null, 'behind the origin');
    assert.equal(rayTriangle([0.2, 0.2, 5], [1, 0, 0], a, b, c), null, 'parallel');
  });

  test('far from the origin the f64 hit stays exact', () => {
    const F = 1e8;
    const t = rayTriangle([F + 0.25, 0.25, 10], [0, 0, -1], [F, 0, 1], [F + 1, 0, 1], [F, 1, 1]);
    assert.equal(t, 9);
  });

  test('closest point of a segment to a ray, clamped to the segment', () => {
    const r = closestPointOnSegmentToRay([0, 0, 5], [0, 0, -1], [-1, 0, 0], [1, 0, 0]);
    assert.deepEqual(r.point, [0, 0, 0]);
    assert.equal(r.fraction, 0.5);
    const end = closestPointOnSegmentToRay([5, 1, 5], [0, 0, -1], [-1, 0, 0], [1, 0, 0]);
    assert.deepEqual(end.point, [1, 0, 0]);
    assert.equal(end.fraction, 1);
  });

  test('ray meets a tilted plane at plane coordinates (s, t)', () => {
    const plane = { origin: [0, 0, 1], u: [1, 0, 0], v: [0, Math.SQRT1_2, Math.SQRT1_2] };
    const hit = rayPlaneCoordinates([0.3, 0, 10], [0, 0, -1], plane);
    assert.ok(Math.abs(hit.s - 0.3) < 1e-12);
    assert.ok(Math.abs(hit.t) < 1e-12);
    assert.ok(Math.abs(hit.point[2] - 1) < 1e-12);
    assert.equal(rayPlaneCoordinates([0, 0, 10], [1, 0, 0], plane), null, 'parallel');
  });

  test('heatmap cells: row 0 at the bottom, the far edges belong to the last cell', () => {
    const extent = { origin: [-1, -1], size: [2, 1] };
    assert.deepEqual(heatmapCell(extent, 4, 2, -0.9, -0.9), { i: 0, j: 0 });
    assert.deepEqual(heatmapCell(extent, 4, 2, 0.6, -0.2), { i: 3, j: 1 });
    assert.deepEqual(heatmapCell(extent, 4, 2, 1, 0), { i: 3, j: 1 });
    assert.equal(heatmapCell(extent, 4, 2, 1.01, 0), null);
    assert.equal(heatmapCell(extent, 4, 2, 0, NaN), null);
  });

  test('nearest corner of a face', () => {
    const p = Float64Array.from([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]);
    assert.equal(nearestCorner([0.9, 0.2, 0], [0, 1, 2, 3], p).vertex, 1);
  });
});

describe('values at a pick', () => {
  test('every quantity on the picked locations, with the file\'s numbers', () => {
    const s = {
      quantities: [
        { kind: 'scalar', name: 'h', on: 'vertex', count: 3, values: Float64Array.from([0.1, 0.2, 1 / 3]) },
        { kind: 'vector', name: 'n', on: 'face', count: 1, values: Float64Array.from([0, 0, 1]) },
        { kind: 'color', name: 'c', on: 'face', count: 1, values: Float32Array.from([1, 0.5, 0]) },
        { kind: 'scalar', name: 'other', on: 'edge', count: 2, values: Float64Array.from([5, 6]) },
      ],
    };
    assert.deepEqual(quantityValuesAt(s, { vertex: 2, face: 0 }), [
      { name: 'h', kind: 'scalar', on: 'vertex', index: 2, value: 1 / 3 },
      { name: 'n', kind: 'vector', on: 'face', index: 0, value: [0, 0, 1] },
      { name: 'c', kind: 'color', on: 'face', index: 0, value: [1, 0.5, 0] },
    ]);
    assert.deepEqual(quantityValuesAt(s, { vertex: 9 }), [], 'an out-of-range index reports nothing');
  });
});

describe('points picked on the CPU', () => {
  // A camera at the origin looking down -z with a 90-degree field of view, aspect 1, near
  // 0.1, far 100: the view-projection matrix in three.js's column-major layout.
  const n = 0.1, f = 100;
  const VP = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -(f + n) / (f - n), -1, 0, 0, (-2 * f * n) / (f - n), 0];
  const radius = () => 2;

  test('the covering point nearest the camera wins', () => {
    // Three points on the view axis (the centre pixel of a 100 x 100 view) and one aside.
    const p = Float32Array.from([0, 0, -10, 0, 0, -5, 0, 0, -20, 3, 0, -5]);
    const hit = pickPointOnCpu(p, VP, 100, 100, 49.5, 49.5, radius, 4);
    assert.equal(hit.index, 1);
    assert.ok(Math.abs(hit.depth - 5) < 1e-6);
  });

  test('within the tolerance the nearest on screen; behind the camera or clipped: nothing', () => {
    const p = Float32Array.from([0.2, 0, -1, 0.3, 0, -1]);  // 10 and 15 pixels right of centre
    const hit = pickPointOnCpu(p, VP, 100, 100, 50, 50, radius, 9);
    assert.equal(hit.index, 0);
    assert.equal(pickPointOnCpu(p, VP, 100, 100, 50, 50, radius, 2), null);
    assert.equal(pickPointOnCpu(Float32Array.from([0, 0, 5]), VP, 100, 100, 50, 50, radius, 4), null);
    const keep = (x, y, z) => z < -7;
    assert.equal(pickPointOnCpu(Float32Array.from([0, 0, -5, 0, 0, -10]), VP, 100, 100, 50, 50, radius, 4, keep).index, 1);
  });
});
