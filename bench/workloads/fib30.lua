-- fib30: recursive fib(n), n = 30 by default (argument 1 overrides).
local harness = require("harness")

local function fib(n)
  if n < 2 then return n end
  return fib(n - 1) + fib(n - 2)
end

local n = math.tointeger(tonumber(arg[1] or "30"))
local r = harness.run(function() return fib(n) end)
print("result=" .. r)
