// The heap object behind a tgLang `volumeMesh` (for the plot binding).
#pragma once
#include "geom/volume_mesh.h"
#include "object/native_object.h"

namespace tg {

struct VolumeMeshObject : NativeObject {
  static const NativeType kType;
  VolumeMeshObject() : NativeObject(kType) {}
  geom::VolumeMesh mesh;
  size_t byteSize() const override { return mesh.byteSize(); }
  std::string describe() const override { return mesh.describe(); }
};

Value volumeMeshValue(geom::VolumeMesh&& m);

}  // namespace tg
