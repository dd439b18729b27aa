// Point cloud (docs/tgvis.md §3.2): one THREE.Points draw with sphere-shaded sprites of a
// world-space radius (materials.js), so a million points stay one draw call and 12 bytes
// of GPU position each (plus 12 of colour when a quantity colours them).
import * as THREE from 'three';
import { centredFloat32, spreadOrder } from '../geometry_buffers.js';
import { colorFromSrgb, pickMaterial, pointSpriteMaterial } from '../materials.js';
import { pointAt, quantityValuesAt } from '../picking.js';
import { RadiusStructure } from './structure.js';

export class PointCloud extends RadiusStructure {
  static kind = 'pointCloud';

  constructor(source, context) {
    super(source, context);
    this.positionsLocal = centredFloat32(source.points, context.centre);
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute('position', new THREE.BufferAttribute(this.positionsLocal, 3));
    this.geometry.computeBoundingSphere();
    this.material = pointSpriteMaterial();
    // One pointScale uniform object for every sprite material: the viewer sets it from the
    // canvas height and field of view before each frame.
    this.material.uniforms.pointScale = context.shared.pointScale;
    this.material.uniforms.pointRadius.value = this.options.radius;
    this.points = new THREE.Points(this.geometry, this.material);
    this.points.frustumCulled = false;
    this.points.name = source.name;
    this.object.add(this.points);

    const pick = pickMaterial('vertex', { points: true });
    pick.uniforms.pointScale = context.shared.pointScale;
    pick.uniforms.pointRadius = this.material.uniforms.pointRadius;  // same object: radius edits reach both
    this.pickPoints = new THREE.Points(this.geometry, pick);
    this.pickPoints.frustumCulled = false;
    this.pickObject.add(this.pickPoints);
    this.preview = null;  // the decimated stand-in drawn while the camera moves (setDetail)
    this.finishBuild();
  }

  // Level of detail for slow renderers: with a fraction in (0, 1) only that share of the
  // points is drawn (an even sample, see spreadOrder), with null all of them. The viewer
  // uses it while the camera moves when a full frame would be too slow to follow the mouse
  // (software WebGL), and draws everything again once the camera rests.
  setDetail(fraction) {
    const n = this.source.pointCount;
    if (fraction === null || fraction >= 1 || n === 0) {
      this.points.visible = true;
      if (this.preview) this.preview.visible = false;
      return;
    }
    if (!this.preview) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', this.geometry.getAttribute('position'));
      g.setIndex(new THREE.BufferAttribute(spreadOrder(n), 1));
      this.preview = new THREE.Points(g, this.material);
      this.preview.frustumCulled = false;
      this.preview.name = `${this.name}/preview`;
      this.object.add(this.preview);
      this.syncPreviewColors();
    }
    this.preview.geometry.setDrawRange(0, Math.max(1, Math.round(fraction * n)));
    this.preview.visible = true;
    this.points.visible = false;
  }

  syncPreviewColors() {
    if (!this.preview) return;
    const color = this.geometry.getAttribute('color');
    if (color) this.preview.geometry.setAttribute('color', color);
    else this.preview.geometry.deleteAttribute('color');
  }

  applyColors() {
    const colors = this.activeElementColors();
    if (colors) {
      this.geometry.setAttribute('color', new THREE.BufferAttribute(colors.rgb, 3));
      this.material.vertexColors = true;
    } else {
      this.geometry.deleteAttribute('color');
      this.material.vertexColors = false;
      this.material.uniforms.baseColor.value.copy(colorFromSrgb(this.options.color));
    }
    this.syncPreviewColors();
    this.material.needsUpdate = true;
  }

  setRadius(value) {
    this.material.uniforms.pointRadius.value = value;
  }

  elementPositionsLocal() {
    return this.positionsLocal;
  }

  allocatePickIds(ranges) {
    this.pickPoints.material.uniforms.pickBase.value = ranges.allocate(this.source.pointCount, { structure: this, part: 'point' });
  }

  describePick(part, index) {
    return {
      element: 'point',
      index,
      position: pointAt(this.source.points, index),
      quantities: quantityValuesAt(this.source, { point: index }),
    };
  }

  // glTF has no sprite points: export plain points (POINTS mode) with their colours.
  exportObject() {
    if (this.source.pointCount === 0) return null;
    this.setDetail(null);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', this.geometry.getAttribute('position'));
    const color = this.geometry.getAttribute('color');
    if (color) g.setAttribute('color', color);
    const m = new THREE.PointsMaterial({
      size: 2 * this.options.radius, color: color ? 0xffffff : colorFromSrgb(this.options.color), vertexColors: !!color,
    });
    return Object.assign(new THREE.Points(g, m), { name: this.name });
  }
}
