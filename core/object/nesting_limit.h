// The nesting depth in force for printing a value and keying a cached function's
// argument: both recurse in C++, a frame per level, and raise tgRuntimeError "nesting too
// deep" past it. kMaxPrintDepth (object/format.h) unless a host on a smaller stack lowered
// it (the Studio's engine: wasm frames on V8's own ~1 MB stack overflowed near 9000).
// Process-wide; set it before running programs.
#pragma once
#include <cstddef>

namespace tg {

size_t maxPrintDepth();
void setMaxPrintDepth(size_t levels);

}  // namespace tg
