// Registry bookkeeping: modules, stable native keys, and the process-wide standard registry.
#include "runtime/registry.h"

namespace tg {

void Registry::addModule(std::string name, std::string doc) {
  for (auto& m : modules_) {
    if (m.name == name) {
      if (m.doc.empty()) m.doc = std::move(doc);
      return;
    }
  }
  modules_.push_back(ModuleInfo{std::move(name), std::move(doc)});
}

bool Registry::hasModule(std::string_view name) const {
  for (const auto& m : modules_) {
    if (m.name == name) return true;
  }
  if (name.empty()) return false;
  for (const auto& f : functions_) {
    if (f.receiver.empty() && f.module == name) return true;
  }
  for (const auto& c : constants_) {
    if (c.module == name) return true;
  }
  return false;
}

std::string Registry::keyOf(const NativeFunction& f) {
  if (!f.receiver.empty()) return f.receiver + "." + f.name + f.signature;
  if (!f.module.empty()) return f.module + "::" + f.name + f.signature;
  return f.name + f.signature;
}

namespace {

// key == keyOf(f), without building the string.
bool keyMatches(const NativeFunction& f, std::string_view key) {
  auto eat = [&key](std::string_view part) {
    if (key.substr(0, part.size()) != part) return false;
    key.remove_prefix(part.size());
    return true;
  };
  if (!f.receiver.empty()) {
    if (!eat(f.receiver) || !eat(".")) return false;
  } else if (!f.module.empty()) {
    if (!eat(f.module) || !eat("::")) return false;
  }
  return eat(f.name) && key == f.signature;
}

}  // namespace

int Registry::indexOfKey(std::string_view key) const {
  for (size_t k = 0; k < functions_.size(); ++k) {
    if (keyMatches(functions_[k], key)) return static_cast<int>(k);
  }
  return -1;
}

const Registry& Registry::standard() {
  // Never destroyed: freeing its thousand-odd strings at exit was pure start-up-and-exit
  // cost for every `tglang run` (the OS reclaims the memory anyway).
  static const Registry& reg = *[] {
    auto* r = new Registry;
    registerStandardLibrary(*r);
    return r;
  }();
  return reg;
}

}  // namespace tg
