// The whole standard library, registered in a fixed order (registry indices are stable for a
// given build; .tgb files name natives by key, not index).
#include "stdlib/stdlib.h"

namespace tg {

void registerStandardLibrary(Registry& r) {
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
}

const Registry& standardRegistry() {
  // Never destroyed: freeing its thousand-odd strings at exit was pure start-up-and-exit
  // cost for every `tglang run` (the OS reclaims the memory anyway).
  static const Registry& reg = *[] {
    auto* r = new Registry;
    registerStandardLibrary(*r);
    return r;
  }();
  return reg;
}

}  // namespace tg
