-- table_insert: n = 1e6 inserts with int keys 0..n-1 into a fresh Lua table.
-- Wall clock: bench/run builds bench/lua/monoclock.c (CLOCK_MONOTONIC, ms); without it
-- fall back to os.clock (CPU time) and say so, so the runner can flag the numbers.
local ok, now_ms = pcall(require, "monoclock")
if not ok then now_ms = function() return os.clock() * 1000.0 end; print("clock=cpu") end

local function kernel(n)
  local t = {}
  for i = 0, n - 1 do
    t[i] = i
  end
  return t
end

local n = math.tointeger(tonumber(arg[1] or "1000000"))
-- warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
-- at least once, so that tiered JITs reach their steady state first (as in the .tg and .py)
local warm_ms = tonumber(arg[2] or "250")
local w0 = now_ms()
local w = kernel(n)
while now_ms() - w0 < warm_ms do w = kernel(n) end
w = nil
-- timed: argument 3 runs (default 1), each printed; the runner takes their median
local runs = math.tointeger(tonumber(arg[3] or "1"))
local t
for _ = 1, runs do
  t = nil  -- the last run's table is garbage before the clock starts
  local t0 = now_ms()
  t = kernel(n)
  local t1 = now_ms()
  print(string.format("time_ms=%.3f", t1 - t0))
end
local count = 0
for _ in pairs(t) do count = count + 1 end
print("result=" .. (count + t[n - 1]))
