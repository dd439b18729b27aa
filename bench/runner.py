#!/usr/bin/env python3
"""tgLang benchmark runner (Python 3 standard library only).

For every workload in bench/workloads/ it runs the tgLang program on the native tgVM,
the Lua 5.4 program and the Python program (plain Python for scalar workloads, NumPy
for array workloads), plus the same .tg on the wasm build under Node, R times each,
interleaved. Every program times its own kernel after an untimed warm-up (the kernel
repeated for --warmup-ms, 250 by default, and --wasm-warmup-ms, 1500, for the wasm runs;
at least once), then times --timed-runs more runs and prints

    time_ms=<float>      (one line per timed run)
    result=<checksum>

so interpreter start-up, compilation and set-up are excluded. The runner checks that
all implementations (and all repetitions) print the same checksum, takes the median of
each process's timed runs as the process's time, runs --procs processes of every native
implementation per repetition (interleaved) and takes the fastest of them as the
repetition's sample, then the median of the samples, and prints a table. `--write` also stores it in bench/RESULTS.md. `--baseline PATH` also runs every
.tg workload with a second native tglang (an older build, say), each repetition next to
the main binary's, and adds "baseline ms" and "tgVM/baseline" columns (ratios above
1.03 marked '!').

Usually started through bench/run, which installs Lua/NumPy, builds what is missing and
compiles the Lua wall-clock helper; see bench/README.md.
"""

from __future__ import annotations

import argparse
import datetime
import hashlib
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass

BENCH = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(BENCH)
WORKLOADS_DIR = os.path.join(BENCH, "workloads")


@dataclass
class Workload:
    name: str
    # "scalar": target is Lua 5.4; "array": target is NumPy; "parfor": a VM loop run in
    # parallel, so Lua 5.4's sequential loop is the target (the issue's own target for it
    # is the speed-up) and NumPy's vectorised version is shown for reference
    kind: str
    size: int
    quick_size: int
    what: str
    threads: tuple = (None,)  # tgVM thread counts to time (None: CLI default)
    # "kernel": a geometry kernel (argument 4: the inputs' directory, bench/data), target
    #   Open3D (<name>.py imports open3d), no Lua.
    # "thesis": a thesis listing from ../shared/seed/listings, unchanged, run as a whole
    #   process (`tglang run LISTING args`) in a scratch directory; for fragments,
    #   bench/thesis/<listing>.prelude.tg / .epilogue.tg make the program around it. The
    #   target is 10x the thesis's Table 8 time (thesis_ms); one more run with
    #   --profile-natives splits the time between the VM and the kernels.
    listing: str = ""
    args: tuple = ()      # "{data}" stands for the inputs' directory
    reference: str = "Open3D"  # what a "kernel" row's <name>.py runs
    max_procs: int = 0         # at most this many processes per repetition (0: --procs)
    thesis_ms: float = 0.0
    # "process" workloads are timed from outside as whole processes (start-up, compile,
    # run, exit: what `time tglang run x.tg` shows); `size` is then the number of process
    # runs per repetition, whose median wall time is the repetition's sample


WORKLOADS = [
    Workload("fib30", "scalar", 30, 25, "recursive fib(30)"),
    Workload("int_loop", "scalar", 10_000_000, 1_000_000, "nested int loop, 1e7 adds"),
    Workload("scalar_madd", "scalar", 5_000_000, 500_000, "5e6 scalar a[i]*b[i] madds"),
    # array workloads also at 1 thread: the CLI splits element-wise maps over the cores,
    # the wasm build has no threads, so that row compares the two at equal thread counts
    Workload("array_expr", "array", 5_000_000, 500_000, "(a * b).sum(), 5e6", threads=(None, 1)),
    Workload("table_insert", "scalar", 1_000_000, 100_000, "1e6 int-key inserts"),
    Workload("string_build", "scalar", 1_000_000, 100_000, "1e6-part string (join)"),
    Workload("method_calls", "scalar", 1_000_000, 100_000, "1e6 method calls"),
    Workload("thesis_array_math", "array", 5_000_000, 500_000, "ch6_array_math, 5e6",
             threads=(None, 1)),
    Workload("parfor_sum", "parfor", 10_000_000, 1_000_000, "parfor a[i]=f(i), sum, 1e7",
             threads=(1, 2)),
    Workload("startup", "process", 20, 5, "whole process: print(1)"),
    Workload("toplevel_loop", "process", 3, 1, "whole process: 1e7-step int loop at top level"),
    Workload("main_loop", "process", 3, 1, "whole process: the same loop in func main"),
    # geometry kernels against Open3D 0.16, one thread each (the runner sets OMP_NUM_THREADS=1)
    Workload("voxel_1m", "kernel", 0, 0, "voxelDownsample(0.01), 1M points"),
    Workload("knn_1m", "kernel", 0, 0, "kD-tree + 16 nearest of each, 1M points"),
    Workload("normals_1m", "kernel", 0, 0, "PCA normals, k = 16, 1M points (unoriented)"),
    Workload("normals_oriented_100k", "kernel", 0, 0, "PCA normals + MST orientation, 100k points"),
    Workload("poisson_disk", "kernel", 0, 0, "Poisson-disk sampling, 200k-triangle torus, 32k points"),
    Workload("taubin", "kernel", 0, 0, "10 Taubin steps, 200k-triangle torus"),
    Workload("stl_load_1m", "kernel", 0, 0, "load a 1M-triangle binary STL"),
    # thesis Table 8 (tgVM on an i7-10850H): the listings themselves, whole processes
    Workload("thesis_hole_detection", "thesis", 5, 1, "appA_hole_detection, 126k-triangle plate, 96 holes' rims",
             listing="appA_hole_detection.tg", args=("{data}/plate.stl",), thesis_ms=737.0),
    Workload("thesis_polar_web", "thesis", 5, 1, "ch6_polar_web_restored",
             listing="ch6_polar_web_restored.tg", thesis_ms=40.0),
    Workload("thesis_voxel_downsampling", "thesis", 5, 1, "ch6_voxel_downsampling's functions, 100k points",
             listing="ch6_voxel_downsampling.tg", thesis_ms=2300.0),
    # grids (thesis Table 8; the two workloads the thesis does not print are our examples)
    Workload("thesis_mean_camber", "thesis", 5, 1, "ch5_mean_camber (as printed: 256 x 256; Table 8 says 128 x 128)",
             listing="ch5_mean_camber.tg", thesis_ms=210.0),
    Workload("thesis_line_grid_heat", "thesis", 5, 1, "examples/line_grid_heat: 4096 cells, 2000 steps",
             listing="examples/line_grid_heat.tg", thesis_ms=739.0),
    Workload("thesis_cube_grid_sphere", "thesis", 5, 1, "examples/cube_grid_sphere: octree refined 4x at a sphere, 114k cells",
             listing="examples/cube_grid_sphere.tg", thesis_ms=150.0),
    Workload("fmm_1m", "kernel", 0, 0, "signed distance by fast marching, 1000 x 1000 nodes (SciPy: exact EDT of the mask)",
             reference="SciPy"),
    # (its warm-up factorises: ~16 s here, SciPy's ~55 s, so one process per repetition)
    Workload("heat_1m", "kernel", 0, 0, "signed distance by the heat method, 1000 x 1000 nodes, factorisations reused (SciPy: SuperLU)",
             reference="SciPy", max_procs=1),
]
KERNEL_KINDS = ("kernel", "thesis")  # rows with geometry inputs (bench/data/make_inputs.py)
LISTINGS_DIR = os.path.join(os.path.dirname(ROOT), "shared", "seed", "listings")
THESIS_SPEEDUP = 10.0  # the goal: the thesis's scripts at least 10x faster

STARTUP_TARGET_MS = 5.0       # the goal for `tglang run` of print(1)
STARTUP_TARGET_RSS_KB = 5 * 1024
TOPLEVEL_TARGET = 1.10        # top-level code within 10% of the same code in func main

BASELINE_TOLERANCE = 1.03  # tgVM/baseline above this is marked '!' (more than 3% slower)

REL_TOL = 1e-12  # checksums that are floats may differ in the last digit (libm sin)


class BenchError(Exception):
    pass


# ---------------------------------------------------------------- running programs

def parse_output(text: str) -> dict:
    """result=, clock= (last one wins) and every time_ms= line (one per timed run)."""
    out = {"time_ms": []}
    for line in text.splitlines():
        for key in ("result", "time_ms", "clock"):
            if line.startswith(key + "="):
                value = line[len(key) + 1:].strip()
                if key == "time_ms":
                    out[key].append(value)
                else:
                    out[key] = value
    return out


SPENT = {}  # implementation -> wall seconds spent running its processes
CPU_SHARE = {}  # implementation -> [process CPU time / process wall time] per run


def children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_program(cmd: list, env: dict, timeout: float, key: str = "?", cwd: str = WORKLOADS_DIR) -> dict:
    t0 = time.monotonic()
    c0 = children_cpu()
    try:
        p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True,
                           text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise BenchError(f"timed out after {timeout:.0f} s: {' '.join(cmd)}")
    finally:
        wall = time.monotonic() - t0
        SPENT[key] = SPENT.get(key, 0.0) + wall
    if wall > 0:
        CPU_SHARE.setdefault(key, []).append((children_cpu() - c0) / wall)
    if p.returncode != 0:
        raise BenchError(f"exit code {p.returncode}: {' '.join(cmd)}\n"
                         f"--- stdout\n{p.stdout[-2000:]}--- stderr\n{p.stderr[-2000:]}")
    out = parse_output(p.stdout)
    if "result" not in out or not out["time_ms"]:
        raise BenchError(f"no result=/time_ms= line: {' '.join(cmd)}\n"
                         f"--- stdout\n{p.stdout[-2000:]}--- stderr\n{p.stderr[-2000:]}")
    try:
        runs = [float(v) for v in out["time_ms"]]
    except ValueError:
        raise BenchError(f"bad time_ms= line in {out['time_ms']!r}: {' '.join(cmd)}")
    out["ms"] = statistics.median(runs)  # the process's sample: the median of its timed runs
    return out


RSS_KB = {}  # (workload, implementation) -> [peak RSS of each process, KB]
CPU_MS = {}  # (workload, implementation) -> [user + system ms of each process]


def run_process(cmd: list, env: dict, runs: int, timeout: float, key: str, wname: str,
                procrun: str, cwd: str = WORKLOADS_DIR) -> dict:
    """A "process" workload: `runs` whole-process runs, each timed from outside by the
    procrun helper (bench/procrun.c: fork to exit, and the child's own peak RSS); the
    sample is their median wall time. result= is the whole stdout."""
    times, out_text = [], None
    for _ in range(runs):
        t0 = time.monotonic()
        try:
            p = subprocess.run([procrun, *cmd], cwd=cwd, env=env, capture_output=True,
                               text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise BenchError(f"timed out after {timeout:.0f} s: {' '.join(cmd)}")
        finally:
            SPENT[key] = SPENT.get(key, 0.0) + (time.monotonic() - t0)
        report = p.stderr.rstrip().splitlines()[-1:] or [""]
        fields = dict(f.split("=", 1) for f in report[0].split()[1:] if "=" in f)
        if p.returncode != 0 or not report[0].startswith("procrun ") or "wall_ms" not in fields:
            raise BenchError(f"exit code {p.returncode}: {' '.join(cmd)}\n"
                             f"--- stdout\n{p.stdout[-2000:]}--- stderr\n{p.stderr[-2000:]}")
        RSS_KB.setdefault((wname, key), []).append(int(fields["maxrss_kb"]))
        CPU_MS.setdefault((wname, key), []).append(float(fields.get("cpu_ms", "nan")))
        if float(fields["wall_ms"]) > 0:
            CPU_SHARE.setdefault(key, []).append(float(fields.get("cpu_ms", "0")) / float(fields["wall_ms"]))
        times.append(float(fields["wall_ms"]))
        out_text = p.stdout.strip()
    return {"result": out_text, "ms": statistics.median(times), "time_ms": times}


OTHER_RESULTS = {}  # kernel workload -> Open3D's result= (not compared: another algorithm)
PROFILES = {}  # thesis workload -> (run ms, natives ms, VM ms, [(native, calls, ms)])


def profile_split(cmd: list, env: dict, timeout: float, cwd: str):
    """One more run with --profile-natives: where the listing's time goes."""
    prof = cmd[:2] + ["--profile-natives"] + cmd[2:]
    p = subprocess.run(prof, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    run = natives = vm = None
    top = []
    for line in p.stderr.splitlines():
        f = line.split()
        if line.startswith("profile: run"):
            run, natives, vm = float(f[2]), float(f[6]), float(f[f.index("VM") + 1])
        elif run is not None and len(f) == 4 and f[0] != "native":
            top.append((f[0], int(f[1]), float(f[2])))
    return (run, natives, vm, top[:4]) if run is not None else None


def same_checksum(a: str, b: str) -> bool:
    if a == b:
        return True
    try:
        return int(a) == int(b)
    except ValueError:
        pass
    try:
        x, y = float(a), float(b)
    except ValueError:
        return False
    if x == y:
        return True
    return abs(x - y) <= REL_TOL * max(abs(x), abs(y))


# ---------------------------------------------------------------- implementations

class Impls:
    """Command lines for each implementation. The tglang binaries are copied to a
    private directory first, so a concurrent rebuild of build/ cannot change or remove
    them halfway through a run."""

    def __init__(self, args):
        self.tmp = tempfile.mkdtemp(prefix="tgbench-")
        self.ident = {}  # snapshot -> "built HH:MM, sha256 ..." of the copy
        self.native = self._snapshot([args.native], "native")
        # a second native binary (--baseline), copied like the others
        self.baseline = self._snapshot([args.baseline], "baseline") if args.baseline else None
        self.wasm = None
        if not args.no_wasm:
            wasm_dir = os.path.dirname(args.wasm)
            self.wasm = self._snapshot([args.wasm, os.path.join(wasm_dir, "tglang.wasm")],
                                       "wasm")
        self.lua = args.lua
        self.python = args.python
        self.data = args.data
        self.scratch = os.path.join(self.tmp, "scratch")  # the thesis rows' working directory
        os.makedirs(self.scratch)
        self.node = args.node
        # --quick is a smoke test: no time for steady states
        self.warmup_ms = 0 if args.quick else args.warmup_ms
        self.wasm_warmup_ms = 0 if args.quick else args.wasm_warmup_ms
        self.timed_runs = str(1 if args.quick else max(1, args.timed_runs))
        self.wasm_tf = not args.no_wasm_tf
        self.env = dict(os.environ)
        self.env.pop("TG_THREADS", None)
        if args.lua_cpath:
            self.env["LUA_CPATH"] = args.lua_cpath + ";;"
        # NumPy's element-wise kernels are single-threaded; keep BLAS from adding threads
        for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
            self.env[v] = "1"

    def _snapshot(self, files, sub):
        d = os.path.join(self.tmp, sub)
        os.makedirs(d)
        for f in files:
            if not os.path.exists(f):
                raise BenchError(f"missing {f} (build it with scripts/build.sh)")
            shutil.copy2(f, d)
        copy = os.path.join(d, os.path.basename(files[0]))
        # what was timed, as copied (copy2 keeps the mtime): build/ may be rebuilt later
        with open(copy, "rb") as fh:
            digest = hashlib.sha256(fh.read()).hexdigest()[:12]
        self.ident[sub] = f"built {mtime(copy)}, sha256 {digest}"
        return copy

    def cleanup(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def tg(self, w, n, threads, binary=None):
        t = [] if threads is None else ["--threads", str(threads)]
        return [binary or self.native, "run"] + t + [w.name + ".tg", str(n),
                                                     str(self.warmup_ms), self.timed_runs]

    def tg_wasm(self, w, n, node_flags=()):
        return self.node_wasm(node_flags) + ["run", w.name + ".tg", str(n),
                                             str(self.wasm_warmup_ms), self.timed_runs]

    def node_wasm(self, node_flags=()):
        """node [flags] build/wasm/tglang.js: --stack-size as the build's pre-js would set it
        (TG_NODE_STACK_KB, default 4000); given here, the pre-js does not re-run node,
        saving a start-up per run."""
        kb = os.environ.get("TG_NODE_STACK_KB", "4000")
        stack = [f"--stack-size={kb}"] if kb not in ("", "0") else []
        return [self.node, *stack, *node_flags, self.wasm]

    def kernel_cmds(self, w):
        """Geometry kernels: tgVM at one thread (as Open3D with OMP_NUM_THREADS=1 and the
        single-threaded wasm build), Open3D, wasm; argument 4 is the inputs' directory."""
        tail = ["0", str(self.warmup_ms), self.timed_runs, self.data]
        cmds = {("tg", None): [self.native, "run", "--threads", "1", w.name + ".tg"] + tail,
                ("py", None): [self.python, w.name + ".py"] + tail}
        if self.wasm:
            cmds[("wasm", None)] = self.node_wasm() + ["run", w.name + ".tg", "0",
                                                      str(self.wasm_warmup_ms), self.timed_runs, self.data]
        return cmds

    def thesis_program(self, w):
        """The listing as a runnable file: itself, or (a fragment) composed with
        bench/thesis/<name>.prelude.tg and .epilogue.tg in the scratch directory."""
        # a thesis listing, or (the workloads Table 8 names but the thesis does not print)
        # an example of ours
        listing = os.path.join(ROOT, w.listing) if w.listing.startswith("examples/") else os.path.join(LISTINGS_DIR, w.listing)
        stem = os.path.join(BENCH, "thesis", os.path.splitext(w.listing)[0])
        parts = [stem + ".prelude.tg", listing, stem + ".epilogue.tg"]
        if not any(os.path.exists(x) for x in (parts[0], parts[2])):
            return listing
        prog = os.path.join(self.scratch, w.listing)
        with open(prog, "w") as out:
            for part in parts:
                if os.path.exists(part):
                    with open(part) as f:
                        out.write(f.read().rstrip("\n") + "\n")
        return prog

    def thesis_cmds(self, w):
        prog = self.thesis_program(w)
        args = [a.replace("{data}", self.data) for a in w.args]
        cmds = {("tg", None): [self.native, "run", prog] + args}
        if self.wasm:
            cmds[("wasm", None)] = self.node_wasm() + ["run", prog] + args
        return cmds

    def process_cmds(self, w):
        """Whole-process workloads: the plain command a user would time."""
        cmds = {("tg", None): [self.native, "run", w.name + ".tg"]}
        if self.baseline:
            cmds[("base", None)] = [self.baseline, "run", w.name + ".tg"]
        cmds.update({("lua", None): [self.lua, w.name + ".lua"],
                     ("py", None): [self.python, w.name + ".py"]})
        if self.wasm:
            cmds[("wasm", None)] = self.node_wasm() + ["run", w.name + ".tg"]
        return cmds

    def lua_cmd(self, w, n):
        return [self.lua, w.name + ".lua", str(n), str(self.warmup_ms), self.timed_runs]

    def py_cmd(self, w, n):
        return [self.python, w.name + ".py", str(n), str(self.warmup_ms), self.timed_runs]


# ---------------------------------------------------------------- formatting

def fmt_ms(v):
    if v is None:
        return "—"
    if v >= 100:
        return f"{v:.0f}"
    if v >= 10:
        return f"{v:.1f}"
    return f"{v:.2f}"


def fmt_ratio(a, b):
    if a is None or b is None or b <= 0:
        return "—"
    return f"{a / b:.2f}"


def fmt_base_ratio(r):
    """tgVM/baseline with three decimals (the tolerance is 3%), '!' when above it."""
    if r is None:
        return "—"
    return f"{r:.3f}" + (" !" if r > BASELINE_TOLERANCE else "")


def base_ratio(m):
    """The row's tgVM/baseline: the median of the paired ratios (each tgVM process over the
    baseline process that ran right next to it, in the same round), else the ratio of the
    medians (whole-process rows, whose processes are not paired one to one)."""
    pairs = m.get("pairs") or []
    if pairs:
        return statistics.median(pairs)
    if m.get("tg") and m.get("base"):
        return m["tg"] / m["base"]
    return None


def target_cell(w, tg, lua, py, main_tg=None):
    if tg is None:
        return "—"
    if w.name == "startup":
        return f"≤ {STARTUP_TARGET_MS:.0f} ms: " + ("met" if tg <= STARTUP_TARGET_MS else f"{tg:.1f} ms")
    if w.name == "toplevel_loop":
        if not main_tg:
            return "—"
        r = tg / main_tg
        return f"≤ {TOPLEVEL_TARGET:.2f}x main_loop: " + ("met" if r <= TOPLEVEL_TARGET else "not met") + f" ({r:.2f}x)"
    if w.kind == "thesis":
        goal = w.thesis_ms / THESIS_SPEEDUP
        return (f"≤ {goal:.0f} ms (thesis {w.thesis_ms:.0f} ms / {THESIS_SPEEDUP:.0f}): "
                + ("met" if tg <= goal else "not met") + f" ({w.thesis_ms / tg:.1f}x the thesis)")
    if w.kind == "process":
        return "—"
    base, label = {"array": (py, "NumPy"), "kernel": (py, w.reference)}.get(w.kind, (lua, "Lua"))
    if base is None:
        return "—"
    r = tg / base
    if r <= 1.0:
        return f"≤ {label}: met"
    return f"≤ {label}: {r:.2f}x slower"


def machine_info():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    load = "unknown"
    try:
        with open("/proc/loadavg") as f:
            load = " ".join(f.read().split()[:3])
    except OSError:
        pass
    return {"nproc": os.cpu_count(), "cpu": cpu, "load": load,
            "date": datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z"),
            "kernel": platform.release()}


def tool_version(cmd):
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
        return (p.stdout or p.stderr).strip().splitlines()[0]
    except (OSError, subprocess.SubprocessError, IndexError):
        return "unknown"


def git_rev():
    try:
        rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, timeout=30).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--", "core"],
                               capture_output=True, text=True, timeout=30).stdout.strip()
        return rev + (" (core/ has uncommitted changes)" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


# ---------------------------------------------------------------- main

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reps", type=int, default=5, help="repetitions (default 5)")
    ap.add_argument("--warmup-ms", type=int, default=250,
                    help="untimed warm-up per program run, native tgVM, Lua and Python (default 250)")
    ap.add_argument("--wasm-warmup-ms", type=int, default=1500,
                    help="the same for the wasm runs: V8 needs about a second to finish optimising "
                         "the interpreter loop (default 1500)")
    ap.add_argument("--timed-runs", type=int, default=5,
                    help="timed kernel runs per process after the warm-up; the process's "
                         "time is their median (default 5)")
    ap.add_argument("--procs", type=int, default=3,
                    help="processes per repetition of each kernel row's native programs "
                         "(tgVM, baseline, Lua, Python; interleaved), the fastest process's "
                         "time being the repetition's sample: a process lands on a fast or a "
                         "slow phase of the machine as a whole, and a short kernel's timed "
                         "runs all fall in one (default 3; the wasm runs: 1)")
    ap.add_argument("--quick", action="store_true", help="1 repetition, sizes / 10")
    ap.add_argument("--write", action="store_true", help="write bench/RESULTS.md")
    ap.add_argument("--no-wasm", action="store_true", help="skip the wasm build")
    ap.add_argument("--wasm-reps", type=int, default=5,
                    help="repetitions of the wasm runs (default 5, at most --reps)")
    ap.add_argument("--no-wasm-tf", action="store_true",
                    help="skip the second wasm run under node --no-liftoff")
    ap.add_argument("--only", default="", help="comma-separated workload names")
    ap.add_argument("--native", default=os.path.join(ROOT, "build/native/tglang"))
    ap.add_argument("--baseline", default="", metavar="PATH",
                    help="a second native tglang (e.g. built from an older commit) that runs "
                         "every .tg workload too, each repetition next to the main binary's "
                         "(alternating which goes first); adds the columns 'baseline ms' and "
                         "'tgVM/baseline' (above 1.03 marked '!')")
    ap.add_argument("--baseline-label", default="", metavar="LABEL",
                    help="name of the baseline in the notes and RESULTS.md (default: its path)")
    ap.add_argument("--wasm", default=os.path.join(ROOT, "build/wasm/tglang.js"))
    ap.add_argument("--lua", default=shutil.which("lua5.4") or "lua5.4")
    ap.add_argument("--python", default="/usr/bin/python3",
                    help="Python with NumPy (default Debian's /usr/bin/python3)")
    ap.add_argument("--node", default=shutil.which("node") or "node")
    ap.add_argument("--lua-cpath", default=os.path.join(BENCH, ".build", "?.so"),
                    help="LUA_CPATH entry for the monoclock module")
    ap.add_argument("--timeout", type=float, default=180.0, help="seconds per program")
    ap.add_argument("--data", default=os.path.join(BENCH, ".build", "data"),
                    help="the geometry rows' inputs (written by bench/data/make_inputs.py when missing)")
    ap.add_argument("--procrun", default=os.path.join(BENCH, ".build", "procrun"),
                    help="the whole-process timer (bench/procrun.c, built by bench/run)")
    args = ap.parse_args()
    if args.baseline:
        args.baseline = os.path.abspath(args.baseline)
        args.baseline_label = args.baseline_label or args.baseline
    reps = 1 if args.quick else max(1, args.reps)
    procs = 1 if args.quick else max(1, args.procs)
    args.procs = procs
    wasm_reps = max(1, min(reps, args.wasm_reps))

    selected = WORKLOADS
    if args.only:
        names = [s.strip() for s in args.only.split(",") if s.strip()]
        unknown = set(names) - {w.name for w in WORKLOADS}
        if unknown:
            ap.error("unknown workload(s): " + ", ".join(sorted(unknown)))
        selected = [w for w in WORKLOADS if w.name in names]
    if any(w.kind in ("process", "thesis") for w in selected) and not os.access(args.procrun, os.X_OK):
        print(f"bench: {args.procrun} missing (bench/run builds it): whole-process rows skipped",
              file=sys.stderr)
        selected = [w for w in selected if w.kind not in ("process", "thesis")]

    if any(w.kind == "thesis" for w in selected) and not os.path.isdir(LISTINGS_DIR):
        print(f"bench: {LISTINGS_DIR} missing: the thesis rows are skipped", file=sys.stderr)
        selected = [w for w in selected if w.kind != "thesis"]
    if any(w.kind in KERNEL_KINDS for w in selected):
        # deterministic inputs, written once (a stamp keeps them while make_inputs.py is unchanged)
        subprocess.run([args.python, os.path.join(BENCH, "data", "make_inputs.py"), args.data], check=True)

    try:
        impls = Impls(args)
    except BenchError as e:
        print(f"bench: {e}", file=sys.stderr)
        return 2

    info = machine_info()
    info["rev"] = git_rev()  # when the binaries were copied (others may commit meanwhile)
    print(f"# tgLang benchmarks: {reps} rep(s) ({wasm_reps} for wasm) of "
          f"{procs} process(es) (fastest kept; 1 for wasm) of {impls.timed_runs} timed run(s) each"
          f"{' (quick sizes)' if args.quick else ''}, "
          f"{info['nproc']} cores, {info['cpu']}, load {info['load']}", flush=True)
    if impls.baseline:
        print(f"# baseline: {args.baseline_label} ({args.baseline}), run next to tgVM in "
              "every repetition", flush=True)
    started = time.monotonic()
    failures = []
    cpu_clock_lua = False
    rows = []  # (workload, threads, medians dict, samples dict)

    for w in selected:
        n = w.quick_size if args.quick else w.size
        # one entry per implementation key -> command
        cmds = {}
        cwd = WORKLOADS_DIR
        if w.kind == "process":
            cmds = impls.process_cmds(w)
        elif w.kind == "kernel":
            cmds = impls.kernel_cmds(w)
        elif w.kind == "thesis":
            cmds = impls.thesis_cmds(w)
            cwd = impls.scratch
        else:
            for t in w.threads:
                cmds[("tg", t)] = impls.tg(w, n, t)
                if impls.baseline:
                    cmds[("base", t)] = impls.tg(w, n, t, impls.baseline)
            cmds[("lua", None)] = impls.lua_cmd(w, n)
            cmds[("py", None)] = impls.py_cmd(w, n)
        if impls.wasm and w.kind not in ("process",) + KERNEL_KINDS:
            # the wasm build is single-threaded (TG_HAVE_THREADS=0): time it once
            cmds[("wasm", None)] = impls.tg_wasm(w, n)
            if impls.wasm_tf:
                cmds[("wasmtf", None)] = impls.tg_wasm(w, n, ["--no-liftoff"])
        samples = {k: [] for k in cmds}  # per repetition: the fastest of its processes
        pair_ratios = {}  # thread count -> [tgVM / baseline, per round]
        ref = None  # (checksum, key)
        bad = False
        base_bad = False  # the baseline failed: its cells stay empty, the rest goes on
        for rep in range(reps):
            order = list(cmds)
            if rep % 2 == 1:
                # the baseline goes first in odd repetitions, so a drift of the machine's
                # speed within a repetition favours neither binary
                for i, key in enumerate(order):
                    if key[0] == "tg" and ("base", key[1]) in cmds:
                        j = order.index(("base", key[1]))
                        order[i], order[j] = order[j], order[i]
            # kernel rows: `procs` rounds of every native program, interleaved; each
            # program's fastest process of the repetition is its sample (whole-process
            # rows run their own n processes and take the median: one round)
            whole = w.kind in ("process", "thesis")  # timed from outside, n processes
            rounds = 1 if whole else (min(procs, w.max_procs) if w.max_procs else procs)
            best = {}
            for rnd in range(rounds):
                this_round = {}
                for key in order:
                    cmd = cmds[key]
                    if key[0].startswith("wasm") and (rep >= wasm_reps or rnd > 0):
                        continue
                    if key[0] == "base" and base_bad:
                        continue
                    try:
                        label = key[0] if key[1] is None else f"{key[0]}@{key[1]}t"
                        if whole:
                            out = run_process(cmd, impls.env, n, args.timeout, label, w.name,
                                              args.procrun, cwd)
                        else:
                            out = run_program(cmd, impls.env, args.timeout, label, cwd)
                    except BenchError as e:
                        msg = f"{w.name} [{key[0]}]: {e}"
                        print(f"bench: FAILED {msg}", file=sys.stderr, flush=True)
                        failures.append(msg)
                        if key[0] == "base":
                            base_bad = True
                            continue
                        bad = True
                        break
                    if out.get("clock") == "cpu":
                        cpu_clock_lua = True
                    if w.kind == "kernel" and key[0] == "py":
                        # Open3D's own algorithm: its checksum is its own (RESULTS.md lists it)
                        OTHER_RESULTS[w.name] = out["result"]
                    elif ref is None:
                        ref = (out["result"], key)
                    elif not same_checksum(out["result"], ref[0]):
                        msg = (f"{w.name}: CHECKSUM MISMATCH: {key[0]} printed result="
                               f"{out['result']} but {ref[1][0]} printed result={ref[0]}")
                        print(f"bench: {msg}", file=sys.stderr, flush=True)
                        failures.append(msg)
                        if key[0] == "base":
                            # (the reference is always tgVM's: it runs first in repetition 0)
                            base_bad = True
                            continue
                        bad = True
                        break
                    best[key] = min(best.get(key, out["ms"]), out["ms"])
                    this_round[key] = out["ms"]
                if bad:
                    break
                # tgVM over the baseline process next to it: the pair shares the machine's
                # phase, which a slow phase lasting a whole repetition does not spoil
                for key, ms in this_round.items():
                    if key[0] == "tg" and ("base", key[1]) in this_round and not base_bad and w.kind != "process":
                        pair_ratios.setdefault(key[1], []).append(ms / this_round[("base", key[1])])
            if bad:
                break
            for key, ms in best.items():
                if not (key[0] == "base" and base_bad):
                    samples[key].append(ms)
        if base_bad:
            for k in samples:
                if k[0] == "base":
                    samples[k] = []
        med = {k: (statistics.median(v) if v and not bad else None)
               for k, v in samples.items()}
        for t in w.threads:
            rows.append((w, t, {"tg": med[("tg", t)], "lua": med.get(("lua", None)),
                                "py": med.get(("py", None)),
                                "base": med.get(("base", t)),
                                "pairs": [] if bad or base_bad else pair_ratios.get(t, []),
                                "wasm": med.get(("wasm", None)) if t in (None, 1) else None,
                                "wasmtf": med.get(("wasmtf", None)) if t in (None, 1) else None},
                         {k[0] + ("" if k[1] is None else f"@{k[1]}t"): v
                          for k, v in samples.items()
                          if (k[1] == t if k[0] in ("tg", "base") else t in (None, 1))}))
        if w.kind == "thesis" and not bad:
            PROFILES[w.name] = profile_split(cmds[("tg", None)], impls.env, args.timeout, cwd)
        status = "ok" if not bad else "FAILED"
        print(f"  {w.name}: {status} ({time.monotonic() - started:.0f} s so far)",
              file=sys.stderr, flush=True)

    elapsed = time.monotonic() - started
    info["load_end"] = machine_info()["load"]
    table = render_table(rows, bool(impls.baseline))
    notes = render_notes(rows, cpu_clock_lua, failures, args, impls)
    notes += (f"\nLoad average (1, 5, 15 min; {info['nproc']} cores): {info['load']} at the "
              f"start, {info['load_end']} at the end")
    print()
    print(table)
    print(notes)
    print(f"total bench time {elapsed:.0f} s (process wall time: "
          + ", ".join(f"{k} {v:.0f} s" for k, v in SPENT.items()) + ")")

    if args.write:
        write_results(table, notes, rows, info, reps, wasm_reps, args, elapsed, impls)
        print(f"wrote {os.path.relpath(os.path.join(BENCH, 'RESULTS.md'), os.getcwd())}")
    impls.cleanup()
    return 1 if failures else 0


def row_name(w, t):
    return w.name if t is None else f"{w.name} ({t} thread{'s' if t > 1 else ''})"


def render_table(rows, baseline=False):
    head = ["workload", "tgVM ms", "Lua ms", "Python ms", "tgVM/Lua", "tgVM/Python",
            "wasm ms", "wasm/native", "wasm-TF ms", "wasm-TF/native", "target"]
    if baseline:
        head[2:2] = ["baseline ms", "tgVM/baseline"]
    lines = ["| " + " | ".join(head) + " |",
             "|" + "|".join(["---"] + ["---:"] * (len(head) - 2) + ["---"]) + "|"]
    main_tg = next((m["tg"] for w, _, m, _ in rows if w.name == "main_loop"), None)
    for w, t, m, _ in rows:
        py_label = fmt_ms(m["py"]) + ({"array": " (NumPy)", "parfor": " (NumPy)", "kernel": f" ({w.reference})"}
                                      .get(w.kind, "") if m["py"] else "")
        cells = [row_name(w, t), fmt_ms(m["tg"]), fmt_ms(m["lua"]), py_label,
                 fmt_ratio(m["tg"], m["lua"]), fmt_ratio(m["tg"], m["py"]),
                 fmt_ms(m["wasm"]), fmt_ratio(m["wasm"], m["tg"]),
                 fmt_ms(m["wasmtf"]), fmt_ratio(m["wasmtf"], m["tg"]),
                 target_cell(w, m["tg"], m["lua"], m["py"], main_tg)]
        if baseline:
            cells[2:2] = [fmt_ms(m["base"]), fmt_base_ratio(base_ratio(m))]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def render_notes(rows, cpu_clock_lua, failures, args, impls):
    out = []
    if args.baseline:
        out.append(baseline_note(rows, args))
    par = {t: m["tg"] for w, t, m, _ in rows if w.name == "parfor_sum"}
    if par.get(1) and par.get(2):
        s = par[1] / par[2]
        out.append(f"parfor_sum speed-up 1 -> 2 threads: {s:.2f}x "
                   f"(target: near 2x on 2 cores)")
    procs = {w.name: m for w, _, m, _ in rows if w.kind == "process"}
    if procs:
        out.append("Whole-process rows (startup, toplevel_loop, main_loop) are wall times of "
                   "entire processes, timed from outside; the others time a kernel inside "
                   "the program")
    if "toplevel_loop" in procs and "main_loop" in procs:
        tl, ml = procs["toplevel_loop"], procs["main_loop"]
        out.append("top-level / func main (whole process): " + ", ".join(
            f"{k} {tl[k] / ml[k]:.2f}x" for k in ("tg", "base", "lua", "py", "wasm") if tl.get(k) and ml.get(k)))
    for wname in ("startup", "toplevel_loop", "main_loop"):
        rss = {k: statistics.median(v) for (n, k), v in RSS_KB.items() if n == wname and v}
        if rss:
            extra = ""
            if wname == "startup" and rss.get("tg"):
                extra = (f" (target <= {STARTUP_TARGET_RSS_KB // 1024} MB: "
                         + ("met" if rss["tg"] <= STARTUP_TARGET_RSS_KB else "not met") + ")")
            out.append(f"{wname} peak RSS (median, MB): "
                       + ", ".join(f"{k} {v / 1024:.1f}" for k, v in rss.items()) + extra)
        cpu = {k: statistics.median(v) for (n, k), v in CPU_MS.items() if n == wname and v}
        if cpu:
            out.append(f"{wname} CPU time (user + system, median ms; less sensitive to other "
                       "jobs than wall time): " + ", ".join(f"{k} {fmt_ms(v)}" for k, v in cpu.items()))
    for name, prof in PROFILES.items():
        if prof:
            run, natives, vm, top = prof
            out.append(f"{name}, split (one run with --profile-natives, {fmt_ms(run)} ms from the first "
                       f"statement to exit): natives {natives:.1f} ms ({100 * natives / run:.0f}%), "
                       f"VM {vm:.1f} ms ({100 * vm / run:.0f}%); largest natives: "
                       + ", ".join(f"{n} {ms:.1f} ms ({c} calls)" for n, c, ms in top))
    if OTHER_RESULTS:
        out.append("Reference rows' results (their own algorithms, not compared with tgLang's): "
                   + ", ".join(f"{k} {v}" for k, v in OTHER_RESULTS.items()))
    for key, label in (("wasm", "wasm/native"), ("wasmtf", "wasm-TF/native")):
        pairs = [(row_name(w, t), m[key] / m["tg"]) for w, t, m, _ in rows
                 if m[key] and m["tg"] and w.kind not in ("process", "thesis")]
        if pairs:
            over = [f"{name} {x:.2f}" for name, x in pairs if x > 1.5]
            out.append(f"{label}: median {statistics.median(x for _, x in pairs):.2f}x "
                       f"(target <= 1.5x; above it: {', '.join(over) if over else 'none'})")
    if not args.no_wasm:
        try:
            lag = os.path.getmtime(impls.native) - os.path.getmtime(
                os.path.join(os.path.dirname(impls.wasm), "tglang.wasm"))
        except OSError:
            lag = 0
        if lag > 600:
            out.append(f"WARNING: the wasm build is {lag / 60:.0f} min older than the native "
                       "one, so wasm/native may compare different sources (bench/run "
                       "--fresh-wasm builds the current tree for wasm)")
    if CPU_SHARE:
        out.append("CPU share (process CPU time / process wall time, median per "
                   "implementation; about 1.0 for a single-threaded program on an idle "
                   "machine, lower when other jobs compete for the cores): "
                   + ", ".join(f"{k} {statistics.median(v):.2f}"
                               for k, v in CPU_SHARE.items()))
    if cpu_clock_lua:
        out.append("WARNING: the Lua wall-clock module was not found; Lua times are "
                   "os.clock() CPU time (run bench/run, which builds it)")
    for f in failures:
        out.append("FAILED: " + f.splitlines()[0])
    return "\n".join(out)


def baseline_note(rows, args):
    """Which rows are more than 3% slower than the baseline, with the spread of the paired
    ratios (each tgVM process over the baseline process that ran right next to it), which
    shows how much of a difference the machine's noise covers."""
    pairs = [(row_name(w, t), base_ratio(m), m.get("pairs") or [], m, s) for w, t, m, s in rows
             if base_ratio(m) is not None]
    if not pairs:
        return f"baseline {args.baseline_label}: no rows timed"
    slower = []
    for name, r, pr, m, s in pairs:
        if r > BASELINE_TOLERANCE:
            if len(pr) > 1:
                q = statistics.quantiles(sorted(pr), n=4)
                rng = f" (paired {min(pr):.3f}-{max(pr):.3f}, quartiles {q[0]:.3f}-{q[2]:.3f})"
            else:
                rng = ""
            slower.append(f"{name} {r:.3f}{rng}")
    return (f"tgVM/baseline (baseline: {args.baseline_label}): the median over the row's rounds of "
            f"each tgVM process's time over the baseline process's next to it (whole-process "
            f"rows: the ratio of the medians); median {statistics.median(r for _, r, _, _, _ in pairs):.3f} over "
            f"{len(pairs)} row{'s' if len(pairs) != 1 else ''}; more than {(BASELINE_TOLERANCE - 1) * 100:.0f}% slower: "
            + (", ".join(slower) if slower else "none"))


def rel(path):
    return os.path.relpath(path, ROOT)


def mtime(path):
    try:
        return datetime.datetime.fromtimestamp(os.path.getmtime(path)).strftime("%H:%M")
    except OSError:
        return "?"


def baseline_line(args, impls):
    if not args.baseline:
        return ""
    return (f"\n- tgVM baseline: {args.baseline_label}, `{args.baseline}` "
            f"({impls.ident['baseline']}), run next to the main binary in every repetition")


def write_results(table, notes, rows, info, reps, wasm_reps, args, elapsed, impls):
    path = os.path.join(BENCH, "RESULTS.md")
    lua_v = tool_version([args.lua, "-v"])
    py_v = tool_version([args.python, "-c",
                         "import sys, numpy; print('Python', sys.version.split()[0], "
                         "'NumPy', numpy.__version__)"])
    node_v = tool_version([args.node, "--version"])
    wasm_line = ("wasm not run (--no-wasm)" if args.no_wasm else
                 f"wasm `{rel(args.wasm)}` ({impls.ident['wasm']}) under Node {node_v}")
    samples = []
    for w, t, m, s in rows:
        parts = [f"{k} " + ", ".join(fmt_ms(x) for x in v) for k, v in s.items() if v]
        if m.get("pairs"):
            parts.append("tg/base paired " + ", ".join(f"{x:.3f}" for x in m["pairs"]))
        samples.append(f"- {row_name(w, t)}: " + "; ".join(parts))
    text = f"""# Benchmark results

Written by `bench/run --write` (see [README.md](README.md) for what each workload
does and how it is timed). Times are medians over {reps} repetition(s) ({wasm_reps} for
each wasm column), in milliseconds; a repetition's sample is the fastest of {args.procs}
interleaved process(es) of each native program (one for wasm), and a process's time is the
median of its {args.timed_runs} timed kernel run(s), which follow an untimed warm-up inside the
program (the kernel repeated for {args.warmup_ms} ms, {args.wasm_warmup_ms} ms for the wasm runs; at least once).
"Python" is plain Python for scalar workloads and NumPy for array workloads; the
target column compares tgVM with the issue's baseline for the workload (Lua 5.4 for
scalar workloads, NumPy for array workloads).

- Date: {info['date']}
- Machine: {info['nproc']} cores, {info['cpu']}, Linux {info['kernel']}
- Load average at start: {info['load']}, at the end: {info['load_end']} (1, 5, 15 min; {info['nproc']} cores)
- tgLang: {info['rev']} when the binaries were copied; native `{rel(args.native)}` ({impls.ident['native']}),
  {wasm_line}
- Baselines: {lua_v}; {py_v}{baseline_line(args, impls)}
- Total bench time: {elapsed:.0f} s

{table}

{notes}

Samples (ms, one per repetition, in run order; the whole-process rows: each the median of
the repetition's processes):

{chr(10).join(samples)}
"""
    with open(path, "w") as f:
        f.write(text)


if __name__ == "__main__":
    sys.exit(main())
