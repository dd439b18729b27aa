-- string_build: a string of n = 1e6 parts ("x" each), built the idiomatic Lua way:
-- parts in a table, then table.concat (s = s .. "x" is quadratic in Lua).
-- Wall clock: bench/run builds bench/lua/monoclock.c (CLOCK_MONOTONIC, ms); without it
-- fall back to os.clock (CPU time) and say so, so the runner can flag the numbers.
local ok, now_ms = pcall(require, "monoclock")
if not ok then now_ms = function() return os.clock() * 1000.0 end; print("clock=cpu") end

local function kernel(n)
  local parts = {}
  for i = 1, n do
    parts[i] = "x"
  end
  return table.concat(parts)
end

local n = math.tointeger(tonumber(arg[1] or "1000000"))
-- warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
-- at least once, so that tiered JITs reach their steady state first (as in the .tg and .py)
local warm_ms = tonumber(arg[2] or "250")
local w0 = now_ms()
local w = kernel(n)
while now_ms() - w0 < warm_ms do w = kernel(n) end
-- timed: argument 3 runs (default 1), each printed; the runner takes their median
local runs = math.tointeger(tonumber(arg[3] or "1"))
local s
for _ = 1, runs do
  s = nil  -- the last run's string is garbage before the clock starts
  local t0 = now_ms()
  s = kernel(n)
  local t1 = now_ms()
  print(string.format("time_ms=%.3f", t1 - t0))
end
print("result=" .. #s)
