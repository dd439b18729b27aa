// Named per-element properties (per point of a cloud, per node of a curve network): each
// name maps to a width (values per element) and width * count doubles, element-major.
// The owner keeps every property's length equal to its element count (appendElement,
// validated set). Names iterate in sorted order (std::map), so nothing depends on
// insertion or hashing order.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace tg::geom {

struct Property {
  int width = 1;
  std::vector<double> values;  // width values per element
};

class PropertyTable {
 public:
  // owner: "point cloud" / "curve network", element: "point" / "node" (for messages).
  PropertyTable(const char* owner, const char* element) : owner_(owner), element_(element) {}

  // Adds or replaces a property. Value error unless width >= 1 (and, when allowedWidths is
  // non-zero, bit `width` of it is set: (1u << 1) | (1u << 3) allows widths 1 and 3) and
  // values.size() == width * count.
  void set(const std::string& name, int width, std::vector<double> values, int64_t count,
           unsigned allowedWidths = 0);
  bool has(const std::string& name) const { return props_.count(name) != 0; }
  // Value error "the point cloud has no property 'name'" if absent.
  const Property& get(const std::string& name) const;
  bool remove(const std::string& name) { return props_.erase(name) != 0; }
  std::vector<std::string> names() const;
  const std::map<std::string, Property>& all() const { return props_; }

  void appendElement();  // one more element: zeros in every property
  // One more element whose values are sum_i w_i * (element i's values), for the
  // (element, weight) pairs given (ids must be valid: the owner checks them).
  void appendBlend(const std::vector<std::pair<int64_t, double>>& weights);
  void reserve(int64_t count);
  void clear() { props_.clear(); }

 private:
  const char* owner_;
  const char* element_;
  std::map<std::string, Property> props_;
};

}  // namespace tg::geom
