// libFuzzer target for the volume mesh readers and writers (geom/volume_mesh.h). The first
// input byte picks the format (bit 0: Medit .mesh or legacy VTK); the rest is the file.
// readVolumeMeshBytes must either throw GeomError(IO) naming the file, or return a mesh
// whose cells hold 4 or 8 distinct in-range vertex ids and whose positions are finite. The
// mesh is then used (volumes, quality, its boundary as a surface mesh) and written back in
// the same format, which must read again to the same cells and positions. A crash, another
// exception, a sanitizer report, a leak or a hang is a bug. Allocations over 64 MB abort.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "geom/geom_error.h"
#include "geom/volume_mesh.h"

using namespace tg::geom;

extern "C" const char* __asan_default_options() { return "max_allocation_size_mb=64"; }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const char* format = (data[0] & 1) ? "vtk" : "mesh";
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  VolumeMesh m;
  try {
    m = readVolumeMeshBytes(bytes, format, "fuzz.in");
  } catch (const GeomError& e) {
    if (e.kind != ErrorKind::IO || std::string(e.what()).find("fuzz.in") == std::string::npos) std::abort();
    return 0;
  }
  for (double x : m.positions())
    if (!std::isfinite(x)) std::abort();
  for (int64_t c = 0; c < m.cellCount(); ++c) {
    const auto ids = m.cellVertices(c);
    if (ids.size() != 4 && ids.size() != 8) std::abort();
    for (size_t k = 0; k < ids.size(); ++k) {
      if (ids[k] < 0 || ids[k] >= m.vertexCount()) std::abort();
      for (size_t j = 0; j < k; ++j)
        if (ids[j] == ids[k]) std::abort();
    }
  }
  volatile double sink = m.volume();
  for (double q : m.cellQuality()) sink = sink + q;
  (void)sink;
  try {
    const SurfaceMesh b = m.boundary();
    (void)b.faceCount();
  } catch (const GeomError&) {
  }
  const std::string again = writeVolumeMeshBytes(m, format);
  VolumeMesh r;
  try {
    r = readVolumeMeshBytes(again, format, "fuzz.out");
  } catch (const GeomError&) {
    std::abort();  // what we write must read back
  }
  if (r.cellCount() != m.cellCount() || r.positions() != m.positions()) std::abort();
  for (int64_t c = 0; c < m.cellCount(); ++c)
    if (r.cellVertices(c) != m.cellVertices(c)) std::abort();
  return 0;
}
