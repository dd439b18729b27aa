// The whole standard library, registered in a fixed order (registry indices are stable for a
// given build; .tgb files name natives by key, not index).
#include "stdlib/stdlib.h"

namespace tg {

void registerStandardLibrary(Registry& r) {
  r.reserveFunctions(r.functions().size() + 520);  // about 400 today: no entry is moved while registering
  registerMathModule(r);
  registerMathConstants(r);
  registerTestingModule(r);
  registerTimeModule(r);
  registerOsModule(r);
  registerFileTypes(r);
  registerScalarMethods(r);
  registerStringMethods(r);
  registerCollectionMethods(r);
  registerTableMethods(r);
  registerErrorMethods(r);

  registerArrayModule(r);
  registerArrayMethods(r);
  registerLinalgModule(r);
  registerParallelModule(r);

  registerSurfaceMesh(r);
  registerPointCloud(r);
  registerCurveNetwork(r);
  registerPlot(r);
  registerCellGrids(r);
  registerFdmGrids(r);
  registerVolumeMesh(r);
}

const Registry& standardRegistry() {
  // Filled on first use: `print(1)` asks the registry nothing, and building its thousand-odd
  // strings was most of such a script's start-up. Never destroyed (Registry::lazy).
  static const Registry& reg = Registry::lazy(registerStandardLibrary);
  return reg;
}

}  // namespace tg
