// Helpers shared by the geometry bindings (surfaceMesh, pointCloud, curveNetwork, plot):
// turning geom::GeomError into the tgLang error of its kind, and moving kernel results
// into arrays without copying.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "geom/geom_error.h"
#include "object/heap_account.h"
#include "object/native_object.h"
#include "stdlib/native_util.h"

namespace tg::geomb {

inline const char* categoryOf(geom::ErrorKind k) {
  switch (k) {
    case geom::ErrorKind::Bounds: return errc::Bounds;
    case geom::ErrorKind::IO: return errc::IO;
    case geom::ErrorKind::Memory: return errc::Runtime;
    case geom::ErrorKind::Value: break;
  }
  return errc::Value;
}

// Runs f, re-raising a GeomError as "what: message" in its category; a message that
// already names the call ("box: ...", "laplaceCotan needs ...") is not named twice.
template <class F>
auto guarded(const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const geom::GeomError& e) {
    const std::string msg = e.what(), full = what;
    const std::string method = full.substr(full.rfind('.') + 1);  // "laplaceCotan needs ..."
    if (msg.compare(0, full.size() + 2, full + ": ") == 0) throwError(categoryOf(e.kind), msg);
    if (msg.compare(0, method.size() + 1, method + " ") == 0 || msg.compare(0, method.size() + 1, method + ":") == 0)
      throwError(categoryOf(e.kind), full + msg.substr(method.size()));
    throwError(categoryOf(e.kind), full + ": " + msg);
  }
}

// Checks a kernel's estimated allocation against the host's limits before it runs (the
// kernels allocate with std::vector, which knows nothing of the heap account): over the
// single-buffer limit or the heap limit is a catchable "out of memory".
inline void reserveBudget(double bytes) {
  const double capped = bytes < 0 ? 0 : bytes > 1e18 ? 1e18 : bytes;
  heap::checkAllocation(static_cast<size_t>(capped));
  if (heap::limit() != 0 && heap::bytesInUse() + static_cast<size_t>(capped) > heap::limit()) {
    throwError(errc::Runtime, "out of memory: about " + std::to_string(static_cast<long long>(capped / 1e6)) +
                                  " MB more would pass the heap limit");
  }
}
constexpr double kBytesPerMeshFace = 160;  // OpenMesh: a face, 1.5 edges, 3 halfedges, 0.5 vertex

// One method call on a geometry object T (a NativeObject that is also ViewedMemory): the
// typed arguments, the receiver, and edit(), which first gives array views of the
// object's memory their own copy.
template <class T>
struct MethodCall {
  MethodCall(Value* a, int n, const char* what) : g(a, n, what, true), self(a[0]), obj(g.template native<T>(0)) {}
  native::Args g;
  Value self;
  T* obj;
  T& edit() {
    obj->detachViews();
    return *obj;
  }
};

// Runs f(call) for a method of C (a MethodCall), its GeomErrors raised as tgLang errors.
template <class C, class F>
Value methodCall(Value* a, int n, const char* what, F&& f) {
  C c(a, n, what);
  return guarded(what, [&] { return f(c); });
}

// A new native object of type Obj holding `data` in its member (moved in), charged to the
// heap account at its size: how the bindings return a kernel's mesh, cloud or grid.
template <class Obj, class T>
Value nativeHolding(T Obj::*member, T&& data) {
  auto o = makeNative<Obj>();
  (*o).*member = std::move(data);
  o->recharge();
  return o.value();
}

// The vector becomes the array's buffer (moved, not copied).
inline Value doubleArray(std::vector<double>&& v, std::vector<int64_t> dims) {
  auto a = makeArray(DType::Double, {0});
  a->shape = std::move(dims);
  a->d = std::move(v);
  return a.value();
}
inline Value intArray(std::vector<int64_t>&& v, std::vector<int64_t> dims) {
  auto a = makeArray(DType::Int, {0});
  a->shape = std::move(dims);
  a->i = std::move(v);
  return a.value();
}
inline Value intArray(std::vector<int64_t>&& v) {
  const auto n = static_cast<int64_t>(v.size());
  return intArray(std::move(v), {n});
}

// A point argument: a numeric array of exactly 3 elements.
inline std::array<double, 3> vec3Arg(const native::Args& g, int k, const char* what) {
  ArrayObject* a = g.array(k);
  if (a->size() != 3 || a->dtype == DType::Bool) {
    throwError(errc::Value, std::string(what) + ": expected an array of 3 numbers, got " +
                                std::string(dtypeName(a->dtype)) + " array of shape " + shapeString(a->shape));
  }
  return {a->getDouble(0), a->getDouble(1), a->getDouble(2)};
}

// The elements of a numeric array as doubles, checking its shape is [n, width] (width 1:
// [n] or [n, 1]).
inline std::vector<double> rowsArg(const native::Args& g, int k, int64_t n, int width, const char* what) {
  ArrayObject* a = g.array(k);
  const bool ok = a->dtype != DType::Bool &&
                  ((width == 1 && a->rank() == 1 && a->shape[0] == n) ||
                   (a->rank() == 2 && a->shape[0] == n && a->shape[1] == width));
  if (!ok) {
    throwError(errc::Value, std::string(what) + ": expected an array of shape [" + std::to_string(n) +
                                (width == 1 ? "" : "," + std::to_string(width)) + "], got " +
                                shapeString(a->shape));
  }
  std::vector<double> out(static_cast<size_t>(a->size()));
  for (int64_t i = 0; i < a->size(); ++i) out[static_cast<size_t>(i)] = a->getDouble(i);
  return out;
}

}  // namespace tg::geomb
