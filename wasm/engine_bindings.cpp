// The engine's C interface, called by wasm/engine.mjs (and by nothing else). One engine per
// module instance: a worker loads one. Built on core/api only (buildFile, RunSession,
// ReplSession), so the Studio compiles and runs programs exactly as the CLI does.
//
// Why a small extern "C" API and not embind: what crosses is plain data (paths, source
// lines, numbers, JSON the C++ side already writes for `check --json`), so embind's runtime
// and its JS-side object lifetimes (delete()) would buy nothing and cost download size.
// Strings come in NUL-terminated UTF-8 (ccall converts them); text goes out through
// pointer + length (program output may hold NUL bytes), valid until the next call.
#include <emscripten/emscripten.h>
#include <malloc.h>

#include <memory>
#include <string>
#include <vector>

#include "api/engine.h"
#include "api/language_services.h"
#include "api/repl_session.h"
#include "bytecode/tgb.h"
#include "lang/source.h"
#include "util/string_escape.h"

namespace {

struct Engine {
  std::vector<std::string> args;  // for the next tg_run_start (args[0] is the path)
  std::string out, err;           // program output the JS side has not taken yet
  std::unique_ptr<tg::RunSession> run;
  std::unique_ptr<tg::ReplSession> repl;
  std::string reply;  // the last JSON answer handed out
};

// V8's own stack (~1 MB in a worker, not adjustable) holds the wasm frames: printing
// 10000 nested collections overflowed it near 9000 levels (measured in Node), so the
// engine's limit is 4000, "nesting too deep" past it instead of a failed instance.
constexpr size_t kEngineNestingLimit = 4000;

Engine& engine() {
  static Engine e = [] {
    tg::setNestingLimit(kEngineNestingLimit);
    return Engine{};
  }();
  return e;
}

void toOut(std::string_view s) { engine().out += s; }
void toErr(std::string_view s) { engine().err += s; }

bool endsWith(const std::string& s, const char* suffix) {
  const std::string t(suffix);
  return s.size() > t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

// A program from source (diagnostics as the CLI prints them, and as JSON in reply) or from
// a .tgb file; false when there is nothing to run.
bool loadProgram(const std::string& path, tg::Program& program) {
  Engine& e = engine();
  if (endsWith(path, ".tgb")) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) {
      e.err += "error: cannot read '" + path + "'\n";
      return false;
    }
    std::vector<uint8_t> bytes;
    uint8_t buf[65536];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) bytes.insert(bytes.end(), buf, buf + n);
    std::fclose(f);
    try {
      program = tg::decodeProgram(bytes);
    } catch (std::exception& ex) {
      e.err += path + ": invalid bytecode: " + ex.what() + "\n";
      return false;
    }
    return true;
  }
  tg::BuildResult r = tg::buildFile(path, tg::BuildOptions{});
  if (!r.ok()) {
    e.err += r.formatDiagnostics(true);
    e.reply = tg::diagnosticsToJson(r.diagnostics);
    return false;
  }
  program = std::move(r.program);
  return true;
}

std::string& outputStream(int stream) { return stream == 2 ? engine().err : engine().out; }

}  // namespace

extern "C" {

// `tglang check --json PATH`: the diagnostics as a JSON array.
EMSCRIPTEN_KEEPALIVE const char* tg_check(const char* path) {
  engine().reply = tg::diagnosticsToJson(tg::buildFile(path, tg::BuildOptions{}).diagnostics);
  return engine().reply.c_str();
}

EMSCRIPTEN_KEEPALIVE void tg_args_clear() { engine().args.clear(); }
EMSCRIPTEN_KEEPALIVE void tg_args_push(const char* arg) { engine().args.emplace_back(arg); }

// Compiles PATH and starts it with the pushed arguments. Returns 1 when running (call
// tg_run_step), 0 when it could not start: the reason is on stderr, exit code 2 in
// tg_run_exit_code, compile diagnostics as JSON in tg_reply.
EMSCRIPTEN_KEEPALIVE int tg_run_start(const char* path) {
  Engine& e = engine();
  e.run.reset();
  e.reply = "[]";
  tg::Program program;
  if (!loadProgram(path, program)) return 0;
  tg::RunOptions ro;
  ro.args = e.args;
  ro.args.insert(ro.args.begin(), path);
  ro.out = toOut;
  ro.err = toErr;
  e.run = std::make_unique<tg::RunSession>(program, std::move(ro));
  return e.run->done() ? 0 : 1;
}

// One slice of about `budget` ticks; 1 once the program has ended.
EMSCRIPTEN_KEEPALIVE int tg_run_step(double budget) {
  Engine& e = engine();
  return !e.run || e.run->step(static_cast<int64_t>(budget)) ? 1 : 0;
}

EMSCRIPTEN_KEEPALIVE void tg_run_stop() {
  if (engine().run) engine().run->requestStop();
}

EMSCRIPTEN_KEEPALIVE int tg_run_exit_code() { return engine().run ? engine().run->exitCode() : 2; }
EMSCRIPTEN_KEEPALIVE double tg_run_ticks() {
  return engine().run ? static_cast<double>(engine().run->ticks()) : 0.0;
}

// The uncaught error as {category, message, file, line, column, text}, or null.
EMSCRIPTEN_KEEPALIVE const char* tg_run_error() {
  Engine& e = engine();
  const tg::RunError* err = e.run ? e.run->error() : nullptr;
  if (!err) return "null";
  std::string& j = e.reply;
  j = "{\"category\": ";
  tg::appendQuoted(j, err->category, tg::QuoteStyle::Json);
  j += ", \"message\": ";
  tg::appendQuoted(j, err->message, tg::QuoteStyle::Json);
  j += ", \"file\": ";
  tg::appendQuoted(j, err->file, tg::QuoteStyle::Json);
  j += ", \"line\": " + std::to_string(err->line) + ", \"column\": " + std::to_string(err->col) + ", \"text\": ";
  tg::appendQuoted(j, err->text, tg::QuoteStyle::Json);
  j += "}";
  return j.c_str();
}

// Frees the finished (or abandoned) run: its heap, the VM's stack.
EMSCRIPTEN_KEEPALIVE void tg_run_end() { engine().run.reset(); }

EMSCRIPTEN_KEEPALIVE const char* tg_reply() { return engine().reply.c_str(); }

// Output since the last tg_output_clear: stream 1 stdout, 2 stderr.
EMSCRIPTEN_KEEPALIVE const char* tg_output_data(int stream) { return outputStream(stream).data(); }
EMSCRIPTEN_KEEPALIVE int tg_output_size(int stream) { return static_cast<int>(outputStream(stream).size()); }
EMSCRIPTEN_KEEPALIVE void tg_output_clear() {
  engine().out.clear();
  engine().err.clear();
}

// Bytes malloc has handed out and not had back (the program's heap in use).
EMSCRIPTEN_KEEPALIVE double tg_heap_in_use() { return static_cast<double>(mallinfo().uordblks); }

// ---- REPL: one session, made on first use; tg_repl_reset starts a new one.

EMSCRIPTEN_KEEPALIVE int tg_repl_is_complete(const char* text) { return tg::ReplSession::isComplete(text) ? 1 : 0; }

// 1 when the input is running (call tg_repl_step); 2 when it was a command (:help,
// :modules, :types), answered on stdout; 0 after a compile error, reported on stderr.
EMSCRIPTEN_KEEPALIVE int tg_repl_begin(const char* input) {
  Engine& e = engine();
  if (!e.repl) e.repl = std::make_unique<tg::ReplSession>(toOut);
  std::string reply;
  if (e.repl->command(input, reply)) {
    e.out += reply;
    return 2;
  }
  if (input[0] == ':') {  // as the CLI answers (its own :q and !CMD do not apply here)
    e.out += std::string("unknown command ") + input + " (try :help)\n";
    return 2;
  }
  return e.repl->begin(input, toErr) ? 1 : 0;
}

EMSCRIPTEN_KEEPALIVE int tg_repl_step(double budget) {
  Engine& e = engine();
  return !e.repl || e.repl->step(static_cast<int64_t>(budget)) ? 1 : 0;
}
EMSCRIPTEN_KEEPALIVE int tg_repl_succeeded() { return engine().repl && engine().repl->succeeded() ? 1 : 0; }
EMSCRIPTEN_KEEPALIVE void tg_repl_stop() {
  if (engine().repl) engine().repl->requestStop();
}
EMSCRIPTEN_KEEPALIVE void tg_repl_reset() { engine().repl.reset(); }

// Editor services at a 1-based position of PATH (core/api/language_services.h), the files
// read from the project folder: KIND is "complete" (or "completion"), "hover", "signature"
// or "definition"; the answer is that service's JSON (docs/language_services.md), or
// {"error": ...} for an unknown kind.
EMSCRIPTEN_KEEPALIVE const char* tg_services(const char* kind, const char* path, int line, int column) {
  tg::ServiceRequest rq;
  rq.path = path;
  rq.line = line;
  rq.column = column;
  const std::string k = kind;
  std::string& reply = engine().reply;
  if (k == "complete" || k == "completion") reply = tg::completionJson(rq);
  else if (k == "hover") reply = tg::hoverJson(rq);
  else if (k == "signature") reply = tg::signatureHelpJson(rq);
  else if (k == "definition") reply = tg::definitionJson(rq);
  else {
    reply = "{\"error\": ";
    tg::appendQuoted(reply, "unknown service '" + k + "'", tg::QuoteStyle::Json);
    reply += "}";
  }
  return reply.c_str();
}

}  // extern "C"
