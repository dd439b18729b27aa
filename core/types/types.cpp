#include "types/types.h"

#include <cctype>

namespace tg {

const char* elemName(ElemType e) {
  switch (e) {
    case ElemType::Double: return "double";
    case ElemType::Int: return "int";
    case ElemType::Bool: return "bool";
    default: return "?";
  }
}

bool Type::sameAs(const Type& o) const {
  if (kind != o.kind) return false;
  if (kind == TypeKind::Array) return elem == o.elem && rank == o.rank;
  if (kind == TypeKind::Special || kind == TypeKind::Native) return name == o.name;
  return true;
}

std::string typeToString(const Type& t) {
  switch (t.kind) {
    case TypeKind::Invalid: return "<invalid>";
    case TypeKind::Any: return "any";
    case TypeKind::None: return "none";
    case TypeKind::Int: return "int";
    case TypeKind::Double: return "double";
    case TypeKind::Bool: return "bool";
    case TypeKind::String: return "string";
    case TypeKind::Collection: return "collection";
    case TypeKind::Table: return "table";
    case TypeKind::Error: return "error";
    case TypeKind::Number: return "number";
    case TypeKind::Elem: return "elem";
    case TypeKind::Self: return "self";
    case TypeKind::Special:
    case TypeKind::Native: return t.name;
    case TypeKind::Array: {
      if (t.elem == ElemType::Unknown) return "array";
      std::string s = std::string("array<") + elemName(t.elem);
      if (!t.shape.empty()) {
        s += ",{";
        for (size_t i = 0; i < t.shape.size(); ++i) {
          if (i) s += ",";
          s += t.shape[i] < 0 ? "?" : std::to_string(t.shape[i]);
        }
        s += "}";
      } else if (t.rank >= 0) {
        s += "," + std::to_string(t.rank);
      }
      return s + ">";
    }
  }
  return "?";
}

namespace {

struct TypeReader {
  const std::string& s;
  const NativeTypeTest& isNative;
  size_t i = 0;
  void ws() { while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i; }
  bool eat(char c) {
    ws();
    if (i < s.size() && s[i] == c) { ++i; return true; }
    return false;
  }
  bool eat(const char* w) {
    ws();
    size_t n = std::char_traits<char>::length(w);
    if (s.compare(i, n, w) == 0) { i += n; return true; }
    return false;
  }
  std::string ident() {
    ws();
    size_t b = i;
    while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_' ||
                            (s[i] == ':' && i + 1 < s.size() && s[i + 1] == ':') ||
                            (s[i] == ':' && i > 0 && s[i - 1] == ':')))
      ++i;
    return s.substr(b, i - b);
  }
  bool type(Type& t) {
    std::string n = ident();
    if (n.empty()) return false;
    if (n == "int") t = Type::of(TypeKind::Int);
    else if (n == "double") t = Type::of(TypeKind::Double);
    else if (n == "bool") t = Type::of(TypeKind::Bool);
    else if (n == "string") t = Type::of(TypeKind::String);
    else if (n == "none") t = Type::of(TypeKind::None);
    else if (n == "any") t = Type::of(TypeKind::Any);
    else if (n == "number") t = Type::of(TypeKind::Number);
    else if (n == "elem") t = Type::of(TypeKind::Elem);
    else if (n == "self") t = Type::of(TypeKind::Self);
    else if (n == "collection") t = Type::of(TypeKind::Collection);
    else if (n == "table") t = Type::of(TypeKind::Table);
    else if (n == "error") t = Type::of(TypeKind::Error);
    else if (n == "array") {
      t = Type::array(ElemType::Unknown);
      if (eat('<')) {
        std::string e = ident();
        if (e == "double") t.elem = ElemType::Double;
        else if (e == "int") t.elem = ElemType::Int;
        else if (e == "bool") t.elem = ElemType::Bool;
        else return false;
        if (eat(',')) {
          if (eat('{')) {
            do {
              ws();
              if (eat('?')) { t.shape.push_back(-1); continue; }
              size_t b = i;
              while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
              if (b == i) return false;
              t.shape.push_back(std::stoll(s.substr(b, i - b)));
            } while (eat(','));
            if (!eat('}')) return false;
            t.rank = static_cast<int>(t.shape.size());
          } else {
            ws();
            size_t b = i;
            while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
            if (b == i) return false;
            t.rank = std::stoi(s.substr(b, i - b));
          }
        }
        if (!eat('>')) return false;
      }
    } else if (eat('<')) {  // a parametrised library type: fdmGrid<2>
      ws();
      size_t b = i;
      while (i < s.size() && i - b < 9 && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
      const std::string digits = s.substr(b, i - b);
      if (digits.empty() || !eat('>')) return false;
      t = Type::named(TypeKind::Native, n + "<" + digits + ">");
    } else if (isNative && isNative(n)) {
      t = Type::named(TypeKind::Native, n);
    } else {
      t = Type::named(TypeKind::Special, n);
    }
    return true;
  }
};

}  // namespace

bool parseTypeString(const std::string& s, Type& out, const NativeTypeTest& isNative) {
  TypeReader r{s, isNative};
  if (!r.type(out)) return false;
  r.ws();
  return r.i == s.size();
}

bool parseSignature(const std::string& s, Signature& out, const NativeTypeTest& isNative) {
  TypeReader r{s, isNative};
  out = Signature{};
  if (!r.eat('(')) return false;
  if (!r.eat(')')) {
    do {
      Type t;
      if (!r.type(t)) return false;
      if (r.eat("...")) {
        out.variadic = true;
        out.params.push_back(t);
        break;
      }
      out.params.push_back(t);
    } while (r.eat(','));
    if (!r.eat(')')) return false;
  }
  if (r.eat("->")) {
    if (!r.type(out.ret)) return false;
  } else {
    out.ret = Type::of(TypeKind::None);
  }
  r.ws();
  return r.i == s.size();
}


}  // namespace tg
