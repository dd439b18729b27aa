// Which module draws which .tgvis kind (Polyscope's structure/quantity split): one module
// per structure kind and per quantity kind. A kind missing here is skipped by the viewer
// with a note in the panel (web/tgvis.js already skips kinds unknown to the format).
import { ColorQuantity } from './quantities/color.js';
import { ScalarQuantity } from './quantities/scalar.js';
import { VectorQuantity } from './quantities/vector.js';
import { CurveNetwork } from './structures/curve_network.js';
import { Heatmap } from './structures/heatmap.js';
import { PointCloud } from './structures/point_cloud.js';
import { SurfaceMesh } from './structures/surface_mesh.js';

export const STRUCTURE_MODULES = Object.freeze({
  surfaceMesh: SurfaceMesh,
  pointCloud: PointCloud,
  curveNetwork: CurveNetwork,
  heatmap: Heatmap,
});

export const QUANTITY_MODULES = Object.freeze({
  scalar: ScalarQuantity,
  vector: VectorQuantity,
  color: ColorQuantity,
});
