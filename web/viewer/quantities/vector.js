// Vector quantity: an arrow per element (docs/tgvis.md §4.2), all arrows of a quantity one
// InstancedMesh (a million arrows are one draw call, not a million meshes). Arrows start at
// the element (vertex, point, node position or face centroid) and are lengthScale * |v|
// long; without a lengthScale the longest is 5 % of the scene's diagonal.
import * as THREE from 'three';
import { arrowInstanceMatrices, automaticLengthScale } from '../geometry_buffers.js';
import { colorFromSrgb, surfaceMaterial } from '../materials.js';
import { Quantity } from './quantity.js';

// A unit arrow along +Y from the origin: shaft radius 1 up to 0.72, head radius 2.4 from
// there to 1. Instance matrices scale X/Z by the arrow's radius and Y by its length.
function unitArrowGeometry() {
  const shaft = new THREE.CylinderGeometry(1, 1, 0.72, 10, 1, false);
  shaft.translate(0, 0.36, 0);
  const head = new THREE.ConeGeometry(2.4, 0.28, 12, 1, false);
  head.translate(0, 0.86, 0);
  const merged = new THREE.BufferGeometry();
  const parts = [shaft.toNonIndexed(), head.toNonIndexed()];
  const count = parts.reduce((n, g) => n + g.attributes.position.count, 0);
  const position = new Float32Array(3 * count);
  const normal = new Float32Array(3 * count);
  let o = 0;
  for (const g of parts) {
    position.set(g.attributes.position.array, o);
    normal.set(g.attributes.normal.array, o);
    o += g.attributes.position.array.length;
    g.dispose();
  }
  shaft.dispose();
  head.dispose();
  merged.setAttribute('position', new THREE.BufferAttribute(position, 3));
  merged.setAttribute('normal', new THREE.BufferAttribute(normal, 3));
  return merged;
}

const DEFAULT_ARROW_RGB = [0.1, 0.1, 0.12];

export class VectorQuantity extends Quantity {
  static kind = 'vector';
  static colorsStructure = false;

  constructor(source, owner, context) {
    super(source, owner, context);
    this.visible = source.enabled;
    this.lengthScale = source.lengthScale ?? automaticLengthScale(source.values, context.diagonal);
    this.rgb = source.color || DEFAULT_ARROW_RGB;
    this.mesh = null;  // built the first time it is shown
  }

  // The arrows' object, created on first use and parented to the structure's group.
  build() {
    if (this.mesh) return this.mesh;
    const bases = this.owner.elementPositionsLocal(this.on);
    const values = this.source.values;
    let longest = 0;
    for (let i = 0; i < values.length; i += 3) longest = Math.max(longest, Math.hypot(values[i], values[i + 1], values[i + 2]));
    // Thickness follows the longest arrow, so arrows keep their shape whatever the units.
    const radius = Math.max(1e-6 * this.context.diagonal, 0.025 * longest * this.lengthScale);
    const { matrices, count } = arrowInstanceMatrices(bases, values, this.lengthScale, radius);
    const material = surfaceMaterial({ color: colorFromSrgb(this.rgb) });
    const mesh = new THREE.InstancedMesh(unitArrowGeometry(), material, count);
    mesh.instanceMatrix = new THREE.InstancedBufferAttribute(matrices, 16);
    mesh.frustumCulled = false;
    mesh.name = `${this.owner.name}/${this.name}`;
    this.mesh = mesh;
    return mesh;
  }

  setVisible(visible) {
    this.visible = visible;
    if (visible && !this.mesh) this.owner.object.add(this.build());
    if (this.mesh) this.mesh.visible = visible;
  }

  dispose() {
    if (!this.mesh) return;
    this.mesh.geometry.dispose();
    this.mesh.material.dispose();
    this.mesh.dispose();
  }
}
