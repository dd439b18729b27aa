// Registration entry points of the standard library, one per module / receiver type.
// registerStandardLibrary calls all of them; see stdlib/stdlib.cpp.
#pragma once
#include "runtime/registry.h"

namespace tg {

// Registers every module of the standard library into r.
void registerStandardLibrary(Registry& r);
// The default registry: the whole standard library, built once. Hosts may pass their own
// (EngineOptions::registry) to add or hide modules.
const Registry& standardRegistry();

// ---- core runtime library (stdlib/*.cpp)
void registerMathModule(Registry& r);         // "math" scalar functions, cross, crossInPlace; global abs/min/max
void registerMathConstants(Registry& r);      // "math/constants"
void registerTestingModule(Registry& r);      // "testing"
void registerTimeModule(Registry& r);         // "utils/time"
void registerOsModule(Registry& r);           // "utils/os"
void registerFileTypes(Registry& r);          // ifile.*, ofile.* (stdlib/file_types.cpp)
void registerScalarMethods(Registry& r);      // int.*, double.*, bool.*
void registerStringMethods(Registry& r);      // string.*
void registerCollectionMethods(Registry& r);  // collection.*
void registerTableMethods(Registry& r);       // table.*
void registerErrorMethods(Registry& r);       // error.*

// ---- arrays, linear algebra and parallel combinators (written separately)
void registerArrayModule(Registry& r);   // "data/array" (+ elementwise math overloads)
void registerArrayMethods(Registry& r);  // array.*
void registerLinalgModule(Registry& r);
void registerParallelModule(Registry& r);  // "parallel"

// ---- geometry types (bindings of geom/)
void registerSurfaceMesh(Registry& r);  // surfaceMesh.*, "geometry/surface_mesh"
void registerPointCloud(Registry& r);   // pointCloud.*, "geometry/pointcloud"
void registerCurveNetwork(Registry& r);  // curveNetwork.*, "geometry/curve"
void registerPlot(Registry& r);          // plot.* (.tgvis scenes)
void registerFdmGrids(Registry& r);      // fdmGrid<2>, "grid/fdm"; "shape/2d/curve" (NACA airfoils)
void registerVolumeMesh(Registry& r);     // volumeMesh, "geometry/volume_mesh"
void registerCellGrids(Registry& r);     // lineGrid, squareGrid, cubeGrid; "grid/line", "grid/square", "grid/cube"

}  // namespace tg
