-- scalar_madd: a scalar loop of n = 5e6 double multiply-adds over two arrays
-- (Lua tables with 1-based integer keys), acc = acc + a[i] * b[i].
local harness = require("harness")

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
local r = harness.run(function() return kernel(a, b, n) end)
print(string.format("result=%.17g", r))
