#include "api/repl_session.h"

#include <map>
#include <set>

#include "api/engine.h"
#include "lang/lexer.h"
#include "object/errors.h"
#include "vm/vm.h"

namespace tg {

ReplSession::ReplSession(std::function<void(std::string_view)> out, int threads,
                         const Registry* registry)
    : out_(std::move(out)), threads_(threads), registry_(registryOrStandard(registry)) {}
ReplSession::~ReplSession() = default;

bool ReplSession::isComplete(std::string_view text) {
  int depth = 0;
  bool inString = false;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
      continue;
    }
    if (c == '"') inString = true;
    else if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      size_t end = text.find("*/", i + 2);
      if (end == std::string_view::npos) return false;
      i = end + 1;
    } else if (c == '(' || c == '[' || c == '{') {
      ++depth;
    } else if (c == ')' || c == ']' || c == '}') {
      --depth;
    }
  }
  return depth <= 0 && !inString;
}

namespace {

// An input is auto-printed when it is a bare expression: no trailing ';' or '}', and it
// does not start a statement or declaration.
bool isBareExpression(const std::string& input) {
  std::vector<Token> toks = lex(input, 0);
  if (toks.size() < 2) return false;
  const Token& last = toks[toks.size() - 2];
  if (last.kind == Tok::Semicolon || last.kind == Tok::RBrace) return false;
  switch (toks[0].kind) {
    case Tok::Print: case Tok::Return: case Tok::If: case Tok::For: case Tok::ParFor:
    case Tok::While: case Tok::Func: case Tok::Special: case Tok::Import: case Tok::Module:
    case Tok::ExtendModule: case Tok::Extend: case Tok::Test: case Tok::Try: case Tok::Throw:
    case Tok::Break: case Tok::Continue: case Tok::Error:
      return false;
    default: break;
  }
  // `TYPE NAME ...` is a declaration missing its ';'
  if (toks[0].kind == Tok::Ident && toks.size() > 2 &&
      (toks[1].kind == Tok::Ident || (toks[0].text == "array" && toks[1].kind == Tok::Lt)))
    return false;
  for (const Token& t : toks)
    if (t.kind == Tok::Assign) return false;
  return true;
}

bool declaresSomething(const std::string& input) {
  std::vector<Token> toks = lex(input, 0);
  int depth = 0;
  for (const Token& t : toks) {
    if (t.kind == Tok::LBrace) ++depth;
    if (t.kind == Tok::RBrace) --depth;
    if (depth == 0 && (t.kind == Tok::Func || t.kind == Tok::Special || t.kind == Tok::Import ||
                       t.kind == Tok::Module || t.kind == Tok::ExtendModule || t.kind == Tok::Extend))
      return true;
  }
  return false;
}

}  // namespace

bool ReplSession::eval(const std::string& input, const std::function<void(std::string_view)>& err) {
  if (!begin(input, err)) return false;
  // in slices of 2^20 ticks, as VM::call runs (a new slice lets V8 move onto optimised code)
  while (!step(int64_t{1} << 20)) {
  }
  return succeeded_;
}

bool ReplSession::begin(const std::string& input, const std::function<void(std::string_view)>& err) {
  succeeded_ = false;
  running_.reset();
  std::string src = isBareExpression(input) ? "print(" + input + ");" : input;
  BuildOptions bo;
  bo.registry = &registry_;
  bo.replMode = true;
  bo.previousGlobals = &globals_;
  bo.replHistory = history_;
  BuildResult r = buildSource("<repl>", src, bo);
  if (!r.ok() && src != input) {
    // The print wrapper failed: compile the input as the statement it is (with its ';'),
    // so errors point at what the user typed, and a none-valued call still runs.
    BuildResult stmt = buildSource("<repl>", input + ";", bo);
    r = std::move(stmt);
  }
  if (!r.ok()) {
    err(r.formatDiagnostics(false));
    return false;
  }
  std::shared_ptr<const LinkedProgram> lp;
  try {
    lp = linkProgram(r.program, registry_);
  } catch (std::exception& e) {
    err(std::string("error: ") + e.what() + "\n");
    return false;
  }
  if (!vm_) {
    VMOptions vo;
    vo.threads = threads_;
    vo.out = out_;
    vo.interrupt = &stop_;
    vm_ = std::make_unique<VM>(lp, vo);
  } else {
    vm_->replaceProgram(lp);
  }
  globals_ = r.globals;
  if (declaresSomething(input)) history_.push_back(SourceText{"<repl:" + std::to_string(++counter_) + ">", input});
  stop_.store(false, std::memory_order_relaxed);
  err_ = err;
  running_ = lp;
  try {
    vm_->start(lp->program.scriptFunction, {});
  } catch (ThrownError& e) {
    vm_->flushOutput();
    err_(VM::formatError(*e.error, lp->program));
    running_.reset();
    return false;
  }
  return true;
}

bool ReplSession::step(int64_t budget) {
  if (!running_) return true;
  RunState st = vm_->resume(budget);
  if (st == RunState::Suspended) return false;
  if (st == RunState::Failed) err_(VM::formatError(*vm_->error(), running_->program));
  succeeded_ = st == RunState::Finished;
  running_.reset();
  return true;
}

const char* ReplSession::helpText() {
  return "  :help      this text\n"
         "  :modules   library modules, their functions and constants\n"
         "  :types     built-in types and their methods\n"
         "  Statements end with ';'. An expression without ';' is printed. Unbalanced\n"
         "  brackets continue the input on the next line.\n";
}

bool ReplSession::command(const std::string& line, std::string& out) const {
  if (line == ":help") out = helpText();
  else if (line == ":modules") out = describeModules(registry_);
  else if (line == ":types") out = describeTypes(registry_);
  else return false;
  return true;
}

std::string describeModules(const Registry& r) {
  std::map<std::string, std::vector<const NativeFunction*>> byModule;
  std::set<std::string> names;
  for (const auto& m : r.modules()) names.insert(m.name);
  for (const NativeFunction& f : r.functions())
    if (f.receiver.empty()) {
      byModule[f.module].push_back(&f);
      if (!f.module.empty()) names.insert(f.module);
    }
  std::string out;
  for (const auto& c : r.constants()) names.insert(c.module);
  for (const std::string& m : names) {
    out += "module \"" + m + "\"\n";
    for (const NativeFunction* f : byModule[m]) out += "  " + f->name + f->signature + "  -- " + f->doc + "\n";
    for (const auto& c : r.constants())
      if (c.module == m) out += "  " + c.name + " : " + c.type + "  -- " + c.doc + "\n";
  }
  out += "global functions\n";
  for (const NativeFunction* f : byModule[""]) out += "  " + f->name + f->signature + "  -- " + f->doc + "\n";
  return out;
}

std::string describeTypes(const Registry& r) {
  std::map<std::string, std::vector<const NativeFunction*>> byType;
  for (const NativeFunction& f : r.functions())
    if (!f.receiver.empty()) byType[f.receiver].push_back(&f);
  std::string out = "built-in: int double bool string none array<dtype,rank|{shape}> collection table error\n";
  out += "library:";
  for (const NativeTypeDecl& t : r.types()) out += " " + t.family + (t.params.empty() ? "" : "<N>");
  out += "\nand user specials\n";
  auto header = [&r](const std::string& type) {
    const NativeTypeDecl* t = r.findType(type);
    if (!t) return type + "\n";
    std::string h = type;
    if (!t->params.empty()) {
      h += "<";
      for (size_t k = 0; k < t->params.size(); ++k) h += (k ? "|" : "") + std::to_string(t->params[k]);
      h += ">";
    }
    if (!t->iterItem.empty()) h += "  (for x : it gives " + t->iterItem + ")";
    return h + "  -- " + t->doc + "\n";
  };
  for (const auto& [type, fns] : byType) {
    out += header(type);
    for (const NativeFunction* f : fns) out += "  ." + f->name + f->signature + "  -- " + f->doc + "\n";
  }
  return out;
}

}  // namespace tg
