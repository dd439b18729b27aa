#include "geom/volume_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "geom/geom_error.h"

namespace tg::geom {

namespace {

// Outward faces, counter-clockwise seen from outside. Hexahedra: by grid side (-x, +x, -y,
// +y, -z, +z); tetrahedra: opposite vertex 3, 2, 1, 0.
constexpr int kHexFaces[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 3, 2, 1}, {4, 5, 6, 7}};
constexpr int kTetFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
// A hexahedron's corners' three edges, in right-handed order.
constexpr int kHexCorner[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7}, {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
// Six tetrahedra around the 0-6 diagonal.
constexpr int kHexTets[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};

using V3 = std::array<double, 3>;
V3 minus(const double* a, const double* b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double det3(const V3& a, const V3& b, const V3& c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
}
double norm3(const V3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// The real cube root by Newton's method from IEEE operations only (libm's cbrt differs
// between targets in the last bit; this gives the same bits on all): within an ulp or two.
double cubeRoot(double a) {
  if (a == 0 || !std::isfinite(a)) return a;
  const double x = std::fabs(a);
  int e;
  const double m = std::frexp(x, &e);  // x = m 2^e
  const int r = ((e % 3) + 3) % 3;
  double y = std::ldexp(0.7937005259840998 + 0.2 * m, (e - r) / 3) * (r == 0 ? 1.0 : r == 1 ? 1.2599210498948732 : 1.5874010519681994);
  for (int k = 0; k < 8; ++k) y = y - (y * y * y - x) / (3.0 * y * y);
  return std::copysign(y, a);
}

}  // namespace

int64_t VolumeMesh::addVertex(const Point3& p) {
  if (!isFinite(p)) fail(ErrorKind::Value, "vertex " + std::to_string(vertexCount()) + " is not finite");
  positions_.insert(positions_.end(), p.begin(), p.end());
  return vertexCount() - 1;
}

int64_t VolumeMesh::addCell(VolumeCellKind kind, const int64_t* ids) {
  const int n = static_cast<int>(kind);
  for (int k = 0; k < n; ++k) {
    if (ids[k] < 0 || ids[k] >= vertexCount()) failIndex("vertex", ids[k], vertexCount(), "volume mesh");
    for (int m = 0; m < k; ++m)
      if (ids[m] == ids[k]) fail(ErrorKind::Value, "cell " + std::to_string(cellCount()) + " repeats vertex " + std::to_string(ids[k]));
  }
  kinds_.push_back(static_cast<uint8_t>(n));
  ids_.insert(ids_.end(), ids, ids + n);
  start_.push_back(static_cast<int64_t>(ids_.size()));
  cellProps_.appendElement();
  return cellCount() - 1;
}

VolumeMesh VolumeMesh::fromCellGrid(const CellGrid& grid, const std::vector<int64_t>* cellList) {
  if (grid.dimension() != 3) fail(ErrorKind::Value, "a volume mesh comes from a cubeGrid (3-D)");
  if (!grid.initialized()) fail(ErrorKind::Value, "the grid has no cells");
  std::vector<int64_t> cells = cellList ? *cellList : std::vector<int64_t>();
  if (!cellList) {
    cells.resize(static_cast<size_t>(grid.cellCount()));
    for (int64_t c = 0; c < grid.cellCount(); ++c) cells[static_cast<size_t>(c)] = c;
  }
  std::vector<int64_t> slot(static_cast<size_t>(grid.cellCount()), -1);  // grid cell -> mesh cell
  for (int64_t c : cells) {
    if (c < 0 || c >= grid.cellCount()) failIndex("cell", c, grid.cellCount(), "grid");
    if (slot[static_cast<size_t>(c)] >= 0) fail(ErrorKind::Value, "cell " + std::to_string(c) + " is listed twice");
    slot[static_cast<size_t>(c)] = 0;
  }
  const int finest = grid.maxLevel();
  const double step = std::ldexp(grid.baseSize(), -finest);
  // corners on the finest lattice, shared between cells
  std::unordered_map<uint64_t, int64_t> corner;
  VolumeMesh m;
  const Box3 b = grid.bounds();
  for (size_t k = 0; k < cells.size(); ++k) {
    const int64_t c = cells[k];
    slot[static_cast<size_t>(c)] = static_cast<int64_t>(k);
    const Point3 ctr = grid.center(c);
    const double s = grid.size(c);
    const auto span = int64_t{1} << (finest - grid.level(c));
    int64_t lo[3];
    for (int a = 0; a < 3; ++a) lo[a] = std::llround((ctr[static_cast<size_t>(a)] - 0.5 * s - b.min[static_cast<size_t>(a)]) / step);
    int64_t ids[8];
    for (int v = 0; v < 8; ++v) {
      const int bx = (v == 1 || v == 2 || v == 5 || v == 6), by = (v == 2 || v == 3 || v == 6 || v == 7), bz = v >= 4;
      const int64_t x = lo[0] + bx * span, y = lo[1] + by * span, z = lo[2] + bz * span;
      const uint64_t key = (static_cast<uint64_t>(x) << 42) | (static_cast<uint64_t>(y) << 21) | static_cast<uint64_t>(z);
      auto it = corner.find(key);
      if (it == corner.end()) {
        it = corner.emplace(key, m.addVertex({b.min[0] + static_cast<double>(x) * step, b.min[1] + static_cast<double>(y) * step,
                                              b.min[2] + static_cast<double>(z) * step})).first;
      }
      ids[v] = it->second;
    }
    m.addCell(VolumeCellKind::Hexahedron, ids);
  }
  // faces whose far side is all in the mesh are interior, whatever their vertex ids
  for (size_t k = 0; k < cells.size(); ++k)
    for (int side = 0; side < 6; ++side) {
      const auto across = grid.faceNeighbors(cells[k], side);
      if (across.empty()) continue;
      bool all = true;
      for (int64_t nb : across) all = all && slot[static_cast<size_t>(nb)] >= 0;
      if (all) m.coveredFaces_.push_back(static_cast<int64_t>(k) * 6 + side);
    }
  return m;
}

int64_t VolumeMesh::countOf(VolumeCellKind kind) const {
  return std::count(kinds_.begin(), kinds_.end(), static_cast<uint8_t>(kind));
}

VolumeCellKind VolumeMesh::kind(int64_t cell) const {
  if (cell < 0 || cell >= cellCount()) failIndex("cell", cell, cellCount(), "volume mesh");
  return static_cast<VolumeCellKind>(kinds_[static_cast<size_t>(cell)]);
}

std::vector<int64_t> VolumeMesh::cellVertices(int64_t cell) const {
  kind(cell);
  return std::vector<int64_t>(ids_.begin() + start_[static_cast<size_t>(cell)], ids_.begin() + start_[static_cast<size_t>(cell) + 1]);
}

std::vector<double> VolumeMesh::cellVolumes() const {
  std::vector<double> out(static_cast<size_t>(cellCount()));
  const double* P = positions_.data();
  for (int64_t c = 0; c < cellCount(); ++c) {
    const int64_t* v = &ids_[static_cast<size_t>(start_[static_cast<size_t>(c)])];
    auto p = [&](int k) { return P + 3 * v[k]; };
    double vol = 0;
    if (kinds_[static_cast<size_t>(c)] == 4) {
      vol = det3(minus(p(1), p(0)), minus(p(2), p(0)), minus(p(3), p(0))) / 6.0;
    } else {
      for (const auto& t : kHexTets) vol += det3(minus(p(t[1]), p(t[0])), minus(p(t[2]), p(t[0])), minus(p(t[3]), p(t[0]))) / 6.0;
    }
    out[static_cast<size_t>(c)] = vol;
  }
  return out;
}

double VolumeMesh::volume() const {
  double sum = 0;
  for (double v : cellVolumes()) sum += v;
  return sum;
}

std::vector<double> VolumeMesh::cellQuality() const {
  std::vector<double> out(static_cast<size_t>(cellCount()));
  const double* P = positions_.data();
  for (int64_t c = 0; c < cellCount(); ++c) {
    const int64_t* v = &ids_[static_cast<size_t>(start_[static_cast<size_t>(c)])];
    auto p = [&](int k) { return P + 3 * v[k]; };
    double q;
    if (kinds_[static_cast<size_t>(c)] == 4) {
      const double vol = det3(minus(p(1), p(0)), minus(p(2), p(0)), minus(p(3), p(0))) / 6.0;
      double edges = 0;
      for (int a = 0; a < 4; ++a)
        for (int b2 = a + 1; b2 < 4; ++b2) {
          const V3 e = minus(p(b2), p(a));
          edges += e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        }
      q = edges > 0 ? std::copysign(12.0 * cubeRoot(9.0 * vol * vol) / edges, vol) : 0.0;
    } else {
      q = 1.0;
      for (int k = 0; k < 8; ++k) {
        const V3 e1 = minus(p(kHexCorner[k][0]), p(k)), e2 = minus(p(kHexCorner[k][1]), p(k)), e3 = minus(p(kHexCorner[k][2]), p(k));
        const double l = norm3(e1) * norm3(e2) * norm3(e3);
        q = std::min(q, l > 0 ? det3(e1, e2, e3) / l : -1.0);
      }
    }
    out[static_cast<size_t>(c)] = std::clamp(q, -1.0, 1.0);
  }
  return out;
}

QualityStats VolumeMesh::qualityStats(VolumeCellKind kind) const {
  QualityStats s;
  const std::vector<double> q = cellQuality();
  for (int64_t c = 0; c < cellCount(); ++c) {
    if (kinds_[static_cast<size_t>(c)] != static_cast<uint8_t>(kind)) continue;
    const double v = q[static_cast<size_t>(c)];
    s.min = s.count ? std::min(s.min, v) : v;
    s.max = s.count ? std::max(s.max, v) : v;
    s.mean += v;
    ++s.count;
  }
  if (s.count) s.mean /= static_cast<double>(s.count);
  return s;
}

SurfaceMesh VolumeMesh::boundary(std::vector<int64_t>* faceCell) const {
  // every face by its sorted vertex ids: the ones seen once, not covered, are the boundary
  std::map<std::vector<int64_t>, std::pair<int, int64_t>> seen;  // -> (count, cell * 6 + face)
  std::vector<uint8_t> covered;
  if (!coveredFaces_.empty()) {
    covered.assign(static_cast<size_t>(cellCount()) * 6, 0);
    for (int64_t f : coveredFaces_) covered[static_cast<size_t>(f)] = 1;
  }
  auto faceIds = [&](int64_t c, int f) {
    const int64_t* v = &ids_[static_cast<size_t>(start_[static_cast<size_t>(c)])];
    std::vector<int64_t> ids;
    if (kinds_[static_cast<size_t>(c)] == 4) ids = {v[kTetFaces[f][0]], v[kTetFaces[f][1]], v[kTetFaces[f][2]]};
    else ids = {v[kHexFaces[f][0]], v[kHexFaces[f][1]], v[kHexFaces[f][2]], v[kHexFaces[f][3]]};
    return ids;
  };
  for (int64_t c = 0; c < cellCount(); ++c) {
    const int faces = kinds_[static_cast<size_t>(c)] == 4 ? 4 : 6;
    for (int f = 0; f < faces; ++f) {
      if (!covered.empty() && covered[static_cast<size_t>(c * 6 + f)]) continue;
      std::vector<int64_t> key = faceIds(c, f);
      std::sort(key.begin(), key.end());
      auto [it, fresh] = seen.emplace(std::move(key), std::make_pair(1, c * 6 + f));
      if (!fresh) ++it->second.first;
    }
  }
  // in cell order, faces in their order: deterministic
  std::vector<int64_t> boundaryFaces;
  for (const auto& [key, use] : seen)
    if (use.first == 1) boundaryFaces.push_back(use.second);
  std::sort(boundaryFaces.begin(), boundaryFaces.end());
  PolygonSoup soup;
  std::vector<int64_t> remap(static_cast<size_t>(vertexCount()), -1);
  if (faceCell) faceCell->clear();
  for (int64_t cf : boundaryFaces) {
    std::vector<int64_t> ids = faceIds(cf / 6, static_cast<int>(cf % 6));
    for (int64_t& id : ids) {
      if (remap[static_cast<size_t>(id)] < 0) {
        remap[static_cast<size_t>(id)] = soup.vertexCount();
        soup.addVertex(positions_[static_cast<size_t>(3 * id)], positions_[static_cast<size_t>(3 * id + 1)], positions_[static_cast<size_t>(3 * id + 2)]);
      }
      id = remap[static_cast<size_t>(id)];
    }
    soup.addFace(ids.data(), static_cast<int64_t>(ids.size()));
    if (faceCell) faceCell->push_back(cf / 6);
  }
  return SurfaceMesh::fromSoup(std::move(soup));
}

size_t VolumeMesh::byteSize() const {
  size_t n = positions_.capacity() * sizeof(double) + kinds_.capacity() + (start_.capacity() + ids_.capacity() + coveredFaces_.capacity()) * sizeof(int64_t);
  for (const auto& [name, p] : cellProps_.all()) n += p.values.capacity() * sizeof(double);
  return n;
}

std::string VolumeMesh::describe() const {
  return "volumeMesh(V=" + std::to_string(vertexCount()) + ", tets=" + std::to_string(countOf(VolumeCellKind::Tetrahedron)) +
         ", hexes=" + std::to_string(countOf(VolumeCellKind::Hexahedron)) + ")";
}

}  // namespace tg::geom
