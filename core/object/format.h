// The printed form of every value (print, string concatenation, toString, the REPL).
#pragma once
#include <string>

#include "object/value.h"

namespace tg {

// Containers nested deeper than this cannot be printed (formatValue raises tgRuntimeError
// "nesting too deep to print"); cached-function keys use the same limit.
constexpr size_t kMaxPrintDepth = 10000;

// Shortest round-trip decimal; integral values print without ".0" (2.0 -> "2").
std::string formatDouble(double d);
// Top-level form: strings raw. Inside containers strings are quoted.
std::string formatValue(const Value& v);
std::string formatNested(const Value& v);

}  // namespace tg
