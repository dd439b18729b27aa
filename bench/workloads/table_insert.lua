-- table_insert: n = 1e6 inserts with int keys 0..n-1 into a fresh Lua table.
local harness = require("harness")

local function kernel(n)
  local t = {}
  for i = 0, n - 1 do
    t[i] = i
  end
  return t
end

local n = math.tointeger(tonumber(arg[1] or "1000000"))
local t = harness.run(function() return kernel(n) end)
local count = 0
for _ in pairs(t) do count = count + 1 end
print("result=" .. (count + t[n - 1]))
