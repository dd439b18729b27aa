// Editor language services (api/language_services.h): completion, hover, signature help and
// definition on small programs held in memory, broken ones included, and bad positions.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "api/language_services.h"

namespace {

using namespace tg;
using nlohmann::json;

// In-memory files, as the editor's unsaved buffers.
struct Workspace {
  std::map<std::string, std::string> files;

  ServiceRequest at(const std::string& path, int line, int col) const {
    ServiceRequest rq;
    rq.path = path;
    rq.line = line;
    rq.column = col;
    rq.readFile = [this](const std::string& p, std::string& text) {
      auto it = files.find(p);
      if (it == files.end()) return false;
      text = it->second;
      return true;
    };
    return rq;
  }
  // line and column of the first `marker` in file path, then the marker removed
  ServiceRequest atMarker(const std::string& path, const std::string& marker = "|") {
    std::string& text = files[path];
    const size_t at = text.find(marker);
    EXPECT_NE(at, std::string::npos) << "no marker in " << path;
    int line = 1, col = 1;
    for (size_t i = 0; i < at; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    text.erase(at, marker.size());
    return this->at(path, line, col);
  }
};

json complete(const ServiceRequest& rq) { return json::parse(completionJson(rq)); }
json definition(const ServiceRequest& rq) { return json::parse(definitionJson(rq)); }

std::map<std::string, json> itemsByLabel(const json& completion) {
  std::map<std::string, json> out;
  for (const json& it : completion.at("items")) out[it.at("label").get<std::string>()] = it;
  return out;
}

std::set<std::string> labelsOfKind(const json& completion, const std::string& kind) {
  std::set<std::string> out;
  for (const json& it : completion.at("items"))
    if (it.at("kind") == kind) out.insert(it.at("label").get<std::string>());
  return out;
}

std::string hoverText(const ServiceRequest& rq) {
  json h = json::parse(hoverJson(rq));
  std::string s;
  for (const json& c : h.at("contents")) s += c.at("value").get<std::string>() + "\n";
  return s;
}

const char* kLib =
    "// mode: module\n"
    "func helper(int a, double b) -> double {\n"
    "  return a + b;\n"
    "}\n"
    "int libCount = 3;\n";

TEST(LanguageServices, MethodsOfASurfaceMeshAfterADotOnAnIncompleteLine) {
  Workspace w;
  w.files["main.tg"] =
      "import \"geometry/surface_mesh\" as sm;\n"
      "surfaceMesh m = sm::load(\"x.stl\");\n"
      "int n = m.|\n"
      "print(n);\n";
  json c = complete(w.atMarker("main.tg"));
  auto items = itemsByLabel(c);
  ASSERT_TRUE(items.count("vertexCount")) << c.dump();
  ASSERT_TRUE(items.count("edgeSplit"));
  EXPECT_EQ(items["vertexCount"].at("kind"), "method");
  EXPECT_EQ(items["vertexCount"].at("detail"), "surfaceMesh.vertexCount() -> int");
  EXPECT_EQ(items["vertexCount"].at("insertText"), "vertexCount()");
  EXPECT_FALSE(items["vertexCount"].at("documentation").get<std::string>().empty());
  EXPECT_EQ(items["edgeSplit"].at("insertTextFormat"), "snippet");
  // methods only: no locals, keywords or constructors
  EXPECT_FALSE(items.count("n"));
  EXPECT_FALSE(items.count("while"));
  EXPECT_FALSE(items.count("init"));
}

TEST(LanguageServices, MethodsOfAPointCloudWithAPrefixInsideAnUnclosedCall) {
  Workspace w;
  w.files["main.tg"] =
      "pointCloud pc;\n"
      "print(pc.kn|\n";
  json c = complete(w.atMarker("main.tg"));
  std::set<std::string> methods = labelsOfKind(c, "method");
  EXPECT_TRUE(methods.count("knn")) << c.dump();
  EXPECT_TRUE(methods.count("size"));
  EXPECT_FALSE(methods.count("vertexCount"));  // a mesh method, not a cloud's
}

TEST(LanguageServices, MembersOfASpecial) {
  Workspace w;
  w.files["main.tg"] =
      "special P {\n"
      "  int x;\n"
      "  double y = 1.5;\n"
      "  func get() -> int { return self.x; }\n"
      "}\n"
      "P p = P();\n"
      "p.|\n";
  auto items = itemsByLabel(complete(w.atMarker("main.tg")));
  ASSERT_TRUE(items.count("x"));
  EXPECT_EQ(items["x"].at("kind"), "field");
  EXPECT_EQ(items["y"].at("detail"), "double");
  EXPECT_EQ(items["get"].at("kind"), "method");
  EXPECT_EQ(items["get"].at("detail"), "P.get() -> int");
}

TEST(LanguageServices, LocalsAreOfferedOnlyInsideTheirBlock) {
  const std::string src =
      "int top = 1;\n"
      "func f(int param) -> int {\n"
      "  int outer = 2;\n"
      "  if param > 0 {\n"
      "    int inner = 3;\n"
      "    @IN\n"
      "  }\n"
      "  @AFTER\n"
      "  for i from 0 to 3 {\n"
      "    @LOOP\n"
      "  }\n"
      "  return outer;\n"
      "}\n"
      "func g() {\n"
      "  int other = 4;\n"
      "}\n"
      "@TOP\n";
  auto variables = [&](const std::string& marker) {
    Workspace w;
    std::string text = src;
    for (const char* m : {"@IN", "@AFTER", "@LOOP", "@TOP"})
      if (m != marker) text.replace(text.find(m), std::string(m).size(), "");
    w.files["main.tg"] = text;
    json c = complete(w.atMarker("main.tg", marker));
    std::set<std::string> v = labelsOfKind(c, "variable");
    for (const std::string& p : labelsOfKind(c, "parameter")) v.insert(p + " (param)");
    return v;
  };
  EXPECT_EQ(variables("@IN"), (std::set<std::string>{"inner", "outer", "param (param)", "top"}));
  EXPECT_EQ(variables("@AFTER"), (std::set<std::string>{"outer", "param (param)", "top"}));
  EXPECT_EQ(variables("@LOOP"), (std::set<std::string>{"i", "outer", "param (param)", "top"}));
  EXPECT_EQ(variables("@TOP"), (std::set<std::string>{"top"}));
}

TEST(LanguageServices, ScopeCompletionListsFunctionsKeywordsTypesAndImports) {
  Workspace w;
  w.files["main.tg"] =
      "import \"math\" as math;\n"
      "func area(double r) -> double { return r * r; }\n"
      "|\n";
  auto items = itemsByLabel(complete(w.atMarker("main.tg")));
  EXPECT_EQ(items["area"].at("kind"), "function");
  EXPECT_EQ(items["area"].at("detail"), "area(double r) -> double");
  EXPECT_EQ(items["area"].at("insertText"), "area($0)");
  EXPECT_EQ(items["math"].at("kind"), "module");
  EXPECT_EQ(items["while"].at("kind"), "keyword");
  EXPECT_EQ(items["surfaceMesh"].at("kind"), "type");
  EXPECT_EQ(items["int"].at("kind"), "type");
  EXPECT_EQ(items["max"].at("kind"), "function");  // a global library function
}

TEST(LanguageServices, UnclosedFunctionStillOffersItsParametersAndLocals) {
  Workspace w;
  w.files["main.tg"] =
      "func f(int count) {\n"
      "  double total = 0;\n"
      "  |\n";
  std::set<std::string> v = labelsOfKind(complete(w.atMarker("main.tg")), "variable");
  EXPECT_TRUE(v.count("total"));
  w.files["main.tg"] = "func f(int count) {\n  double total = 0;\n  \n";
  EXPECT_TRUE(labelsOfKind(complete(w.at("main.tg", 3, 3)), "parameter").count("count"));
}

TEST(LanguageServices, ModuleMembersOfALibraryModuleAndOfAnImportedFile) {
  Workspace w;
  w.files["lib.tg"] = kLib;
  w.files["main.tg"] =
      "import \"math\" as m;\n"
      "import \"lib.tg\" as lib;\n"
      "double a = m::|\n";
  auto items = itemsByLabel(complete(w.atMarker("main.tg")));
  ASSERT_TRUE(items.count("sqrt"));
  EXPECT_EQ(items["sqrt"].at("kind"), "function");
  EXPECT_NE(items["sqrt"].at("detail").get<std::string>().find("math::sqrt(double) -> double"), std::string::npos);
  EXPECT_FALSE(items["sqrt"].at("documentation").get<std::string>().empty());
  EXPECT_FALSE(items.count("helper"));

  w.files["main.tg"] = "import \"lib.tg\" as lib;\nprint(lib::|\n";
  items = itemsByLabel(complete(w.atMarker("main.tg")));
  // only its functions: an imported file's variables are not reachable through the alias
  EXPECT_EQ(items.size(), 1u);
  EXPECT_EQ(items["helper"].at("detail"), "helper(int a, double b) -> double");
}

TEST(LanguageServices, ModuleNamesAfterImport) {
  Workspace w;
  w.files["main.tg"] = "import |\n";
  auto items = itemsByLabel(complete(w.atMarker("main.tg")));
  ASSERT_TRUE(items.count("geometry/surface_mesh"));
  EXPECT_EQ(items["math"].at("insertText"), "\"math\"");
  w.files["main.tg"] = "import \"geo|\n";
  items = itemsByLabel(complete(w.atMarker("main.tg")));
  ASSERT_TRUE(items.count("geometry/pointcloud"));
  EXPECT_EQ(items["geometry/pointcloud"].at("insertText"), "geometry/pointcloud");
}

TEST(LanguageServices, NothingInsideAComment) {
  Workspace w;
  w.files["main.tg"] = "int x = 1; // x.|\n";
  EXPECT_TRUE(complete(w.atMarker("main.tg")).at("items").empty());
}

TEST(LanguageServices, HoverShowsTypesSignaturesAndDocs) {
  Workspace w;
  w.files["main.tg"] =
      "import \"geometry/surface_mesh\" as sm;\n"
      "import \"math\" as math;\n"
      "surfaceMesh mesh = sm::load(\"x.stl\");\n"
      "int n = mesh.vertexCount();\n"
      "func twice(double v) -> double { return 2 * v; }\n"
      "double r = twice(math::sqrt(2.0));\n";
  EXPECT_EQ(hoverText(w.at("main.tg", 4, 15)),
            "```tglang\nsurfaceMesh.vertexCount() -> int\n```\nVertex slots (deleted ones count until compact()).\n");
  EXPECT_EQ(hoverText(w.at("main.tg", 4, 9)), "```tglang\n(global) surfaceMesh mesh\n```\n");
  EXPECT_EQ(hoverText(w.at("main.tg", 5, 45)), "```tglang\n(parameter) double v\n```\n");
  EXPECT_EQ(hoverText(w.at("main.tg", 6, 12)), "```tglang\n(function) twice(double v) -> double\n```\n");
  EXPECT_NE(hoverText(w.at("main.tg", 6, 24)).find("math::sqrt(double) -> double"), std::string::npos);
  EXPECT_NE(hoverText(w.at("main.tg", 3, 3)).find("(type) surfaceMesh"), std::string::npos);
  // no name under the cursor: the expression's type (the literal 2)
  EXPECT_EQ(hoverText(w.at("main.tg", 5, 41)), "```tglang\nint\n```\n");
  json h = json::parse(hoverJson(w.at("main.tg", 4, 15)));
  EXPECT_EQ(h.at("range"), (json{{"startLineNumber", 4}, {"startColumn", 14}, {"endLineNumber", 4}, {"endColumn", 25}}));
}

TEST(LanguageServices, HoverOnALocalInBrokenCode) {
  Workspace w;
  w.files["main.tg"] =
      "func f() {\n"
      "  array<double,1> xs = [1.0, 2.0];\n"
      "  print(xs.size();\n"  // a missing ')'
      "  int k = xs[0] +;\n"
      "}\n";
  EXPECT_EQ(hoverText(w.at("main.tg", 2, 19)), "```tglang\n(local) array<double,1> xs\n```\n");
  // inside the statement that lacks its ')': found once the line's brackets are closed
  EXPECT_EQ(hoverText(w.at("main.tg", 3, 9)), "```tglang\n(local) array<double,1> xs\n```\n");
  EXPECT_NE(hoverText(w.at("main.tg", 3, 12)).find("array.size() -> int"), std::string::npos);
  json d = definition(w.at("main.tg", 3, 9));
  ASSERT_EQ(d.at("locations").size(), 1u) << d.dump();
  EXPECT_EQ(d.at("locations")[0].at("range").at("startLineNumber"), 2);
}

json signature(const ServiceRequest& rq) { return json::parse(signatureHelpJson(rq)); }

TEST(LanguageServices, SignatureHelpInsideCalls) {
  Workspace w;
  w.files["lib.tg"] = kLib;
  w.files["main.tg"] = "import \"lib.tg\" as lib;\ndouble d = lib::helper(1, |\n";
  json s = signature(w.atMarker("main.tg"));
  ASSERT_EQ(s.at("signatures").size(), 1u) << s.dump();
  EXPECT_EQ(s.at("signatures")[0].at("label"), "helper(int a, double b) -> double");
  EXPECT_EQ(s.at("signatures")[0].at("parameters")[1].at("label"), (json{14, 22}));
  EXPECT_EQ(s.at("activeParameter"), 1);

  // overloads of a library function; the nested call's '(' does not count
  w.files["main.tg"] = "import \"math\" as math;\nprint(math::max(abs(-1), |));\n";
  s = signature(w.atMarker("main.tg"));
  ASSERT_GE(s.at("signatures").size(), 1u) << s.dump();
  EXPECT_NE(s.at("signatures")[0].at("label").get<std::string>().find("math::max("), std::string::npos);
  EXPECT_EQ(s.at("activeParameter"), 1);

  // a method of a mesh, in a call that is not closed
  w.files["main.tg"] = "surfaceMesh m;\nbool ok = m.edgeSplit(|\n";
  s = signature(w.atMarker("main.tg"));
  ASSERT_GE(s.at("signatures").size(), 1u) << s.dump();
  EXPECT_EQ(s.at("signatures")[0].at("label").get<std::string>().rfind("surfaceMesh.edgeSplit(", 0), 0u);
  EXPECT_EQ(s.at("activeParameter"), 0);
  EXPECT_FALSE(s.at("signatures")[0].at("documentation").get<std::string>().empty());

  // not in a call
  w.files["main.tg"] = "int x = (1 + 2) * |3;\n";
  EXPECT_TRUE(signature(w.atMarker("main.tg")).at("signatures").empty());
}

TEST(LanguageServices, DefinitionAcrossAnImportAndOfLocals) {
  Workspace w;
  w.files["lib/util.tg"] = kLib;
  w.files["main.tg"] =
      "import \"lib/util.tg\" as u;\n"
      "func f(int k) -> double {\n"
      "  double local = u::helper(k, 1.0);\n"
      "  return local + u::helper(1, local);\n"
      "}\n";
  json d = definition(w.at("main.tg", 3, 21));  // helper
  ASSERT_EQ(d.at("locations").size(), 1u) << d.dump();
  EXPECT_EQ(d.at("locations")[0].at("file"), "lib/util.tg");
  EXPECT_EQ(d.at("locations")[0].at("range"),
            (json{{"startLineNumber", 2}, {"startColumn", 6}, {"endLineNumber", 2}, {"endColumn", 12}}));
  d = definition(w.at("main.tg", 4, 22));  // helper again
  ASSERT_EQ(d.at("locations").size(), 1u) << d.dump();
  EXPECT_EQ(d.at("locations")[0].at("range").at("startLineNumber"), 2);
  d = definition(w.at("main.tg", 4, 10));  // local
  EXPECT_EQ(d.at("locations")[0].at("file"), "main.tg");
  EXPECT_EQ(d.at("locations")[0].at("range").at("startLineNumber"), 3);
  EXPECT_EQ(d.at("locations")[0].at("range").at("startColumn"), 10);
  d = definition(w.at("main.tg", 3, 28));  // the parameter k
  EXPECT_EQ(d.at("locations")[0].at("range"),
            (json{{"startLineNumber", 2}, {"startColumn", 12}, {"endLineNumber", 2}, {"endColumn", 13}}));
  d = definition(w.at("main.tg", 1, 12));  // on the import path: the file
  EXPECT_EQ(d.at("locations")[0].at("file"), "lib/util.tg");
  // a library function has no source
  w.files["main.tg"] = "print(max(1, 2));\n";
  EXPECT_TRUE(definition(w.at("main.tg", 1, 8)).at("locations").empty());
}

TEST(LanguageServices, BadPositionsAndFilesGiveEmptyResults) {
  Workspace w;
  w.files["main.tg"] = "int x = 1;\nprint(x);\n";
  const std::pair<int, int> bad[] = {{0, 1}, {1, 0}, {-3, 2}, {3, 5}, {99, 1}, {1, 12}, {2, 500}};
  for (auto [line, col] : bad) {
    SCOPED_TRACE(std::to_string(line) + ":" + std::to_string(col));
    EXPECT_EQ(completionJson(w.at("main.tg", line, col)), R"({"items":[]})");
    EXPECT_EQ(hoverJson(w.at("main.tg", line, col)), R"({"contents":[]})");
    EXPECT_EQ(signatureHelpJson(w.at("main.tg", line, col)), R"({"activeParameter":0,"activeSignature":0,"signatures":[]})");
    EXPECT_EQ(definitionJson(w.at("main.tg", line, col)), R"({"locations":[]})");
  }
  EXPECT_EQ(hoverJson(w.at("missing.tg", 1, 1)), R"({"contents":[]})");
  EXPECT_EQ(completionJson(w.at("missing.tg", 1, 1)), R"({"items":[]})");
  // the end of the last line is a position (the cursor after the last character)
  EXPECT_NE(completionJson(w.at("main.tg", 2, 10)), R"({"items":[]})");
}

// Every prefix of a program that uses every construct, at its end and at a few positions:
// what an editor sends while the program is typed. Each answer must be valid JSON.
TEST(LanguageServices, EveryPrefixOfAProgramIsServed) {
  const std::string program =
      "import \"math\" as math;\n"
      "import \"lib.tg\" as lib;\n"
      "module geom { int version = 2; func area(double r) -> double { return r * r; } }\n"
      "special P { int x; func init(int v) { self.x = v; } func get() -> int { return self.x; } }\n"
      "func f(array<double,{3}> a, int n) -> int {\n"
      "  table t = {\"k\": 1};\n"
      "  for (i, v) : enumerate(a) when (v > 0) { n = n + i; }\n"
      "  parfor j from 0 to 3 { a[j] = math::sqrt(a[j]); }\n"
      "  try { throw tgValueError(\"x\"); } catch tgValueError as e { print(e.message()); }\n"
      "  while n > 10 { n = n - 1; if n == 5 { break; } elif n == 6 { continue; } else { } }\n"
      "  return n + lib::helper(1, 2.0).toInt() + P(n).get() + geom::version;\n"
      "}\n"
      "test \"t\" { print(f([1.0, 2.0, 3.0], 2)); }\n";
  Workspace w;
  w.files["lib.tg"] = kLib;
  for (size_t cut = 0; cut <= program.size(); cut += 3) {
    w.files["main.tg"] = program.substr(0, cut);
    int line = 1, col = 1;
    for (size_t i = 0; i < cut; ++i) {
      if (program[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    SCOPED_TRACE("prefix of " + std::to_string(cut) + " bytes");
    for (int dc : {0, -1, -4}) {
      if (col + dc < 1) continue;
      EXPECT_NO_THROW(json::parse(completionJson(w.at("main.tg", line, col + dc))));
      EXPECT_NO_THROW(json::parse(hoverJson(w.at("main.tg", line, col + dc))));
      EXPECT_NO_THROW(json::parse(signatureHelpJson(w.at("main.tg", line, col + dc))));
      EXPECT_NO_THROW(json::parse(definitionJson(w.at("main.tg", line, col + dc))));
    }
  }
  // the whole program checks: the services saw it resolve (a ref at P(n))
  w.files["main.tg"] = program;
  EXPECT_NE(hoverText(w.at("main.tg", 11, 44)).find("special P"), std::string::npos);
}

}  // namespace
