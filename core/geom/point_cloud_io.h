// Point-cloud files: .xyz, .pts and .ply (positions only; properties are neither read nor
// written). Every failure is a GeomError of kind IO; problems in a file's contents say
// where: "scan.xyz:12: 'abc' is not a number".
//
//   .xyz  one point per line: x y z, then any further columns (ignored). Values are
//         separated by blanks or commas; '#' starts a comment to the end of the line;
//         blank lines are skipped. Fewer than 3 values on a line is an error.
//   .pts  as .xyz, except that a line holding a single integer is a point count: the
//         points up to the next count line (or the end) must be exactly that many. The
//         count is optional (a file without one is read as .xyz); files that concatenate
//         several "count + points" blocks are read whole.
//   .ply  the vertex element's x, y, z properties (any scalar type); other properties
//         and elements are skipped. ascii, binary_little_endian and binary_big_endian are
//         read; ascii or binary_little_endian is written, coordinates as doubles.
//
// Text output uses the shortest decimal form that reads back as the same double, so a
// write/read round trip is exact. Coordinates must be finite (else an IO error at the
// line).
#pragma once
#include <string>

#include "geom/point_cloud.h"

namespace tg::geom {

enum class PointFileFormat { Auto, Xyz, Pts, PlyAscii, PlyBinary };

// Auto picks by the extension, case-insensitively: .xyz (and .txt), .pts, .ply (reading
// detects ascii/binary from the header; writing .ply with Auto writes binary little
// endian). Another extension with Auto is an IO error.
PointCloud readPointCloud(const std::string& path, PointFileFormat format = PointFileFormat::Auto);
void writePointCloud(const PointCloud& cloud, const std::string& path, PointFileFormat format = PointFileFormat::Auto);

}  // namespace tg::geom
