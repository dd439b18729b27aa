// Colour quantity: an sRGB colour per element (docs/tgvis.md §4.3) that replaces the
// structure's base colour when shown. The file's colours are sRGB like CSS; three.js
// colour attributes are linear, hence the conversion.
import { srgbArrayToLinear } from '../colormaps.js';
import { Quantity } from './quantity.js';

export class ColorQuantity extends Quantity {
  static kind = 'color';
  static colorsStructure = true;

  elementColors() {
    return { on: this.on, rgb: srgbArrayToLinear(this.source.values) };
  }
}
