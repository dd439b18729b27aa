-- Probe: plain concatenation s = s .. "x" for n parts (lua5.4 string_concat.lua N).
local n = math.tointeger(tonumber(arg[1] or "10000"))
local t0 = os.clock()
local s = ""
for i = 1, n do s = s .. "x" end
print("result=" .. #s)
print(string.format("cpu_ms=%.3f", (os.clock() - t0) * 1e3))
