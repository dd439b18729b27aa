// Heap objects behind tgLang `pointCloud` and `curveNetwork` (for the other bindings:
// plot, boundary loops, sampling).
#pragma once
#include "geom/curve_network.h"
#include "geom/point_cloud.h"
#include "object/array_buffer.h"
#include "object/native_object.h"

namespace tg {

struct PointCloudObject : NativeObject, ViewedMemory {
  static const NativeType kType;
  PointCloudObject() : NativeObject(kType) {}
  geom::PointCloud cloud;
  size_t byteSize() const override;
  std::string describe() const override { return "pointCloud(" + std::to_string(cloud.size()) + " points)"; }
  int64_t iterLength() const override { return cloud.size(); }
  Value iterItem(int64_t i) const override;
};

struct CurveNetworkObject : NativeObject, ViewedMemory {
  static const NativeType kType;
  CurveNetworkObject() : NativeObject(kType) {}
  geom::CurveNetwork net;
  size_t byteSize() const override;
  std::string describe() const override {
    return "curveNetwork(" + std::to_string(net.nodeCount()) + " nodes, " + std::to_string(net.edgeCount()) + " edges)";
  }
};

Value pointCloudValue(geom::PointCloud&& c);
Value curveNetworkValue(geom::CurveNetwork&& n);

}  // namespace tg
