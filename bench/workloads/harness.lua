-- The timing protocol of every Lua workload (bench/README.md, "How programs are timed"):
-- arg[2] ms of untimed warm-up (at least one run), then arg[3] timed runs, each printed as
-- time_ms=. Wall clock: bench/run builds bench/lua/monoclock.c (CLOCK_MONOTONIC, ms);
-- without it fall back to os.clock (CPU time) and say so, so the runner can flag the numbers.
local ok, now_ms = pcall(require, "monoclock")
if not ok then now_ms = function() return os.clock() * 1000.0 end; print("clock=cpu") end

local harness = {}

-- Runs kernel() as above and returns the last run's result.
function harness.run(kernel)
  local warm_ms = tonumber(arg[2] or "250")
  local w0 = now_ms()
  local r = kernel()
  while now_ms() - w0 < warm_ms do r = kernel() end
  for _ = 1, math.tointeger(tonumber(arg[3] or "1")) do
    r = nil  -- the last run's result is garbage before the clock starts
    local t0 = now_ms()
    r = kernel()
    local t1 = now_ms()
    print(string.format("time_ms=%.3f", t1 - t0))
  end
  return r
end

return harness
