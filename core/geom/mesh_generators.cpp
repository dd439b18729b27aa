// Meshes for tests and teaching, with outward-facing faces: box, icosphere, UV sphere,
// cylinder, torus, plane grid.
#include <cmath>
#include <map>
#include <utility>

#include "util/trig.h"
#include "geom/surface_mesh_impl.h"

namespace tg::geom {

namespace {

void requirePositive(double x, const char* what, const char* name) {
  if (!(x > 0) || !std::isfinite(x)) fail(ErrorKind::Value, std::string(what) + ": " + name + " must be positive and finite");
}
void requireAtLeast(int n, int lo, const char* what, const char* name) {
  if (n < lo) fail(ErrorKind::Value, std::string(what) + ": " + name + " must be at least " + std::to_string(lo) + ", got " + std::to_string(n));
}
// Beyond this a generator would only be a way to exhaust memory in one call.
void requireAtMost(double faces, const char* what) {
  if (faces > 5e7) fail(ErrorKind::Value, std::string(what) + ": more than 50 million faces requested");
}

}  // namespace

SurfaceMesh makeBox(const Vec3& size) {
  for (int k = 0; k < 3; ++k) requirePositive(size[static_cast<size_t>(k)], "box", "each size");
  PolygonSoup s;
  for (int i = 0; i < 8; ++i)
    s.addVertex((i & 1 ? 0.5 : -0.5) * size[0], (i & 2 ? 0.5 : -0.5) * size[1], (i & 4 ? 0.5 : -0.5) * size[2]);
  const int64_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    s.addTriangle(q[0], q[1], q[2]);
    s.addTriangle(q[0], q[2], q[3]);
  }
  return SurfaceMesh::fromSoup(std::move(s));
}

SurfaceMesh makeIcosphere(double radius, int subdivisions) {
  requirePositive(radius, "icosphere", "radius");
  requireAtLeast(subdivisions, 0, "icosphere", "subdivisions");
  requireAtMost(20.0 * std::pow(4.0, subdivisions), "icosphere");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<P3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                       {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int64_t, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                           {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                           {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                           {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& p : v) p = unit(p);
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int64_t, int64_t>, int64_t> mid;
    auto midpoint = [&](int64_t a, int64_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(unit(v[static_cast<size_t>(a)] + v[static_cast<size_t>(b)]));
      return mid[key] = static_cast<int64_t>(v.size()) - 1;
    };
    std::vector<std::array<int64_t, 3>> g;
    g.reserve(f.size() * 4);
    for (const auto& t3 : f) {
      const int64_t a = midpoint(t3[0], t3[1]), b = midpoint(t3[1], t3[2]), c = midpoint(t3[2], t3[0]);
      g.push_back({t3[0], a, c});
      g.push_back({t3[1], b, a});
      g.push_back({t3[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  PolygonSoup s;
  for (const auto& p : v) s.addVertex(radius * p[0], radius * p[1], radius * p[2]);
  for (const auto& t3 : f) s.addTriangle(t3[0], t3[1], t3[2]);
  return SurfaceMesh::fromSoup(std::move(s));
}

SurfaceMesh makeUVSphere(double radius, int slices, int stacks) {
  requirePositive(radius, "uvSphere", "radius");
  requireAtLeast(slices, 3, "uvSphere", "slices");
  requireAtLeast(stacks, 2, "uvSphere", "stacks");
  requireAtMost(2.0 * slices * stacks, "uvSphere");
  PolygonSoup s;
  s.addVertex(0, 0, radius);  // north pole: 0
  for (int i = 1; i < stacks; ++i) {
    const double th = M_PI * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double ph = 2 * M_PI * j / slices;
      s.addVertex(radius * trig::sin(th) * trig::cos(ph), radius * trig::sin(th) * trig::sin(ph), radius * trig::cos(th));
    }
  }
  const int64_t south = s.vertexCount();
  s.addVertex(0, 0, -radius);
  auto ring = [&](int i, int j) { return 1 + int64_t{i - 1} * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) s.addTriangle(0, ring(1, j), ring(1, j + 1));
  for (int i = 1; i < stacks - 1; ++i) {
    for (int j = 0; j < slices; ++j) {
      const int64_t q[4] = {ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)};
      s.addFace(q, 4);
    }
  }
  for (int j = 0; j < slices; ++j) s.addTriangle(south, ring(stacks - 1, j + 1), ring(stacks - 1, j));
  return SurfaceMesh::fromSoup(std::move(s));
}

SurfaceMesh makeCylinder(double radius, double height, int segments, bool capped) {
  requirePositive(radius, "cylinder", "radius");
  requirePositive(height, "cylinder", "height");
  requireAtLeast(segments, 3, "cylinder", "segments");
  requireAtMost(4.0 * segments, "cylinder");
  PolygonSoup s;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * M_PI * j / segments;
      s.addVertex(radius * trig::cos(a), radius * trig::sin(a), (k ? 0.5 : -0.5) * height);
    }
  for (int j = 0; j < segments; ++j) {
    const int64_t j1 = (j + 1) % segments;
    const int64_t q[4] = {j, j1, segments + j1, segments + j};
    s.addFace(q, 4);
  }
  if (capped) {
    std::vector<int64_t> bottom, top;
    for (int j = segments - 1; j >= 0; --j) bottom.push_back(j);
    for (int j = 0; j < segments; ++j) top.push_back(segments + j);
    s.addFace(bottom.data(), segments);
    s.addFace(top.data(), segments);
  }
  return SurfaceMesh::fromSoup(std::move(s));
}

SurfaceMesh makeTorus(double R, double r, int nu, int nv) {
  requirePositive(R, "torus", "majorRadius");
  requirePositive(r, "torus", "minorRadius");
  if (r >= R) fail(ErrorKind::Value, "torus: minorRadius must be smaller than majorRadius");
  requireAtLeast(nu, 3, "torus", "majorSegments");
  requireAtLeast(nv, 3, "torus", "minorSegments");
  requireAtMost(1.0 * nu * nv, "torus");
  PolygonSoup s;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      s.addVertex((R + r * trig::cos(v)) * trig::cos(u), (R + r * trig::cos(v)) * trig::sin(u), r * trig::sin(v));
    }
  auto id = [&](int i, int j) { return int64_t{(i % nu)} * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int64_t q[4] = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
      s.addFace(q, 4);
    }
  return SurfaceMesh::fromSoup(std::move(s));
}

SurfaceMesh makePlaneGrid(double width, double height, int nx, int ny) {
  requirePositive(width, "planeGrid", "width");
  requirePositive(height, "planeGrid", "height");
  requireAtLeast(nx, 1, "planeGrid", "nx");
  requireAtLeast(ny, 1, "planeGrid", "ny");
  requireAtMost(1.0 * nx * ny, "planeGrid");
  PolygonSoup s;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) s.addVertex(width * (double(i) / nx - 0.5), height * (double(j) / ny - 0.5), 0.0);
  auto id = [&](int i, int j) { return int64_t{j} * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int64_t q[4] = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
      s.addFace(q, 4);
    }
  return SurfaceMesh::fromSoup(std::move(s));
}

}  // namespace tg::geom
