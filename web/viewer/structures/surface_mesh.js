// Surface mesh (docs/tgvis.md §3.1): triangles or CSR polygons (fan-triangulated for
// display), smooth or flat shading, an optional edge overlay, vertex and face quantities.
import * as THREE from 'three';
import {
  centredFloat32, cornerColors, faceCentroids, faceCorners, meshDisplayBuffers, meshEdges, meshTriangles,
} from '../geometry_buffers.js';
import { colorFromSrgb, pickMaterial, surfaceMaterial } from '../materials.js';
import { nearestCorner, pointAt, quantityValuesAt, rayTriangle } from '../picking.js';
import { Structure } from './structure.js';

export class SurfaceMesh extends Structure {
  static kind = 'surfaceMesh';

  constructor(source, context) {
    super(source, context);
    this.triangulation = meshTriangles(source);
    this.geometry = new THREE.BufferGeometry();
    this.material = surfaceMaterial({ color: colorFromSrgb(this.options.color) });
    // Faces step back in depth a little so the edge lines drawn on them win the depth test.
    this.material.polygonOffset = true;
    this.material.polygonOffsetFactor = 1;
    this.material.polygonOffsetUnits = 1;
    this.mesh = new THREE.Mesh(this.geometry, this.material);
    this.mesh.frustumCulled = false;
    this.mesh.name = source.name;
    this.object.add(this.mesh);
    this.edgeLines = null;
    this.pickMesh = new THREE.Mesh(this.geometry, pickMaterial('triangle'));
    this.pickMesh.frustumCulled = false;
    this.pickObject.add(this.pickMesh);
    this.rebuildGeometry();
    this.finishBuild();
  }

  // Positions and normals for the current shading (colours follow in applyColors).
  rebuildGeometry() {
    const b = meshDisplayBuffers(this.source, this.context.centre,
      { shading: this.options.shading, triangulation: this.triangulation });
    this.geometry.setAttribute('position', new THREE.BufferAttribute(b.position, 3));
    this.geometry.setAttribute('normal', new THREE.BufferAttribute(b.normal, 3));
    this.geometry.computeBoundingSphere();
  }

  applyColors() {
    const colors = this.activeElementColors();
    if (colors) {
      const { triangles, triangleFace } = this.triangulation;
      this.geometry.setAttribute('color', new THREE.BufferAttribute(cornerColors(triangles, triangleFace, colors), 3));
      this.material.vertexColors = true;
      this.material.color.set(0xffffff);
    } else {
      this.geometry.deleteAttribute('color');
      this.material.vertexColors = false;
      this.material.color.copy(colorFromSrgb(this.options.color));
    }
    this.material.needsUpdate = true;
  }

  optionControls() {
    return [
      { key: 'color', label: 'colour', type: 'color' },
      { key: 'shading', label: 'shading', type: 'select', choices: ['smooth', 'flat'] },
      { key: 'edges', label: 'edges', type: 'checkbox' },
      { key: 'edgeColor', label: 'edge colour', type: 'color' },
    ];
  }

  setOption(key, value) {
    super.setOption(key, value);
    if (key === 'color') this.applyColors();
    else if (key === 'shading') this.rebuildGeometry();
    else if (key === 'edges' || key === 'edgeColor') this.updateEdges();
  }

  finishBuild() {
    super.finishBuild();
    this.updateEdges();
  }

  // The edge overlay: each polygon side once (not the fan diagonals), built on first use.
  updateEdges() {
    if (this.options.edges && !this.edgeLines && this.source.faceCount > 0) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(centredFloat32(this.source.vertices, this.context.centre), 3));
      g.setIndex(new THREE.BufferAttribute(meshEdges(this.source), 1));
      this.edgeLines = new THREE.LineSegments(g, new THREE.LineBasicMaterial());
      this.edgeLines.frustumCulled = false;
      this.edgeLines.name = `${this.name}/edges`;
      this.object.add(this.edgeLines);
    }
    if (this.edgeLines) {
      this.edgeLines.visible = this.options.edges;
      this.edgeLines.material.color.copy(colorFromSrgb(this.options.edgeColor));
    }
  }

  elementPositionsLocal(on) {
    if (on === 'face') return Float32Array.from(faceCentroids(this.source, this.context.centre));
    return centredFloat32(this.source.vertices, this.context.centre);
  }

  allocatePickIds(ranges) {
    const triangles = this.triangulation.triangles.length / 3;
    this.pickMesh.material.uniforms.pickBase.value = ranges.allocate(triangles, { structure: this, part: 'triangle' });
  }

  // A pick on triangle `t`: the face it belongs to, the exact hit point on that face (the
  // ray against the face's triangles in f64 world coordinates), and the face's corner
  // nearest to it, with the value of every vertex and face quantity there.
  describePick(part, t, ray) {
    const s = this.source;
    const face = this.triangulation.triangleFace[t];
    const corners = faceCorners(s);
    const [begin, end] = corners.range(face);
    const cornerList = Array.from(corners.indices.subarray(begin, end));
    let hit = null;
    for (let k = 1; k + 1 < cornerList.length && !hit; k++) {
      const a = pointAt(s.vertices, cornerList[0]);
      const b = pointAt(s.vertices, cornerList[k]);
      const c = pointAt(s.vertices, cornerList[k + 1]);
      const rayT = rayTriangle(ray.origin, ray.direction, a, b, c);
      if (rayT !== null) hit = [0, 1, 2].map((i) => ray.origin[i] + rayT * ray.direction[i]);
    }
    if (!hit) {
      // The id buffer saw the face but the f64 ray just grazes past its rim: use the centroid.
      hit = [0, 1, 2].map((i) => cornerList.reduce((sum, v) => sum + s.vertices[3 * v + i], 0) / cornerList.length);
    }
    const near = nearestCorner(hit, cornerList, s.vertices);
    return {
      element: 'face',
      index: face,
      position: hit,
      face: { index: face, corners: cornerList },
      vertex: { index: near.vertex, position: pointAt(s.vertices, near.vertex) },
      quantities: quantityValuesAt(s, { face, vertex: near.vertex }),
    };
  }

  exportObject() {
    if (this.source.faceCount === 0) return null;
    const group = new THREE.Group();
    group.name = this.name;
    const g = new THREE.BufferGeometry();
    for (const name of ['position', 'normal', 'color']) {
      const a = this.geometry.getAttribute(name);
      if (a) g.setAttribute(name, a);
    }
    const m = new THREE.MeshStandardMaterial({
      color: this.material.color.clone(), vertexColors: this.material.vertexColors,
      roughness: 0.65, metalness: 0, side: THREE.DoubleSide,
    });
    group.add(Object.assign(new THREE.Mesh(g, m), { name: this.name }));
    if (this.edgeLines && this.edgeLines.visible) {
      group.add(Object.assign(new THREE.LineSegments(this.edgeLines.geometry, this.edgeLines.material), { name: `${this.name}/edges` }));
    }
    return group;
  }
}
