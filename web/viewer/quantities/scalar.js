// Scalar quantity: one number per element, coloured through a colormap over a range
// (docs/tgvis.md §4.1). The structure it belongs to asks for per-element colours and draws
// them its own way (corner colours on a mesh, point colours, tube colours).
import { COLORMAP_NAMES, dataRange, scalarColors } from '../colormaps.js';
import { Quantity } from './quantity.js';

export class ScalarQuantity extends Quantity {
  static kind = 'scalar';
  // Scalars and colours replace a structure's base colour: at most one of them is shown.
  static colorsStructure = true;

  constructor(source, owner, context) {
    super(source, owner, context);
    this.colormap = source.colormap || 'viridis';
    this.dataRange = dataRange(source.values);
    // The file's range if it gave one, else the data's (NaN ignored).
    this.fileRange = source.range ? [source.range[0], source.range[1]] : null;
    this.range = this.fileRange ? [...this.fileRange] : [...this.dataRange];
  }

  // {on, rgb}: linear-light colours, 3 per element, for three.js colour attributes.
  elementColors() {
    return { on: this.on, rgb: scalarColors(this.source.values, this.range, this.colormap, { linear: true }) };
  }

  colorbar() {
    return { title: `${this.owner.name} · ${this.name}`, colormap: this.colormap, range: this.range };
  }

  setColormap(name) {
    this.colormap = COLORMAP_NAMES.includes(name) ? name : 'viridis';
  }

  setRange(lo, hi) {
    if (!(Number.isFinite(lo) && Number.isFinite(hi)) || lo > hi) return false;
    this.range = [lo, hi];
    return true;
  }

  resetRange() {
    this.range = this.fileRange ? [...this.fileRange] : [...this.dataRange];
  }
}
