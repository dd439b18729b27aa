// Reading a program's sources: the main file and, recursively, the .tg files it imports,
// lexed and parsed (shared by buildSource and the editor's language services).
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lang/ast.h"
#include "lang/source.h"
#include "lang/token.h"

namespace tg {

using ReadFileFn = std::function<bool(const std::string& path, std::string& text)>;

bool readFileFromDisk(const std::string& path, std::string& text);

struct SourceLoader {
  ReadFileFn readFile;                // empty: readFileFromDisk
  std::vector<SourceText>& files;     // filled in load order (the sink's file list)
  DiagnosticSink& diags;
  bool keepTokens = false;            // keep each file's tokens in `tokens`
  std::vector<std::unique_ptr<FileAst>> asts;
  std::vector<std::vector<Token>> tokens;
  std::vector<std::vector<std::pair<std::string, int>>> fileImports;  // alias -> file index
  std::vector<int> order;             // files in the order their top-level code runs
  std::map<std::string, int> byPath;  // normalised path -> file index
  std::vector<int> state;             // 0 new, 1 loading, 2 done

  SourceLoader(ReadFileFn read, std::vector<SourceText>& f, DiagnosticSink& d)
      : readFile(std::move(read)), files(f), diags(d) {}

  // Parses text as a file of the program; returns its index.
  int parse(const std::string& path, std::string text);
  // The main file and everything it imports.
  int loadMain(const std::string& path, std::string text);
  // Loads the .tg files that file idx imports, depth first.
  void resolveImports(int idx);
};

// `import "x.tg"` (a file) rather than a library module.
bool isFileImport(const ImportDecl& imp);

}  // namespace tg
