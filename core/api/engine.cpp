#include "api/engine.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <unordered_map>

#if defined(__GLIBC__) && !defined(__EMSCRIPTEN__)
#include <malloc.h>
#endif
#if defined(__linux__) && !defined(__EMSCRIPTEN__)
#include <sys/mman.h>
#include <sys/resource.h>
#include <signal.h>
#include <unistd.h>
#endif

#include "api/source_loader.h"
#include "compiler/compiler.h"
#include "bytecode/verifier.h"
#include "lang/lexer.h"
#include "lang/parser.h"
#include "object/errors.h"
#include "object/format.h"
#include "object/nesting_limit.h"
#include "stdlib/stdlib.h"
#include "vm/vm.h"

namespace tg {

namespace fs = std::filesystem;

const Registry& registryOrStandard(const Registry* r) { return r ? *r : standardRegistry(); }

std::string BuildResult::formatDiagnostics(bool withFile) const {
  std::string out;
  for (const Diagnostic& d : diagnostics) {
    const SourceText* src = nullptr;
    for (const SourceText& f : files)
      if (f.path == d.file) src = &f;
    out += formatDiagnostic(d, src, withFile);
  }
  return out;
}

// Diagnostics in reading order (the parser, name resolution and type checking run as
// separate passes and would otherwise list line 9 before line 2): files in order of their
// first diagnostic, then line and column; a stable sort keeps same-position reports in order.
static std::vector<Diagnostic> sortedDiagnostics(std::vector<Diagnostic> ds) {
  std::vector<std::string> files;
  for (const Diagnostic& d : ds)
    if (std::find(files.begin(), files.end(), d.file) == files.end()) files.push_back(d.file);
  auto rank = [&](const Diagnostic& d) { return std::find(files.begin(), files.end(), d.file) - files.begin(); };
  std::stable_sort(ds.begin(), ds.end(), [&](const Diagnostic& a, const Diagnostic& b) {
    if (rank(a) != rank(b)) return rank(a) < rank(b);
    if (a.line != b.line) return a.line < b.line;
    return a.col < b.col;
  });
  return ds;
}

BuildResult buildSource(const std::string& path, const std::string& source, const BuildOptions& opts) {
  BuildResult res;
  DiagnosticSink diags(&res.files);
  SourceLoader loader(opts.readFile, res.files, diags);
  loader.loadMain(path, source);
  std::vector<int> order = loader.order;
  // REPL history: declarations only, sharing the input's namespace
  for (const SourceText& h : opts.replHistory) {
    int idx = loader.parse(h.path, h.text);
    loader.asts[idx]->statements.clear();
    loader.asts[idx]->tests.clear();
    loader.state[idx] = 2;
  }
  if (diags.hasErrors()) {
    res.diagnostics = sortedDiagnostics(diags.list());
    return res;
  }
  CheckInput in;
  for (auto& a : loader.asts) in.files.push_back(a.get());
  in.fileOrder = order;
  in.fileImports = loader.fileImports;
  in.library = &libraryInterfaceOf(registryOrStandard(opts.registry));
  in.previousGlobals = opts.previousGlobals;
  in.sharedNamespace = opts.replMode;
  CheckedProgram checked = checkProgram(in, diags);
  if (diags.hasErrors()) {
    res.diagnostics = sortedDiagnostics(diags.list());
    return res;
  }
  res.globals = checked.globals;
  CompileOptions co;
  co.optimize = opts.optimize;
  res.program = compileProgram(checked, *in.library, res.files, co);
  // The compiler's output must pass the same verifier as a .tgb file: a failure here is a
  // compiler bug (a wrong stack depth, a jump off the end), reported instead of run.
  try {
    verifyProgram(res.program);
  } catch (const VerifyError& e) {
    Diagnostic d;
    d.category = "Internal error";
    d.message = std::string("the compiled program fails verification: ") + e.what();
    res.diagnostics.push_back(d);
    res.program = Program();
  }
  return res;
}

BuildResult buildFile(const std::string& path, const BuildOptions& opts) {
  std::string text;
  auto reader = opts.readFile ? opts.readFile : readFileFromDisk;
  if (!reader(path, text)) {
    BuildResult res;
    Diagnostic d;
    d.category = "IO error";
    d.message = "cannot read '" + path + "'";
    d.file = path;
    res.diagnostics.push_back(d);
    return res;
  }
  return buildSource(path, text, opts);
}

namespace {

#if defined(__SANITIZE_ADDRESS__)
#define TG_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer)
#define TG_SANITIZED 1
#endif
#endif

// Bytes the kernel says can be allocated without swapping (MemAvailable), 0 if unknown.
uint64_t memAvailableBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  uint64_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb << 10;
  }
  return 0;
}

// The address-space cap: TG_MAX_MEMORY_MB if set (0: none), else 3/4 of the memory
// available at start-up (MemAvailable; RAM if unknown), at least 1 GiB.
// Linux lets a process reserve far more than it can touch, and the kernel's OOM killer
// then ends it without a word; under the cap an allocation that cannot be backed fails at
// once, which the VM turns into a catchable "out of memory" tgRuntimeError with the
// statement's location. The quarter left over is headroom: a cap equal to RAM let the OOM
// killer win whenever other processes held memory (the cap counts reserved address space,
// the killer resident pages, and both are near the limit when a doubling string fails).
// (Sanitizers reserve terabytes of shadow memory: no cap for them.)
void capAddressSpace() {
#if defined(__linux__) && !defined(__EMSCRIPTEN__) && !defined(TG_SANITIZED)
  const uint64_t ram = static_cast<uint64_t>(sysconf(_SC_PHYS_PAGES)) * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
  uint64_t cap = defaultMemoryCap(ram, memAvailableBytes());
  if (const char* mb = std::getenv("TG_MAX_MEMORY_MB")) cap = std::strtoull(mb, nullptr, 10) << 20;
  if (cap == 0) return;
  rlimit lim{};
  if (getrlimit(RLIMIT_AS, &lim) != 0) return;
  if (lim.rlim_max != RLIM_INFINITY && cap > lim.rlim_max) cap = lim.rlim_max;
  if (lim.rlim_cur != RLIM_INFINITY && lim.rlim_cur <= cap) return;  // already tighter
  lim.rlim_cur = static_cast<rlim_t>(cap);
  (void)setrlimit(RLIMIT_AS, &lim);
#endif
}

}  // namespace

#if defined(__GLIBC__) && !defined(__EMSCRIPTEN__)
// The first 256 MiB of the heap in transparent huge pages. A first touch of a 4 KiB page
// costs about 9.5 us on the VMs we run on (a 2 MiB page about as much), so a program
// that fills 50 MB spent ~120 ms in page faults: loading a 126k-triangle mesh, writing
// its scene. glibc's own switch for this (GLIBC_TUNABLES=glibc.malloc.hugetlb=1) is read
// only at start-up, so the heap is grown here in one 256 MiB step (address space, not
// memory: pages are backed when touched) and that range is advised. Growth beyond it
// uses ordinary pages. TG_SMALL_PAGES=1 turns this off (e.g. to compare).
static void useHugePagesForHeap() {
  constexpr size_t kReserve = size_t(256) << 20, kHuge = size_t(2) << 20;
  const char* off = std::getenv("TG_SMALL_PAGES");
  if (off && *off && std::strcmp(off, "0") != 0) {
    mallopt(M_TOP_PAD, 16 << 20);
    return;
  }
  mallopt(M_TOP_PAD, static_cast<int>(kReserve));
  const auto start = reinterpret_cast<uintptr_t>(sbrk(0));
  void* volatile grow = malloc(kHuge);  // grows the heap by kReserve (volatile: not elided)
  free(grow);                           // the trim threshold keeps the heap grown
  mallopt(M_TOP_PAD, 16 << 20);
  const auto end = reinterpret_cast<uintptr_t>(sbrk(0));
  const uintptr_t lo = (start + kHuge - 1) & ~(kHuge - 1), hi = end & ~(kHuge - 1);
  if (hi > lo) (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}
#endif

uint64_t defaultMemoryCap(uint64_t ramBytes, uint64_t availableBytes) {
  const uint64_t base = availableBytes > 0 && availableBytes < ramBytes ? availableBytes : ramBytes;
  return std::max<uint64_t>(base / 4 * 3, uint64_t{1} << 30);
}

void configureProcessHeap() {
#if defined(__GLIBC__) && !defined(__EMSCRIPTEN__)
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  useHugePagesForHeap();
#endif
  capAddressSpace();
}

namespace {
// The buffered stdout of the program the CLI is running (set while it runs).
std::atomic<const std::string*> gCrashOut{nullptr};

struct CrashOutputScope {
  explicit CrashOutputScope(const VM& vm, bool toStdout) {
    if (toStdout) gCrashOut.store(&vm.pendingOutput());
  }
  ~CrashOutputScope() { gCrashOut.store(nullptr); }
};

#if defined(__linux__) && !defined(__EMSCRIPTEN__)
void writeAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w <= 0) return;
    p += w;
    n -= static_cast<size_t>(w);
  }
}

void onFatalSignal(int sig) {
  // Only async-signal-safe calls: write(2), signal, raise.
  if (const std::string* out = gCrashOut.load()) writeAll(1, out->data(), out->size());
  const char* name = sig == SIGSEGV ? "SIGSEGV" : sig == SIGBUS ? "SIGBUS" : sig == SIGFPE ? "SIGFPE"
                   : sig == SIGILL ? "SIGILL" : "SIGABRT";
  const char* a = "tglang: internal error: fatal signal ";
  writeAll(2, a, std::strlen(a));
  writeAll(2, name, std::strlen(name));
  const char* b = " (please report the program that caused it)\n";
  writeAll(2, b, std::strlen(b));
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}
#endif
}  // namespace

void installCrashHandlers() {
#if defined(__linux__) && !defined(__EMSCRIPTEN__) && !defined(TG_SANITIZED)
  // An own stack for the handler: a C++ stack overflow leaves no room on the faulting one.
  static char altStack[64 * 1024];
  stack_t ss{};
  ss.ss_sp = altStack;
  ss.ss_size = sizeof altStack;
  (void)sigaltstack(&ss, nullptr);
  struct sigaction sa{};
  sa.sa_handler = onFatalSignal;
  sa.sa_flags = SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) (void)sigaction(sig, &sa, nullptr);
#endif
}

void setNestingLimit(size_t levels) { setMaxPrintDepth(levels); }

int defaultThreadCount() {
#if defined(TG_HAVE_THREADS) && TG_HAVE_THREADS == 0
  return 1;
#else
  if (const char* t = std::getenv("TG_THREADS")) {
    int n = std::atoi(t);
    if (n > 0) return n;
  }
  unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
#endif
}

namespace {

std::function<void(std::string_view)> orStdout(const std::function<void(std::string_view)>& f) {
  if (f) return f;
  return [](std::string_view s) {
    std::cout << s;
    std::cout.flush();
  };
}
std::function<void(std::string_view)> orStderr(const std::function<void(std::string_view)>& f) {
  if (f) return f;
  return [](std::string_view s) { std::cerr << s; };
}

// On failure returns nullptr and sets rc: 2 for bytecode the linker rejects, else 1.
std::unique_ptr<VM> makeVM(const Program& program, const RunOptions& opts,
                           const std::function<void(std::string_view)>& err, bool& ok, int& rc) {
  ok = false;
  rc = 1;
  std::shared_ptr<const LinkedProgram> lp;
  try {
    lp = linkProgram(program, registryOrStandard(opts.registry));
  } catch (const VerifyError& e) {
    err(std::string("invalid bytecode: ") + e.what() + "\n");
    rc = 2;
    return nullptr;
  } catch (std::exception& e) {
    err(std::string("error: ") + e.what() + "\n");
    return nullptr;
  }
  VMOptions vo;
  vo.threads = opts.threads;
  vo.out = orStdout(opts.out);
  vo.err = err;
  vo.scriptPath = opts.args.empty() ? "" : opts.args[0];
  vo.interrupt = opts.interrupt;
  vo.profileNatives = opts.profileNatives;
  ok = true;
  return std::make_unique<VM>(lp, vo);
}

Value argsCollection(const RunOptions& opts) {
  auto c = makeCollection();
  for (const std::string& a : opts.args) c->items.push_back(makeString(a));
  return c.value();
}

// The profileNatives report: natives by time, then the VM's share.
void reportNativeProfile(const VM& vm, const Program& program, double runMs,
                         const std::function<void(std::string_view)>& err) {
  const std::vector<NativeTime>& times = vm.nativeTimes();
  std::vector<size_t> order;
  double nativeMs = 0;
  int64_t calls = 0;
  for (size_t i = 0; i < times.size(); ++i) {
    if (times[i].calls == 0) continue;
    order.push_back(i);
    nativeMs += static_cast<double>(times[i].ns) / 1e6;
    calls += times[i].calls;
  }
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return times[a].ns != times[b].ns ? times[a].ns > times[b].ns : a < b;
  });
  auto pct = [&](double ms) { return runMs > 0 ? 100.0 * ms / runMs : 0.0; };
  char line[256];
  std::string out;
  std::snprintf(line, sizeof line,
                "profile: run %.1f ms = natives %.1f ms (%.1f%%, %lld calls) + VM %.1f ms (%.1f%%)\n",
                runMs, nativeMs, pct(nativeMs), static_cast<long long>(calls), runMs - nativeMs,
                pct(runMs - nativeMs));
  out += line;
  // a native's key is its name and signature: the name is enough here
  auto name = [&](size_t i) { return program.natives[i].substr(0, program.natives[i].find('(')); };
  int width = 6;
  for (size_t i : order) width = std::max(width, static_cast<int>(name(i).size()));
  std::snprintf(line, sizeof line, "  %-*s %10s %10s %6s\n", width, "native", "calls", "ms", "%");
  out += line;
  for (size_t i : order) {
    const double ms = static_cast<double>(times[i].ns) / 1e6;
    std::snprintf(line, sizeof line, "  %-*s %10lld %10.2f %6.1f\n", width, name(i).c_str(),
                  static_cast<long long>(times[i].calls), ms, pct(ms));
    out += line;
  }
  err(out);
}

// main's result as the exit code (0 unless an int); an int outside 0..255 sets `bad` to
// the error message (the OS keeps only the low 8 bits: 300 would exit with 44 and 256 with
// "success").
int exitCodeOfMain(const Value& r, std::string& bad) {
  if (!r.isInt()) return 0;
  if (r.asInt() < 0 || r.asInt() > 255) {
    bad = "main returned " + std::to_string(r.asInt()) + ", but an exit code must be in 0..255";
    return 1;
  }
  return static_cast<int>(r.asInt());
}

RunError runErrorOf(const ErrorObject& e, const Program& p) {
  RunError r;
  r.category = e.category;
  r.message = e.message;
  for (const TraceFrame& f : e.trace)
    if (f.line > 0) {
      r.file = f.file;
      r.line = f.line;
      r.col = f.col;
      break;
    }
  r.text = VM::formatError(e, p);
  return r;
}

}  // namespace

int runProgram(const Program& program, const RunOptions& opts) {
  auto err = orStderr(opts.err);
  bool ok;
  int rc;
  std::unique_ptr<VM> vm = makeVM(program, opts, err, ok, rc);
  if (!ok) return rc;
  CrashOutputScope crashOut(*vm, !opts.out);
  const auto started = std::chrono::steady_clock::now();
  struct ProfileReport {  // after the program's own output and error, however it ends
    const RunOptions& opts;
    VM& vm;
    const Program& program;
    std::chrono::steady_clock::time_point started;
    std::function<void(std::string_view)>& err;
    ~ProfileReport() {
      if (!opts.profileNatives) return;
      vm.flushOutput();
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
      reportNativeProfile(vm, program, ms, err);
    }
  } profile{opts, *vm, program, started, err};
  int code = 0;
  try {
    vm->call(program.scriptFunction, {});
    if (program.mainFunction >= 0) {
      std::vector<Value> args;
      if (program.mainTakesArgs) args.push_back(argsCollection(opts));
      Value r = vm->call(program.mainFunction, std::move(args));
      std::string bad;
      code = exitCodeOfMain(r, bad);
      if (!bad.empty()) {
        vm->flushOutput();
        err("tgRuntimeError: " + bad + "\n");
        return 1;
      }
    }
  } catch (ThrownError& e) {
    vm->flushOutput();
    err(VM::formatError(*e.error, program));
    return 1;
  }
  vm->flushOutput();
  return code;
}

int runTests(const Program& program, const RunOptions& opts) {
  auto err = orStderr(opts.err);
  auto out = orStdout(opts.out);
  bool ok;
  int rc;
  std::unique_ptr<VM> vm = makeVM(program, opts, err, ok, rc);
  if (!ok) return rc;
  CrashOutputScope crashOut(*vm, !opts.out);
  try {
    vm->call(program.scriptFunction, {});
  } catch (ThrownError& e) {
    vm->flushOutput();
    err(VM::formatError(*e.error, program));
    out("0 passed, 1 failed\n");
    return 1;
  }
  vm->flushOutput();  // the top-level statements' output comes before the verdicts
  int passed = 0, failed = 0;
  for (const TestProto& t : program.tests) {
    try {
      vm->call(t.function, {});
      vm->flushOutput();
      out("PASS " + t.name + "\n");
      ++passed;
    } catch (ThrownError& e) {
      vm->flushOutput();
      // the one-line reason on stdout beside the verdict, the stack trace on stderr
      out("FAIL " + t.name + "\n  " + e.error->category + ": " + e.error->message + "\n");
      err(VM::formatError(*e.error, program));
      ++failed;
    }
  }
  out(std::to_string(passed) + " passed, " + std::to_string(failed) + " failed\n");
  return failed == 0 ? 0 : 1;
}

// ---------------------------------------------------------------- RunSession

RunSession::RunSession(const Program& program, RunOptions opts) : opts_(std::move(opts)), err_(orStderr(opts_.err)) {
  if (!opts_.interrupt) opts_.interrupt = &ownStop_;
  try {
    linked_ = linkProgram(program, registryOrStandard(opts_.registry));
  } catch (const VerifyError& e) {
    err_(std::string("invalid bytecode: ") + e.what() + "\n");
    finish(2);
    return;
  } catch (std::exception& e) {
    err_(std::string("error: ") + e.what() + "\n");
    finish(1);
    return;
  }
  VMOptions vo;
  vo.threads = opts_.threads;
  vo.out = orStdout(opts_.out);
  vo.err = err_;
  vo.scriptPath = opts_.args.empty() ? "" : opts_.args[0];
  vo.interrupt = opts_.interrupt;
  try {
    vm_ = std::make_unique<VM>(linked_, vo);
    vm_->start(linked_->program.scriptFunction, {});
    phase_ = Phase::Script;
  } catch (ThrownError& e) {
    fail(runErrorOf(*e.error, linked_->program));
  } catch (std::bad_alloc&) {
    fail(RunError{"tgRuntimeError", "out of memory", "", 0, 0, "tgRuntimeError: out of memory\n"});
  }
}

RunSession::~RunSession() = default;

void RunSession::requestStop() { opts_.interrupt->store(true, std::memory_order_relaxed); }

int64_t RunSession::ticks() const { return vm_ ? vm_->slicedTicks() : 0; }

void RunSession::finish(int code) {
  exitCode_ = code;
  phase_ = Phase::Done;
}

void RunSession::fail(RunError e) {
  if (vm_) vm_->flushOutput();
  err_(e.text);
  error_ = std::move(e);
  hasError_ = true;
  finish(1);
}

bool RunSession::step(int64_t budget) {
  if (phase_ == Phase::Done) return true;
  const Program& program = linked_->program;
  try {
    switch (vm_->resume(budget)) {
      case RunState::Suspended:
        return false;
      case RunState::Failed:
        fail(runErrorOf(*vm_->error(), program));
        return true;
      case RunState::Finished:
        break;
    }
    if (phase_ == Phase::Script && program.mainFunction >= 0) {
      std::vector<Value> args;
      if (program.mainTakesArgs) args.push_back(argsCollection(opts_));
      vm_->start(program.mainFunction, std::move(args));
      phase_ = Phase::Main;
      return false;
    }
    std::string bad;
    const int code = phase_ == Phase::Main ? exitCodeOfMain(vm_->result(), bad) : 0;
    if (!bad.empty()) {
      fail(RunError{"tgRuntimeError", bad, "", 0, 0, "tgRuntimeError: " + bad + "\n"});
      return true;
    }
    finish(code);
  } catch (ThrownError& e) {  // start() of main: a frame that does not fit
    fail(runErrorOf(*e.error, program));
  } catch (std::bad_alloc&) {
    fail(RunError{"tgRuntimeError", "out of memory", "", 0, 0, "tgRuntimeError: out of memory\n"});
  }
  return true;
}

}  // namespace tg
