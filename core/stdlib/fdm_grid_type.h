// The heap object behind tgLang `fdmGrid<2>` and `fdmGrid<3>`: a geom::FdmGrid and its
// named fields (one object type for both: the family's methods are registered once). A
// field (distanceField("phi")) is handed out as an array view of the grid's memory, so a
// plot can tell it is a field of this grid (addHeatmap places it at the grid's extent).
#pragma once
#include <map>
#include <string>
#include <vector>

#include "geom/fdm_grid.h"
#include "object/array_buffer.h"
#include "object/native_object.h"

namespace tg {

struct FdmGridObject : NativeObject, ViewedMemory {
  static const NativeType kType2, kType3;  // fdmGrid<2>, fdmGrid<3>
  explicit FdmGridObject(int dim) : NativeObject(dim == 3 ? kType3 : kType2), grid(dim) {}
  geom::FdmGrid grid;
  std::map<std::string, std::vector<double>> fields;
  size_t byteSize() const override;
  std::string describe() const override { return grid.describe(); }
};

// The grid in v if it is an fdmGrid of either dimension, else nullptr.
FdmGridObject* fdmGridCast(const Value& v);

}  // namespace tg
