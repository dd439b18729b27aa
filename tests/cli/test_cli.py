#!/usr/bin/env python3
"""End-to-end checks of the `tglang` command line: help, exit codes, check --json,
compile/run of .tgb files, disasm with source lines, test over a directory, the REPL.
Usage: test_cli.py --exe build/native/tglang   (prints `N passed, N failed`)"""
import argparse
import json
import os
import shlex
import subprocess
import sys
import tempfile

RESULTS = []


def run(exe, args, cwd, stdin=None, timeout=60):
    p = subprocess.run(exe + args, cwd=cwd, input=stdin, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def check(name, cond, detail=""):
    RESULTS.append((name, bool(cond), detail))


def write(d, name, text):
    path = os.path.join(d, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    opts = ap.parse_args()
    exe = [os.path.abspath(w) if os.sep in w else w for w in shlex.split(opts.exe)]
    d = tempfile.mkdtemp(prefix="tglang-cli-")

    # help for the tool and every command
    code, out, _ = run(exe, ["--help"], d)
    check("--help exits 0 and lists commands", code == 0 and "run" in out and "disasm" in out, out)
    for cmd in ["run", "test", "check", "services", "compile", "disasm", "repl"]:
        code, out, _ = run(exe, [cmd, "--help"], d)
        check(cmd + " --help", code == 0 and ("usage: tglang " + cmd) in out, out)
    code, _, err = run(exe, ["frobnicate"], d)
    check("unknown command exits 2", code == 2 and "unknown command" in err, err)

    # exit codes: 0 ok, 1 runtime error, 2 compile error, main's result
    write(d, "ok.tg", 'print("hi");\n')
    write(d, "rt.tg", 'int z = 0;\nprint(1 / z);\n')
    write(d, "ce.tg", 'int x = 2.5;\nprint(y);\n')
    write(d, "main7.tg", 'func main() -> int { return 7; }\n')
    check("exit 0", run(exe, ["run", "ok.tg"], d)[0] == 0)
    code, _, err = run(exe, ["run", "rt.tg"], d)
    check("runtime error exits 1 with location", code == 1 and "rt.tg:2:" in err and "tgValueError" in err, err)
    code, _, err = run(exe, ["run", "ce.tg"], d)
    check("compile error exits 2, all errors reported", code == 2 and "ce.tg:1:" in err and "ce.tg:2:" in err, err)
    check("main's result is the exit code", run(exe, ["run", "main7.tg"], d)[0] == 7)
    code, _, err = run(exe, ["run", "missing.tg"], d)
    check("missing file exits 2 with a message", code == 2 and "missing.tg" in err, err)
    write(d, "prof.tg", 'import "math" as math;\ndouble s = 0.0;\nfor i from 0 to 1000 { s = s + math::sqrt(i * 1.0); }\nprint(s > 0.0);\nint z = 0;\nprint(1 / z);\n')
    code, out, err = run(exe, ["run", "--profile-natives", "prof.tg"], d)
    lines = err.splitlines()
    sqrt_row = [l.split() for l in lines if l.strip().startswith("math::sqrt")]
    check("run --profile-natives: program output first, then the error, then the split and the natives",
          code == 1 and out == "true\n" and "tgValueError" in err and
          any(l.startswith("profile: run ") and " natives " in l and " VM " in l for l in lines) and
          err.index("tgValueError") < err.index("profile: run") and
          len(sqrt_row) == 1 and sqrt_row[0][1] == "1000", err)

    # check --json
    code, out, _ = run(exe, ["check", "--json", "ce.tg"], d)
    try:
        diags = json.loads(out)
    except ValueError:
        diags = None
    check("check --json is a JSON list with positions",
          code == 2 and isinstance(diags, list) and len(diags) >= 2 and
          all({"category", "message", "file", "line", "column"} <= set(x) for x in diags) and
          diags[0]["line"] == 1, out)
    code, out, _ = run(exe, ["check", "--json", "ok.tg"], d)
    check("check --json of a clean file is []", code == 0 and json.loads(out) == [], out)
    code, out, err = run(exe, ["check", "ok.tg"], d)
    check("check of a clean file prints nothing", code == 0 and out == "" and err == "", out + err)

    # services: the editor's JSON answers, also for a file with errors
    write(d, "svc.tg", 'import "math" as math;\nint total = 1;\nprint(math::sqrt(total);\nm.\n')
    code, out, _ = run(exe, ["services", "complete", "svc.tg", "3", "13"], d)
    check("services complete lists module members", code == 0 and
          "sqrt" in [i["label"] for i in json.loads(out)["items"]], out)
    code, out, _ = run(exe, ["services", "hover", "svc.tg", "3", "18"], d)
    check("services hover names the global's type", code == 0 and "int total" in json.loads(out)["contents"][0]["value"], out)
    code, out, _ = run(exe, ["services", "signature", "svc.tg", "3", "18"], d)
    check("services signature", code == 0 and json.loads(out)["signatures"][0]["label"].startswith("math::sqrt("), out)
    code, out, _ = run(exe, ["services", "definition", "svc.tg", "3", "18"], d)
    check("services definition", code == 0 and json.loads(out)["locations"][0]["range"]["startLineNumber"] == 2, out)
    code, out, _ = run(exe, ["services", "hover", "svc.tg", "0", "1"], d)
    check("services at line 0 is empty", code == 0 and json.loads(out) == {"contents": []}, out)
    code, _, err = run(exe, ["services", "frob", "svc.tg", "1", "1"], d)
    check("services with an unknown kind exits 2", code == 2 and "unknown service" in err, err)
    code, _, err = run(exe, ["services", "hover", "svc.tg", "x", "1"], d)
    check("services with a bad line exits 2", code == 2, err)

    # compile -> .tgb -> run gives the same output; disasm shows source lines
    prog = write(d, "prog.tg", 'func sq(int x) -> int { return x * x; }\n'
                               'for i from 0 to 4 { print(i, sq(i)); }\n'
                               'try { throw tgValueError("boom"); } catch tgValueError as e { print(e); }\n')
    _, src_out, _ = run(exe, ["run", "prog.tg"], d)
    code, _, err = run(exe, ["compile", "prog.tg", "-o", "prog.tgb"], d)
    check("compile writes a .tgb", code == 0 and os.path.getsize(os.path.join(d, "prog.tgb")) > 0, err)
    code, tgb_out, err = run(exe, ["run", "prog.tgb"], d)
    check("run .tgb == run source", code == 0 and tgb_out == src_out and src_out.count("\n") == 5, tgb_out + err)
    code, out, _ = run(exe, ["disasm", "prog.tgb"], d)
    check("disasm interleaves source lines", code == 0 and "for i from 0 to 4" in out and "FOR_LOOP" in out, out[:400])
    with open(os.path.join(d, "bad.tgb"), "wb") as f:
        f.write(b"\xa1\x65magic\x64TGBX")
    code, _, err = run(exe, ["run", "bad.tgb"], d)
    check("malformed .tgb is rejected cleanly", code == 2 and "invalid bytecode" in err, err)

    # test mode over a directory: per-file results and one summary line
    write(d, "suite/a.tg", 'import "testing" as t;\ntest "one" { t.assertTrue(true); }\n'.replace("t.", "t::"))
    write(d, "suite/b.tg", 'import "testing" as t;\ntest "two" { t::assertEqual(1, 2); }\ntest "three" { }\n')
    code, out, _ = run(exe, ["test", "suite"], d)
    check("test DIR sums results", code == 1 and out.strip().endswith("2 passed, 1 failed") and "FAIL two" in out, out)

    # REPL (Figure 53)
    session = ('array<double,{2,2,2}> T = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0] with(2 | 2 | 2);\n'
               'print(T)\nT\nT[1, 1, 1]\n:modules\n!echo shell-ok\n:q\n')
    code, out, _ = run(exe, ["repl"], d, stdin=session)
    check("repl: Figure 53 session", code == 0 and
          "Syntax error at line 1, column 8: missing ';' at end of statement" in out and
          "array{dtype=double, shape=[2,2,2], size=8}" in out and "\n8\n" in out and
          'module "math"' in out and "shell-ok" in out, out)

    failed = [r for r in RESULTS if not r[1]]
    for name, ok, detail in RESULTS:
        print(("PASS " if ok else "FAIL ") + name)
        if not ok and detail:
            print("  " + detail.replace("\n", "\n  ")[:2000])
    print("%d passed, %d failed" % (len(RESULTS) - len(failed), len(failed)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
