// Heap objects behind tgLang `lineGrid`, `squareGrid` and `cubeGrid` (CellGridObject<1|2|3>),
// for the bindings that take them (plot heatmaps, fdm grids).
#pragma once
#include "geom/cell_grid.h"
#include "object/native_object.h"

namespace tg {

template <int D>
struct CellGridObject : NativeObject {
  static const NativeType kType;
  CellGridObject() : NativeObject(kType), grid(D) {}
  geom::CellGrid grid;
  size_t byteSize() const override { return grid.byteSize(); }
  std::string describe() const override { return grid.describe(); }
  int64_t iterLength() const override { return grid.cellCount(); }  // for c : g gives the cell ids
  Value iterItem(int64_t i) const override { return Value::integer(i); }
};

extern template struct CellGridObject<1>;
extern template struct CellGridObject<2>;
extern template struct CellGridObject<3>;

}  // namespace tg
