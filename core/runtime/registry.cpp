// Registry bookkeeping: modules, stable native keys, filling on first use.
#include "runtime/registry.h"

#include <mutex>

namespace tg {

uint64_t Registry::nextStamp() {
  static std::atomic<uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

Registry::Registry(Fill fill) : fill_(fill), state_(kPending) {}

const Registry& Registry::lazy(Fill fill) {
  // Never destroyed: freeing its strings at exit would only cost exit time.
  return *new Registry(fill);
}

void Registry::fill() const {
  // One lock for every lazy registry (they are filled once each, and there is one in a
  // process); recursive because the fill itself calls add(), which comes back here and
  // must then find the registry being filled by its own thread and go on.
  static std::recursive_mutex& lock = *new std::recursive_mutex;
  std::lock_guard<std::recursive_mutex> guard(lock);
  if (state_.load(std::memory_order_relaxed) != kPending) return;  // filled, or being filled by this thread
  state_.store(kFilling, std::memory_order_relaxed);
  // Only lazy() makes pending registries, and it allocates them non-const.
  Registry& self = const_cast<Registry&>(*this);
  const Fill f = self.fill_;
  self.fill_ = nullptr;
  struct Done {
    const Registry& r;
    ~Done() { r.state_.store(kReady, std::memory_order_release); }
  } done{*this};
  f(self);
}

void Registry::changing() {
  ready();
  if (state_.load(std::memory_order_relaxed) != kFilling) stamp_ = nextStamp();
}

Registry::Registry(const Registry& o)
    : functions_((o.ready(), o.functions_)), constants_(o.constants_), modules_(o.modules_), types_(o.types_) {}

Registry::Registry(Registry&& o) noexcept
    : functions_((o.ready(), std::move(o.functions_))),
      constants_(std::move(o.constants_)),
      modules_(std::move(o.modules_)),
      types_(std::move(o.types_)) {
  o.stamp_ = nextStamp();
}

Registry& Registry::operator=(const Registry& o) {
  if (this != &o) {
    o.ready();
    ready();
    functions_ = o.functions_;
    constants_ = o.constants_;
    modules_ = o.modules_;
    types_ = o.types_;
    stamp_ = nextStamp();
  }
  return *this;
}

Registry& Registry::operator=(Registry&& o) noexcept {
  if (this != &o) {
    o.ready();
    ready();
    functions_ = std::move(o.functions_);
    constants_ = std::move(o.constants_);
    modules_ = std::move(o.modules_);
    types_ = std::move(o.types_);
    stamp_ = nextStamp();
    o.stamp_ = nextStamp();
  }
  return *this;
}

void Registry::addModule(std::string name, std::string doc) {
  changing();
  for (auto& m : modules_) {
    if (m.name == name) {
      if (m.doc.empty()) m.doc = std::move(doc);
      return;
    }
  }
  modules_.push_back(ModuleInfo{std::move(name), std::move(doc)});
}

bool Registry::hasModule(std::string_view name) const {
  ready();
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

void Registry::removeModule(std::string_view name) {
  changing();
  std::erase_if(functions_, [&](const NativeFunction& f) { return f.receiver.empty() && f.module == name; });
  std::erase_if(constants_, [&](const NativeConstant& c) { return c.module == name; });
  std::erase_if(modules_, [&](const ModuleInfo& m) { return m.name == name; });
}

const NativeTypeDecl* Registry::findType(std::string_view family) const {
  ready();
  for (const NativeTypeDecl& t : types_)
    if (t.family == family) return &t;
  return nullptr;
}

int Registry::indexOfKey(std::string_view key) const {
  ready();
  for (size_t k = 0; k < functions_.size(); ++k) {
    if (keyMatches(functions_[k], key)) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace tg
