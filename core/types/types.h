// Static types of tgLang (Table 6) as the checker sees them.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tg {

enum class TypeKind : uint8_t {
  Invalid,     // poison after an error: never reported twice
  Any,         // statically unknown (collection/table elements): runtime-checked
  None,
  Int,
  Double,
  Bool,
  String,
  Array,
  Collection,
  Table,
  Error,
  Special,     // user record; name holds the qualified name
  Native,      // library type: plot, ifile, surfaceMesh, ...; name holds it
  // pseudo-types of native signatures only
  Number,      // parameter: int or double, passed as is
  Elem,        // return: the receiver array's element type
  Self,        // return: the receiver's type
};

enum class ElemType : uint8_t { Unknown, Double, Int, Bool };

struct Type {
  TypeKind kind = TypeKind::Invalid;
  ElemType elem = ElemType::Unknown;  // arrays
  int rank = -1;                      // arrays: -1 unknown
  std::vector<int64_t> shape;         // arrays: empty if unknown; -1 for an unknown extent
  std::string name;                   // specials and native types

  static Type of(TypeKind k) { Type t; t.kind = k; return t; }
  static Type array(ElemType e, int rank = -1) { Type t; t.kind = TypeKind::Array; t.elem = e; t.rank = rank; return t; }
  static Type named(TypeKind k, std::string n) { Type t; t.kind = k; t.name = std::move(n); return t; }

  bool is(TypeKind k) const { return kind == k; }
  bool isNumeric() const { return kind == TypeKind::Int || kind == TypeKind::Double; }
  bool isScalar() const {
    return kind == TypeKind::Int || kind == TypeKind::Double || kind == TypeKind::Bool;
  }
  bool isReference() const { return !isScalar() && kind != TypeKind::None; }
  bool sameAs(const Type& o) const;  // identical static type (arrays: same elem and rank)
};

std::string typeToString(const Type& t);   // user-facing: "array<double,{3}>"
// Whether a bare type name is a library type (answered by the registry the caller links
// against); names it rejects are user specials. `name<N>` is always a library type.
using NativeTypeTest = std::function<bool(const std::string& family)>;

// Type descriptors in bytecode are typeToString() forms; this parses them back and is
// also how native signatures ("(double, array) -> array<int,1>") are read.
bool parseTypeString(const std::string& s, Type& out, const NativeTypeTest& isNative = {});
struct Signature {
  std::vector<Type> params;
  bool variadic = false;  // trailing `any...`
  Type ret;
};
bool parseSignature(const std::string& s, Signature& out, const NativeTypeTest& isNative = {});

const char* elemName(ElemType e);

}  // namespace tg
