// Methods on strings. Strings are byte strings (UTF-8 passes through untouched); lengths
// and positions count bytes.
#include <cstdlib>
#include <cctype>
#include <charconv>
#include <string>

#include "object/format.h"
#include "object/heap_account.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;

std::string quoted(const std::string& s) { return formatNested(makeString(s)); }

std::string_view trimmed(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

Value sLength(NativeContext&, Value* a, int n) {
  return Value::integer(static_cast<int64_t>(Args(a, n, "string.length", true).str(0).size()));
}

Value sSubstr(NativeContext&, Value* a, int n) {
  Args g(a, n, "string.substr", true);
  const std::string& s = g.str(0);
  const int64_t start = g.integer(1), len = g.integer(2);
  const auto size = static_cast<int64_t>(s.size());
  if (start < 0 || start > size) {
    throwError(errc::Bounds, "substr start " + std::to_string(start) + " out of bounds for string of length " +
                                 std::to_string(size));
  }
  if (len < 0) throwError(errc::Value, "substr length must not be negative, got " + std::to_string(len));
  return makeString(s.substr(static_cast<size_t>(start), static_cast<size_t>(len)));
}

Value sFind(NativeContext&, Value* a, int n) {
  Args g(a, n, "string.find", true);
  const size_t pos = g.str(0).find(g.str(1));
  return Value::integer(pos == std::string::npos ? -1 : static_cast<int64_t>(pos));
}

Value sContains(NativeContext&, Value* a, int n) {
  Args g(a, n, "string.contains", true);
  return Value::boolean(g.str(0).find(g.str(1)) != std::string::npos);
}

Value sStartsWith(NativeContext&, Value* a, int n) {
  Args g(a, n, "string.startsWith", true);
  return Value::boolean(g.str(0).starts_with(g.str(1)));
}

Value sEndsWith(NativeContext&, Value* a, int n) {
  Args g(a, n, "string.endsWith", true);
  return Value::boolean(g.str(0).ends_with(g.str(1)));
}

Value sSplit(NativeContext&, Value* a, int n) {
  Args g(a, n, "string.split", true);
  const std::string& s = g.str(0);
  const std::string& sep = g.str(1);
  if (sep.empty()) throwError(errc::Value, "split separator must not be empty");
  auto out = makeCollection();
  size_t from = 0;
  for (;;) {
    const size_t pos = s.find(sep, from);
    if (pos == std::string::npos) {
      out->items.push_back(makeString(s.substr(from)));
      break;
    }
    out->items.push_back(makeString(s.substr(from, pos - from)));
    from = pos + sep.size();
  }
  return out.value();
}

Value sReplace(NativeContext&, Value* a, int n) {
  Args g(a, n, "string.replace", true);
  const std::string& s = g.str(0);
  const std::string& from = g.str(1);
  const std::string& to = g.str(2);
  if (from.empty()) throwError(errc::Value, "replace: the text to replace must not be empty");
  std::string out;
  size_t at = 0;
  for (;;) {
    const size_t pos = s.find(from, at);
    if (pos == std::string::npos) break;
    out.append(s, at, pos - at);
    out += to;
    at = pos + from.size();
  }
  out.append(s, at, std::string::npos);
  return makeString(std::move(out));
}

Value sToUpper(NativeContext&, Value* a, int n) {
  std::string s = Args(a, n, "string.toUpper", true).str(0);
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return makeString(std::move(s));
}

Value sToLower(NativeContext&, Value* a, int n) {
  std::string s = Args(a, n, "string.toLower", true).str(0);
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return makeString(std::move(s));
}

Value sTrim(NativeContext&, Value* a, int n) {
  return makeString(std::string(trimmed(Args(a, n, "string.trim", true).str(0))));
}

Value sToInt(NativeContext&, Value* a, int n) {
  const std::string& s = Args(a, n, "string.toInt", true).str(0);
  std::string_view t = trimmed(s);
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  int64_t v = 0;
  auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || res.ptr != t.data() + t.size()) {
    throwError(errc::Value, "cannot convert " + quoted(s) + " to int");
  }
  if (res.ec == std::errc::result_out_of_range) {
    throwError(errc::Value, "cannot convert " + quoted(s) + " to int (out of range)");
  }
  if (res.ec != std::errc()) throwError(errc::Value, "cannot convert " + quoted(s) + " to int");
  return Value::integer(v);
}

Value sToDouble(NativeContext&, Value* a, int n) {
  const std::string& s = Args(a, n, "string.toDouble", true).str(0);
  std::string_view t = trimmed(s);
  // strtod, not from_chars: Emscripten 3.1.6 has no floating-point from_chars. strtod is
  // lenient (second signs, inner blanks, hex): only a plain decimal, inf or nan gets to it.
  {
    size_t i = 0;
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
    std::string_view body = t.substr(i);
    bool word = body == "inf" || body == "nan" || body == "infinity";
    size_t digits = 0;
    bool ok = !body.empty();
    if (!word) {
      size_t j = 0;
      while (j < body.size() && std::isdigit(static_cast<unsigned char>(body[j]))) ++j, ++digits;
      if (j < body.size() && body[j] == '.') {
        ++j;
        while (j < body.size() && std::isdigit(static_cast<unsigned char>(body[j]))) ++j, ++digits;
      }
      if (digits > 0 && j < body.size() && (body[j] == 'e' || body[j] == 'E')) {
        ++j;
        if (j < body.size() && (body[j] == '+' || body[j] == '-')) ++j;
        size_t e0 = j;
        while (j < body.size() && std::isdigit(static_cast<unsigned char>(body[j]))) ++j;
        if (j == e0) ok = false;
      }
      ok = ok && digits > 0 && j == body.size();
    }
    if (!ok) throwError(errc::Value, "cannot convert " + quoted(s) + " to double");
  }
  std::string buf(t);
  char* end = nullptr;
  double v = buf.empty() ? 0 : std::strtod(buf.c_str(), &end);
  if (t.empty() || end != buf.c_str() + buf.size()) {
    throwError(errc::Value, "cannot convert " + quoted(s) + " to double");
  }
  return Value::number(v);
}

Value sRepeat(NativeContext&, Value* a, int n) {
  Args g(a, n, "string.repeat", true);
  const std::string& s = g.str(0);
  const int64_t k = g.integer(1);
  if (k < 0) throwError(errc::Value, "repeat count must not be negative, got " + std::to_string(k));
  if (s.empty()) return makeString("");
  if (!s.empty() && static_cast<uint64_t>(k) > (uint64_t{1} << 31) / s.size()) {
    throwError(errc::Value, "repeat: result would be too long");
  }
  heap::checkAllocation(s.size() * static_cast<size_t>(k));
  std::string out;
  out.reserve(s.size() * static_cast<size_t>(k));
  for (int64_t j = 0; j < k; ++j) out += s;
  return makeString(std::move(out));
}

Value sAt(NativeContext&, Value* a, int n) {
  Args g(a, n, "string.at", true);
  const std::string& s = g.str(0);
  const int64_t k = g.integer(1);
  if (k < 0 || k >= static_cast<int64_t>(s.size())) {
    throwError(errc::Bounds, "index " + std::to_string(k) + " out of bounds for string of length " +
                                 std::to_string(s.size()));
  }
  return makeString(std::string(1, s[static_cast<size_t>(k)]));
}

Value sToString(NativeContext&, Value* a, int n) {
  Args g(a, n, "string.toString", true);
  g.str(0);
  return g[0];
}

}  // namespace

void registerStringMethods(Registry& r) {
  native::addMethods(r, "string", {
      {"length", "() -> int", sLength, "Length in bytes."},
      {"substr", "(int, int) -> string", sSubstr, "substr(start, len): up to len bytes from start."},
      {"find", "(string) -> int", sFind, "Position of the first occurrence, or -1."},
      {"contains", "(string) -> bool", sContains, "Whether the text occurs in the string."},
      {"startsWith", "(string) -> bool", sStartsWith, "Whether the string begins with the text."},
      {"endsWith", "(string) -> bool", sEndsWith, "Whether the string ends with the text."},
      {"split", "(string) -> collection", sSplit, "Pieces between occurrences of the separator (\"a,b\".split(\",\") -> [\"a\", \"b\"])."},
      {"replace", "(string, string) -> string", sReplace, "replace(from, to): every occurrence of from replaced by to."},
      {"toUpper", "() -> string", sToUpper, "ASCII letters upper-cased."},
      {"toLower", "() -> string", sToLower, "ASCII letters lower-cased."},
      {"trim", "() -> string", sTrim, "Without leading and trailing whitespace."},
      {"toInt", "() -> int", sToInt, "Parses a decimal int; tgValueError on bad text."},
      {"toDouble", "() -> double", sToDouble, "Parses a double (\"2.5\", \"1e-3\", \"inf\"); tgValueError on bad text."},
      {"repeat", "(int) -> string", sRepeat, "The string repeated n times."},
      {"at", "(int) -> string", sAt, "The one-byte string at the position; tgBoundsError out of range."},
      {"toString", "() -> string", sToString, "The string itself."},
  });
}

}  // namespace tg
