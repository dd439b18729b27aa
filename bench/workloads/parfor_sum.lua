-- parfor_sum: a[i] = f(i) over n = 1e7 elements, then the sum. Lua has no threads:
-- this is the sequential loop (the baseline for the 1-thread tgVM time).
-- Wall clock: bench/run builds bench/lua/monoclock.c (CLOCK_MONOTONIC, ms); without it
-- fall back to os.clock (CPU time) and say so, so the runner can flag the numbers.
local ok, now_ms = pcall(require, "monoclock")
if not ok then now_ms = function() return os.clock() * 1000.0 end; print("clock=cpu") end

local function f(i)
  return (i % 1000) * 0.5
end

local function kernel(a, n)
  for i = 0, n - 1 do
    a[i + 1] = f(i)
  end
  local s = 0.0
  for i = 1, n do s = s + a[i] end
  return s
end

local n = math.tointeger(tonumber(arg[1] or "10000000"))
local a = {}
for i = 1, n do a[i] = 0.0 end
-- warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
-- at least once, so that tiered JITs reach their steady state first (as in the .tg and .py)
local warm_ms = tonumber(arg[2] or "250")
local w0 = now_ms()
local r = kernel(a, n)
while now_ms() - w0 < warm_ms do r = kernel(a, n) end
-- timed: argument 3 runs (default 1), each printed; the runner takes their median
local runs = math.tointeger(tonumber(arg[3] or "1"))
for _ = 1, runs do
  local t0 = now_ms()
  r = kernel(a, n)
  local t1 = now_ms()
  print(string.format("time_ms=%.3f", t1 - t0))
end
print(string.format("result=%.17g", r))
