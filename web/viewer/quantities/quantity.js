// What every quantity shares: its source (docs/tgvis.md §4), the structure it belongs to,
// its name and the elements it lives on. Kinds that colour their structure (scalar, colour)
// set `colorsStructure` and answer elementColors(); at most one of them is shown at a time.
export class Quantity {
  static kind = '';
  static colorsStructure = false;

  constructor(source, owner, context) {
    this.source = source;
    this.owner = owner;
    this.context = context;
    this.name = source.name;
    this.on = source.on;
  }

  // {title, colormap, range} for a colour bar, or null (no bar).
  colorbar() {
    return null;
  }

  dispose() {}
}
