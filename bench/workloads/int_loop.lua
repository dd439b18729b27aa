-- int_loop: nested integer loop summing n = 1e7 values (1000 x n/1000), s += i * j.
-- Wall clock: bench/run builds bench/lua/monoclock.c (CLOCK_MONOTONIC, ms); without it
-- fall back to os.clock (CPU time) and say so, so the runner can flag the numbers.
local ok, now_ms = pcall(require, "monoclock")
if not ok then now_ms = function() return os.clock() * 1000.0 end; print("clock=cpu") end

local function kernel(outer, inner)
  local s = 0
  for i = 0, outer - 1 do
    for j = 0, inner - 1 do
      s = s + i * j
    end
  end
  return s
end

local n = math.tointeger(tonumber(arg[1] or "10000000"))
local outer = 1000
local inner = n // outer
-- warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
-- at least once, so that tiered JITs reach their steady state first (as in the .tg and .py)
local warm_ms = tonumber(arg[2] or "250")
local w0 = now_ms()
local r = kernel(outer, inner)
while now_ms() - w0 < warm_ms do r = kernel(outer, inner) end
-- timed: argument 3 runs (default 1), each printed; the runner takes their median
local runs = math.tointeger(tonumber(arg[3] or "1"))
for _ = 1, runs do
  local t0 = now_ms()
  r = kernel(outer, inner)
  local t1 = now_ms()
  print(string.format("time_ms=%.3f", t1 - t0))
end
print("result=" .. r)
