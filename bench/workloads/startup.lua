-- startup: the whole process for a one-line script (timed by the runner from outside).
print(1)
