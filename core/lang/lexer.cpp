#include "lang/lexer.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unordered_map>

namespace tg {

const char* tokName(Tok t) {
  switch (t) {
    case Tok::End: return "end of file";
    case Tok::Error: return "invalid token";
    case Tok::Ident: return "identifier";
    case Tok::Int: return "integer literal";
    case Tok::Double: return "double literal";
    case Tok::String: return "string literal";
#define TG_KW_NAME(name, text) case Tok::name: return "'" text "'";
      TG_KEYWORDS(TG_KW_NAME)
#undef TG_KW_NAME
    case Tok::LParen: return "'('";
    case Tok::RParen: return "')'";
    case Tok::LBracket: return "'['";
    case Tok::RBracket: return "']'";
    case Tok::LBrace: return "'{'";
    case Tok::RBrace: return "'}'";
    case Tok::Comma: return "','";
    case Tok::Semicolon: return "';'";
    case Tok::Colon: return "':'";
    case Tok::ColonColon: return "'::'";
    case Tok::Dot: return "'.'";
    case Tok::Arrow: return "'->'";
    case Tok::At: return "'@'";
    case Tok::Pipe: return "'|'";
    case Tok::Assign: return "'='";
    case Tok::Plus: return "'+'";
    case Tok::Minus: return "'-'";
    case Tok::Star: return "'*'";
    case Tok::Slash: return "'/'";
    case Tok::Percent: return "'%'";
    case Tok::StarStar: return "'**'";
    case Tok::Eq: return "'=='";
    case Tok::Ne: return "'!='";
    case Tok::Lt: return "'<'";
    case Tok::Le: return "'<='";
    case Tok::Gt: return "'>'";
    case Tok::Ge: return "'>='";
    case Tok::AndAnd: return "'&&'";
    case Tok::OrOr: return "'||'";
    case Tok::Bang: return "'!'";
  }
  return "token";
}

namespace {

const std::unordered_map<std::string_view, Tok>& keywords() {
  static const std::unordered_map<std::string_view, Tok> k = {
#define TG_KW_MAP(name, text) {text, Tok::name},
      TG_KEYWORDS(TG_KW_MAP)
#undef TG_KW_MAP
  };
  return k;
}

bool isIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isIdentChar(char c) { return isIdentStart(c) || isDigit(c); }

class Lexer {
 public:
  Lexer(std::string_view s, int32_t file) : s_(s), file_(file) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    for (;;) {
      skipSpaceAndComments(out);
      Token t;
      t.pos = here();
      if (i_ >= s_.size()) {
        t.kind = Tok::End;
        t.end = t.pos;
        out.push_back(t);
        return out;
      }
      scan(t);
      out.push_back(std::move(t));
    }
  }

 private:
  SrcPos here() const { return SrcPos{file_, line_, colAt(i_)}; }
  SrcPos prevPos() const { return SrcPos{file_, line_, colAt(i_) - 1}; }
  // 1-based column of byte idx of the current line, counted in characters (UTF-8 code
  // points: continuation bytes 10xxxxxx do not count), so "é" before a token moves it by
  // one column, as an editor shows it. Incremental: tokens are asked for left to right.
  int32_t colAt(size_t idx) const {
    if (colLine_ != lineStart_ || idx < colIdx_) {
      colLine_ = lineStart_;
      colIdx_ = lineStart_;
      colCount_ = 0;
    }
    for (; colIdx_ < idx && colIdx_ < s_.size(); ++colIdx_)
      if ((static_cast<unsigned char>(s_[colIdx_]) & 0xC0) != 0x80) ++colCount_;
    return colCount_ + 1;
  }
  char peek(size_t k = 0) const { return i_ + k < s_.size() ? s_[i_ + k] : '\0'; }
  void advance() {
    if (s_[i_] == '\n') {
      ++line_;
      lineStart_ = i_ + 1;
    }
    ++i_;
  }

  void skipSpaceAndComments(std::vector<Token>& out) {
    while (i_ < s_.size()) {
      char c = s_[i_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
        advance();
      } else if (c == '/' && peek(1) == '/') {
        while (i_ < s_.size() && s_[i_] != '\n') advance();
      } else if (c == '/' && peek(1) == '*') {
        SrcPos start = here();
        advance();
        advance();
        bool closed = false;
        while (i_ < s_.size()) {
          if (s_[i_] == '*' && peek(1) == '/') {
            advance();
            advance();
            closed = true;
            break;
          }
          advance();
        }
        if (!closed) {
          Token t;
          t.kind = Tok::Error;
          t.text = "unterminated comment";
          t.pos = start;
          t.end = start;
          out.push_back(t);
        }
      } else {
        return;
      }
    }
  }

  void scan(Token& t) {
    char c = s_[i_];
    if (isIdentStart(c)) {
      size_t b = i_;
      while (i_ < s_.size() && isIdentChar(s_[i_])) advance();
      std::string_view word = s_.substr(b, i_ - b);
      auto it = keywords().find(word);
      t.kind = it == keywords().end() ? Tok::Ident : it->second;
      t.text = std::string(word);
      t.end = prevPos();
      return;
    }
    if (isDigit(c) || (c == '.' && isDigit(peek(1)))) return scanNumber(t);
    if (c == '"') return scanString(t);
    auto one = [&](Tok k) {
      t.kind = k;
      advance();
      t.end = prevPos();
    };
    auto two = [&](Tok k) {
      t.kind = k;
      advance();
      advance();
      t.end = prevPos();
    };
    switch (c) {
      case '(': return one(Tok::LParen);
      case ')': return one(Tok::RParen);
      case '[': return one(Tok::LBracket);
      case ']': return one(Tok::RBracket);
      case '{': return one(Tok::LBrace);
      case '}': return one(Tok::RBrace);
      case ',': return one(Tok::Comma);
      case ';': return one(Tok::Semicolon);
      case ':': return peek(1) == ':' ? two(Tok::ColonColon) : one(Tok::Colon);
      case '.': return one(Tok::Dot);
      case '@': return one(Tok::At);
      case '+': return one(Tok::Plus);
      case '-': return peek(1) == '>' ? two(Tok::Arrow) : one(Tok::Minus);
      case '*': return peek(1) == '*' ? two(Tok::StarStar) : one(Tok::Star);
      case '/': return one(Tok::Slash);
      case '%': return one(Tok::Percent);
      case '=': return peek(1) == '=' ? two(Tok::Eq) : one(Tok::Assign);
      case '!': return peek(1) == '=' ? two(Tok::Ne) : one(Tok::Bang);
      case '<': return peek(1) == '=' ? two(Tok::Le) : one(Tok::Lt);
      case '>': return peek(1) == '=' ? two(Tok::Ge) : one(Tok::Gt);
      case '&':
        if (peek(1) == '&') return two(Tok::AndAnd);
        break;
      case '|': return peek(1) == '|' ? two(Tok::OrOr) : one(Tok::Pipe);
      default: break;
    }
    t.kind = Tok::Error;
    unsigned char uc = static_cast<unsigned char>(c);
    if (uc >= 0x20 && uc < 0x7f)
      t.text = std::string("unexpected character '") + c + "'";
    else
      t.text = "unexpected byte 0x" + std::string(1, "0123456789abcdef"[uc >> 4]) +
               std::string(1, "0123456789abcdef"[uc & 15]);
    advance();
    t.end = prevPos();
  }

  void scanNumber(Token& t) {
    size_t b = i_;
    bool isDouble = false;
    while (isDigit(peek())) advance();
    // "2.toString()" is an int and a method call; "2." and "2.5" are doubles.
    if (peek() == '.' && !isIdentStart(peek(1))) {
      isDouble = true;
      advance();
      while (isDigit(peek())) advance();
    }
    if ((peek() == 'e' || peek() == 'E') &&
        (isDigit(peek(1)) || ((peek(1) == '+' || peek(1) == '-') && isDigit(peek(2))))) {
      isDouble = true;
      advance();
      if (peek() == '+' || peek() == '-') advance();
      while (isDigit(peek())) advance();
    }
    std::string text(s_.substr(b, i_ - b));
    t.text = text;
    t.end = prevPos();
    if (isIdentStart(peek())) {
      t.kind = Tok::Error;
      t.text = "invalid number literal '" + text + peek() + "...'";
      while (isIdentChar(peek())) advance();
      t.end = prevPos();
      return;
    }
    if (isDouble) {
      t.kind = Tok::Double;
      t.dval = std::strtod(text.c_str(), nullptr);
    } else {
      errno = 0;
      unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
      if (errno == ERANGE || v > static_cast<unsigned long long>(INT64_MAX)) {
        t.kind = Tok::Error;
        t.text = "integer literal " + text + " does not fit in a 64-bit int";
        t.int64MinMagnitude = errno != ERANGE && v == static_cast<unsigned long long>(INT64_MAX) + 1;
        if (t.int64MinMagnitude) t.text += " (the smallest int is written -" + text + ")";
        return;
      }
      t.kind = Tok::Int;
      t.ival = static_cast<int64_t>(v);
    }
  }

  void scanString(Token& t) {
    advance();  // opening quote
    std::string value;
    for (;;) {
      if (i_ >= s_.size() || s_[i_] == '\n') {
        t.kind = Tok::Error;
        t.text = "unterminated string literal";
        t.end = prevPos();
        return;
      }
      char c = s_[i_];
      if (c == '"') {
        advance();
        break;
      }
      if (c == '\\') {
        advance();
        char e = peek();
        switch (e) {
          case 'n': value += '\n'; break;
          case 't': value += '\t'; break;
          case 'r': value += '\r'; break;
          case '0': value += '\0'; break;
          case '"': value += '"'; break;
          case '\\': value += '\\'; break;
          default:
            t.kind = Tok::Error;
            t.text = std::string("unknown escape sequence '\\") + e + "'";
            while (i_ < s_.size() && s_[i_] != '"' && s_[i_] != '\n') advance();
            if (peek() == '"') advance();
            t.end = prevPos();
            return;
        }
        advance();
        continue;
      }
      value += c;
      advance();
    }
    t.kind = Tok::String;
    t.text = std::move(value);
    t.end = prevPos();
  }

  std::string_view s_;
  int32_t file_;
  size_t i_ = 0;
  int32_t line_ = 1;
  size_t lineStart_ = 0;
  mutable size_t colLine_ = 0, colIdx_ = 0;  // colAt's cache: line start, byte reached
  mutable int32_t colCount_ = 0;             // characters in [colLine_, colIdx_)
};

}  // namespace

std::vector<Token> lex(std::string_view text, int32_t fileIndex) {
  return Lexer(text, fileIndex).run();
}

}  // namespace tg
