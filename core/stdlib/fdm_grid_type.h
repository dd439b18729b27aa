// The heap object behind tgLang `fdmGrid<2>`: a geom::FdmGrid and its named fields. A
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
  static const NativeType kType;  // fdmGrid<2>
  explicit FdmGridObject(const NativeType& t, int dim) : NativeObject(t), grid(dim) {}
  geom::FdmGrid grid;
  std::map<std::string, std::vector<double>> fields;
  size_t byteSize() const override;
  std::string describe() const override { return grid.describe(); }
};

}  // namespace tg
