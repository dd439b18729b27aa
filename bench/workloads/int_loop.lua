-- int_loop: nested integer loop summing n = 1e7 values (1000 x n/1000), s += i * j.
local harness = require("harness")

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
local r = harness.run(function() return kernel(outer, inner) end)
print("result=" .. r)
