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
local w = kernel(n)                     -- warm-up (untimed)
local t0 = now_ms()
local s = kernel(n)
local t1 = now_ms()
print("result=" .. #s)
print(string.format("time_ms=%.3f", t1 - t0))
