-- parfor_sum: a[i] = f(i) over n = 1e7 elements, then the sum. Lua has no threads:
-- this is the sequential loop (the baseline for the 1-thread tgVM time).
local harness = require("harness")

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
local r = harness.run(function() return kernel(a, n) end)
print(string.format("result=%.17g", r))
