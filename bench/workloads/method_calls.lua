-- method_calls: n = 1e6 method calls on an object (table with a metatable), s += p:add(i).
-- Wall clock: bench/run builds bench/lua/monoclock.c (CLOCK_MONOTONIC, ms); without it
-- fall back to os.clock (CPU time) and say so, so the runner can flag the numbers.
local ok, now_ms = pcall(require, "monoclock")
if not ok then now_ms = function() return os.clock() * 1000.0 end; print("clock=cpu") end

local P = {}
P.__index = P
function P.new(x) return setmetatable({ x = x }, P) end
function P:add(k) return self.x + k end

local function kernel(p, n)
  local s = 0
  for i = 0, n - 1 do
    s = s + p:add(i)
  end
  return s
end

local n = math.tointeger(tonumber(arg[1] or "1000000"))
local p = P.new(3)
-- warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
-- at least once, so that tiered JITs reach their steady state first (as in the .tg and .py)
local warm_ms = tonumber(arg[2] or "250")
local w0 = now_ms()
local r = kernel(p, n)
while now_ms() - w0 < warm_ms do r = kernel(p, n) end
-- timed: argument 3 runs (default 1), each printed; the runner takes their median
local runs = math.tointeger(tonumber(arg[3] or "1"))
for _ = 1, runs do
  local t0 = now_ms()
  r = kernel(p, n)
  local t1 = now_ms()
  print(string.format("time_ms=%.3f", t1 - t0))
end
print("result=" .. r)
