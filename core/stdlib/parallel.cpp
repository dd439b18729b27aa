// Module "parallel": deterministic parallel combinators taking user functions by name.
//
// Every map runs through NativeContext::parallelFor, which splits [0, n) into fixed
// contiguous chunks and runs each chunk on its own worker context; results go to per-index
// slots, so the output is the same for any thread count. If calls fail, the error of the
// lowest failing index is raised (also thread-count independent). Reductions either run
// serially in input order (the by-key reductions) or over fixed-size blocks whose partial
// results are combined in block order (reduceSum), never in completion order.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "stdlib/array_internal.h"
#include "util/arith.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;

[[noreturn]] void fail(const char* cat, const char* what, const std::string& msg) {
  throwError(cat, std::string(what) + ": " + msg);
}

// Runs f(workerCtx, k) for every k in [0, n) through ctx.parallelFor; rethrows the error of
// the lowest failing index. Chunks stop early once a lower index has failed.
template <class F>
void forEachIndex(NativeContext& ctx, int64_t n, F f) {
  if (n <= 0) return;
  std::mutex mu;
  std::atomic<int64_t> firstErr{std::numeric_limits<int64_t>::max()};
  std::exception_ptr err;
  ctx.parallelFor(n, [&](NativeContext& w, int64_t begin, int64_t end) {
    for (int64_t k = begin; k < end; ++k) {
      if (firstErr.load(std::memory_order_relaxed) < k) return;
      try {
        f(w, k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (k < firstErr.load(std::memory_order_relaxed)) {
          firstErr.store(k, std::memory_order_relaxed);
          err = std::current_exception();
        }
        return;
      }
    }
  });
  if (err) std::rethrow_exception(err);
}

// The items a map iterates: a collection's items, an array's elements (rank 1) or rows
// (rank >= 2), a table's [key, value] entries, or a native object's iteration items.
struct Items {
  const std::vector<Value>* list = nullptr;  // collection items or materialised items
  std::vector<Value> owned;
  const ArrayObject* arr = nullptr;
  int64_t n = 0;

  Value at(int64_t k) const {
    if (list) return (*list)[static_cast<size_t>(k)];
    if (arr->rank() == 1) return arr->get(k);
    std::vector<int64_t> shape(arr->shape.begin() + 1, arr->shape.end());
    auto row = newArray(arr->dtype, shape);
    const int64_t len = row->size();
    arr::withDType(arr->dtype, [&](auto tag) {
      using T = decltype(tag);
      const T* s = bufferOf<T>(*arr).cdata() + k * len;
      std::copy(s, s + len, bufferOf<T>(*row).data());
    });
    return row.value();
  }
};

void itemsOf(const Value& v, Items& it, const char* what) {
  if (v.isKind(ObjKind::Collection)) {
    it.list = &v.as<CollectionObject>()->items;
    it.n = static_cast<int64_t>(it.list->size());
  } else if (isArray(v)) {
    it.arr = v.as<ArrayObject>();
    it.n = it.arr->shape.empty() ? 0 : it.arr->shape[0];
  } else if (v.isKind(ObjKind::Table)) {
    v.as<TableObject>()->forEach([&](const Value& key, const Value& value) {
      it.owned.push_back(makeCollection({key, value}).value());
    });
    it.list = &it.owned;
    it.n = static_cast<int64_t>(it.owned.size());
  } else if (v.isKind(ObjKind::Native) && v.as<NativeObject>()->iterLength() >= 0) {
    // Materialised serially: iterItem need not be thread-safe.
    const NativeObject& o = *v.as<NativeObject>();
    const int64_t len = o.iterLength();
    it.owned.reserve(static_cast<size_t>(len));
    for (int64_t k = 0; k < len; ++k) it.owned.push_back(o.iterItem(k));
    it.list = &it.owned;
    it.n = len;
  } else {
    fail(errc::Type, what, "cannot iterate over " + runtimeTypeName(v) +
                               " (expected a collection, array, table or iterable object)");
  }
}

// Calls fn(item(k), extra...) for every item; results in index order.
std::vector<Value> mapCalls(NativeContext& ctx, const std::string& fn, const Items& items,
                            const std::vector<Value>& extra) {
  std::vector<Value> out(static_cast<size_t>(items.n));
  if (items.n == 0) return out;
  const int nargs = static_cast<int>(extra.size()) + 1;
  // The target is resolved once, from the first item (worker VMs share the program, so
  // its index is valid on each of them).
  NativeContext::FunctionRef target;
  {
    std::vector<Value> first{items.at(0)};
    first.insert(first.end(), extra.begin(), extra.end());
    target = ctx.resolveFunction(fn, first.data(), nargs);
  }
  forEachIndex(ctx, items.n, [&](NativeContext& w, int64_t k) {
    Value small[4];  // argument slots without an allocation for up to 3 extra arguments
    std::vector<Value> large;
    Value* args = small;
    if (nargs > 4) {
      large.resize(static_cast<size_t>(nargs));
      args = large.data();
    }
    args[0] = items.at(k);
    for (int e = 1; e < nargs; ++e) args[e] = extra[static_cast<size_t>(e - 1)];
    out[static_cast<size_t>(k)] = w.callFunction(target, fn, args, nargs);
  });
  return out;
}

Value pMap(NativeContext& ctx, Value* a, int n) {
  const char* what = "parallel::map";
  Args g(a, n, what);
  const std::string fn = g.str(0);
  const CollectionObject& src = *g.collection(1);
  if (src.items.empty()) fail(errc::Value, what, "src must hold the data to iterate as its first element");
  Items items;
  itemsOf(src.items[0], items, what);
  const std::vector<Value> extra(src.items.begin() + 1, src.items.end());
  return makeCollection(mapCalls(ctx, fn, items, extra)).value();
}

// dtype of an array built from results, decided by the first one.
DType resultDType(const Value& v, const char* what, const std::string& fn) {
  if (v.isDouble()) return DType::Double;
  if (v.isInt()) return DType::Int;
  if (v.isBool()) return DType::Bool;
  fail(errc::Type, what, "function \"" + fn + "\" must return int, double or bool, got " + runtimeTypeName(v));
}

void storeResult(ArrayObject& out, int64_t k, const Value& v, const char* what, const std::string& fn) {
  const bool ok = out.dtype == DType::Double ? v.isNumber() : out.dtype == DType::Int ? v.isInt() : v.isBool();
  if (!ok) {
    fail(errc::Type, what, "function \"" + fn + "\" returned " + runtimeTypeName(v) + " at index " + std::to_string(k) +
                               " after " + dtypeName(out.dtype) + " results");
  }
  out.set(k, v);
}

Items flatItems(const ArrayObject& x, std::vector<Value>& storage) {
  // Elements in row-major order (rank > 1 arrays are mapped elementwise too).
  Items it;
  if (x.rank() == 1) {
    it.arr = &x;
    it.n = x.size();
    return it;
  }
  const int64_t len = x.size();
  storage.reserve(static_cast<size_t>(len));
  for (int64_t k = 0; k < len; ++k) storage.push_back(x.get(k));
  it.list = &storage;
  it.n = len;
  return it;
}

Value pMapArray(NativeContext& ctx, Value* a, int n) {
  const char* what = "parallel::mapArray";
  Args g(a, n, what);
  const std::string fn = g.str(0);
  const ArrayObject& x = *g.array(1);
  std::vector<Value> storage;
  const Items items = flatItems(x, storage);
  const std::vector<Value> res = mapCalls(ctx, fn, items, {});
  if (res.empty()) return newArray(x.dtype, x.shape).value();
  auto out = newArray(resultDType(res[0], what, fn), x.shape);
  for (size_t k = 0; k < res.size(); ++k) storeResult(*out, static_cast<int64_t>(k), res[k], what, fn);
  return out.value();
}

// The k-th component of a collection or array result.
Value component(const Value& r, size_t c) {
  if (r.isKind(ObjKind::Collection)) return r.as<CollectionObject>()->items[c];
  return r.as<ArrayObject>()->get(static_cast<int64_t>(c));
}

size_t componentCount(const Value& r, int64_t k, const char* what, const std::string& fn) {
  if (r.isKind(ObjKind::Collection)) return r.as<CollectionObject>()->items.size();
  if (isArray(r) && r.as<ArrayObject>()->rank() == 1) return static_cast<size_t>(r.as<ArrayObject>()->size());
  fail(errc::Type, what, "function \"" + fn + "\" must return a collection (or rank-1 array), got " + runtimeTypeName(r) +
                             " at index " + std::to_string(k));
}

Value pMapArrayCollect(NativeContext& ctx, Value* a, int n) {
  const char* what = "parallel::mapArrayCollect";
  Args g(a, n, what);
  const std::string fn = g.str(0);
  const ArrayObject& x = *g.array(1);
  std::vector<Value> storage;
  const Items items = flatItems(x, storage);
  const std::vector<Value> res = mapCalls(ctx, fn, items, {});
  if (res.empty()) return makeCollection().value();
  const size_t K = componentCount(res[0], 0, what, fn);
  std::vector<Ref<ArrayObject>> cols;
  for (size_t c = 0; c < K; ++c) cols.push_back(newArray(resultDType(component(res[0], c), what, fn), x.shape));
  for (size_t k = 0; k < res.size(); ++k) {
    const size_t kk = componentCount(res[k], static_cast<int64_t>(k), what, fn);
    if (kk != K) {
      fail(errc::Value, what, "function \"" + fn + "\" returned " + std::to_string(kk) + " values at index " + std::to_string(k) +
                                  " but " + std::to_string(K) + " at index 0");
    }
    for (size_t c = 0; c < K; ++c) storeResult(*cols[c], static_cast<int64_t>(k), component(res[k], c), what, fn);
  }
  std::vector<Value> outs;
  for (auto& c : cols) outs.push_back(c.value());
  return makeCollection(std::move(outs)).value();
}

// ============================================================================ reductions

// Elements of a row: a collection's items or a rank-1 array's elements.
struct Row {
  const std::vector<Value>* items = nullptr;
  const ArrayObject* arr = nullptr;
  size_t size() const { return items ? items->size() : static_cast<size_t>(arr->size()); }
  Value at(size_t k) const { return items ? (*items)[k] : arr->get(static_cast<int64_t>(k)); }
};

Row rowOf(const Value& v, size_t k, const char* what) {
  Row r;
  if (v.isKind(ObjKind::Collection)) r.items = &v.as<CollectionObject>()->items;
  else if (isArray(v) && v.as<ArrayObject>()->rank() == 1) r.arr = v.as<ArrayObject>();
  else fail(errc::Type, what, "row " + std::to_string(k) + " is " + runtimeTypeName(v) + ", not a collection");
  return r;
}

double rowNumber(const Value& v, size_t row, size_t col, const char* what) {
  if (!v.isNumber()) {
    fail(errc::Type, what, "row " + std::to_string(row) + ", element " + std::to_string(col) + " is " + runtimeTypeName(v) +
                               ", not a number");
  }
  return v.toDouble();
}

Value pReduceByKeySumCountInt(NativeContext&, Value* a, int n) {
  const char* what = "parallel::reduceByKeySumCountInt";
  Args g(a, n, what);
  const CollectionObject& rows = *g.collection(0);
  std::unordered_map<int64_t, size_t> slot;
  std::vector<int64_t> keys;
  std::vector<std::vector<double>> acc;  // k sums + count
  size_t width = 0;
  for (size_t r = 0; r < rows.items.size(); ++r) {
    const Row row = rowOf(rows.items[r], r, what);
    if (row.size() < 1) fail(errc::Value, what, "row " + std::to_string(r) + " is empty (expected [key, v1, ..., vk])");
    if (r == 0) width = row.size();
    if (row.size() != width) {
      fail(errc::Value, what, "row " + std::to_string(r) + " has " + std::to_string(row.size()) + " elements, row 0 has " +
                                  std::to_string(width));
    }
    const Value key = row.at(0);
    if (!key.isInt()) fail(errc::Type, what, "row " + std::to_string(r) + " key is " + runtimeTypeName(key) + ", not int");
    auto [it, fresh] = slot.emplace(key.asInt(), keys.size());
    if (fresh) {
      keys.push_back(key.asInt());
      acc.emplace_back(width, 0.0);
    }
    std::vector<double>& s = acc[it->second];
    for (size_t c = 1; c < width; ++c) s[c - 1] += rowNumber(row.at(c), r, c, what);
    s[width - 1] += 1.0;
  }
  auto table = makeTable();
  for (size_t k = 0; k < keys.size(); ++k) {
    std::vector<Value> vals;
    vals.reserve(acc[k].size());
    for (double v : acc[k]) vals.push_back(Value::number(v));
    table->put(Value::integer(keys[k]), makeCollection(std::move(vals)).value());
  }
  return table.value();
}

enum class KeyOp { Sum, Min, Max, Count, Mean };

Value pReduceByKey(NativeContext&, Value* a, int n) {
  const char* what = "parallel::reduceByKey";
  Args g(a, n, what);
  const CollectionObject& rows = *g.collection(0);
  const std::string& opName = g.str(1);
  KeyOp op;
  if (opName == "sum") op = KeyOp::Sum;
  else if (opName == "min") op = KeyOp::Min;
  else if (opName == "max") op = KeyOp::Max;
  else if (opName == "count") op = KeyOp::Count;
  else if (opName == "mean") op = KeyOp::Mean;
  else fail(errc::Value, what, "unknown op \"" + opName + "\" (expected \"sum\", \"min\", \"max\", \"count\" or \"mean\")");

  struct Acc {
    std::vector<double> d;
    std::vector<int64_t> i;
    int64_t count = 0;
  };
  std::unordered_map<int64_t, size_t> intSlot;
  std::unordered_map<std::string, size_t> strSlot;
  std::vector<Value> keys;
  std::vector<Acc> acc;
  size_t width = 0;
  std::vector<bool> allInt;
  for (size_t r = 0; r < rows.items.size(); ++r) {
    const Row row = rowOf(rows.items[r], r, what);
    if (row.size() < 1 || (row.size() < 2 && op != KeyOp::Count)) {
      fail(errc::Value, what, "row " + std::to_string(r) + " needs a key and at least one value");
    }
    if (r == 0) {
      width = row.size();
      allInt.assign(width, true);
    }
    if (row.size() != width) {
      fail(errc::Value, what, "row " + std::to_string(r) + " has " + std::to_string(row.size()) + " elements, row 0 has " +
                                  std::to_string(width));
    }
    const Value key = row.at(0);
    size_t s;
    bool fresh = false;
    if (key.isInt()) {
      auto [it, f] = intSlot.emplace(key.asInt(), keys.size());
      s = it->second;
      fresh = f;
    } else if (key.isKind(ObjKind::String)) {
      auto [it, f] = strSlot.emplace(stringOf(key), keys.size());
      s = it->second;
      fresh = f;
    } else {
      fail(errc::Type, what, "row " + std::to_string(r) + " key is " + runtimeTypeName(key) + ", not int or string");
    }
    if (fresh) {
      keys.push_back(key);
      Acc x;
      x.d.assign(width - 1, 0.0);
      x.i.assign(width - 1, 0);
      acc.push_back(std::move(x));
    }
    Acc& A = acc[s];
    for (size_t c = 1; c < width; ++c) {
      const Value v = row.at(c);
      const double dv = rowNumber(v, r, c, what);
      if (!v.isInt()) allInt[c] = false;
      const int64_t iv = v.isInt() ? v.asInt() : 0;
      double& d = A.d[c - 1];
      int64_t& i = A.i[c - 1];
      switch (op) {
        case KeyOp::Sum: case KeyOp::Mean:
          d += dv;
          i = arith::add(i, iv);
          break;
        case KeyOp::Min:  // a nan wins
          if (fresh || (!std::isnan(d) && (std::isnan(dv) || dv < d))) d = dv;
          if (fresh || iv < i) i = iv;
          break;
        case KeyOp::Max:
          if (fresh || (!std::isnan(d) && (std::isnan(dv) || dv > d))) d = dv;
          if (fresh || iv > i) i = iv;
          break;
        case KeyOp::Count: break;
      }
    }
    ++A.count;
  }
  auto table = makeTable();
  for (size_t k = 0; k < keys.size(); ++k) {
    const Acc& A = acc[k];
    if (op == KeyOp::Count) {
      table->put(keys[k], Value::integer(A.count));
      continue;
    }
    std::vector<Value> vals;
    for (size_t c = 1; c < width; ++c) {
      if (op == KeyOp::Mean) vals.push_back(Value::number(A.d[c - 1] / static_cast<double>(A.count)));
      else if (allInt[c]) vals.push_back(Value::integer(A.i[c - 1]));
      else vals.push_back(Value::number(A.d[c - 1]));
    }
    if (vals.size() == 1) table->put(keys[k], vals[0]);
    else table->put(keys[k], makeCollection(std::move(vals)).value());
  }
  return table.value();
}

// Block size of the array reductions: fixed, so results do not depend on the thread count.
constexpr int64_t kBlock = 1 << 15;

template <class Combine, class Leaf>
double blockReduce(NativeContext& ctx, const ArrayObject& x, double init, Leaf leaf, Combine combine) {
  const int64_t len = x.size();
  const int64_t nb = (len + kBlock - 1) / kBlock;
  std::vector<double> part(static_cast<size_t>(nb), init);
  forEachIndex(ctx, nb, [&](NativeContext&, int64_t b) {
    const int64_t lo = b * kBlock, hi = std::min(len, lo + kBlock);
    part[static_cast<size_t>(b)] = leaf(lo, hi);
  });
  double r = init;
  for (double p : part) r = combine(r, p);
  return r;
}

const ArrayObject& numericArray(const Args& g, const char* what) {
  const ArrayObject& x = *g.array(0);
  if (x.dtype == DType::Bool) fail(errc::Type, what, "not defined for array<bool>");
  return x;
}

Value pReduceSum(NativeContext& ctx, Value* a, int n) {
  const char* what = "parallel::reduceSum";
  Args g(a, n, what);
  const ArrayObject& x = numericArray(g, what);
  const double r = blockReduce(ctx, x, 0.0,
      [&](int64_t lo, int64_t hi) {
        double s = 0;
        if (x.dtype == DType::Double) for (int64_t k = lo; k < hi; ++k) s += x.d[k];
        else for (int64_t k = lo; k < hi; ++k) s += static_cast<double>(x.i[k]);
        return s;
      },
      [](double p, double q) { return p + q; });
  return Value::number(r);
}

template <bool Max>
Value reduceExtreme(NativeContext& ctx, Value* a, int n, const char* what) {
  Args g(a, n, what);
  const ArrayObject& x = numericArray(g, what);
  if (x.size() == 0) fail(errc::Value, what, "empty array");
  auto pick = [](double p, double q) {
    if (std::isnan(p) || std::isnan(q)) return std::numeric_limits<double>::quiet_NaN();
    return Max ? (p < q ? q : p) : (q < p ? q : p);
  };
  const double init = Max ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  const double r = blockReduce(ctx, x, init,
      [&](int64_t lo, int64_t hi) {
        double m = init;
        for (int64_t k = lo; k < hi; ++k) m = pick(m, x.getDouble(k));
        return m;
      },
      pick);
  return Value::number(r);
}

Value pReduceMin(NativeContext& ctx, Value* a, int n) { return reduceExtreme<false>(ctx, a, n, "parallel::reduceMin"); }
Value pReduceMax(NativeContext& ctx, Value* a, int n) { return reduceExtreme<true>(ctx, a, n, "parallel::reduceMax"); }

Value pThreadCount(NativeContext& ctx, Value*, int) { return Value::integer(ctx.threadCount()); }

}  // namespace

void registerParallelModule(Registry& r) {
  const char* m = "parallel";
  r.addModule(m, "Deterministic parallel maps and reductions; functions are passed by name.");
  native::addFunctions(r, m, {
      {"map", "(string, collection) -> collection", pMap,
       "map(fn, src): [fn(item, src[1], ...) for each item of src[0]] (a collection, array rows/elements, table entries or iterable object), in order."},
      {"mapArray", "(string, array) -> array", pMapArray,
       "mapArray(fn, x): fn applied to every element; same shape, dtype of the first result."},
      {"mapArrayCollect", "(string, array) -> collection", pMapArrayCollect,
       "mapArrayCollect(fn, x): fn returns K values per element; K arrays shaped like x, one per component."},
      {"reduceByKeySumCountInt", "(collection) -> table", pReduceByKeySumCountInt,
       "reduceByKeySumCountInt(rows): rows [int key, v1..vk] -> table key -> [sum v1, ..., sum vk, count] (doubles), keys in first-appearance order."},
      {"reduceByKey", "(collection, string) -> table", pReduceByKey,
       "reduceByKey(rows, op): rows [key, v1..vk] -> table key -> op over each column (op: sum, min, max, count, mean); one value column gives scalars."},
      {"reduceSum", "(array) -> double", pReduceSum, "Sum of all elements over fixed blocks combined in order (same result for any thread count)."},
      {"reduceMin", "(array) -> double", pReduceMin, "Smallest element (as double; nan if any is nan)."},
      {"reduceMax", "(array) -> double", pReduceMax, "Largest element (as double; nan if any is nan)."},
      {"threadCount", "() -> int", pThreadCount, "Number of worker threads parallel maps and parfor use (1 in wasm)."},
  });
}

}  // namespace tg
