// Deep structural equality of runtime values: the generic `==` on runtime-typed values and
// the basis of collection.contains/indexOf and testing::assertEqual.
#pragma once
#include <string>

#include "object/value.h"

namespace tg {

// int and double compare by value (1 == 1.0); bools only with bools; strings by content;
// arrays by shape and elements; collections elementwise; tables by their key -> value sets
// (order ignored); specials by type name and fields; errors by category and message;
// native objects by identity. none == none. NaN is unequal to everything (as IEEE).
// Iterative (no depth limit a program can reach); a container nested more than a million
// levels (in practice, one that contains itself) raises tgRuntimeError.
bool valuesEqual(const Value& a, const Value& b);

// Appends an encoding of v's type and contents (deep) to key: the memo key of `cached`
// functions. Two values get the same key only when no program can tell them apart by
// reading them (same types all the way down, same bits, same order), so a cache hit
// returns what the call would compute. Native objects (files, meshes) are keyed by
// identity. Nesting beyond kMaxPrintDepth raises tgRuntimeError.
void appendValueKey(std::string& key, const Value& v);

}  // namespace tg
