// What every structure kind shares (Polyscope's Structure): its display group and picking
// group, its options and quantities, which colour quantity is shown, and visibility.
// Subclasses (surface_mesh.js, point_cloud.js, curve_network.js, heatmap.js) build the
// three.js objects and answer picks.
import * as THREE from 'three';
import { initialColorQuantity } from '../geometry_buffers.js';
import { colorFromSrgb } from '../materials.js';

// Base colours for structures whose file gives none, in scene order (sRGB, distinct hues
// that read on light and dark backgrounds).
export const PALETTE = [
  [0.27, 0.51, 0.71], [0.89, 0.47, 0.2], [0.35, 0.65, 0.35], [0.75, 0.3, 0.35],
  [0.55, 0.45, 0.7], [0.6, 0.5, 0.35], [0.85, 0.55, 0.75], [0.5, 0.55, 0.55],
];
const DEFAULT_EDGE_RGB = [0.15, 0.15, 0.17];

export class Structure {
  // context: {centre, diagonal, defaultRadius, index, quantityModules, shared} (viewer.js)
  constructor(source, context) {
    this.source = source;
    this.context = context;
    this.name = source.name;
    this.kind = source.kind;
    const o = source.options;
    this.options = {
      visible: o.visible,
      color: o.color || PALETTE[context.index % PALETTE.length],
      shading: o.shading,
      edges: o.edges,
      edgeColor: o.edgeColor || DEFAULT_EDGE_RGB,
      radius: o.radius ?? context.defaultRadius,
    };
    this.object = new THREE.Group();
    this.object.name = source.name;
    this.pickObject = new THREE.Group();
    this.quantities = [];
    for (const q of source.quantities || []) {
      const Module = context.quantityModules[q.kind];
      if (Module) this.quantities.push(new Module(q, this, context));
    }
    const initial = initialColorQuantity(source);
    this.colorQuantity = initial ? this.quantities.find((q) => q.source === initial) : null;
  }

  get visible() {
    return this.options.visible;
  }

  setVisible(visible) {
    this.options.visible = visible;
    this.object.visible = visible;
    this.pickObject.visible = visible;
  }

  // The quantities that can colour the structure (scalars, colours) and the vectors.
  colorQuantities() {
    return this.quantities.filter((q) => q.constructor.colorsStructure);
  }

  vectorQuantities() {
    return this.quantities.filter((q) => q.constructor.kind === 'vector');
  }

  // Show quantity `name` (a scalar or colour), or the base colour when name is null.
  setColorQuantity(name) {
    this.colorQuantity = name === null ? null : this.colorQuantities().find((q) => q.name === name) || null;
    this.applyColors();
  }

  // The active colour source as {on, rgb (linear, 3 per element)}, or null for the base colour.
  activeElementColors() {
    return this.colorQuantity ? this.colorQuantity.elementColors() : null;
  }

  baseColorLinear() {
    const c = colorFromSrgb(this.options.color);
    return [c.r, c.g, c.b];
  }

  colorbar() {
    return this.visible && this.colorQuantity ? this.colorQuantity.colorbar() : null;
  }

  // Options the panel offers for this kind: [{key, label, type: 'color'|'select'|'checkbox'|
  // 'number', choices?, min?, step?}]. Subclasses list theirs.
  optionControls() {
    return [{ key: 'color', label: 'colour', type: 'color' }];
  }

  setOption(key, value) {
    this.options[key] = value;
  }

  // Called once after construction: build objects, then show the enabled quantities.
  finishBuild() {
    this.applyColors();
    for (const v of this.vectorQuantities()) if (v.visible) v.setVisible(true);
    this.setVisible(this.options.visible);
  }

  // Positions (centred, float32, 3 per element) where arrows of quantities on `on` start.
  elementPositionsLocal() {
    throw new Error(`${this.kind} has no element positions`);
  }

  // The object for GLB export: subclasses return copies with glTF-friendly materials.
  exportObject() {
    return null;
  }

  dispose() {
    const seen = new Set();
    const release = (obj) => {
      obj.traverse((child) => {
        for (const thing of [child.geometry, ...(Array.isArray(child.material) ? child.material : [child.material])]) {
          if (thing && !seen.has(thing)) {
            seen.add(thing);
            if (thing.map) thing.map.dispose();
            thing.dispose();
          }
        }
        if (child.isInstancedMesh) child.dispose();
      });
    };
    release(this.object);
    release(this.pickObject);
    for (const q of this.quantities) q.dispose();
  }
}

// Structures drawn at a world-space radius (point sprites; tubes and node spheres): the
// panel offers a colour and a radius; a radius edit goes to setRadius(value).
export class RadiusStructure extends Structure {
  optionControls() {
    return [
      { key: 'color', label: 'colour', type: 'color' },
      { key: 'radius', label: 'radius', type: 'number', min: 0, step: this.context.defaultRadius / 4 },
    ];
  }

  setOption(key, value) {
    super.setOption(key, value);
    if (key === 'color') this.applyColors();
    else if (key === 'radius') this.setRadius(value);
  }

  setRadius() {
    throw new Error(`${this.kind} does not implement setRadius`);
  }
}
