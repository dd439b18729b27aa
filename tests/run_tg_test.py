#!/usr/bin/env python3
"""tgLang test driver (Python 3 standard library only).

Runs one tgLang test file, or every test in a directory, with a tglang executable
given as a command prefix, so the same driver runs the native and the wasm build:

    python3 tests/run_tg_test.py --exe build/native/tglang tests/conformance/x/foo.tg
    python3 tests/run_tg_test.py --exe "node build/wasm/tglang.js" --all tests/conformance

Contract for a test file foo.tg (directives are whole lines, anywhere in the file):

    // mode: run|test|check      subcommand to run (default: run)
    // mode: module              helper imported by other tests: not run (skipped)
    // args: a b c               extra arguments after the file name (shell-like quoting)
    // expect-exit: N            expected exit code (default 0)
    // expect-stderr: some text  stderr must contain this substring (repeatable)
    // env: NAME=value            set in the program's environment (repeatable)
    // input: SRC [DEST]          copy SRC (relative to the repository) into the working
                                 directory as DEST (default: its basename) before the run
    // tgvis: FILE N              after the run, FILE (in the working directory) must parse
                                 with the Studio's JS reader (web/tgvis.js) and hold N
                                 structures (checked when node is installed)
    // then: SCRIPT [args]        after a successful run, `<exe> run SCRIPT args` (SCRIPT
                                 relative to the repository) in the same working directory,
                                 its stdout appended to the run's: checks of the files the
                                 program wrote (e.g. a remeshed mesh's edge lengths)

The driver cds to the file's directory and runs `<exe> <mode> foo.tg [args]`.
Expected stdout is foo.out next to foo.tg (missing file = empty stdout); stdout is
compared exactly after normalising CRLF to LF. A mismatch prints a unified diff.

Options for the thesis listings (whose directory is read-only):
    --expected FILE    expected stdout file instead of <basename>.out
    --directives FILE  extra directives, one per line, `key: value` (the `//` is optional)
    --cwd DIR          working directory (created if missing); the file is then passed
                       by absolute path instead of by basename
    --prelude FILE / --epilogue FILE
                       a fragment listing runs inside a program of ours: the driver writes
                       <cwd>/<name>.tg = prelude + the listing's text, unchanged + epilogue
                       and runs that (needs --cwd)
    --check-listing    run `<exe> check FILE`; pass if exit 0, or exit 2 where every
                       diagnostic says "is not available" (or matches an `allow:` line of
                       --check-rules FILE; `expect:` lines must appear in stderr)

Exit status: 0 pass, 1 fail, 77 skipped (ctest SKIP_RETURN_CODE).
"""

import argparse
import concurrent.futures
import difflib
import json
import shutil
import os
import tempfile
import re
import shlex
import signal
import subprocess
import sys
import time

SKIP = 77
DIRECTIVE_RE = re.compile(r"^\s*(?://\s*)?(mode|args|expect-exit|expect-stderr|expect-stdout-re|env|input|tgvis|then)\s*:(.*)$")
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODES = ("run", "test", "check", "module")


class Spec:
    def __init__(self):
        self.mode = "run"
        self.args = []
        self.exit = 0
        self.stderr = []
        self.env = {}
        self.inputs = []  # (source relative to the repository, destination in the cwd)
        self.tgvis = []   # (file in the cwd, expected structure count)
        self.then = []    # [script relative to the repository, args...]


def parse_directives(text, spec, require_comment=True):
    for line in text.splitlines():
        if require_comment and not line.lstrip().startswith("//"):
            continue
        m = DIRECTIVE_RE.match(line)
        if not m:
            continue
        key, value = m.group(1), m.group(2).strip()
        if key == "mode":
            if value not in MODES:
                raise ValueError("unknown mode %r (expected one of %s)" % (value, ", ".join(MODES)))
            spec.mode = value
        elif key == "args":
            spec.args.extend(shlex.split(value))
        elif key == "expect-exit":
            spec.exit = int(value)
        elif key == "expect-stderr":
            if value:
                spec.stderr.append(value)
        elif key == "env":
            name, sep, val = value.partition("=")
            if not sep or not name.strip():
                raise ValueError("env directive needs NAME=value, got %r" % value)
            spec.env[name.strip()] = val.strip()
        elif key == "input":
            parts = shlex.split(value)
            if not 1 <= len(parts) <= 2:
                raise ValueError("input directive needs SRC [DEST], got %r" % value)
            spec.inputs.append((parts[0], parts[1] if len(parts) == 2 else os.path.basename(parts[0])))
        elif key == "then":
            parts = shlex.split(value)
            if not parts:
                raise ValueError("then directive needs SCRIPT [args]")
            spec.then.append(parts)
        elif key == "tgvis":
            parts = value.split()
            if len(parts) != 2:
                raise ValueError("tgvis directive needs FILE COUNT, got %r" % value)
            spec.tgvis.append((parts[0], int(parts[1])))
        elif key == "expect-stdout-re":
            # for output with run-dependent parts (timings): stdout must match fully
            spec.stdout_re = value
    return spec


def read_text(path):
    with open(path, "rb") as f:
        return f.read().decode("utf-8", errors="replace")


def norm(s):
    return s.replace("\r\n", "\n")


def run_cmd(cmd, cwd, timeout, env=None):
    """Returns (exit_code or None on timeout, stdout, stderr, seconds)."""
    t0 = time.monotonic()
    try:
        # Own process group, so a timeout kills the whole tree (e.g. node and children).
        p = subprocess.Popen(cmd, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, start_new_session=True,
                             env=dict(os.environ, **env) if env else None)
    except OSError as e:
        return 127, "", "cannot run %s: %s\n" % (cmd[0], e), 0.0
    try:
        out, err = p.communicate(timeout=timeout)
        code = p.returncode
    except subprocess.TimeoutExpired:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except OSError:
            pass
        out, err = p.communicate()
        code = None
    dec = lambda b: norm(b.decode("utf-8", errors="replace"))
    return code, dec(out), dec(err), time.monotonic() - t0


def show_stderr(err, limit=4000):
    if not err:
        return "  (stderr empty)\n"
    if len(err) > limit:
        err = err[:limit] + "\n... (%d more chars)" % (len(err) - limit)
    return "".join("  | " + l + "\n" for l in err.splitlines())


def shown(path):
    rel = os.path.relpath(path)
    return path if rel.startswith("..") else rel


def run_one(exe, path, opts, log):
    """Runs one test; returns 'pass', 'fail' or 'skip'. Writes a report to log."""
    path = os.path.abspath(path)
    directory, base = os.path.split(path)
    stem = os.path.splitext(base)[0]
    try:
        source = read_text(path)
    except OSError as e:
        log.write("FAIL %s: cannot read: %s\n" % (shown(path), e))
        return "fail"

    if opts.check_listing:
        return run_check_listing(exe, path, opts, log)

    spec = Spec()
    try:
        parse_directives(source, spec)
        if opts.directives:
            parse_directives(read_text(opts.directives), spec, require_comment=False)
    except (ValueError, OSError) as e:
        log.write("FAIL %s: bad directive: %s\n" % (shown(path), e))
        return "fail"
    if spec.mode == "module":
        log.write("SKIP %s (mode: module)\n" % shown(path))
        return "skip"

    if opts.cwd:
        cwd = os.path.abspath(opts.cwd)
        os.makedirs(cwd, exist_ok=True)
        target = path
        if opts.prelude or opts.epilogue:
            parts = [read_text(opts.prelude) if opts.prelude else "", source,
                     read_text(opts.epilogue) if opts.epilogue else ""]
            target = os.path.join(cwd, base)
            with open(target, "w", encoding="utf-8") as f:
                f.write("\n".join(p if p.endswith("\n") or not p else p + "\n" for p in parts))
    else:
        cwd, target = directory, base
    expected_file = opts.expected or os.path.join(directory, stem + ".out")
    expected = norm(read_text(expected_file)) if os.path.exists(expected_file) else ""

    for src, dest in spec.inputs:
        dest = os.path.join(cwd, dest)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        shutil.copyfile(os.path.join(REPO, src), dest)
    cmd = exe + [spec.mode, target] + spec.args
    if opts.via_tgb and spec.mode in ("run", "test"):
        if spec.exit == 2:
            log.write("SKIP %s (compile error test; nothing to serialise)\n" % shown(path))
            return "skip"
        if "main(collection" in source:
            # args[0] names the file actually run, which differs by design
            log.write("SKIP %s (prints args[0])\n" % shown(path))
            return "skip"
        # compile to a .tgb first: the bytecode file must behave exactly like the source
        tgb = os.path.join(tempfile.mkdtemp(prefix="tgb-"), stem + ".tgb")
        ccode, cout, cerr, _ = run_cmd(exe + ["compile", target, "-o", tgb], cwd, opts.timeout, spec.env)
        if ccode != 0:
            log.write("FAIL %s\n  - compile to .tgb failed (exit %s)\n  stderr:\n%s" % (shown(path), ccode, show_stderr(cerr)))
            return "fail"
        cmd = exe + [spec.mode, tgb] + spec.args
    code, out, err, secs = run_cmd(cmd, cwd, opts.timeout, spec.env)
    for script, *targs in spec.then if code == spec.exit else []:
        tcode, tout, terr, _ = run_cmd(exe + ["run", os.path.join(REPO, script)] + targs, cwd, opts.timeout, spec.env)
        out += tout
        err += terr
        if tcode != 0:
            out += "(then %s: exit %s)\n" % (script, tcode)
    problems = []
    if code is None:
        problems.append("timed out after %g s" % opts.timeout)
    elif code != spec.exit:
        problems.append("exit code %d, expected %d" % (code, spec.exit))
    for s in spec.stderr:
        if s not in err:
            problems.append("stderr lacks %r" % s)
    diff = ""
    stdout_re = getattr(spec, "stdout_re", None)
    if stdout_re is not None:
        if not re.fullmatch(stdout_re, out, re.S):
            problems.append("stdout does not match %r" % stdout_re)
            diff = "actual stdout:\n" + out
    elif out != expected:
        problems.append("stdout differs from %s" % os.path.relpath(expected_file))
        diff = "".join(difflib.unified_diff(
            expected.splitlines(True), out.splitlines(True),
            fromfile="expected (%s)" % os.path.basename(expected_file), tofile="actual stdout"))
        if diff and not diff.endswith("\n"):
            diff += "\n"
        if not diff:
            diff = "(difference in trailing newline only)\n"

    if code == spec.exit:
        problems.extend(check_tgvis(spec.tgvis, cwd, opts.timeout))

    if not problems:
        log.write("PASS %s (%.2fs)\n" % (shown(path), secs))
        return "pass"
    log.write("FAIL %s\n  command: %s\n  cwd: %s\n" % (shown(path), shlex.join(cmd), cwd))
    for p in problems:
        log.write("  - %s\n" % p)
    if diff:
        log.write(diff)
    log.write("  stderr:\n" + show_stderr(err))
    return "fail"


TGVIS_CHECK = """
import { parseTgvis } from %s;
import { readFileSync } from "node:fs";
const [file, want] = process.argv.slice(-2);
const bytes = readFileSync(file);
const scene = parseTgvis(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
const n = scene.structures.length;
if (String(n) !== want) { console.error(file + ": " + n + " structures, expected " + want); process.exit(1); }
"""


def check_tgvis(files, cwd, timeout):
    """Problems with the .tgvis files a run should have written (parsed by web/tgvis.js)."""
    if not files:
        return []
    node = shutil.which("node")
    if not node:
        return []
    script = TGVIS_CHECK % json.dumps("file://" + os.path.join(REPO, "web", "tgvis.js"))
    problems = []
    for name, count in files:
        f = os.path.join(cwd, name)
        if not os.path.exists(f):
            problems.append("%s was not written" % name)
            continue
        code, out, err, _ = run_cmd([node, "--input-type=module", "-e", script, f, str(count)], cwd, timeout)
        if code != 0:
            problems.append("%s does not parse as expected with web/tgvis.js: %s" % (name, err.strip()[-500:]))
    return problems


def read_check_rules(path):
    """tests/listings/NAME.check: `allow: TEXT` lines widen what a diagnostic may say
    (default: only "is not available"); `expect: TEXT` lines must appear in stderr."""
    allow, expect = ["is not available"], []
    if path and os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            for line in f:
                line = line.strip()
                if line.startswith("allow:"):
                    allow.append(line[6:].strip())
                elif line.startswith("expect:"):
                    expect.append(line[7:].strip())
    return allow, expect


def run_check_listing(exe, path, opts, log):
    cwd = os.path.abspath(opts.cwd) if opts.cwd else os.path.dirname(path)
    os.makedirs(cwd, exist_ok=True)
    cmd = exe + ["check", path]
    code, out, err, secs = run_cmd(cmd, cwd, opts.timeout)
    allow, expect = read_check_rules(opts.check_rules)
    problems = []
    if code is None:
        problems.append("timed out after %g s" % opts.timeout)
    else:
        if code not in (0, 2):
            problems.append("exit code %d, expected 0 (ok) or 2 (library not available yet)" % code)
        # every diagnostic must be one the rules allow: by default only missing library parts
        diags = [l for l in err.splitlines() if re.search(r" error at line \d+, column \d+: ", l)]
        if code == 2 and not diags:
            problems.append("exit 2 without a diagnostic")
        for d in diags:
            if not any(a in d for a in allow):
                problems.append("diagnostic not allowed for this listing: " + d)
        for e in expect:
            if e not in err:
                problems.append("expected in stderr: " + e)
    if not problems:
        log.write("PASS %s (check, exit %d, %.2fs)\n" % (shown(path), code, secs))
        return "pass"
    log.write("FAIL %s\n  command: %s\n  cwd: %s\n" % (shown(path), shlex.join(cmd), cwd))
    for p in problems:
        log.write("  - %s\n" % p)
    log.write("  stderr:\n" + show_stderr(err))
    return "fail"


def run_all(exe, root, opts):
    files = []
    for d, dirs, names in os.walk(root):
        dirs.sort()
        files.extend(os.path.join(d, n) for n in sorted(names) if n.endswith(".tg"))
    counts = {"pass": 0, "fail": 0, "skip": 0}

    def one(f):
        buf = _Buf()
        return run_one(exe, f, opts, buf), buf.text

    # Tests run in parallel (-j); reports are printed in file order.
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, opts.jobs)) as pool:
        for r, text in pool.map(one, files):
            counts[r] += 1
            if r == "fail" or opts.verbose:
                sys.stdout.write(text)
                sys.stdout.flush()
    if counts["skip"]:
        print("%d skipped" % counts["skip"])
    print("%d passed, %d failed" % (counts["pass"], counts["fail"]))
    return 1 if counts["fail"] else 0


class _Buf:
    def __init__(self):
        self.text = ""

    def write(self, s):
        self.text += s


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True,
                    help='tglang command prefix, e.g. build/native/tglang or "node build/wasm/tglang.js"')
    ap.add_argument("--all", metavar="DIR", help="run every .tg test under DIR")
    ap.add_argument("--expected", metavar="FILE", help="expected stdout file")
    ap.add_argument("--directives", metavar="FILE", help="extra directives file")
    ap.add_argument("--cwd", metavar="DIR", help="working directory (created if missing)")
    ap.add_argument("--check-listing", action="store_true", help="listing check mode")
    ap.add_argument("--prelude", help="program text before a fragment listing")
    ap.add_argument("--epilogue", help="program text after a fragment listing")
    ap.add_argument("--via-tgb", action="store_true",
                    help="compile each test to .tgb and run that instead of the source")
    ap.add_argument("--check-rules", help="listing check rules file (allow:/expect: lines)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per test (default 60)")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                    help="with --all: tests run in parallel (default: number of CPUs)")
    ap.add_argument("-v", "--verbose", action="store_true", help="with --all: also print passes")
    ap.add_argument("file", nargs="?", help="the .tg test file")
    opts = ap.parse_args(argv)

    exe = shlex.split(opts.exe)
    if not exe:
        ap.error("--exe is empty")
    # Tests run in their own directory: make path-like words of the prefix absolute
    # ("node build/wasm/tglang.js" -> "node /abs/build/wasm/tglang.js"); bare words
    # such as "node" stay PATH lookups.
    exe = [os.path.abspath(w) if (os.sep in w and not w.startswith("-")) else w for w in exe]
    if opts.all:
        if opts.file or opts.expected or opts.directives or opts.cwd:
            ap.error("--all takes no file, --expected, --directives or --cwd")
        if not os.path.isdir(opts.all):
            ap.error("not a directory: %s" % opts.all)
        return run_all(exe, opts.all, opts)
    if not opts.file:
        ap.error("give a .tg file or --all DIR")
    r = run_one(exe, opts.file, opts, sys.stdout)
    return {"pass": 0, "fail": 1, "skip": SKIP}[r]


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
