#include "bytecode/disasm.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string_view>
#include <vector>

#include "util/string_escape.h"

namespace tg {

namespace {

std::string quote(std::string_view s, size_t maxLen = std::string::npos) {
  std::string out;
  appendQuoted(out, s, QuoteStyle::TgLang, maxLen);
  return out;
}

// Shortest %g form that reads back to the same double; always shows it is a double.
std::string formatDouble(double d) {
  if (std::isnan(d)) return std::signbit(d) ? "-nan" : "nan";
  if (std::isinf(d)) return d < 0 ? "-inf" : "inf";
  char buf[40];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, d);
    if (std::strtod(buf, nullptr) == d) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string constantText(const Constant& c, size_t maxLen = std::string::npos) {
  switch (c.kind) {
    case Constant::Kind::Int: return std::to_string(c.i);
    case Constant::Kind::Double: return formatDouble(c.d);
    case Constant::Kind::String: return quote(c.s, maxLen);
  }
  return "?";
}

const char* unOpName(int32_t v) {
  switch (v) {
    case static_cast<int32_t>(UnOp::Neg): return "-";
    case static_cast<int32_t>(UnOp::Not): return "!";
  }
  return nullptr;
}

std::string pc4(int64_t pc) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%04lld", static_cast<long long>(pc));
  return buf;
}

template <class T>
bool inRange(int32_t v, const std::vector<T>& table) {
  return v >= 0 && static_cast<size_t>(v) < table.size();
}

class Disassembler {
 public:
  Disassembler(const Program& p, bool withSource) : p_(p), withSource_(withSource) {
    for (int i = 0; i < static_cast<int>(Op::COUNT_); ++i) {
      const size_t len = std::string_view(opInfo(static_cast<Op>(i)).name).size();
      if (len > nameWidth_) nameWidth_ = len;
    }
  }

  std::string run() {
    tables();
    for (size_t i = 0; i < p_.functions.size(); ++i) function(static_cast<int>(i));
    return std::move(out_);
  }

 private:
  const Program& p_;
  bool withSource_;
  size_t nameWidth_ = 0;
  std::string out_;
  std::map<int32_t, std::vector<std::string_view>> lines_;  // file index -> source lines

  void line(const std::string& s) {
    out_ += s;
    out_ += '\n';
  }

  std::string functionName(int32_t f) const {
    if (!inRange(f, p_.functions)) return "?";
    return p_.functions[f].name;
  }

  void tables() {
    if (!p_.constants.empty()) {
      line("; constants");
      for (size_t i = 0; i < p_.constants.size(); ++i) {
        const Constant& c = p_.constants[i];
        const char* kind = c.kind == Constant::Kind::Int      ? "int"
                           : c.kind == Constant::Kind::Double ? "double"
                           : c.kind == Constant::Kind::String ? "string"
                                                              : "?";
        line("  K" + std::to_string(i) + " = " + constantText(c) + "  ; " + kind);
      }
    }
    auto list = [&](const char* title, char letter, const std::vector<std::string>& v, bool q) {
      if (v.empty()) return;
      line(std::string("; ") + title);
      for (size_t i = 0; i < v.size(); ++i)
        line(std::string("  ") + letter + std::to_string(i) + " = " + (q ? quote(v[i]) : v[i]));
    };
    list("strings", 'S', p_.strings, true);
    list("types", 'T', p_.types, false);
    list("natives", 'N', p_.natives, false);
    if (!p_.specials.empty()) {
      line("; specials");
      for (size_t i = 0; i < p_.specials.size(); ++i) {
        const SpecialProto& s = p_.specials[i];
        std::string t = "  P" + std::to_string(i) + " = " + s.name + " {";
        for (size_t j = 0; j < s.fields.size(); ++j) {
          t += (j ? ", " : " ") + s.fields[j];
          if (j < s.fieldTypes.size()) t += ": " + s.fieldTypes[j];
        }
        line(t + (s.fields.empty() ? "}" : " }"));
      }
    }
    if (!p_.globals.empty()) {
      line("; globals");
      for (size_t i = 0; i < p_.globals.size(); ++i)
        line("  G" + std::to_string(i) + " = " + p_.globals[i].name + ": " + p_.globals[i].type);
    }
    if (!p_.tests.empty()) {
      line("; tests");
      for (const TestProto& t : p_.tests)
        line("  " + quote(t.name) + " -> F" + std::to_string(t.function) + " (" +
             functionName(t.function) + ")");
    }
    if (!p_.files.empty()) {
      line("; files");
      for (size_t i = 0; i < p_.files.size(); ++i)
        line("  #" + std::to_string(i) + " " + p_.files[i].path);
    }
    line("; script F" + std::to_string(p_.scriptFunction) + " (" + functionName(p_.scriptFunction) +
         ")" +
         (p_.mainFunction >= 0 ? ", main F" + std::to_string(p_.mainFunction) + " (" +
                                     functionName(p_.mainFunction) + ")" +
                                     (p_.mainTakesArgs ? " takes args" : "")
                               : std::string(", no main")));
  }

  const std::vector<std::string_view>* sourceLines(int32_t file) {
    if (!inRange(file, p_.files)) return nullptr;
    auto it = lines_.find(file);
    if (it != lines_.end()) return &it->second;
    std::vector<std::string_view> v;
    std::string_view text = p_.files[file].text;
    size_t begin = 0;
    while (begin <= text.size()) {
      size_t end = text.find('\n', begin);
      if (end == std::string_view::npos) end = text.size();
      std::string_view l = text.substr(begin, end - begin);
      if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
      v.push_back(l);
      if (end == text.size()) break;
      begin = end + 1;
    }
    return &lines_.emplace(file, std::move(v)).first->second;
  }

  std::string operand(const FunctionProto& f, Op op, char kind, int32_t v) const {
    const std::string n = std::to_string(v);
    switch (kind) {
      case 'L': {
        std::string s = "L" + n;
        if (v >= 0 && static_cast<size_t>(v) < f.localNames.size() && !f.localNames[v].empty())
          s += " (" + f.localNames[v] + ")";
        else if (v < 0 || v >= f.numLocals)
          s += " (?)";
        return s;
      }
      case 'G':
        return "G" + n + " (" + (inRange(v, p_.globals) ? p_.globals[v].name : "?") + ")";
      case 'K':
        return "K" + n + " (" + (inRange(v, p_.constants) ? constantText(p_.constants[v], 40) : "?") + ")";
      case 'S': return "S" + n + " " + (inRange(v, p_.strings) ? quote(p_.strings[v]) : "(?)");
      case 'F': return "F" + n + " (" + functionName(v) + ")";
      case 'N':
        return "N" + n + " (" + (inRange(v, p_.natives) ? p_.natives[v] : "?") + ")";
      case 'T': return "T" + n + " (" + (inRange(v, p_.types) ? p_.types[v] : "?") + ")";
      case 'P':
        return "P" + n + " (" + (inRange(v, p_.specials) ? p_.specials[v].name : "?") + ")";
      case 'J': return "-> " + pc4(v);
      case 'C': return "#" + n;
      case 'O': {
        const char* name = nullptr;
        if (op == Op::UNARY)
          name = unOpName(v);
        else if (v >= 0 && v <= static_cast<int32_t>(BinOp::Or))
          name = binOpName(static_cast<BinOp>(v));
        return std::string(name ? name : "?") + " (" + n + ")";
      }
      case 'D': {
        // object/objects.h: DType { Double = 0, Int = 1, Bool = 2 }.
        static const char* const kDtypes[] = {"double", "int", "bool"};
        return "D" + n + " (" + (v >= 0 && v < 3 ? kDtypes[v] : "?") + ")";
      }
      default: return n;  // 'I' and anything unknown
    }
  }

  void function(int index) {
    const FunctionProto& f = p_.functions[index];
    line("");
    line("func " + f.name + " params=" + std::to_string(f.numParams) +
         " locals=" + std::to_string(f.numLocals) + " stack=" + std::to_string(f.maxStack));
    std::string info = "  ; F" + std::to_string(index);
    if (inRange(f.file, p_.files))
      info += " at " + p_.files[f.file].path + ":" + std::to_string(f.line);
    if (f.returnsValue) info += ", returns a value";
    if (f.cached) info += ", cached";
    if (!f.paramTypes.empty()) {
      info += ", params (";
      for (size_t i = 0; i < f.paramTypes.size(); ++i) info += (i ? ", " : "") + f.paramTypes[i];
      info += ")";
    }
    line(info);

    size_t locIdx = 0;
    int32_t curFile = -1, curLine = -1;
    bool haveLoc = false;
    const size_t n = f.code.size();
    for (size_t pc = 0; pc < n;) {
      if (withSource_) {
        while (locIdx < f.locs.size() && f.locs[locIdx].pc >= 0 &&
               static_cast<size_t>(f.locs[locIdx].pc) <= pc) {
          const SourceLoc& l = f.locs[locIdx++];
          if (!haveLoc || l.file != curFile || l.line != curLine) {
            haveLoc = true;
            pendingSource(l, curFile);
            curFile = l.file;
            curLine = l.line;
          }
        }
        // Skip malformed (negative) pcs rather than stall.
        while (locIdx < f.locs.size() && f.locs[locIdx].pc < 0) ++locIdx;
      }
      const int32_t word = f.code[pc];
      std::string s = "  " + pc4(static_cast<int64_t>(pc)) + "  ";
      if (word < 0 || word >= static_cast<int32_t>(Op::COUNT_)) {
        line(s + "<invalid opcode " + std::to_string(word) + ">");
        ++pc;
        continue;
      }
      const Op op = static_cast<Op>(word);
      const OpInfo& oi = opInfo(op);
      const size_t count = static_cast<size_t>(opOperandCount(op));
      std::string name = oi.name;
      if (count > 0) name.resize(nameWidth_ + 1, ' ');
      s += name;
      if (count > n - pc - 1) {
        line(s + "<truncated: needs " + std::to_string(count) + " operand(s)>");
        break;
      }
      for (size_t k = 0; k < count; ++k) {
        if (k) s += ", ";
        s += operand(f, op, oi.operands[k], f.code[pc + 1 + k]);
      }
      line(s);
      pc += 1 + count;
    }
  }

  void pendingSource(const SourceLoc& l, int32_t prevFile) {
    const auto* lines = sourceLines(l.file);
    if (l.file != prevFile && prevFile != -1 && inRange(l.file, p_.files))
      line("       ; " + p_.files[l.file].path);
    if (!lines || l.line < 1 || static_cast<size_t>(l.line) > lines->size()) return;
    char buf[16];
    std::snprintf(buf, sizeof buf, "%4d | ", l.line);
    line(buf + std::string((*lines)[l.line - 1]));
  }
};

}  // namespace

std::string disassemble(const Program& program, bool withSource) {
  return Disassembler(program, withSource).run();
}

}  // namespace tg
