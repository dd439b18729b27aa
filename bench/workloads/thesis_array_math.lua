-- thesis_array_math: the ch6_array_math listing in Lua: N = 5e6 elements,
-- y = sin(x) ^ 2.0 + x * 2.0 + 1.0 as one loop over tables (Lua has no array type).
local harness = require("harness")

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
local y = harness.run(function() return kernel(x, N) end)
print(string.format("result=%.17g", y[N // 2 + 1]))
