// The heap object behind a tgLang `surfaceMesh` (for the other bindings: plot, point
// sampling, boundary loops as curve networks).
#pragma once
#include "geom/surface_mesh.h"
#include "object/array_buffer.h"
#include "object/native_object.h"

namespace tg {

struct MeshObject : NativeObject, ViewedMemory {
  static const NativeType kType;
  MeshObject() : NativeObject(kType) {}
  geom::SurfaceMesh mesh;
  size_t byteSize() const override { return mesh.byteSize(); }
  std::string describe() const override { return mesh.describe(); }
};

}  // namespace tg
