// A compiled TGBC program: what the compiler produces, what .tgb files hold (CBOR, see
// compiler/tgb.h) and what the VM links and runs. Plain data, no pointers: natives are named
// by registry key and bound when the VM loads the program.
#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "bytecode/opcodes.h"

namespace tg {

struct Constant {
  enum class Kind : uint8_t { Int, Double, String } kind = Kind::Int;
  int64_t i = 0;
  double d = 0;
  std::string s;
  bool operator==(const Constant& o) const {
    return kind == o.kind && i == o.i && s == o.s &&
           (kind != Kind::Double || (d == o.d && std::signbit(d) == std::signbit(o.d)));
  }
};

// pc -> source position; entries sorted by pc, each valid until the next one.
struct SourceLoc {
  int32_t pc = 0;
  int32_t file = 0;  // index into Program::files
  int32_t line = 0;
  int32_t col = 0;
};

struct FunctionProto {
  std::string name;  // qualified: "main", "geom::area", "Rectangle.area", "<script>"
  int32_t numParams = 0;   // including `self` for methods
  int32_t numLocals = 0;   // including parameters
  int32_t maxStack = 0;    // operand stack depth bound
  bool cached = false;     // memoised by argument values
  bool returnsValue = false;
  std::vector<std::string> paramTypes;  // type descriptors, for CALL_BY_NAME overloads
  std::vector<int32_t> code;
  std::vector<SourceLoc> locs;
  std::vector<std::string> localNames;  // debug names, "" for temporaries
  int32_t file = 0;
  int32_t line = 0;
};

struct SpecialProto {
  std::string name;
  std::vector<std::string> fields;
  std::vector<std::string> fieldTypes;  // type descriptors; default values come from these
};

struct TestProto {
  std::string name;
  int32_t function = -1;
};

struct SourceFile {
  std::string path;
  std::string text;  // kept for source lines in runtime stack traces
};

struct GlobalSlot {
  std::string name;  // "x", "geom::version"
  std::string type;  // type descriptor; the VM sets the default value from it
};

struct Program {
  std::vector<Constant> constants;
  std::vector<std::string> strings;   // identifiers, categories, method names
  std::vector<std::string> types;     // type descriptors for CHECK_TYPE: "double",
                                      // "array<double,{3}>", "collection", "Rectangle"
  std::vector<std::string> natives;   // registry keys (Registry::keyOf)
  std::vector<FunctionProto> functions;
  std::vector<SpecialProto> specials;
  std::vector<GlobalSlot> globals;
  std::vector<TestProto> tests;
  std::vector<SourceFile> files;
  int32_t scriptFunction = -1;        // top-level statements
  int32_t mainFunction = -1;          // -1 if there is no main
  bool mainTakesArgs = false;
};

}  // namespace tg
