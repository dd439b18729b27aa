// An interactive session: each input is compiled against the declarations of the earlier
// inputs and runs in one VM whose globals persist. Shared by the CLI REPL and (later) the
// Studio console.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "lang/checker.h"
#include "lang/source.h"

namespace tg {

class VM;
class Registry;

class ReplSession {
 public:
  // registry: the library inputs are checked and linked against (nullptr = the standard one).
  explicit ReplSession(std::function<void(std::string_view)> out, int threads = 1,
                       const Registry* registry = nullptr);
  ~ReplSession();

  // True when `text` is complete (balanced brackets, no open string or comment).
  static bool isComplete(std::string_view text);

  // Compiles and runs one input. An expression without a trailing ';' is printed.
  // Errors (compile or runtime) are written to `err`. Returns false on error.
  bool eval(const std::string& input, const std::function<void(std::string_view)>& err);

 private:
  std::function<void(std::string_view)> out_;
  int threads_;
  const Registry& registry_;
  std::vector<SourceText> history_;  // earlier inputs that declared something
  std::vector<GlobalInfo> globals_;
  std::unique_ptr<VM> vm_;
  int counter_ = 0;
};

// The REPL's introspection text (:modules, :types), read from a runtime registry.
std::string describeModules(const Registry& r);
std::string describeTypes(const Registry& r);

}  // namespace tg
