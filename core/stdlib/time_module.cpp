// Module "utils/time": monotonic clocks for timing code.
#include <chrono>

#include "stdlib/stdlib.h"

namespace tg {

namespace {

template <class Unit>
int64_t nowIn() {
  return std::chrono::duration_cast<Unit>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Value tNowMs(NativeContext&, Value*, int) { return Value::integer(nowIn<std::chrono::milliseconds>()); }
Value tNowUs(NativeContext&, Value*, int) { return Value::integer(nowIn<std::chrono::microseconds>()); }

}  // namespace

void registerTimeModule(Registry& r) {
  r.addModule("utils/time", "Monotonic clocks for measuring elapsed time.");
  r.add(NativeFunction{"utils/time", "", "nowMs", "() -> int",
                       "Milliseconds on a monotonic clock (differences are elapsed time).", tNowMs});
  r.add(NativeFunction{"utils/time", "", "nowUs", "() -> int",
                       "Microseconds on a monotonic clock (differences are elapsed time).", tNowUs});
}

}  // namespace tg
