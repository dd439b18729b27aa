// Locale-independent numbers and the line-aware cursor of the text mesh formats.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "geom/geom_error.h"
#include "geom/mesh_io_detail.h"
#include "util/string_escape.h"

// libstdc++ defines __cpp_lib_to_chars once floating-point from_chars and to_chars are both
// there; Emscripten 3.1.6's libc++ has neither (it takes the strtod / "%.17g" path).
// (-DTG_MESHIO_FP_CHARCONV=0 tries the fallback natively.)
#ifndef TG_MESHIO_FP_CHARCONV
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
#define TG_MESHIO_FP_CHARCONV 1
#else
#define TG_MESHIO_FP_CHARCONV 0
#endif
#endif

namespace tg::geom::meshio {

void failFile(const std::string& name, const std::string& message) {
  fail(ErrorKind::IO, name + ": " + message);
}
void failLine(const std::string& name, int64_t line, const std::string& message) {
  fail(ErrorKind::IO, name + ":" + std::to_string(line) + ": " + message);
}
void failByte(const std::string& name, uint64_t offset, const std::string& message) {
  fail(ErrorKind::IO, name + ": byte " + std::to_string(offset) + ": " + message);
}

std::string quoted(std::string_view token) {
  std::string out;
  appendQuoted(out, token, QuoteStyle::TgLang, 40);
  return out;
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

namespace {

// strtod on a copy of [b, e) (it needs a terminator). Only reached for a token that
// already has the shape of a number, so strtod's leniency (hex, inner blanks) never shows.
bool strtodToken(const char* b, const char* e, double& out) {
  char small[128];
  std::string big;
  const size_t n = static_cast<size_t>(e - b);
  const char* s;
  if (n < sizeof small) {
    std::memcpy(small, b, n);
    small[n] = 0;
    s = small;
  } else {
    big.assign(b, n);
    s = big.c_str();
  }
  char* end = nullptr;
  out = std::strtod(s, &end);
  return end == s + n;
}

#if !TG_MESHIO_FP_CHARCONV
bool isDigit(char c) { return c >= '0' && c <= '9'; }
// [-](digits[.digits] | .digits)([eE][+-]digits) | [-](inf|infinity|nan), as from_chars
// accepts them (the '+' is gone already).
bool numberShaped(const char* b, const char* e) {
  if (b != e && *b == '-') ++b;
  const std::string_view body(b, static_cast<size_t>(e - b));
  if (equalsIgnoreCase(body, "inf") || equalsIgnoreCase(body, "infinity") ||
      equalsIgnoreCase(body, "nan"))
    return true;
  size_t digits = 0;
  while (b != e && isDigit(*b)) ++b, ++digits;
  if (b != e && *b == '.') {
    ++b;
    while (b != e && isDigit(*b)) ++b, ++digits;
  }
  if (digits == 0) return false;
  if (b != e && (*b == 'e' || *b == 'E')) {
    ++b;
    if (b != e && (*b == '+' || *b == '-')) ++b;
    const char* e0 = b;
    while (b != e && isDigit(*b)) ++b;
    if (b == e0) return false;
  }
  return b == e;
}
#endif

}  // namespace

bool parseDouble(std::string_view token, double& out) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && (*b == '+' || *b == '-')) return false;
  }
  if (b == e) return false;
#if TG_MESHIO_FP_CHARCONV
  const auto r = std::from_chars(b, e, out);
  if (r.ptr != e) return false;
  if (r.ec == std::errc::result_out_of_range) return strtodToken(b, e, out);  // inf, 0, subnormal
  return r.ec == std::errc();
#else
  return numberShaped(b, e) && strtodToken(b, e, out);
#endif
}

bool parseInt(std::string_view token, int64_t& out) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && *b == '-') return false;
  }
  if (b == e) return false;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

void appendDouble(std::string& out, double v) {
  char buf[40];
  if (std::isnan(v)) {
    out += std::signbit(v) ? "-nan" : "nan";
    return;
  }
  if (std::isinf(v)) {
    out += v < 0 ? "-inf" : "inf";
    return;
  }
#if TG_MESHIO_FP_CHARCONV
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<size_t>(r.ptr - buf));
#else
  const int n = std::snprintf(buf, sizeof buf, "%.17g", v);
  out.append(buf, static_cast<size_t>(n));
#endif
}

void appendInt(std::string& out, int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<size_t>(r.ptr - buf));
}

std::string_view TextCursor::restOfLine() const {
  const char* e = p_;
  while (e != end_ && *e != '\n') ++e;
  while (e != p_ && isBlank(e[-1])) --e;
  const char* b = p_;
  while (b != e && isBlank(*b)) ++b;
  return {b, static_cast<size_t>(e - b)};
}

double TextCursor::number(const char* what) {
  const std::string_view t = token();
  if (t.empty()) fail(std::string("expected ") + what + ", found the end of the line");
  double v;
  if (!parseDouble(t, v)) fail(std::string("expected ") + what + ", found " + quoted(t));
  return v;
}

int64_t TextCursor::integer(const char* what) {
  const std::string_view t = token();
  if (t.empty()) fail(std::string("expected ") + what + ", found the end of the line");
  int64_t v;
  if (!parseInt(t, v)) fail(std::string("expected ") + what + " (an integer), found " + quoted(t));
  return v;
}

void appendPositionRows(std::string& out, const PolygonSoup& soup, std::string_view prefix) {
  const double* p = soup.positions.data();
  for (int64_t v = 0; v < soup.vertexCount(); ++v) {
    out += prefix;
    appendDouble(out, p[3 * v]);
    out += ' ';
    appendDouble(out, p[3 * v + 1]);
    out += ' ';
    appendDouble(out, p[3 * v + 2]);
    out += '\n';
  }
}

void appendFaceRows(std::string& out, const PolygonSoup& soup, std::string_view faceLead, int64_t indexBase) {
  for (int64_t f = 0; f < soup.faceCount(); ++f) {
    if (faceLead.empty()) appendInt(out, soup.faceSize(f));
    else out += faceLead;
    for (int64_t i = soup.faceStart[f]; i < soup.faceStart[f + 1]; ++i) {
      out += ' ';
      appendInt(out, soup.faceIndices[static_cast<size_t>(i)] + indexBase);
    }
    out += '\n';
  }
}

}  // namespace tg::geom::meshio
