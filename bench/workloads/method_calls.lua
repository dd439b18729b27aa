-- method_calls: n = 1e6 method calls on an object (table with a metatable), s += p:add(i).
local harness = require("harness")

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
local r = harness.run(function() return kernel(p, n) end)
print("result=" .. r)
