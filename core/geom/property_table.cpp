#include "geom/property_table.h"

#include "geom/geom_error.h"

namespace tg::geom {

void PropertyTable::set(const std::string& name, int width, std::vector<double> values, int64_t count,
                        unsigned allowedWidths) {
  if (name.empty()) fail(ErrorKind::Value, std::string(owner_) + " property name must not be empty");
  if (allowedWidths != 0) {
    if (width < 1 || width > 31 || !(allowedWidths & (1u << width))) {
      std::string list;
      for (int w = 1; w < 32; ++w)
        if (allowedWidths & (1u << w)) list += (list.empty() ? "" : " or ") + std::to_string(w);
      fail(ErrorKind::Value, std::string(owner_) + " property '" + name + "' has width " + std::to_string(width) +
                                 " (it must be " + list + ")");
    }
  } else if (width < 1) {
    fail(ErrorKind::Value, std::string(owner_) + " property '" + name + "' has width " + std::to_string(width) +
                               " (it must be at least 1)");
  }
  const auto expected = static_cast<uint64_t>(width) * static_cast<uint64_t>(count);
  if (values.size() != expected)
    fail(ErrorKind::Value, std::string(owner_) + " property '" + name + "' has " + std::to_string(values.size()) +
                               " values, expected " + std::to_string(expected) + " (" + std::to_string(count) + " " +
                               element_ + "s x width " + std::to_string(width) + ")");
  props_[name] = Property{width, std::move(values)};
}

const Property& PropertyTable::get(const std::string& name) const {
  auto it = props_.find(name);
  if (it == props_.end()) fail(ErrorKind::Value, std::string("the ") + owner_ + " has no property '" + name + "'");
  return it->second;
}

std::vector<std::string> PropertyTable::names() const {
  std::vector<std::string> out;
  out.reserve(props_.size());
  for (const auto& [name, p] : props_) out.push_back(name);
  return out;
}

void PropertyTable::appendElement() {
  for (auto& [name, p] : props_) p.values.resize(p.values.size() + static_cast<size_t>(p.width), 0.0);
}

void PropertyTable::appendBlend(const std::vector<std::pair<int64_t, double>>& weights) {
  for (auto& [name, p] : props_) {
    const size_t base = p.values.size();
    p.values.resize(base + static_cast<size_t>(p.width), 0.0);
    for (int c = 0; c < p.width; ++c) {
      double v = 0;
      for (const auto& [i, w] : weights) v += w * p.values[static_cast<size_t>(i) * p.width + c];
      p.values[base + c] = v;
    }
  }
}

void PropertyTable::reserve(int64_t count) {
  for (auto& [name, p] : props_) p.values.reserve(static_cast<size_t>(count) * static_cast<size_t>(p.width));
}

}  // namespace tg::geom
