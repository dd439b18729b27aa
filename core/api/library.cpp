// The front end's view of a runtime registry (lang/checker.h, LibraryInterface), answered
// on demand: nothing is read from the registry until the checker asks, and then only the
// entries it asks about are turned into signatures. `print(1)` asks nothing, so the
// standard registry (filled on first use, Registry::lazy) is never even built.
#include <algorithm>
#include <stdexcept>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <string_view>
#include <unordered_map>

#include "api/engine.h"
#include "vm/vm.h"

namespace tg {

namespace {

class RegistryLibrary final : public LibraryInterface {
 public:
  explicit RegistryLibrary(const Registry& r) : r_(r) {}

  bool hasModule(const std::string& name) const override {
    const Index& ix = index();
    return std::binary_search(ix.modules.begin(), ix.modules.end(), std::string_view(name));
  }

  const NativeTypeSig* findType(const std::string& family) const override {
    for (const NativeTypeSig& t : types())
      if (t.family == family) return &t;
    return nullptr;
  }

  std::vector<int> functionOverloads(const std::string& module, const std::string& name) const override {
    return overloads(false, module, name);
  }
  std::vector<int> methodOverloads(const std::string& receiver, const std::string& name) const override {
    return overloads(true, receiver, name);
  }

  int constantIndex(const std::string& module, const std::string& name) const override {
    const Constants& cs = constants();
    for (size_t i = cs.sigs.size(); i-- > 0;)  // the last of equal names, as a map assigned in order
      if (cs.valid[i] && cs.sigs[i].module == module && cs.sigs[i].name == name) return static_cast<int>(i);
    return -1;
  }

  const NativeSig& function(int i) const override {
    const NativeSig* s = signature(i);
    if (!s) throw std::logic_error("library function " + std::to_string(i) + " has no signature");
    return *s;
  }
  const NativeConstSig& constant(int i) const override { return constants().sigs.at(static_cast<size_t>(i)); }

  std::vector<std::string> moduleNames() const override {
    const Index& ix = index();
    return std::vector<std::string>(ix.modules.begin(), ix.modules.end());
  }
  std::string moduleDoc(const std::string& module) const override {
    for (const Registry::ModuleInfo& m : r_.modules())
      if (m.name == module) return m.doc;
    return "";
  }
  std::vector<int> moduleFunctions(const std::string& module) const override { return members(false, module); }
  std::vector<int> receiverMethods(const std::string& receiver) const override { return members(true, receiver); }
  std::vector<int> moduleConstants(const std::string& module) const override {
    const Constants& cs = constants();
    std::map<std::string_view, int> byName;  // the last of equal names, as constantIndex answers
    for (size_t i = 0; i < cs.sigs.size(); ++i)
      if (cs.valid[i] && cs.sigs[i].module == module) byName[cs.sigs[i].name] = static_cast<int>(i);
    std::vector<int> out;
    for (const auto& [name, i] : byName) out.push_back(i);
    return out;
  }
  std::vector<std::string> typeFamilies() const override {
    std::vector<std::string> out;
    for (const NativeTypeSig& t : types()) out.push_back(t.family);
    return out;
  }

 private:
  // Every function by (method?, module or receiver, name), views into the registry's strings.
  struct Entry {
    bool method;
    std::string_view space;
    std::string_view name;
    int index;
  };
  struct Index {
    std::vector<Entry> entries;             // sorted; equal keys in registration order
    std::vector<std::string_view> modules;  // sorted, unique
  };
  struct Constants {
    std::vector<NativeConstSig> sigs;  // by registry index
    std::vector<bool> valid;           // false: its type does not parse
  };

  static bool entryLess(const Entry& a, const Entry& b) {
    if (a.method != b.method) return a.method < b.method;
    if (a.space != b.space) return a.space < b.space;
    if (a.name != b.name) return a.name < b.name;
    return a.index < b.index;
  }

  const Index& index() const {
    std::call_once(indexOnce_, [this] {
      const std::vector<NativeFunction>& fns = r_.functions();
      index_.entries.reserve(fns.size());
      for (size_t i = 0; i < fns.size(); ++i) {
        const NativeFunction& f = fns[i];
        const bool method = !f.receiver.empty();
        index_.entries.push_back(Entry{method, method ? std::string_view(f.receiver) : std::string_view(f.module),
                                       f.name, static_cast<int>(i)});
        if (!f.module.empty()) index_.modules.push_back(f.module);
      }
      std::sort(index_.entries.begin(), index_.entries.end(), entryLess);
      for (const Registry::ModuleInfo& m : r_.modules()) index_.modules.push_back(m.name);
      for (const NativeConstant& c : r_.constants()) index_.modules.push_back(c.module);
      std::sort(index_.modules.begin(), index_.modules.end());
      index_.modules.erase(std::unique(index_.modules.begin(), index_.modules.end()), index_.modules.end());
      std::lock_guard<std::mutex> lock(sigMutex_);
      sigs_.resize(fns.size());
      sigState_.resize(fns.size(), SigState::Unknown);
    });
    return index_;
  }

  // Every function of one module or receiver with a usable signature, sorted by name.
  std::vector<int> members(bool method, const std::string& space) const {
    const Index& ix = index();
    const Entry key{method, space, "", -1};
    std::vector<int> out;
    for (auto it = std::lower_bound(ix.entries.begin(), ix.entries.end(), key, entryLess);
         it != ix.entries.end() && it->method == method && it->space == space; ++it)
      if (signature(it->index)) out.push_back(it->index);
    return out;
  }

  std::vector<int> overloads(bool method, const std::string& space, const std::string& name) const {
    const Index& ix = index();
    const Entry key{method, space, name, -1};
    auto it = std::lower_bound(ix.entries.begin(), ix.entries.end(), key, entryLess);
    std::vector<int> out;
    for (; it != ix.entries.end() && it->method == method && it->space == space && it->name == name; ++it)
      if (signature(it->index)) out.push_back(it->index);
    return out;
  }

  // The function's front-end entry, made on first use; nullptr if its signature does not
  // parse (reported once: a library bug, the function is then unavailable).
  const NativeSig* signature(int k) const {
    index();
    std::lock_guard<std::mutex> lock(sigMutex_);
    const size_t i = static_cast<size_t>(k);
    if (i >= sigs_.size()) return nullptr;
    if (sigState_[i] == SigState::Made) return sigs_[i].get();
    if (sigState_[i] == SigState::Bad) return nullptr;
    const NativeFunction& f = r_.functions()[i];
    auto s = std::make_unique<NativeSig>();
    s->module = f.module;
    s->receiver = f.receiver;
    s->name = f.name;
    s->key = Registry::keyOf(f);
    s->doc = f.doc;
    // Natives share a handful of signatures ("(double) -> double", ...): each is parsed once.
    auto known = parsed_.find(f.signature);
    if (known != parsed_.end()) {
      s->sig = known->second;
    } else if (parseSignature(f.signature, s->sig, nativeTypeTest(r_))) {
      parsed_.emplace(f.signature, s->sig);
    } else {
      std::cerr << "internal: bad native signature " << s->key << "\n";
      sigState_[i] = SigState::Bad;
      return nullptr;
    }
    sigState_[i] = SigState::Made;
    sigs_[i] = std::move(s);
    return sigs_[i].get();
  }

  const std::vector<NativeTypeSig>& types() const {
    std::call_once(typesOnce_, [this] {
      const NativeTypeTest isNative = nativeTypeTest(r_);
      for (const NativeTypeDecl& d : r_.types()) {
        NativeTypeSig t;
        t.family = d.family;
        t.params = d.params;
        t.doc = d.doc;
        if (!d.iterItem.empty()) {
          t.iterable = parseTypeString(d.iterItem, t.iterItem, isNative);
          if (!t.iterable) std::cerr << "internal: bad iteration type '" << d.iterItem << "' of " << d.family << "\n";
        }
        types_.push_back(std::move(t));
      }
    });
    return types_;
  }

  const Constants& constants() const {
    std::call_once(constantsOnce_, [this] {
      const NativeTypeTest isNative = nativeTypeTest(r_);
      const std::vector<NativeConstant>& cs = r_.constants();
      for (size_t i = 0; i < cs.size(); ++i) {
        const NativeConstant& c = cs[i];
        NativeConstSig s;
        s.module = c.module;
        s.name = c.name;
        const bool ok = parseTypeString(c.type, s.type, isNative);
        s.index = static_cast<int>(i);
        s.doc = c.doc;
        if (c.value.isInt()) s.ival = c.value.asInt();
        if (c.value.isDouble()) s.dval = c.value.asDouble();
        if (c.value.isBool()) s.ival = c.value.asBool();
        if (c.value.isKind(ObjKind::String)) s.sval = stringOf(c.value);
        constants_.sigs.push_back(std::move(s));
        constants_.valid.push_back(ok);
      }
    });
    return constants_;
  }

  enum class SigState : unsigned char { Unknown, Made, Bad };

  const Registry& r_;
  mutable std::once_flag indexOnce_, typesOnce_, constantsOnce_;
  mutable Index index_;
  mutable std::vector<NativeTypeSig> types_;
  mutable Constants constants_;
  mutable std::mutex sigMutex_;
  mutable std::vector<std::unique_ptr<NativeSig>> sigs_;
  mutable std::vector<SigState> sigState_;
  mutable std::unordered_map<std::string_view, Signature> parsed_;  // views into the registry
};

}  // namespace

std::unique_ptr<LibraryInterface> makeLibraryInterface(const Registry& r) {
  return std::make_unique<RegistryLibrary>(r);
}

const LibraryInterface& libraryInterfaceOf(const Registry& r) {
  // One interface per registry, kept for the life of the process (registries are few: the
  // standard one and an embedder's own). Keyed by the registry's stamp too, so a registry
  // changed since, or destroyed and another made at its address, gets a new one; the old
  // one is kept (a build elsewhere may still hold it), never destroyed, like the standard
  // registry: freeing them only cost exit time.
  struct Slot {
    uint64_t stamp = 0;
    std::unique_ptr<LibraryInterface> li;
  };
  static std::mutex& mutex = *new std::mutex;
  static auto& cache = *new std::map<const Registry*, Slot>;
  static auto& retired = *new std::vector<std::unique_ptr<LibraryInterface>>;
  std::lock_guard<std::mutex> lock(mutex);
  Slot& slot = cache[&r];
  if (!slot.li || slot.stamp != r.stamp()) {
    if (slot.li) retired.push_back(std::move(slot.li));
    slot.li = makeLibraryInterface(r);
    slot.stamp = r.stamp();
  }
  return *slot.li;
}

}  // namespace tg
