/* monoclock: a monotonic wall clock for the Lua 5.4 benchmark programs.
 *
 * Lua's standard library has only os.time (1 s resolution) and os.clock (CPU time),
 * so bench/run compiles this into bench/.build/monoclock.so and the .lua workloads do
 *   local now_ms = require("monoclock")   -- milliseconds, CLOCK_MONOTONIC, as a float
 * which reads the same clock as tgLang's utils/time (std::chrono::steady_clock) and
 * Python's time.perf_counter.
 *
 * The few Lua C API prototypes are declared here (Lua 5.4 ABI, lua_Number = double)
 * so that no -dev package is needed: Debian's lua5.4 executable exports the API
 * symbols, and the module is linked without -llua.
 */
#include <time.h>

typedef struct lua_State lua_State;
typedef int (*lua_CFunction)(lua_State *L);
extern void lua_pushnumber(lua_State *L, double n);
extern void lua_pushcclosure(lua_State *L, lua_CFunction fn, int n);

static int now_ms(lua_State *L) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  lua_pushnumber(L, (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6);
  return 1;
}

int luaopen_monoclock(lua_State *L) {
  lua_pushcclosure(L, now_ms, 0);
  return 1;
}
