// Colour quantity: an sRGB colour per element (docs/tgvis.md §4.3) that replaces the
// structure's base colour when shown. The file's colours are sRGB like CSS; three.js
// colour attributes are linear, hence the conversion.
import { srgbArrayToLinear } from '../colormaps.js';

export class ColorQuantity {
  static kind = 'color';
  static colorsStructure = true;

  constructor(source, owner) {
    this.source = source;
    this.owner = owner;
    this.name = source.name;
    this.on = source.on;
  }

  elementColors() {
    return { on: this.on, rgb: srgbArrayToLinear(this.source.values) };
  }

  colorbar() {
    return null;
  }

  dispose() {}
}
