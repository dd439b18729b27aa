# toplevel_loop: the 1e7-iteration loop as module-level code (module globals, as a
# Python script's top level has). Timed as a whole process by the runner.
s = 0
for i in range(10000000):
    s = s + i * 3
print(s)
