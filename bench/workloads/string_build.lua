-- string_build: a string of n = 1e6 parts ("x" each), built the idiomatic Lua way:
-- parts in a table, then table.concat (s = s .. "x" is quadratic in Lua).
local harness = require("harness")

local function kernel(n)
  local parts = {}
  for i = 1, n do
    parts[i] = "x"
  end
  return table.concat(parts)
end

local n = math.tointeger(tonumber(arg[1] or "1000000"))
local s = harness.run(function() return kernel(n) end)
print("result=" .. #s)
