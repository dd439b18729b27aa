// Source positions and the diagnostics every front-end stage reports.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tg {

struct SrcPos {
  int32_t file = 0;  // index into the compilation's file list
  int32_t line = 0;  // 1-based
  int32_t col = 0;   // 1-based, in characters (UTF-8 code points)
};

struct SrcRange {
  SrcPos begin;
  SrcPos end;  // position of the last character
};

struct Diagnostic {
  std::string category;  // "Syntax error", "Type error", "Name error", "Import error"
  std::string message;
  std::string file;
  int line = 0;
  int col = 0;
  int endLine = 0;
  int endCol = 0;
};

struct SourceText {
  std::string path;
  std::string text;
  std::string_view lineAt(int line) const;  // 1-based, without the newline
};

// Figure 53's format: "Syntax error at line 1, column 8: missing ';' at end of statement",
// then the source line and a caret under the column. withFile prefixes "path:line:col: ".
std::string formatDiagnostic(const Diagnostic& d, const SourceText* src, bool withFile);
std::string diagnosticsToJson(const std::vector<Diagnostic>& ds);

class DiagnosticSink {
 public:
  explicit DiagnosticSink(const std::vector<SourceText>* files) : files_(files) {}
  void report(std::string category, SrcPos at, std::string message, SrcPos end = {});
  bool hasErrors() const { return !list_.empty(); }
  const std::vector<Diagnostic>& list() const { return list_; }
  size_t count() const { return list_.size(); }

 private:
  const std::vector<SourceText>* files_;
  std::vector<Diagnostic> list_;
};

}  // namespace tg
