// Scenes for the .tgvis tests, shared by tests/unit/test_tgvis.cpp (C++ round trip) and
// tests/tgvis_fixtures.cpp (files for web/test/tgvis.test.mjs), so both readers are tested
// against the same data.
#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "vis/scene.h"

namespace tg::vis::testing {

// Every structure kind, every quantity kind on every location it may have, every option;
// values that f32 could not hold (0.1, 1/3, 1e-300, 2^53 + 2) to show f64 buffers keep bits.
inline Scene fullScene() {
  Scene sc;
  sc.title = "Every structure \xE2\x88\x82\xCE\xA9 \"quoted\"";  // "∂Ω", a quote
  sc.camera = Camera{{3.5, -4, 2.25}, {0.1, 0.2, 0.3}, {0, 0, 1}, 50};

  // A tetrahedron (triangles).
  Structure tet = surfaceMesh("tetra",
                              {0.1, 0.2, 0.3, 1.0 / 3.0, 0, 0, 0, 1e-300, 0, 9007199254740994.0, -2.5e10, 1},
                              {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3});
  tet.options.color = Rgb{0.8, 0.3, 0.1};
  tet.options.shading = Shading::Flat;
  tet.options.showEdges = true;
  tet.options.edgeColor = Rgb{0, 0, 0.25};
  Quantity h = scalarQuantity("height", Location::Vertex, {0.3, 0, std::numeric_limits<double>::quiet_NaN(), 1});
  h.enabled = true;
  tet.quantities.push_back(h);
  Quantity area = scalarQuantity("area", Location::Face, {1.5, 2.5, -3.25, 1e10});
  area.colormap = "coolwarm";
  area.range = Range{-4, 4};
  tet.quantities.push_back(area);
  Quantity normals = vectorQuantity("normal", Location::Vertex, {1, 0, 0, 0, 1, 0, 0, 0, 1, -0.5, -0.5, 0.7071067811865476});
  normals.lengthScale = 0.25;
  normals.color = Rgb{0.2, 0.4, 0.6};
  tet.quantities.push_back(normals);
  tet.quantities.push_back(vectorQuantity("faceNormal", Location::Face, {0, 0, -1, 0, -1, 0, -1, 0, 0, 0.57, 0.57, 0.57}));
  tet.quantities.push_back(colorQuantity("tint", Location::Vertex, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.1, 0.2, 0.3}));
  tet.quantities.push_back(colorQuantity("faceTint", Location::Face, {0.5, 0.5, 0.5, 1, 1, 1, 0, 0, 0, 0.333, 0.666, 0.999}));
  sc.structures.push_back(tet);

  // A triangular prism (polygons: two triangles, three quads).
  Structure prism = polygonMesh("prism", {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2, 1, 0, 2, 0, 1, 2},
                                {0, 3, 6, 10, 14, 18}, {0, 2, 1, 3, 4, 5, 0, 1, 4, 3, 1, 2, 5, 4, 2, 0, 3, 5});
  prism.quantities.push_back(scalarQuantity("faceId", Location::Face, {0, 1, 2, 3, 4}));
  prism.quantities.push_back(colorQuantity("faceColor", Location::Face, {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, 0, 1, 1}));
  prism.quantities.push_back(vectorQuantity("up", Location::Vertex, std::vector<double>(18, 0.5)));
  sc.structures.push_back(prism);

  // Points.
  Structure pts = pointCloud("samples", {0, 0, 0, 1, 1, 1, -1, 2, -3, 0.5, 0.25, 0.125, 1e6, -1e-6, 3});
  pts.options.radius = 0.02;
  pts.options.visible = false;
  pts.options.color = Rgb{0.1, 0.9, 0.1};
  Quantity dist = scalarQuantity("distance", Location::Point, {0, 1.7320508075688772, 3.7416573867739413, 0.57, 1e6});
  dist.colormap = "blues";
  pts.quantities.push_back(dist);
  pts.quantities.push_back(vectorQuantity("velocity", Location::Point, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}));
  pts.quantities.push_back(colorQuantity("rgb", Location::Point, {0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 0.1, 0.1, 0.1, 0.9, 0.8, 0.7}));
  sc.structures.push_back(pts);

  // A curve network: a helix polyline and one chord.
  std::vector<double> nodes;
  std::vector<uint32_t> edges;
  for (int i = 0; i < 6; ++i) {
    double t = i * 0.7;
    nodes.insert(nodes.end(), {std::cos(t), std::sin(t), 0.1 * t});
    if (i) edges.insert(edges.end(), {uint32_t(i - 1), uint32_t(i)});
  }
  edges.insert(edges.end(), {0, 5});
  Structure helix = curveNetwork("helix", nodes, edges);
  helix.options.radius = 0.05;
  helix.options.color = Rgb{0.9, 0.6, 0};
  helix.quantities.push_back(scalarQuantity("t", Location::Node, {0, 0.7, 1.4, 2.1, 2.8, 3.5}));
  Quantity len = scalarQuantity("length", Location::Edge, {0.68, 0.68, 0.68, 0.68, 0.68, 1.9});
  len.colormap = "reds";
  len.range = Range{0, 2};
  len.enabled = true;
  helix.quantities.push_back(len);
  helix.quantities.push_back(vectorQuantity("tangent", Location::Node, std::vector<double>(18, -0.25)));
  helix.quantities.push_back(colorQuantity("edgeColor", Location::Edge, std::vector<double>(18, 0.75)));
  helix.quantities.push_back(colorQuantity("nodeColor", Location::Node, std::vector<double>(18, 0.125)));
  sc.structures.push_back(helix);

  // A 3 x 4 heatmap in a tilted plane, and one in the default plane.
  std::vector<double> field;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) field.push_back(std::sin(0.5 * i) * std::cos(0.3 * j) + 0.1 * j);
  field[5] = std::numeric_limits<double>::quiet_NaN();
  Structure hm = heatmap("field", 4, 3, field, {-1, -0.5}, {2, 1.5});
  hm.heatmap.plane = Plane{{0, 0, 0.5}, {1, 0, 0}, {0, 0.7071067811865476, 0.7071067811865476}};
  hm.heatmap.colormap = "coolwarm";
  hm.heatmap.range = Range{-1, 1};
  sc.structures.push_back(hm);
  sc.structures.push_back(heatmap("flat", 1, 2, {1, 2}, {0, 0}, {1, 1}));

  // A mesh with no vertices and no faces.
  sc.structures.push_back(surfaceMesh("empty", {}, {}));
  return sc;
}

// Nothing at all: no title, no camera, no structures.
inline Scene emptyScene() { return Scene{}; }

// A larger mesh (n x n vertex grid, 2(n-1)^2 triangles) with a vertex scalar and a face
// colour: many buffers, each 16-byte aligned.
inline Scene gridScene(int n = 60) {
  Scene sc;
  sc.title = "grid";
  std::vector<double> v, height, colors;
  std::vector<uint32_t> f;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double x = double(i) / (n - 1), y = double(j) / (n - 1), z = std::sin(6 * x) * std::cos(5 * y);
      v.insert(v.end(), {x, y, z});
      height.push_back(z);
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      uint32_t a = uint32_t(j * n + i), b = a + 1, c = a + uint32_t(n), d = c + 1;
      f.insert(f.end(), {a, b, d, a, d, c});
      double r = double(i) / (n - 2 > 0 ? n - 2 : 1);
      colors.insert(colors.end(), {r, 0.5, 1 - r, r, 0.25, 1 - r});
    }
  Structure m = surfaceMesh("terrain", v, f);
  Quantity hq = scalarQuantity("height", Location::Vertex, height);
  hq.enabled = true;
  m.quantities.push_back(hq);
  m.quantities.push_back(colorQuantity("stripes", Location::Face, colors));
  sc.structures.push_back(m);
  return sc;
}

}  // namespace tg::vis::testing
