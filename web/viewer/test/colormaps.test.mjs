// The viewer's colormaps (web/viewer/colormaps.js): endpoints against matplotlib's and
// ColorBrewer's published colours, monotonic lightness where the map promises it, NaN and
// range handling of scalarColors, colour-space conversion, number formatting.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import {
  COLORMAP_NAMES, NO_DATA_RGB, colormapRGB, colormapTable, dataRange, formatNumber,
  linearToSrgb, scalarColors, srgbToLinear,
} from '../colormaps.js';
import { COLORMAPS as FORMAT_COLORMAPS } from '../../tgvis.js';

const close = (got, want, tol, what) => {
  got.forEach((g, i) => assert.ok(Math.abs(g - want[i]) <= tol, `${what}: channel ${i} is ${g}, expected ${want[i]} ± ${tol}`));
};
// Relative luminance of an sRGB colour (a stand-in for lightness ordering).
const luminance = ([r, g, b]) => 0.2126 * srgbToLinear(r) + 0.7152 * srgbToLinear(g) + 0.0722 * srgbToLinear(b);

describe('colormaps', () => {
  test('every colormap of the format is here', () => {
    assert.deepEqual([...COLORMAP_NAMES].sort(), [...FORMAT_COLORMAPS].sort());
  });

  test('endpoints match the reference maps', () => {
    // matplotlib's _cm_listed values at 0 and 1; ColorBrewer's first and last classes.
    const refs = {
      viridis: [[0.267004, 0.004874, 0.329415], [0.993248, 0.906157, 0.143936]],
      plasma: [[0.050383, 0.029803, 0.527975], [0.940015, 0.975158, 0.131326]],
      magma: [[0.001462, 0.000466, 0.013866], [0.987053, 0.991438, 0.749504]],
      inferno: [[0.001462, 0.000466, 0.013866], [0.988362, 0.998364, 0.644924]],
      blues: [[0xf7 / 255, 0xfb / 255, 1], [0x08 / 255, 0x30 / 255, 0x6b / 255]],
      reds: [[1, 0xf5 / 255, 0xf0 / 255], [0x67 / 255, 0, 0x0d / 255]],
      greys: [[1, 1, 1], [0, 0, 0]],
      coolwarm: [[0.230, 0.299, 0.754], [0.706, 0.016, 0.150]],
      jet: [[0, 0, 0.5], [0.5, 0, 0]],
      turbo: [[0.18995, 0.07176, 0.23217], [0.4796, 0.01583, 0.01055]],
    };
    for (const [name, [lo, hi]] of Object.entries(refs)) {
      const tol = name === 'turbo' ? 0.13 : 0.02;  // turbo: Google's degree-5 fit drifts most at the ends
      close(colormapRGB(name, 0), lo, tol, `${name}(0)`);
      close(colormapRGB(name, 1), hi, tol, `${name}(1)`);
    }
  });

  test('viridis mid-point and coolwarm centre', () => {
    close(colormapRGB('viridis', 0.5), [0.128729, 0.563265, 0.551229], 0.02, 'viridis(0.5)');
    // Moreland's map passes through a light, almost neutral grey at its centre.
    const mid = colormapRGB('coolwarm', 0.5);
    assert.ok(Math.max(...mid) - Math.min(...mid) < 0.06, `coolwarm(0.5) = ${mid} is not neutral`);
    assert.ok(luminance(mid) > 0.6, 'coolwarm(0.5) is light');
  });

  test('sequential maps change lightness monotonically', () => {
    for (const [name, sign] of [['viridis', 1], ['magma', 1], ['inferno', 1], ['blues', -1], ['reds', -1], ['greys', -1], ['greens', -1]]) {
      let prev = luminance(colormapRGB(name, 0));
      for (let i = 1; i <= 50; i++) {
        const l = luminance(colormapRGB(name, i / 50));
        assert.ok(sign * (l - prev) > -1e-3, `${name} lightness turns at t = ${i / 50}`);
        prev = l;
      }
    }
  });

  test('coolwarm is symmetric in lightness about its centre', () => {
    for (const t of [0, 0.1, 0.25, 0.4]) {
      assert.ok(Math.abs(luminance(colormapRGB('coolwarm', t)) - luminance(colormapRGB('coolwarm', 1 - t))) < 0.05, `t = ${t}`);
    }
  });

  test('an unknown name draws as viridis; t is clamped', () => {
    assert.deepEqual(colormapRGB('rainbowish', 0.3), colormapRGB('viridis', 0.3));
    assert.deepEqual(colormapRGB('viridis', -2), colormapRGB('viridis', 0));
    assert.deepEqual(colormapRGB('viridis', 7), colormapRGB('viridis', 1));
  });

  test('colormapTable samples evenly', () => {
    const t = colormapTable('reds', 5);
    assert.equal(t.length, 15);
    close(Array.from(t.subarray(6, 9)), colormapRGB('reds', 0.5), 1e-6, 'entry 2');
  });
});

describe('scalarColors', () => {
  test('values map through the range, clamped, NaN grey', () => {
    const v = new Float64Array([0, 5, 10, -3, 20, NaN]);
    const c = scalarColors(v, [0, 10], 'greys');
    const at = (i) => Array.from(c.subarray(3 * i, 3 * i + 3));
    close(at(0), [1, 1, 1], 1e-6, 'min');
    close(at(2), [0, 0, 0], 1e-6, 'max');
    close(at(1), colormapRGB('greys', 0.5), 2e-3, 'middle');
    assert.deepEqual(at(3), at(0), 'below the range clamps to the low end');
    assert.deepEqual(at(4), at(2), 'above the range clamps to the high end');
    close(at(5), NO_DATA_RGB, 1e-6, 'NaN');
  });

  test('a zero-width range draws the middle colour; linear output converts', () => {
    const c = scalarColors([3, 3], [3, 3], 'greys');
    close(Array.from(c.subarray(0, 3)), colormapRGB('greys', 0.5), 2e-3, 'flat field');
    const lin = scalarColors([0], [0, 1], 'viridis', { linear: true });
    close(Array.from(lin), colormapRGB('viridis', 0).map(srgbToLinear), 1e-3, 'linear');
  });

  test('a million values take well under a second', () => {
    const v = new Float64Array(1_000_000).map((_, i) => Math.sin(i));
    const t0 = performance.now();
    scalarColors(v, [-1, 1], 'coolwarm', { linear: true });
    assert.ok(performance.now() - t0 < 1000);
  });
});

describe('helpers', () => {
  test('dataRange ignores NaN and infinities', () => {
    assert.deepEqual(dataRange([3, NaN, -1, 2]), [-1, 3]);
    assert.deepEqual(dataRange([NaN, NaN]), [0, 0]);
    assert.deepEqual(dataRange([1, Infinity, -Infinity, 4]), [1, 4]);
    assert.deepEqual(dataRange(new Float64Array(0)), [0, 0]);
  });

  test('sRGB <-> linear round-trips', () => {
    for (const c of [0, 0.01, 0.2, 0.5, 0.9, 1]) assert.ok(Math.abs(linearToSrgb(srgbToLinear(c)) - c) < 1e-12);
    assert.ok(Math.abs(srgbToLinear(0.5) - 0.21404) < 1e-4);
  });

  test('formatNumber', () => {
    assert.equal(formatNumber(3), '3');
    assert.equal(formatNumber(1 / 3), '0.333333');
    assert.equal(formatNumber(1e-7), '1e-7');
    assert.equal(formatNumber(NaN), 'NaN (no data)');
  });
});
