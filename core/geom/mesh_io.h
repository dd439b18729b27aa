// Mesh files <-> PolygonSoup: STL (ASCII and binary), OBJ, OFF and PLY (ASCII, binary
// little- and big-endian). Plain C++, no VM: the stdlib bindings call these and turn a
// GeomError into a tgLang error of the same kind.
//
// Reading: the format comes from the extension (case-insensitive) or is named; a file that
// cannot be read as a mesh throws GeomError(ErrorKind::IO) whose message names the file and
// the line (text) or byte offset (binary) of the defect: "cube.obj:7: face vertex index 9
// out of range (the file has 8 vertices)", "cube.stl: byte 84: truncated: ...". Out-of-range
// indices and faces with fewer than 3 vertices are such errors. What loading repairs and
// keeps going is counted in the LoadReport (one note per kind):
//   - STL corners are welded into shared vertices (bitwise-equal coordinates, -0 == +0;
//     vertices numbered in order of first occurrence): verticesMerged;
//   - vertices with a NaN or infinite coordinate are removed and the faces touching them
//     dropped: nonFiniteVertices, facesDropped;
//   - degenerate faces (a vertex repeated) are dropped: facesDropped.
// So every face of a loaded soup has >= 3 distinct, in-range vertex ids and every position
// is finite. An empty mesh (no vertices or no faces) is valid. Readers run in linear time
// and never allocate from a count in the file before checking it against the bytes there.
//
// Writing: doubles in text formats read back bit-exactly; STL stores float32 (binary) and
// triangles only (polygons are fan-triangulated); OBJ, OFF and PLY keep polygons.
#pragma once
#include <string>
#include <string_view>

#include "geom/polygon_soup.h"

namespace tg::geom {

struct MeshWriteOptions {
  bool ascii = false;  // STL and PLY: text instead of binary (OBJ and OFF are always text)
};

// Reads `path`; the format is its extension (.stl, .obj, .off, .ply, any case). `report`
// (may be null) receives the file name, the format read ("stl-binary", "stl-ascii", "obj",
// "off", "ply-ascii", "ply-binary-le", "ply-binary-be") and what was repaired.
PolygonSoup readMesh(const std::string& path, LoadReport* report = nullptr);

// The same on bytes in memory (browser uploads, the fuzzer): `format` is "stl", "obj",
// "off" or "ply" (any case, a leading '.' allowed); `name` is used in messages and the report.
PolygonSoup readMeshBytes(std::string_view bytes, const std::string& format,
                          const std::string& name, LoadReport* report = nullptr);

// Writes `soup` to `path` in the format of its extension. Throws GeomError: IO for an unknown
// extension or a failed write, Value / Bounds for a malformed soup (a face with < 3 vertices,
// a vertex id out of range, inconsistent face offsets), Value for a binary STL of more than
// 2^32-1 triangles.
void writeMesh(const std::string& path, const PolygonSoup& soup,
               const MeshWriteOptions& options = {});

// The bytes writeMesh would write for `format` ("stl", "obj", "off", "ply").
std::string writeMeshBytes(const PolygonSoup& soup, const std::string& format,
                           const MeshWriteOptions& options = {});

}  // namespace tg::geom
