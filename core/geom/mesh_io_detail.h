// Internals shared by the mesh readers and writers (mesh_io_*.cpp): error messages with a
// location, locale-independent numbers, a line-aware text cursor, corner welding and the
// checks every loaded soup goes through. Not part of the geom API.
#pragma once
#include <bit>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "geom/mesh_io.h"
#include "geom/polygon_soup.h"

namespace tg::geom::meshio {

// ---------------------------------------------------------------- errors (ErrorKind::IO)
[[noreturn]] void failFile(const std::string& name, const std::string& message);  // "name: message"
[[noreturn]] void failLine(const std::string& name, int64_t line, const std::string& message);  // "name:7: message"
[[noreturn]] void failByte(const std::string& name, uint64_t offset, const std::string& message);  // "name: byte 84: message"
std::string quoted(std::string_view token);  // "abc" with escapes, long tokens shortened

// A file's bytes for `use` (mapped or read; GeomError(IO) "cannot open ...: reason"), and a
// whole file written (other geometry files' readers and writers share these).
void withFileBytes(const std::string& path, const std::function<void(std::string_view)>& use);
void writeFileBytes(const std::string& path, std::string_view bytes);

// ---------------------------------------------------------------- numbers
// The whole token as a double (decimal or scientific, optional sign, inf, infinity, nan;
// locale-independent). Overflow gives +-inf, underflow 0 or a subnormal.
bool parseDouble(std::string_view token, double& out);
bool parseInt(std::string_view token, int64_t& out);  // optional sign, decimal digits, fits int64
// Shortest digits that read back to the same double (std::to_chars where the library has
// it, "%.17g" otherwise); nan, inf, -inf for the non-finite values.
void appendDouble(std::string& out, double v);
void appendInt(std::string& out, int64_t v);
// The text formats' rows: "<prefix>x y z\n" per vertex, and per face "<lead> i j k\n" with
// lead "f" (OBJ) or the corner count (OFF, faceLead empty) and ids plus indexBase.
void appendPositionRows(std::string& out, const PolygonSoup& soup, std::string_view prefix);
void appendFaceRows(std::string& out, const PolygonSoup& soup, std::string_view faceLead, int64_t indexBase);

// ---------------------------------------------------------------- text
inline bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool isSpace(char c) { return isBlank(c) || c == '\n'; }
bool equalsIgnoreCase(std::string_view a, std::string_view b);

// Walks a text file by lines and blank-separated tokens, counting lines for messages. With
// a comment character, a token starting with it ends the line's tokens and skipSpace skips
// the rest of such a line.
class TextCursor {
 public:
  TextCursor(std::string_view text, const std::string& name, char comment = 0)
      : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()), name_(name),
        comment_(comment) {}

  bool eof() const { return p_ == end_; }
  int64_t line() const { return line_; }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  const std::string& name() const { return name_; }

  // The next token on this line; empty at the line's end (or at a comment).
  std::string_view token() {
    while (p_ != end_ && isBlank(*p_)) ++p_;
    if (p_ != end_ && comment_ && *p_ == comment_) return {};
    const char* b = p_;
    while (p_ != end_ && !isSpace(*p_)) ++p_;
    return {b, static_cast<size_t>(p_ - b)};
  }
  // Moves to the start of the next line (or the end of the text).
  void nextLine() {
    const void* nl = std::memchr(p_, '\n', static_cast<size_t>(end_ - p_));
    if (!nl) {
      p_ = end_;
    } else {
      p_ = static_cast<const char*>(nl) + 1;
      ++line_;
    }
  }
  // Skips blanks, line ends and comments; false at the end of the text.
  bool skipSpace() {
    for (;;) {
      while (p_ != end_ && isBlank(*p_)) ++p_;
      if (p_ == end_) return false;
      if (*p_ == '\n') {
        ++p_;
        ++line_;
      } else if (comment_ && *p_ == comment_) {
        nextLine();
      } else {
        return true;
      }
    }
  }
  // The next token anywhere after the cursor (crossing lines); empty at the end of the text.
  std::string_view anyToken() { return skipSpace() ? token() : std::string_view(); }
  // The rest of this line without its line end (the cursor stays).
  std::string_view restOfLine() const;

  // The next token on this line as a double / an integer; `what` names it in the error.
  double number(const char* what);
  int64_t integer(const char* what);
  // At the end of a text ending in a line break, the error is on the last line.
  [[noreturn]] void fail(const std::string& message) const {
    failLine(name_, p_ == end_ && p_ != begin_ && p_[-1] == '\n' ? line_ - 1 : line_, message);
  }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
  const std::string& name_;
  char comment_;
  int64_t line_ = 1;
};

// ---------------------------------------------------------------- soups
// Every reader ends with this: removes non-finite vertices (dropping their faces), drops
// degenerate faces, and fills the report's counters and notes. Indices must be in range.
void finishSoup(PolygonSoup& soup, LoadReport& report);
// Writers start with this: GeomError Value / Bounds unless the soup is well formed.
void checkSoupForWriting(const PolygonSoup& soup);

// ---------------------------------------------------------------- formats
PolygonSoup readStl(std::string_view bytes, const std::string& name, LoadReport& report);
PolygonSoup readObj(std::string_view bytes, const std::string& name, LoadReport& report);
PolygonSoup readOff(std::string_view bytes, const std::string& name, LoadReport& report);
PolygonSoup readPly(std::string_view bytes, const std::string& name, LoadReport& report);
std::string writeStl(const PolygonSoup& soup, bool ascii);
std::string writeObj(const PolygonSoup& soup);
std::string writeOff(const PolygonSoup& soup);
std::string writePly(const PolygonSoup& soup, bool ascii);

// Scalars of a given byte order in a byte buffer (any host).
template <class T, std::endian Order>
inline T loadOrdered(const unsigned char* p) {
  unsigned char b[sizeof(T)];
  if constexpr (std::endian::native == Order) {
    std::memcpy(b, p, sizeof(T));
  } else {
    for (size_t i = 0; i < sizeof(T); ++i) b[i] = p[sizeof(T) - 1 - i];
  }
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}
template <class T>
inline T loadLE(const unsigned char* p) { return loadOrdered<T, std::endian::little>(p); }
template <class T>
inline T loadBE(const unsigned char* p) { return loadOrdered<T, std::endian::big>(p); }
template <class T>
inline void appendLE(std::string& out, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native != std::endian::little) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

}  // namespace tg::geom::meshio
