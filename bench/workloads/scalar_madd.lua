-- scalar_madd: a scalar loop of n = 5e6 double multiply-adds over two arrays
-- (Lua tables with 1-based integer keys), acc = acc + a[i] * b[i].
-- Wall clock: bench/run builds bench/lua/monoclock.c (CLOCK_MONOTONIC, ms); without it
-- fall back to os.clock (CPU time) and say so, so the runner can flag the numbers.
local ok, now_ms = pcall(require, "monoclock")
if not ok then now_ms = function() return os.clock() * 1000.0 end; print("clock=cpu") end

local function kernel(a, b, n)
  local acc = 0.0
  for i = 1, n do
    acc = acc + a[i] * b[i]
  end
  return acc
end

local n = math.tointeger(tonumber(arg[1] or "5000000"))
local a, b = {}, {}
for i = 0, n - 1 do
  a[i + 1] = (i % 7) * 0.5
  b[i + 1] = (i % 5) * 0.25
end
-- warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
-- at least once, so that tiered JITs reach their steady state first (as in the .tg and .py)
local warm_ms = tonumber(arg[2] or "250")
local w0 = now_ms()
local r = kernel(a, b, n)
while now_ms() - w0 < warm_ms do r = kernel(a, b, n) end
-- timed: argument 3 runs (default 1), each printed; the runner takes their median
local runs = math.tointeger(tonumber(arg[3] or "1"))
for _ = 1, runs do
  local t0 = now_ms()
  r = kernel(a, b, n)
  local t1 = now_ms()
  print(string.format("time_ms=%.3f", t1 - t0))
end
print(string.format("result=%.17g", r))
