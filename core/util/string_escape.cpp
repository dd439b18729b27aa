#include "util/string_escape.h"

#include <cstdio>

namespace tg {

void appendQuoted(std::string& out, std::string_view s, QuoteStyle style, size_t maxChars) {
  const bool json = style == QuoteStyle::Json;
  out += '"';
  size_t n = 0;
  for (unsigned char c : s) {
    if (n++ == maxChars) {
      out += "...";
      break;
    }
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || (c == 0x7f && !json)) {
          char hex[8];
          if (json) std::snprintf(hex, sizeof hex, "\\u%04x", c);
          else if (c == 0) std::snprintf(hex, sizeof hex, "\\0");
          else std::snprintf(hex, sizeof hex, "\\x%02x", c);
          out += hex;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}

}  // namespace tg
