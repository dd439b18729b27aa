// Colormaps of .tgvis 1.0 (docs/tgvis.md §4.1), computed rather than loaded from images, and
// the mapping of scalar values to colours. Pure module (no three.js) so node tests cover it.
//
// All colours here are sRGB components in [0, 1], the space the format and CSS use; the
// viewer converts to three.js's linear working space with srgbToLinear.

// Degree-6 polynomial fits of matplotlib's perceptually uniform maps (Matt Zucker's fits,
// max error well under one 8-bit step): c0 + t c1 + ... + t^6 c6 per channel.
const POLYNOMIALS = {
  viridis: [
    [0.2777273272234177, 0.005407344544966578, 0.3340998053353061],
    [0.1050930431085774, 1.404613529898575, 1.384590162594685],
    [-0.3308618287255563, 0.214847559468213, 0.09509516302823659],
    [-4.634230498983486, -5.799100973351585, -19.33244095627987],
    [6.228269936347081, 14.17993336680509, 56.69055260068105],
    [4.776384997670288, -13.74514537774601, -65.35303263337234],
    [-5.435455855934631, 4.645852612178535, 26.3124352495832],
  ],
  plasma: [
    [0.05873234392399702, 0.02333670892565664, 0.5433401826748754],
    [2.176514634195958, 0.2383834171260182, 0.7539604599784036],
    [-2.689460476458034, -7.455851135738909, 3.110799939717086],
    [6.130348345893603, 42.3461881477227, -28.51885465332158],
    [-11.10743619062271, -82.66631109428045, 60.13984767418263],
    [10.02306557647065, 71.41361770095349, -54.07218655560067],
    [-3.658713842777788, -22.93153465461149, 18.19190778539828],
  ],
  magma: [
    [-0.002136485053939582, -0.000749655052795221, -0.005386127855323933],
    [0.2516605407371642, 0.6775232436837668, 2.494026599312351],
    [8.353717279216625, -3.577719514958484, 0.3144679030132573],
    [-27.66873308576866, 14.26473078096533, -13.64921318813922],
    [52.17613981234068, -27.94360607168351, 12.94416944238394],
    [-50.76852536473588, 29.04658282127291, 4.23415299384598],
    [18.65570506591883, -11.48977351997711, -5.601961508734096],
  ],
  inferno: [
    [0.0002189403691192265, 0.001651004631001012, -0.01948089843709184],
    [0.1065134194856116, 0.5639564367884091, 3.932712388889277],
    [11.60249308247187, -3.972853965665698, -15.9423941062914],
    [-41.70399613139459, 17.43639888205313, 44.35414519872813],
    [77.162935699427, -33.40235894210092, -81.80730925738993],
    [-71.31942824499214, 32.62606426397723, 73.20951985803202],
    [25.13112622477341, -12.24266895238567, -23.07032500287172],
  ],
  // Google's degree-5 fit of Turbo (Mikhailov 2019), same evaluation.
  turbo: [
    [0.13572138, 0.09140261, 0.1066733],
    [4.6153926, 2.19418839, 12.64194608],
    [-42.66032258, 4.84296658, -60.58204836],
    [132.13108234, -14.18503333, 110.36276771],
    [-152.94239396, 4.27729857, -89.90310912],
    [59.28637943, 2.82956604, 27.34824973],
  ],
};

// ColorBrewer's 9-class sequential schemes, interpolated linearly in sRGB between the
// classes (what matplotlib does for its Blues, Reds, Greens, Greys).
const BREWER = {
  blues: ['f7fbff', 'deebf7', 'c6dbef', '9ecae1', '6baed6', '4292c6', '2171b5', '08519c', '08306b'],
  reds: ['fff5f0', 'fee0d2', 'fcbba1', 'fc9272', 'fb6a4a', 'ef3b2c', 'cb181d', 'a50f15', '67000d'],
  greens: ['f7fcf5', 'e5f5e0', 'c7e9c0', 'a1d99b', '74c476', '41ab5d', '238b45', '006d2c', '00441b'],
  greys: ['ffffff', 'f0f0f0', 'd9d9d9', 'bdbdbd', '969696', '737373', '525252', '252525', '000000'],
};
const BREWER_RGB = Object.fromEntries(Object.entries(BREWER).map(([name, hexes]) => [
  name, hexes.map((h) => [0, 2, 4].map((k) => parseInt(h.slice(k, k + 2), 16) / 255)),
]));

export const COLORMAP_NAMES = Object.freeze(['viridis', 'plasma', 'magma', 'inferno', 'coolwarm', 'blues',
  'reds', 'greens', 'greys', 'jet', 'turbo']);
// "no data" (NaN) colour: a neutral grey, as docs/tgvis.md §4.1 says.
export const NO_DATA_RGB = Object.freeze([0.5, 0.5, 0.5]);

const clamp01 = (x) => (x < 0 ? 0 : x > 1 ? 1 : x);

export function srgbToLinear(c) {
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
}
export function linearToSrgb(c) {
  return c <= 0.0031308 ? c * 12.92 : 1.055 * c ** (1 / 2.4) - 0.055;
}

// ---------------------------------------------------------------- coolwarm
// Kenneth Moreland's diverging map ("Diverging Color Maps for Scientific Visualization",
// 2009): the two end colours interpolated in his Msh space (polar CIELAB) through an
// unsaturated white-ish midpoint, which keeps lightness symmetric about the centre.
const D65 = [0.95047, 1.0, 1.08883];
function srgbToLab([r, g, b]) {
  const [R, G, B] = [r, g, b].map(srgbToLinear);
  const xyz = [
    0.4124564 * R + 0.3575761 * G + 0.1804375 * B,
    0.2126729 * R + 0.7151522 * G + 0.072175 * B,
    0.0193339 * R + 0.119192 * G + 0.9503041 * B,
  ];
  const f = (t) => (t > 216 / 24389 ? Math.cbrt(t) : (24389 / 27 * t + 16) / 116);
  const [fx, fy, fz] = xyz.map((v, i) => f(v / D65[i]));
  return [116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)];
}
function labToSrgb([L, a, b]) {
  const fy = (L + 16) / 116;
  const fx = fy + a / 500;
  const fz = fy - b / 200;
  const inv = (t) => (t ** 3 > 216 / 24389 ? t ** 3 : (116 * t - 16) / (24389 / 27));
  const [X, Y, Z] = [fx, fy, fz].map((t, i) => inv(t) * D65[i]);
  const lin = [
    3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z,
    -0.969266 * X + 1.8760108 * Y + 0.041556 * Z,
    0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z,
  ];
  return lin.map((c) => clamp01(linearToSrgb(clamp01(c))));
}
function labToMsh([L, a, b]) {
  const M = Math.hypot(L, a, b);
  return [M, M > 0 ? Math.acos(L / M) : 0, Math.atan2(b, a)];
}
function mshToLab([M, s, h]) {
  return [M * Math.cos(s), M * Math.sin(s) * Math.cos(h), M * Math.sin(s) * Math.sin(h)];
}
function adjustHue([M, s, h], unsaturatedM) {
  if (M >= unsaturatedM) return h;
  const spin = (s * Math.sqrt(unsaturatedM ** 2 - M ** 2)) / (M * Math.sin(s));
  return h > -Math.PI / 3 ? h + spin : h - spin;
}
function divergingMsh(rgb1, rgb2, t) {
  let m1 = labToMsh(srgbToLab(rgb1));
  let m2 = labToMsh(srgbToLab(rgb2));
  if (m1[1] > 0.05 && m2[1] > 0.05 && Math.abs(m1[2] - m2[2]) > Math.PI / 3) {
    const mid = Math.max(m1[0], m2[0], 88);
    if (t < 0.5) { m2 = [mid, 0, 0]; t *= 2; } else { m1 = [mid, 0, 0]; t = 2 * t - 1; }
  }
  if (m1[1] < 0.05 && m2[1] > 0.05) m1[2] = adjustHue(m2, m1[0]);
  else if (m2[1] < 0.05 && m1[1] > 0.05) m2[2] = adjustHue(m1, m2[0]);
  const msh = [0, 1, 2].map((k) => (1 - t) * m1[k] + t * m2[k]);
  return labToSrgb(mshToLab(msh));
}
// The Msh evaluation is a few dozen flops with cbrt/acos; scalar fields of a million values
// go through a 1024-entry table of it instead (well below one 8-bit step apart).
const COOLWARM_LOW = [0.230, 0.299, 0.754];
const COOLWARM_HIGH = [0.706, 0.016, 0.150];
let coolwarmTable = null;
function coolwarm(t, out) {
  if (!coolwarmTable) {
    const n = 1024;
    coolwarmTable = new Float32Array(3 * n);
    for (let i = 0; i < n; i++) coolwarmTable.set(divergingMsh(COOLWARM_LOW, COOLWARM_HIGH, i / (n - 1)), 3 * i);
  }
  const x = t * 1023;
  const i = Math.min(1022, Math.floor(x));
  const f = x - i;
  for (let k = 0; k < 3; k++) out[k] = (1 - f) * coolwarmTable[3 * i + k] + f * coolwarmTable[3 * i + 3 + k];
  return out;
}

// ---------------------------------------------------------------- evaluation
// The sRGB colour of colormap `name` at t in [0, 1] (clamped), written to out[0..2]. Unknown
// names draw as viridis (a later minor version of the format may add maps).
export function colormapRGB(name, t, out = [0, 0, 0]) {
  t = clamp01(t);
  if (name === 'coolwarm') return coolwarm(t, out);
  if (name === 'jet') {
    out[0] = clamp01(1.5 - Math.abs(4 * t - 3));
    out[1] = clamp01(1.5 - Math.abs(4 * t - 2));
    out[2] = clamp01(1.5 - Math.abs(4 * t - 1));
    return out;
  }
  const brewer = BREWER_RGB[name];
  if (brewer) {
    const x = t * (brewer.length - 1);
    const i = Math.min(brewer.length - 2, Math.floor(x));
    const f = x - i;
    for (let k = 0; k < 3; k++) out[k] = (1 - f) * brewer[i][k] + f * brewer[i + 1][k];
    return out;
  }
  const c = POLYNOMIALS[name] || POLYNOMIALS.viridis;
  for (let k = 0; k < 3; k++) {
    let v = 0;
    for (let p = c.length - 1; p >= 0; p--) v = v * t + c[p][k];  // Horner
    out[k] = clamp01(v);
  }
  return out;
}

export function isKnownColormap(name) {
  return COLORMAP_NAMES.includes(name);
}

// A table of n sRGB colours sampled evenly over [0, 1], as Float32Array (r, g, b per entry).
export function colormapTable(name, n = 256) {
  const out = new Float32Array(3 * n);
  const c = [0, 0, 0];
  for (let i = 0; i < n; i++) out.set(colormapRGB(name, n === 1 ? 0 : i / (n - 1), c), 3 * i);
  return out;
}

// [min, max] of the finite values (NaN means "no data" and infinities cannot be placed on a
// colour bar); [0, 0] when there are none. Values may be any typed array or array.
export function dataRange(values) {
  let lo = Infinity;
  let hi = -Infinity;
  for (let i = 0; i < values.length; i++) {
    const v = values[i];
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  if (lo === Infinity) return [0, 0];
  if (!Number.isFinite(lo) || !Number.isFinite(hi)) {
    lo = Infinity; hi = -Infinity;
    for (let i = 0; i < values.length; i++) {
      const v = values[i];
      if (Number.isFinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
    }
    if (lo === Infinity) return [0, 0];
  }
  return [lo, hi];
}

// Colours of scalar values through a colormap into `out` (Float32Array, 3 per value):
// values are normalised to `range` and clamped; NaN gets NO_DATA_RGB; a range of zero width
// maps everything to the map's middle. linear: write linear-light components (what three.js
// vertex colours expect) instead of sRGB. A 1024-entry table keeps a million values fast.
export function scalarColors(values, range, name, { linear = false, out = null } = {}) {
  const n = values.length;
  const res = out || new Float32Array(3 * n);
  const lutSize = 1024;
  const lut = colormapTable(name, lutSize);
  if (linear) for (let i = 0; i < lut.length; i++) lut[i] = srgbToLinear(lut[i]);
  const nd = linear ? NO_DATA_RGB.map(srgbToLinear) : NO_DATA_RGB;
  const [lo, hi] = range;
  const width = hi - lo;
  const scale = width > 0 ? (lutSize - 1) / width : 0;
  const mid = (lutSize - 1) >> 1;
  for (let i = 0; i < n; i++) {
    const v = values[i];
    if (v !== v) {  // NaN
      res[3 * i] = nd[0]; res[3 * i + 1] = nd[1]; res[3 * i + 2] = nd[2];
      continue;
    }
    let k = width > 0 ? Math.round((v - lo) * scale) : mid;
    if (k < 0) k = 0; else if (k > lutSize - 1) k = lutSize - 1;
    res[3 * i] = lut[3 * k]; res[3 * i + 1] = lut[3 * k + 1]; res[3 * i + 2] = lut[3 * k + 2];
  }
  return res;
}

// sRGB colours (a colour quantity's values, any float array of r, g, b) to linear light.
export function srgbArrayToLinear(values, out = new Float32Array(values.length)) {
  for (let i = 0; i < values.length; i++) out[i] = srgbToLinear(clamp01(values[i]));
  return out;
}

// A number for a label or the pick panel: integers as they are, others to `digits`
// significant digits, very large or small magnitudes in exponent form.
export function formatNumber(v, digits = 6) {
  if (Number.isNaN(v)) return 'NaN (no data)';
  if (!Number.isFinite(v)) return String(v);
  if (Number.isInteger(v) && Math.abs(v) < 1e15) return String(v);
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-4 || a >= 1e9)) return v.toExponential(digits - 1).replace(/\.?0+e/, 'e');
  return String(Number(v.toPrecision(digits)));
}
