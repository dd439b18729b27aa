// An interactive session: each input is compiled against the declarations of the earlier
// inputs and runs in one VM whose globals persist. Shared by the CLI REPL and (later) the
// Studio console.
#pragma once
#include <atomic>
#include <cstdint>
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
struct LinkedProgram;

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

  // eval() in slices, for a host that must stay responsive (the Studio's worker):
  // begin() compiles and starts the input (false: a compile error, already on err), then
  // step(budget) until it returns true (budget as RunSession::step's). requestStop() makes
  // the next step end the input with tgInterrupt. The session stays usable after an
  // error or a stop, with the globals earlier inputs set.
  bool begin(const std::string& input, const std::function<void(std::string_view)>& err);
  bool step(int64_t budget);
  bool succeeded() const { return succeeded_; }  // of the last input, once step is done
  void requestStop() { stop_.store(true, std::memory_order_relaxed); }

  // The REPL's own commands (:help, :modules, :types): true when `line` is one, with its
  // text in `out`. Hosts add their own (the CLI: :q, !CMD) around it.
  bool command(const std::string& line, std::string& out) const;
  static const char* helpText();

 private:
  std::function<void(std::string_view)> out_;
  int threads_;
  const Registry& registry_;
  std::vector<SourceText> history_;  // earlier inputs that declared something
  std::vector<GlobalInfo> globals_;
  std::unique_ptr<VM> vm_;
  int counter_ = 0;
  std::atomic<bool> stop_{false};
  std::function<void(std::string_view)> err_;  // of the input running
  std::shared_ptr<const LinkedProgram> running_;
  bool succeeded_ = false;
};

// The REPL's introspection text (:modules, :types), read from a runtime registry.
std::string describeModules(const Registry& r);
std::string describeTypes(const Registry& r);

}  // namespace tg
