-- thesis_array_math: the ch6_array_math listing in Lua: N = 5e6 elements,
-- y = sin(x) ^ 2.0 + x * 2.0 + 1.0 as one loop over tables (Lua has no array type).
-- Wall clock: bench/run builds bench/lua/monoclock.c (CLOCK_MONOTONIC, ms); without it
-- fall back to os.clock (CPU time) and say so, so the runner can flag the numbers.
local ok, now_ms = pcall(require, "monoclock")
if not ok then now_ms = function() return os.clock() * 1000.0 end; print("clock=cpu") end

local sin = math.sin

local function kernel(x, n)
  local y = {}
  for i = 1, n do
    local xi = x[i]
    y[i] = sin(xi) ^ 2.0 + xi * 2.0 + 1.0
  end
  return y
end

local N = math.tointeger(tonumber(arg[1] or "5000000"))
local dx = 1e-6
local stop = (N - 1) * dx
local step = stop / (N - 1)
local x = {}
for i = 0, N - 1 do x[i + 1] = i * step end   -- linspace(0, stop, N)
x[N] = stop
-- warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
-- at least once, so that tiered JITs reach their steady state first (as in the .tg and .py)
local warm_ms = tonumber(arg[2] or "250")
local w0 = now_ms()
local w = kernel(x, N)
while now_ms() - w0 < warm_ms do w = kernel(x, N) end
w = nil
-- timed: argument 3 runs (default 1), each printed; the runner takes their median
local runs = math.tointeger(tonumber(arg[3] or "1"))
local y
for _ = 1, runs do
  y = nil  -- the last run's table is garbage before the clock starts
  local t0 = now_ms()
  y = kernel(x, N)
  local t1 = now_ms()
  print(string.format("time_ms=%.3f", t1 - t0))
end
print(string.format("result=%.17g", y[N // 2 + 1]))
