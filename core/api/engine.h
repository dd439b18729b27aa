// The one entry point hosts use (CLI, REPL, wasm bindings, tests): source -> diagnostics
// or a linked program, and running it. Everything here is plain data and callbacks so the
// browser worker and the native CLI share it unchanged.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bytecode/bytecode.h"
#include "lang/checker.h"
#include "lang/source.h"
#include "runtime/registry.h"

namespace tg {

struct LinkedProgram;

// The library as the front end sees it, answered from a runtime registry on demand
// (api/library.cpp); the registry must outlive it and not change while it is in use.
// libraryInterfaceOf makes one per registry (a new one once the registry has changed) and
// keeps it for the life of the process.
std::unique_ptr<LibraryInterface> makeLibraryInterface(const Registry& r);
const LibraryInterface& libraryInterfaceOf(const Registry& r);

// The registry a host runs with: the one it passed, else the standard library.
const Registry& registryOrStandard(const Registry* r);

struct BuildOptions {
  // The library the program is checked against; nullptr = standardRegistry(). An embedder
  // (the Studio, tests) passes its own to add or hide modules.
  const Registry* registry = nullptr;
  bool optimize = true;
  // REPL: share one namespace across all inputs and keep earlier globals.
  bool replMode = false;
  const std::vector<GlobalInfo>* previousGlobals = nullptr;
  // REPL: earlier inputs whose declarations stay visible (their statements do not rerun).
  std::vector<SourceText> replHistory;
  // Reads a file for imports; defaults to the filesystem.
  std::function<bool(const std::string& path, std::string& text)> readFile;
};

struct BuildResult {
  std::vector<SourceText> files;        // main file first, then imports
  std::vector<Diagnostic> diagnostics;  // empty on success
  Program program;                      // valid when ok()
  std::vector<GlobalInfo> globals;      // REPL: carried to the next input
  bool ok() const { return diagnostics.empty(); }
  // All diagnostics in Figure 53's format (with "file:line:col: " prefixes if withFile).
  std::string formatDiagnostics(bool withFile) const;
};

BuildResult buildSource(const std::string& path, const std::string& source, const BuildOptions& opts);
BuildResult buildFile(const std::string& path, const BuildOptions& opts);

struct RunOptions {
  // The library the program links against (natives by key); nullptr = standardRegistry().
  const Registry* registry = nullptr;
  std::vector<std::string> args;  // args[0] is the script path
  int threads = 1;
  std::function<void(std::string_view)> out;  // stdout; default std::cout
  std::function<void(std::string_view)> err;  // stderr; default std::cerr
  std::atomic<bool>* interrupt = nullptr;
};

// Runs the top-level statements, then main if present. Returns the process exit code:
// main's int result (0 otherwise), 1 after an uncaught error (reported on err).
int runProgram(const Program& program, const RunOptions& opts);
// The uncaught error a run ended with: the runtime's category and message, where it was
// raised (the innermost frame with a source position; line 0 if none), and the text the
// CLI prints for it (location, message, stack trace).
struct RunError {
  std::string category;  // "tgRuntimeError", "tgInterrupt", ...
  std::string message;
  std::string file;
  int line = 0;
  int col = 0;
  std::string text;
};

class VM;

// runProgram in slices, for a host that must stay responsive while a program runs (the
// Studio's worker reads Stop and streams output between slices): the same statements,
// output and exit codes, reported on opts.out/opts.err as the run goes.
class RunSession {
 public:
  // Links the program; a link failure ends the session at once (exit code as runProgram's).
  RunSession(const Program& program, RunOptions opts);
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  // Runs about `budget` ticks (loop back-edges and calls, counted 4096 at a time; <= 0: no
  // limit). Returns true once the program has ended; then exitCode() and error() hold.
  bool step(int64_t budget);
  bool done() const { return phase_ == Phase::Done; }
  // The next step ends the program with tgInterrupt "interrupted" at its next back-edge
  // or call, with that position. Sets opts.interrupt when the host passed one.
  void requestStop();
  int exitCode() const { return exitCode_; }
  const RunError* error() const { return hasError_ ? &error_ : nullptr; }
  int64_t ticks() const;

 private:
  enum class Phase { Script, Main, Done };
  void finish(int code);
  void fail(RunError e);
  std::shared_ptr<const LinkedProgram> linked_;
  RunOptions opts_;
  std::function<void(std::string_view)> err_;
  std::atomic<bool> ownStop_{false};
  std::unique_ptr<VM> vm_;
  Phase phase_ = Phase::Done;
  int exitCode_ = 0;
  bool hasError_ = false;
  RunError error_;
};

// Test mode: top-level statements, then each test block; prints PASS/FAIL per test and
// "N passed, N failed". Returns 0 when all pass, 1 otherwise.
int runTests(const Program& program, const RunOptions& opts);

// The default address-space cap (bytes) for a machine with ramBytes of RAM of which
// availableBytes are available (MemAvailable; 0 = unknown): 3/4 of the available memory,
// at least 1 GiB. The rest is headroom for other processes and the kernel.
uint64_t defaultMemoryCap(uint64_t ramBytes, uint64_t availableBytes);

// Native CLI: on a fatal signal (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT) write the
// running program's buffered stdout first, then name the signal on stderr and die by it,
// so the lines printed before an internal crash are not lost. No-op in wasm.
void installCrashHandlers();

// Printing a value and keying a cached function's argument recurse in C++, a frame per
// level of nesting; past this many levels they raise tgRuntimeError "nesting too deep"
// (default 10000). A host on a smaller stack lowers it first thing (the Studio's engine).
void setNestingLimit(size_t levels);

// The worker count parfor uses by default: TG_THREADS if set, else the core count.
int defaultThreadCount();

// Process-wide heap policy for a host that runs programs (the CLI calls it first thing).
// It also caps the address space at 3/4 of the available memory (TG_MAX_MEMORY_MB overrides, 0 for
// no cap), so a runaway allocation is an "out of memory" tgRuntimeError, not the kernel's
// OOM killer.
// tgLang programs allocate and drop big buffers all the time (every array expression makes
// a temporary); glibc serves blocks over 32 MiB with fresh mmaps, so each one is a
// munmap, an mmap and a page fault per page, which cost more than the arithmetic. Here
// every block comes from the heap and freed memory is kept for reuse (up to 512 MiB at the
// top of the heap before it is trimmed), as the wasm build's heap always does. No-op
// outside glibc.
void configureProcessHeap();

}  // namespace tg
