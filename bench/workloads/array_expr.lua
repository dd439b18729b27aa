-- array_expr: (a * b).sum() over n = 5e6 doubles. Lua has no array type or array
-- expressions; the idiomatic Lua form is the fused loop over tables, the same code
-- as scalar_madd (reported for reference: the target for this workload is NumPy).
local harness = require("harness")

local function kernel(a, b, n)
  local s = 0.0
  for i = 1, n do s = s + a[i] * b[i] end
  return s
end

local n = math.tointeger(tonumber(arg[1] or "5000000"))
local a, b = {}, {}
for i = 0, n - 1 do
  a[i + 1] = (i % 7) * 0.5
  b[i + 1] = (i % 5) * 0.25
end
local r = harness.run(function() return kernel(a, b, n) end)
print(string.format("result=%.17g", r))
