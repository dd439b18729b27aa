// The `tglang` command line: run, test, check, compile, disasm, repl.
// Exit codes: 0 success, 1 runtime error (or failed tests), 2 compile or usage error.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "api/engine.h"
#include "api/language_services.h"
#include "cli/repl.h"
#include "bytecode/disasm.h"
#include "bytecode/tgb.h"

namespace fs = std::filesystem;
using namespace tg;

namespace {

const char* kUsage =
    "usage: tglang <command> [options] ...\n"
    "\n"
    "commands:\n"
    "  run FILE.tg|FILE.tgb [args]   compile (if needed) and run a program\n"
    "  test FILE|DIR                 run the test blocks of a file or of every .tg file in DIR\n"
    "  check FILE [--json]           report diagnostics only\n"
    "  services KIND FILE LINE COL   editor services as JSON; KIND: complete, hover,\n"
    "                                signature or definition\n"
    "  compile FILE -o OUT.tgb       write bytecode\n"
    "  disasm FILE.tg|FILE.tgb       print bytecode with source lines\n"
    "  repl                          interactive session\n"
    "\n"
    "Run `tglang <command> --help` for the options of a command.\n";

struct Common {
  bool optimize = true;
  int threads = 0;
  bool profileNatives = false;
};

bool parseCommon(std::vector<std::string>& args, Common& c, std::string& err) {
  std::vector<std::string> rest;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (!rest.empty()) {  // options end at the file: the rest goes to the script
      rest.push_back(a);
      continue;
    }
    if (a == "--no-opt" || a == "-O0") {
      c.optimize = false;
    } else if (a == "--threads") {
      if (i + 1 >= args.size()) {
        err = "--threads needs a number";
        return false;
      }
      c.threads = std::atoi(args[++i].c_str());
      if (c.threads < 1) {
        err = "--threads needs a positive number";
        return false;
      }
    } else if (a == "--profile-natives") {
      c.profileNatives = true;
    } else if (a.rfind("--threads=", 0) == 0) {
      c.threads = std::atoi(a.c_str() + 10);
    } else {
      rest.push_back(a);
    }
  }
  args = rest;
  return true;
}

bool hasHelp(const std::vector<std::string>& args) {
  return !args.empty() && (args[0] == "--help" || args[0] == "-h");
}

bool readBinary(const std::string& path, std::vector<uint8_t>& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

bool isTgb(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".tgb") == 0;
}

// Loads a program from source or .tgb; reports problems and returns the exit code to use.
int loadProgram(const std::string& path, const Common& c, Program& out) {
  if (isTgb(path)) {
    std::vector<uint8_t> bytes;
    if (!readBinary(path, bytes)) {
      std::cerr << "error: cannot read '" << path << "'\n";
      return 2;
    }
    try {
      out = decodeProgram(bytes);
    } catch (std::exception& e) {
      std::cerr << path << ": invalid bytecode: " << e.what() << "\n";
      return 2;
    }
    return 0;
  }
  BuildOptions bo;
  bo.optimize = c.optimize;
  BuildResult r = buildFile(path, bo);
  if (!r.ok()) {
    std::cerr << r.formatDiagnostics(true);
    return 2;
  }
  out = std::move(r.program);
  return 0;
}

int cmdRun(std::vector<std::string> args) {
  if (hasHelp(args)) {
    std::cout << "usage: tglang run [--no-opt] [--threads N] [--profile-natives] FILE.tg|FILE.tgb [args...]\n"
                 "  Runs the top-level statements, then main() or main(collection args).\n"
                 "  args[0] is FILE, the rest are the extra arguments. The exit code is main's\n"
                 "  result; 1 after an uncaught error, 2 after a compile error.\n"
                 "  --no-opt      disable constant folding and dead-code elimination\n"
                 "  --threads N   worker threads for parfor and parallel:: (default: cores)\n"
                 "  --profile-natives  after the run, print on stderr the time spent in each\n"
                 "                library function and method (kernels) and in the VM itself\n";
    return 0;
  }
  Common c;
  std::string err;
  if (!parseCommon(args, c, err) || args.empty()) {
    std::cerr << (err.empty() ? "tglang run: missing FILE" : err) << "\n";
    return 2;
  }
  Program p;
  if (int rc = loadProgram(args[0], c, p)) return rc;
  RunOptions ro;
  ro.args = args;
  ro.threads = c.threads > 0 ? c.threads : defaultThreadCount();
  ro.profileNatives = c.profileNatives;
  return runProgram(p, ro);
}

void collectTests(const fs::path& p, std::vector<std::string>& out) {
  if (fs::is_directory(p)) {
    std::vector<fs::path> entries;
    for (const auto& e : fs::recursive_directory_iterator(p))
      if (e.is_regular_file() && e.path().extension() == ".tg") entries.push_back(e.path());
    std::sort(entries.begin(), entries.end());
    for (auto& e : entries) out.push_back(e.string());
  } else {
    out.push_back(p.string());
  }
}

int cmdTest(std::vector<std::string> args) {
  if (hasHelp(args)) {
    std::cout << "usage: tglang test [--no-opt] [--threads N] FILE|DIR...\n"
                 "  Runs the top-level statements and then every `test \"name\" { }` block,\n"
                 "  printing PASS/FAIL per test and `N passed, N failed`. Exit 1 on failure.\n";
    return 0;
  }
  Common c;
  std::string err;
  if (!parseCommon(args, c, err) || args.empty()) {
    std::cerr << (err.empty() ? "tglang test: missing FILE or DIR" : err) << "\n";
    return 2;
  }
  std::vector<std::string> files;
  for (const std::string& a : args) {
    if (!fs::exists(a)) {
      std::cerr << "error: '" << a << "' does not exist\n";
      return 2;
    }
    collectTests(a, files);
  }
  if (files.size() == 1) {
    Program p;
    if (int rc = loadProgram(files[0], c, p)) return rc;
    RunOptions ro;
    ro.args = {files[0]};
    ro.threads = c.threads > 0 ? c.threads : defaultThreadCount();
    return runTests(p, ro);
  }
  int passed = 0, failed = 0;
  for (const std::string& f : files) {
    std::cout << "== " << f << "\n";
    Program p;
    if (loadProgram(f, c, p)) {
      ++failed;
      continue;
    }
    std::string captured;
    RunOptions ro;
    ro.args = {f};
    ro.threads = c.threads > 0 ? c.threads : defaultThreadCount();
    ro.out = [&](std::string_view s) { captured += s; };
    runTests(p, ro);
    // tally this file's summary line, print the rest
    std::istringstream ss(captured);
    std::string line;
    while (std::getline(ss, line)) {
      int a, b;
      if (std::sscanf(line.c_str(), "%d passed, %d failed", &a, &b) == 2) {
        passed += a;
        failed += b;
      } else {
        std::cout << line << "\n";
      }
    }
  }
  std::cout << passed << " passed, " << failed << " failed\n";
  return failed == 0 ? 0 : 1;
}

int cmdCheck(std::vector<std::string> args) {
  if (hasHelp(args)) {
    std::cout << "usage: tglang check [--json] FILE\n"
                 "  Lexes, parses and type-checks FILE; prints every diagnostic (exit 2) or\n"
                 "  nothing (exit 0). --json prints a JSON array of {category, message, file,\n"
                 "  line, column, endLine, endColumn} for editors.\n";
    return 0;
  }
  bool json = false;
  std::vector<std::string> rest;
  for (const std::string& a : args) {
    if (a == "--json") json = true;
    else rest.push_back(a);
  }
  if (rest.size() != 1) {
    std::cerr << "tglang check: expected one FILE\n";
    return 2;
  }
  BuildResult r = buildFile(rest[0], BuildOptions{});
  if (json) {
    std::cout << diagnosticsToJson(r.diagnostics);
    return r.ok() ? 0 : 2;
  }
  if (!r.ok()) {
    std::cerr << r.formatDiagnostics(true);
    return 2;
  }
  return 0;
}

int cmdServices(const std::vector<std::string>& args) {
  if (hasHelp(args)) {
    std::cout << "usage: tglang services (complete|hover|signature|definition) FILE LINE COL\n"
                 "  Prints the editor service's JSON answer for the 1-based position LINE:COL\n"
                 "  of FILE (columns in characters); works on files with errors. An answer with\n"
                 "  nothing in it (no items, an empty hover) is still exit 0; bad arguments exit 2.\n"
                 "  Shapes: docs/language_services.md.\n";
    return 0;
  }
  if (args.size() != 4) {
    std::cerr << "tglang services: expected KIND FILE LINE COL\n";
    return 2;
  }
  auto number = [](const std::string& s, int& out) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || v < 0 || v > 1000000000) return false;
    out = static_cast<int>(v);
    return true;
  };
  ServiceRequest rq;
  rq.path = args[1];
  if (!number(args[2], rq.line) || !number(args[3], rq.column)) {
    std::cerr << "tglang services: LINE and COL must be numbers\n";
    return 2;
  }
  const std::string& kind = args[0];
  if (kind == "complete") std::cout << completionJson(rq) << "\n";
  else if (kind == "hover") std::cout << hoverJson(rq) << "\n";
  else if (kind == "signature") std::cout << signatureHelpJson(rq) << "\n";
  else if (kind == "definition") std::cout << definitionJson(rq) << "\n";
  else {
    std::cerr << "tglang services: unknown service '" << kind << "' (complete, hover, signature, definition)\n";
    return 2;
  }
  return 0;
}

int cmdCompile(std::vector<std::string> args) {
  if (hasHelp(args)) {
    std::cout << "usage: tglang compile [--no-opt] FILE.tg -o OUT.tgb\n"
                 "  Writes the compiled program as CBOR bytecode; `tglang run OUT.tgb` gives\n"
                 "  the same output as running FILE.tg.\n";
    return 0;
  }
  Common c;
  std::string out;
  std::vector<std::string> rest;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "-o" && i + 1 < args.size()) out = args[++i];
    else if (args[i] == "--no-opt" || args[i] == "-O0") c.optimize = false;
    else rest.push_back(args[i]);
  }
  if (rest.size() != 1 || out.empty()) {
    std::cerr << "tglang compile: expected FILE -o OUT.tgb\n";
    return 2;
  }
  Program p;
  if (int rc = loadProgram(rest[0], c, p)) return rc;
  std::vector<uint8_t> bytes = encodeProgram(p);
  std::ofstream o(out, std::ios::binary);
  o.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!o) {
    std::cerr << "error: cannot write '" << out << "'\n";
    return 1;
  }
  return 0;
}

int cmdDisasm(std::vector<std::string> args) {
  if (hasHelp(args)) {
    std::cout << "usage: tglang disasm [--no-opt] [--no-source] FILE.tg|FILE.tgb\n"
                 "  Prints constants, globals and every function's bytecode with the source\n"
                 "  lines interleaved.\n";
    return 0;
  }
  Common c;
  bool withSource = true;
  std::vector<std::string> rest;
  for (const std::string& a : args) {
    if (a == "--no-opt" || a == "-O0") c.optimize = false;
    else if (a == "--no-source") withSource = false;
    else rest.push_back(a);
  }
  if (rest.size() != 1) {
    std::cerr << "tglang disasm: expected one FILE\n";
    return 2;
  }
  Program p;
  if (int rc = loadProgram(rest[0], c, p)) return rc;
  std::cout << disassemble(p, withSource);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  tg::configureProcessHeap();
  tg::installCrashHandlers();
  std::ios::sync_with_stdio(false);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "tglang 0.1 (TGBC format " << kTgbFormatVersion << ")\n";
    return 0;
  }
  std::string cmd = args[0];
  args.erase(args.begin());
  try {
    if (cmd == "run") return cmdRun(args);
    if (cmd == "test") return cmdTest(args);
    if (cmd == "check") return cmdCheck(args);
    if (cmd == "services") return cmdServices(args);
    if (cmd == "compile") return cmdCompile(args);
    if (cmd == "disasm") return cmdDisasm(args);
    if (cmd == "repl") return runRepl(args);
  } catch (std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  }
  // `tglang FILE.tg` as a shorthand for run
  if (cmd.size() > 3 && (cmd.compare(cmd.size() - 3, 3, ".tg") == 0 || isTgb(cmd))) {
    args.insert(args.begin(), cmd);
    return cmdRun(args);
  }
  std::cerr << "tglang: unknown command '" << cmd << "'\n" << kUsage;
  return 2;
}
