// Deep structural equality of runtime values: the generic `==` on runtime-typed values and
// the basis of collection.contains/indexOf and testing::assertEqual.
#pragma once
#include "object/value.h"

namespace tg {

// int and double compare by value (1 == 1.0); bools only with bools; strings by content;
// arrays by shape and elements; collections elementwise; tables by their key -> value sets
// (order ignored); specials by type name and fields; errors by category and message;
// native objects by identity. none == none. NaN is unequal to everything (as IEEE).
bool valuesEqual(const Value& a, const Value& b);

}  // namespace tg
