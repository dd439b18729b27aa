// Curve network (docs/tgvis.md §3.3): edges as tubes and nodes as spheres of one radius,
// both instanced (one draw for all edges, one for all nodes), since WebGL lines are one
// pixel wide whatever width is asked for.
import * as THREE from 'three';
import { centredFloat32, curveInstanceColors, edgeCylinderMatrices, nodeSphereMatrices } from '../geometry_buffers.js';
import { pickMaterial, surfaceMaterial } from '../materials.js';
import { closestPointOnSegmentToRay, distance, pointAt, quantityValuesAt } from '../picking.js';
import { RadiusStructure } from './structure.js';

function unitTube() {
  // Radius 1, from y = 0 to y = 1: instance matrices put y along the edge.
  const g = new THREE.CylinderGeometry(1, 1, 1, 12, 1, true);
  g.translate(0, 0.5, 0);
  return g;
}

export class CurveNetwork extends RadiusStructure {
  static kind = 'curveNetwork';

  constructor(source, context) {
    super(source, context);
    this.nodesLocal = centredFloat32(source.nodes, context.centre);
    const E = source.edgeCount;
    const N = source.nodeCount;
    this.edgeMaterial = surfaceMaterial();
    this.nodeMaterial = surfaceMaterial();
    this.tubes = new THREE.InstancedMesh(unitTube(), this.edgeMaterial, E);
    this.spheres = new THREE.InstancedMesh(new THREE.SphereGeometry(1, 12, 8), this.nodeMaterial, N);
    for (const [mesh, what] of [[this.tubes, 'edges'], [this.spheres, 'nodes']]) {
      mesh.frustumCulled = false;
      mesh.name = `${source.name}/${what}`;
      this.object.add(mesh);
    }
    // The picking pass draws the same instances (shared geometry and instance matrices).
    this.pickTubes = new THREE.InstancedMesh(this.tubes.geometry, pickMaterial('instance'), E);
    this.pickSpheres = new THREE.InstancedMesh(this.spheres.geometry, pickMaterial('instance'), N);
    for (const m of [this.pickTubes, this.pickSpheres]) {
      m.frustumCulled = false;
      this.pickObject.add(m);
    }
    this.updateMatrices();
    this.finishBuild();
  }

  updateMatrices() {
    const r = this.options.radius;
    const tubes = new THREE.InstancedBufferAttribute(edgeCylinderMatrices(this.nodesLocal, this.source.edges, r), 16);
    const spheres = new THREE.InstancedBufferAttribute(nodeSphereMatrices(this.nodesLocal, r), 16);
    this.tubes.instanceMatrix = tubes;
    this.pickTubes.instanceMatrix = tubes;
    this.spheres.instanceMatrix = spheres;
    this.pickSpheres.instanceMatrix = spheres;
  }

  applyColors() {
    const { nodeRgb, edgeRgb } = curveInstanceColors(this.source.edges, this.source.nodeCount,
      this.activeElementColors(), this.baseColorLinear());
    this.tubes.instanceColor = new THREE.InstancedBufferAttribute(edgeRgb, 3);
    this.spheres.instanceColor = new THREE.InstancedBufferAttribute(nodeRgb, 3);
    // instanceColor switches the shader variant: recompile once.
    this.edgeMaterial.needsUpdate = true;
    this.nodeMaterial.needsUpdate = true;
  }

  setRadius() {
    this.updateMatrices();
  }

  elementPositionsLocal() {
    return this.nodesLocal;
  }

  allocatePickIds(ranges) {
    this.pickTubes.material.uniforms.pickBase.value = ranges.allocate(this.source.edgeCount, { structure: this, part: 'edge' });
    this.pickSpheres.material.uniforms.pickBase.value = ranges.allocate(this.source.nodeCount, { structure: this, part: 'node' });
  }

  describePick(part, index, ray) {
    const s = this.source;
    if (part === 'node') {
      return { element: 'node', index, position: pointAt(s.nodes, index), quantities: quantityValuesAt(s, { node: index }) };
    }
    const a = s.edges[2 * index];
    const b = s.edges[2 * index + 1];
    const pa = pointAt(s.nodes, a);
    const pb = pointAt(s.nodes, b);
    const { point } = closestPointOnSegmentToRay(ray.origin, ray.direction, pa, pb);
    // Node quantities are reported at the edge's end nearer the hit.
    const nearer = distance(point, pa) <= distance(point, pb) ? a : b;
    return {
      element: 'edge',
      index,
      position: point,
      nodes: [a, b],
      node: { index: nearer, position: pointAt(s.nodes, nearer) },
      quantities: quantityValuesAt(s, { edge: index, node: nearer }),
    };
  }

  exportObject() {
    const group = new THREE.Group();
    group.name = this.name;
    for (const m of [this.tubes, this.spheres]) {
      if (m.count === 0) continue;
      const copy = new THREE.InstancedMesh(m.geometry, new THREE.MeshStandardMaterial({ roughness: 0.65, metalness: 0 }), m.count);
      copy.instanceMatrix = m.instanceMatrix;
      copy.instanceColor = m.instanceColor;
      copy.name = m.name;
      group.add(copy);
    }
    return group.children.length ? group : null;
  }
}
