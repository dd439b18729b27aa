-- toplevel_loop: the 1e7-iteration loop as a top-level chunk (a Lua script's top-level
-- variables are locals of the chunk). Timed as a whole process by the runner.
local s = 0
for i = 0, 10000000 - 1 do
  s = s + i * 3
end
print(s)
