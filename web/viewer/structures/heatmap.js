// Heatmap (docs/tgvis.md §3.4): a 2-D array of values drawn as one textured rectangle in its
// plane, one texel per cell (nearest filtering keeps cells crisp), NaN cells transparent.
// Its values behave as a scalar quantity named "value" so the panel's colormap and range
// controls and the colour bar treat it like any other scalar.
import * as THREE from 'three';
import { scalarColors } from '../colormaps.js';
import { centredFloat32, heatmapCorners } from '../geometry_buffers.js';
import { pickMaterial } from '../materials.js';
import { heatmapCell, rayPlaneCoordinates } from '../picking.js';
import { ScalarQuantity } from '../quantities/scalar.js';
import { Structure } from './structure.js';

export class Heatmap extends Structure {
  static kind = 'heatmap';

  constructor(source, context) {
    super(source, context);
    const valueQuantity = new ScalarQuantity({
      kind: 'scalar', name: 'value', on: 'cell', count: source.nx * source.ny, values: source.values,
      colormap: source.colormap, range: source.range, enabled: true,
    }, this);
    this.quantities = [valueQuantity];
    this.colorQuantity = valueQuantity;

    const corners = heatmapCorners(source).flat();
    const position = centredFloat32(corners, context.centre);
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute('position', new THREE.BufferAttribute(position, 3));
    // uv (0,0) at extent origin (s0,t0): texel row 0 (values row 0) is at the bottom.
    this.geometry.setAttribute('uv', new THREE.BufferAttribute(new Float32Array([0, 0, 1, 0, 1, 1, 0, 1]), 2));
    this.geometry.setIndex([0, 1, 2, 0, 2, 3]);
    this.texels = new Uint8Array(4 * source.nx * source.ny);
    this.texture = new THREE.DataTexture(this.texels, source.nx, source.ny, THREE.RGBAFormat);
    this.texture.colorSpace = THREE.SRGBColorSpace;
    this.texture.magFilter = THREE.NearestFilter;
    this.texture.minFilter = THREE.NearestFilter;
    this.texture.generateMipmaps = false;
    this.material = new THREE.MeshBasicMaterial({ map: this.texture, side: THREE.DoubleSide, alphaTest: 0.5 });
    this.mesh = new THREE.Mesh(this.geometry, this.material);
    this.mesh.frustumCulled = false;
    this.mesh.name = source.name;
    this.object.add(this.mesh);
    this.pickMesh = new THREE.Mesh(this.geometry, pickMaterial('constant'));
    this.pickMesh.frustumCulled = false;
    this.pickObject.add(this.pickMesh);
    this.finishBuild();
  }

  // A heatmap always shows its values; "base colour" does not apply.
  setColorQuantity() {
    this.applyColors();
  }

  applyColors() {
    const q = this.colorQuantity;
    const rgb = scalarColors(this.source.values, q.range, q.colormap);
    const v = this.source.values;
    for (let i = 0; i < v.length; i++) {
      this.texels[4 * i] = Math.round(255 * rgb[3 * i]);
      this.texels[4 * i + 1] = Math.round(255 * rgb[3 * i + 1]);
      this.texels[4 * i + 2] = Math.round(255 * rgb[3 * i + 2]);
      this.texels[4 * i + 3] = Number.isNaN(v[i]) ? 0 : 255;
    }
    this.texture.needsUpdate = true;
  }

  optionControls() {
    return [];
  }

  allocatePickIds(ranges) {
    this.pickMesh.material.uniforms.pickBase.value = ranges.allocate(1, { structure: this, part: 'heatmap' });
  }

  // The id buffer says "this heatmap"; the ray meets its plane at (s, t), which names the cell.
  describePick(part, index, ray) {
    const s = this.source;
    const hit = rayPlaneCoordinates(ray.origin, ray.direction, s.plane);
    const cell = hit && heatmapCell(s.extent, s.nx, s.ny, hit.s, hit.t);
    if (!cell) return null;
    const k = cell.j * s.nx + cell.i;
    return {
      element: 'cell',
      index: k,
      cell: { column: cell.i, row: cell.j },
      position: hit.point,
      quantities: [{ name: 'value', kind: 'scalar', on: 'cell', index: k, value: s.values[k] }],
    };
  }

  exportObject() {
    const m = new THREE.MeshBasicMaterial({ map: this.texture, side: THREE.DoubleSide, alphaTest: 0.5 });
    return Object.assign(new THREE.Mesh(this.geometry, m), { name: this.name });
  }
}
