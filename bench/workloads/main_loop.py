# main_loop: toplevel_loop's loop inside a function (fast locals). Timed as a whole process.
def main():
    s = 0
    for i in range(10000000):
        s = s + i * 3
    print(s)


main()
