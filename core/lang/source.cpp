#include "lang/source.h"

#include "util/string_escape.h"

namespace tg {

std::string_view SourceText::lineAt(int line) const {
  if (line < 1) return {};
  size_t pos = 0;
  for (int l = 1; l < line; ++l) {
    pos = text.find('\n', pos);
    if (pos == std::string::npos) return {};
    ++pos;
  }
  size_t end = text.find('\n', pos);
  if (end == std::string::npos) end = text.size();
  std::string_view v(text.data() + pos, end - pos);
  if (!v.empty() && v.back() == '\r') v.remove_suffix(1);
  return v;
}

std::string formatDiagnostic(const Diagnostic& d, const SourceText* src, bool withFile) {
  std::string out;
  if (withFile) out += d.file + ":" + std::to_string(d.line) + ":" + std::to_string(d.col) + ": ";
  out += d.category + " at line " + std::to_string(d.line) + ", column " + std::to_string(d.col) +
         ": " + d.message + "\n";
  if (src && d.line > 0) {
    std::string_view line = src->lineAt(d.line);
    out.append(line);
    out += "\n";
    // one blank (or the tab) per character before the column: columns count UTF-8 code
    // points, so the caret lands under the character whatever multi-byte text precedes it
    std::string caret;
    int c = 1;
    for (size_t i = 0; i < line.size() && c < d.col; ++i) {
      if ((static_cast<unsigned char>(line[i]) & 0xC0) == 0x80) continue;  // continuation byte
      caret += line[i] == '\t' ? '\t' : ' ';
      ++c;
    }
    out += caret + "^\n";
  }
  return out;
}

static void jsonString(std::string& out, std::string_view s) { appendQuoted(out, s, QuoteStyle::Json); }

std::string diagnosticsToJson(const std::vector<Diagnostic>& ds) {
  std::string out = "[";
  for (size_t i = 0; i < ds.size(); ++i) {
    const Diagnostic& d = ds[i];
    if (i) out += ",";
    out += "\n  {\"category\": ";
    jsonString(out, d.category);
    out += ", \"message\": ";
    jsonString(out, d.message);
    out += ", \"file\": ";
    jsonString(out, d.file);
    out += ", \"line\": " + std::to_string(d.line) + ", \"column\": " + std::to_string(d.col) +
           ", \"endLine\": " + std::to_string(d.endLine) +
           ", \"endColumn\": " + std::to_string(d.endCol) + "}";
  }
  out += ds.empty() ? "]\n" : "\n]\n";
  return out;
}

void DiagnosticSink::report(std::string category, SrcPos at, std::string message, SrcPos end) {
  Diagnostic d;
  d.category = std::move(category);
  d.message = std::move(message);
  if (files_ && at.file >= 0 && at.file < static_cast<int>(files_->size()))
    d.file = (*files_)[at.file].path;
  d.line = at.line;
  d.col = at.col;
  if (end.line == 0) end = at;
  d.endLine = end.line;
  d.endCol = end.col;
  // One report per position and message: recovery can revisit the same spot.
  for (const Diagnostic& o : list_)
    if (o.line == d.line && o.col == d.col && o.file == d.file && o.message == d.message) return;
  list_.push_back(std::move(d));
}

}  // namespace tg
