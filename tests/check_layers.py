#!/usr/bin/env python3
"""Checks the layer graph of core/ (docs/architecture.md, "Layers").

  check_layers.py --build BUILD_DIR --source SOURCE_DIR [--cxx CXX]

1. Every `#include "X/..."` in core/L/ names a layer X that L may use (L itself or the
   closure of its declared dependencies in BUILD_DIR/layers.txt, written by CMake).
2. The build enforces it: L's include folder (BUILD_DIR/layers/L) holds exactly that
   closure, and preprocessing `#include "X/<a header of X>"` with it fails for a layer X
   outside the closure and succeeds for one inside (one probe each way per layer).
Prints one line per violation and a summary; exit 1 if any.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s+"([A-Za-z_]+)/[^"]+"', re.M)


def read_graph(build):
    deps = {}
    with open(os.path.join(build, "layers.txt")) as f:
        for line in f:
            name, _, rest = line.partition(":")
            deps[name.strip()] = [d for d in re.split(r"[;\s]+", rest.strip()) if d]
    closure = {}

    def close(n):
        if n not in closure:
            seen = {n}
            for d in deps.get(n, []):
                seen |= close(d)
            closure[n] = seen
        return closure[n]

    for n in deps:
        close(n)
    return deps, closure


def some_header(source, layer):
    d = os.path.join(source, "core", layer)
    hs = sorted(f for f in os.listdir(d) if f.endswith(".h")) if os.path.isdir(d) else []
    return f"{layer}/{hs[0]}" if hs else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--cxx", default="c++")
    a = ap.parse_args()
    deps, closure = read_graph(a.build)
    problems = []
    files = 0
    for layer in deps:
        d = os.path.join(a.source, "core", layer)
        if not os.path.isdir(d):
            continue
        for f in sorted(os.listdir(d)):
            if not f.endswith((".h", ".cpp")):
                continue
            files += 1
            text = open(os.path.join(d, f), encoding="utf-8").read()
            for m in INCLUDE.finditer(text):
                target = m.group(1)
                if target in deps and target not in closure[layer]:
                    line = text.count("\n", 0, m.start()) + 1
                    problems.append(f"core/{layer}/{f}:{line}: layer '{layer}' may not include '{m.group(0).strip()}' "
                                    f"(it may use: {', '.join(sorted(closure[layer]))})")
    probes = 0
    with tempfile.TemporaryDirectory() as tmp:
        for layer in deps:
            inc = os.path.join(a.build, "layers", layer)
            visible = set(os.listdir(inc)) if os.path.isdir(inc) else set()
            if visible != closure[layer]:
                problems.append(f"layer '{layer}' sees {sorted(visible)} but may use {sorted(closure[layer])}")
            # One real compile each way shows the folder is what the compiler uses.
            allowed = sorted(closure[layer] - {layer})
            forbidden = sorted(set(deps) - closure[layer])
            for other, should_work in ((allowed[0] if allowed else None, True),
                                       (forbidden[0] if forbidden else None, False)):
                header = some_header(a.source, other) if other else None
                if header is None:
                    continue
                src = os.path.join(tmp, "probe.cpp")
                with open(src, "w") as f:
                    f.write(f'#include "{header}"\n')
                r = subprocess.run([a.cxx, "-std=c++20", "-E", "-o", os.devnull, f"-I{inc}", src],
                                   capture_output=True, text=True)
                probes += 1
                if should_work and r.returncode != 0:
                    problems.append(f"layer '{layer}' cannot see '{header}' though it may use '{other}': "
                                    + r.stderr.strip().splitlines()[0])
                if not should_work and r.returncode == 0:
                    problems.append(f"layer '{layer}' can include '{header}' though '{other}' is not among its dependencies")
    for p in problems:
        print(p)
    print(f"layers: {len(deps)} layers, {files} files scanned, {probes} include probes, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
