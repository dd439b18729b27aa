#include "api/source_loader.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "lang/lexer.h"
#include "lang/parser.h"

namespace tg {

namespace fs = std::filesystem;

bool readFileFromDisk(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

bool isFileImport(const ImportDecl& imp) {
  if (!imp.isString) return false;
  const std::string& p = imp.path;
  return p.size() > 3 && p.compare(p.size() - 3, 3, ".tg") == 0;
}

int SourceLoader::parse(const std::string& path, std::string text) {
  int idx = static_cast<int>(files.size());
  files.push_back(SourceText{path, std::move(text)});
  std::vector<Token> toks = lex(files[idx].text, idx);
  asts.push_back(std::make_unique<FileAst>(parseFile(toks, idx, diags)));
  if (keepTokens) tokens.push_back(std::move(toks));
  fileImports.emplace_back();
  state.push_back(1);
  return idx;
}

int SourceLoader::loadMain(const std::string& path, std::string text) {
  int main = parse(path, std::move(text));
  byPath[fs::path(path).lexically_normal().string()] = main;
  resolveImports(main);
  return main;
}

void SourceLoader::resolveImports(int idx) {
  FileAst& ast = *asts[idx];
  fs::path dir = fs::path(files[idx].path).parent_path();
  for (ImportDecl& imp : ast.imports) {
    if (!isFileImport(imp)) continue;
    fs::path p = dir / imp.path;
    std::string key = p.lexically_normal().string();
    auto it = byPath.find(key);
    int target;
    if (it != byPath.end()) {
      target = it->second;
      if (state[target] == 1) {
        diags.report("Import error", imp.range.begin, "import cycle: '" + imp.path + "' is already being imported");
        continue;
      }
    } else {
      std::string text;
      const ReadFileFn& reader = readFile ? readFile : ReadFileFn(readFileFromDisk);
      if (!reader(key, text)) {
        diags.report("Import error", imp.range.begin, "cannot read imported file '" + imp.path + "' (looked for " + key + ")");
        continue;
      }
      target = parse(key, std::move(text));
      byPath[key] = target;
      resolveImports(target);
    }
    fileImports[idx].push_back({imp.alias, target});
  }
  state[idx] = 2;
  order.push_back(idx);
}

}  // namespace tg
