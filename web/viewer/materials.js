// Shader materials the viewer needs beyond three.js's built-ins: screen-space sphere
// sprites for point clouds (one THREE.Points draw, however many points), and the id
// materials of the picking pass (picking.js explains the id buffer).
//
// three.js compiles ShaderMaterials as GLSL ES 3.00 (WebGL2 only since r163), so
// gl_VertexID and gl_InstanceID give each point, triangle or instance its id without an
// extra attribute: a million points cost no id memory. Every material here includes the
// clipping chunks so the clipping plane cuts the picking pass exactly like the picture.
import * as THREE from 'three';

const PICK_VERTEX = /* glsl */ `
#include <common>
#include <clipping_planes_pars_vertex>
uniform uint pickBase;
flat varying vec4 vPickColor;
#ifdef PICK_POINTS
uniform float pointRadius;
uniform float pointScale;
#endif
void main() {
#if defined(PICK_BY_INSTANCE)
  uint id = pickBase + uint(gl_InstanceID);
#elif defined(PICK_BY_TRIANGLE)
  uint id = pickBase + uint(gl_VertexID) / 3u;   // non-indexed: triangle t is vertices 3t..3t+2
#elif defined(PICK_BY_VERTEX)
  uint id = pickBase + uint(gl_VertexID);
#else
  uint id = pickBase;
#endif
  id += 1u;  // 0 is "nothing here"
  vPickColor = vec4(float(id & 255u), float((id >> 8u) & 255u), float((id >> 16u) & 255u), float(id >> 24u)) / 255.0;
  vec4 local = vec4(position, 1.0);
#ifdef USE_INSTANCING
  local = instanceMatrix * local;
#endif
  vec4 mvPosition = modelViewMatrix * local;
  gl_Position = projectionMatrix * mvPosition;
#ifdef PICK_POINTS
  gl_PointSize = max(3.0, 2.0 * pointRadius * pointScale / -mvPosition.z);
#endif
#include <clipping_planes_vertex>
}`;

const PICK_FRAGMENT = /* glsl */ `
#include <clipping_planes_pars_fragment>
flat varying vec4 vPickColor;
void main() {
#include <clipping_planes_fragment>
#ifdef PICK_POINTS
  vec2 c = gl_PointCoord * 2.0 - 1.0;
  if (dot(c, c) > 1.0) discard;
#endif
  gl_FragColor = vPickColor;
}`;

// mode: 'triangle' (non-indexed triangles: id per triangle), 'vertex' (per vertex, for
// points), 'instance' (per InstancedMesh instance), 'constant' (one id for the object).
export function pickMaterial(mode, { points = false, side = THREE.DoubleSide } = {}) {
  const defines = {};
  if (mode === 'triangle') defines.PICK_BY_TRIANGLE = '';
  else if (mode === 'vertex') defines.PICK_BY_VERTEX = '';
  else if (mode === 'instance') defines.PICK_BY_INSTANCE = '';
  if (points) defines.PICK_POINTS = '';
  const uniforms = { pickBase: { value: 0 } };
  if (points) {
    uniforms.pointRadius = { value: 1 };
    uniforms.pointScale = { value: 1 };
  }
  return new THREE.ShaderMaterial({
    name: `pick-${mode}`,
    defines,
    uniforms,
    vertexShader: PICK_VERTEX,
    fragmentShader: PICK_FRAGMENT,
    side,
    clipping: true,
    blending: THREE.NoBlending,
  });
}

// Point sprites shaded as spheres: each point is a square of gl_PointSize pixels (its world
// radius projected at its depth), the fragment shader cuts the disk and lights it with a
// fake sphere normal from a headlight, which reads as 3-D without any geometry per point.
const POINT_VERTEX = /* glsl */ `
#include <common>
#include <clipping_planes_pars_vertex>
uniform float pointRadius;   // world units
uniform float pointScale;    // drawing-buffer pixels per world unit at distance 1
uniform vec3 baseColor;      // linear
varying vec3 vColor;
void main() {
  vec4 mvPosition = modelViewMatrix * vec4(position, 1.0);
  gl_Position = projectionMatrix * mvPosition;
  gl_PointSize = max(2.0, 2.0 * pointRadius * pointScale / -mvPosition.z);
#ifdef USE_COLOR
  vColor = color;
#else
  vColor = baseColor;
#endif
#include <clipping_planes_vertex>
}`;

const POINT_FRAGMENT = /* glsl */ `
#include <common>
#include <clipping_planes_pars_fragment>
varying vec3 vColor;
void main() {
#include <clipping_planes_fragment>
  vec2 c = gl_PointCoord * 2.0 - 1.0;
  float r2 = dot(c, c);
  if (r2 > 1.0) discard;
  vec3 n = vec3(c.x, -c.y, sqrt(1.0 - r2));
  vec3 light = normalize(vec3(0.35, 0.45, 1.0));
  float diffuse = max(dot(n, light), 0.0);
  float specular = pow(max(dot(reflect(-light, n), vec3(0.0, 0.0, 1.0)), 0.0), 24.0);
  gl_FragColor = vec4(vColor * (0.3 + 0.7 * diffuse) + 0.15 * specular, 1.0);
#include <colorspace_fragment>
}`;

export function pointSpriteMaterial() {
  return new THREE.ShaderMaterial({
    name: 'point-sprites',
    uniforms: {
      pointRadius: { value: 1 },
      pointScale: { value: 1 },
      baseColor: { value: new THREE.Color(1, 1, 1) },
    },
    vertexShader: POINT_VERTEX,
    fragmentShader: POINT_FRAGMENT,
    clipping: true,
  });
}

// Drawing-buffer pixels per world unit at view distance 1 for a perspective camera: what
// the sprite shaders multiply a world radius by (and divide by depth).
export function pixelsPerUnitAtUnitDistance(camera, drawingBufferHeight) {
  return (drawingBufferHeight * (camera.zoom || 1)) / (2 * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2));
}

// The surface material of meshes, curve tubes and arrows: lit (Lambert-like standard PBR with
// no metal), both sides (open surfaces are common in geometry processing).
export function surfaceMaterial({ color = 0xffffff, vertexColors = false, flatShading = false } = {}) {
  return new THREE.MeshStandardMaterial({
    color, vertexColors, flatShading, roughness: 0.65, metalness: 0, side: THREE.DoubleSide,
  });
}

// sRGB components [r, g, b] in [0, 1] (the file's colours) to a THREE.Color in the linear
// working space.
export function colorFromSrgb(rgb) {
  return new THREE.Color().setRGB(rgb[0], rgb[1], rgb[2], THREE.SRGBColorSpace);
}
