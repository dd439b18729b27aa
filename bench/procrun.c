/* procrun: runs a command as one whole process and reports its wall time and peak RSS.
 *   procrun CMD [ARGS...]
 * The command's stdout and stderr pass through; after it exits, procrun appends one line
 *   procrun wall_ms=<float> cpu_ms=<float> maxrss_kb=<int> status=<exit code>
 * (cpu_ms: the command's user + system time, which other jobs on a busy machine inflate
 * less than its wall time)
 * to stderr and exits with the command's exit code. bench/runner.py times the whole-process
 * workloads through it: measured from Python, each child's ru_maxrss would start at the
 * Python runner's own 15 MB (Linux keeps the pre-exec high-water mark), and Python's
 * fork/exec would add its cost to every time. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: procrun CMD [ARGS...]\n");
    return 2;
  }
  double t0 = now_ms();
  pid_t pid = fork();
  if (pid < 0) {
    perror("procrun: fork");
    return 2;
  }
  if (pid == 0) {
    execvp(argv[1], argv + 1);
    perror("procrun: exec");
    _exit(127);
  }
  int status = 0;
  struct rusage ru;
  if (wait4(pid, &status, 0, &ru) < 0) {
    perror("procrun: wait4");
    return 2;
  }
  double wall = now_ms() - t0;
  int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  double cpu = (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
               (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
  fprintf(stderr, "procrun wall_ms=%.3f cpu_ms=%.3f maxrss_kb=%ld status=%d\n", wall, cpu,
          ru.ru_maxrss, code);
  return code;
}
