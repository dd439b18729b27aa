-- main_loop: toplevel_loop's loop inside a function. Timed as a whole process.
local function main()
  local s = 0
  for i = 0, 10000000 - 1 do
    s = s + i * 3
  end
  print(s)
end
main()
