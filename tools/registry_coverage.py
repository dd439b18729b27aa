#!/usr/bin/env python3
"""Which standard-library entries does the conformance corpus exercise?

Reads the registry from the REPL (`printf ':modules\\n:types\\n:q\\n' | tglang repl`),
scans tests/conformance/**/*.tg for uses and prints the entries no test uses,
grouped by module (functions, constants) or receiver type (methods).

A use is (comments and string literals are ignored):
  - module function  `alias::name(`  where `alias` is bound by `import "mod" as alias;`
                     (or the default alias of `import "a/mod";`, i.e. `mod`)
  - module constant  `alias::NAME`
  - global function  `name(` not preceded by `.`, `::` or `func`
  - method           `.name(`  (the name alone counts, for every receiver type)
  - constructor      `T x(...)` or `T(...)` covers the method `init` of type T
Overloads of a name are one entry each; by default any use of the name covers all of
them (types are not inferred). With --arity a use also needs the overload's number of
arguments (a variadic `any...` overload takes any number).

    python3 tools/registry_coverage.py [--exe build/native/tglang] [--tests DIR ...]
        [--fail-under-module MOD ...] [--only MOD ...] [--arity] [-v]

MOD is a module name (`math`, `utils/os`, `math/constants`), a receiver type (`int`,
`string`, `table`), or `""` / `globals` for the global functions.

Exit status: 0; 1 if --fail-under-module is given and one of those modules has an
uncovered entry; 2 on usage errors (unknown module, tglang not runnable).
Python 3 standard library only.
"""

import argparse
import os
import re
import subprocess
import sys
from collections import OrderedDict

GLOBAL = ""  # module name of the global functions


class Entry:
    def __init__(self, group, kind, name, signature, doc):
        self.group = group          # module name, receiver type, or "" (globals)
        self.kind = kind            # "function" | "constant" | "method"
        self.name = name
        self.signature = signature  # "(int, int) -> int" or ": double"
        self.doc = doc
        self.arity = signature_arity(signature) if kind != "constant" else None
        self.uses = []              # files using it

    def label(self):
        if self.kind == "method":
            return "." + self.name + self.signature
        if self.kind == "constant":
            return self.name + " " + self.signature
        return self.name + self.signature


def split_top(text, sep=","):
    """Splits at `sep` outside <>, (), [], {}."""
    parts, depth, cur = [], 0, ""
    for ch in text:
        if ch in "<([{":
            depth += 1
        elif ch in ">)]}":
            depth -= 1
        if ch == sep and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    parts.append(cur)
    return [p.strip() for p in parts]


def signature_arity(sig):
    """'(int, any) -> x' -> 2; '(any...) -> x' -> None (variadic); '() -> x' -> 0."""
    m = re.match(r"\((.*)\)\s*(->.*)?$", sig.strip())
    if not m:
        return None
    params = m.group(1).strip()
    if not params:
        return 0
    parts = split_top(params)
    if any(p.endswith("...") for p in parts):
        return None
    return len(parts)


# ---------------------------------------------------------------- registry listing

FUNC_RE = re.compile(r"^  (\.?)([A-Za-z_][A-Za-z0-9_]*)(\(.*?\)\s*->\s*.*?)  -- (.*)$")
CONST_RE = re.compile(r"^  ([A-Za-z_][A-Za-z0-9_]*) (: .*?)  -- (.*)$")
MODULE_RE = re.compile(r'^(?:>> )?module "(.*)"$')
TYPE_RE = re.compile(r"^(?:>> )?([A-Za-z_][A-Za-z0-9_]*)$")


def parse_listing(text):
    """Parses `:modules` and `:types` output. Returns the list of Entry objects."""
    entries = []
    group, in_types_header = None, False
    for raw in text.splitlines():
        line = raw.rstrip("\n")
        if line.startswith(">> "):
            line = line[3:]
            if line.startswith(":"):
                group = None
                continue
        m = MODULE_RE.match(line)
        if m:
            group, kind, in_types_header = m.group(1), "function", False
            continue
        if line == "global functions":
            group, kind, in_types_header = GLOBAL, "function", False
            continue
        if line.startswith("types:"):
            group, in_types_header = None, True
            continue
        if in_types_header and line.startswith("       "):
            continue  # continuation of the "types:" line
        m = TYPE_RE.match(line)
        if m:
            group, kind, in_types_header = m.group(1), "method", False
            continue
        if group is None or not line.startswith("  "):
            continue
        m = FUNC_RE.match(line)
        if m:
            dot, name, sig, doc = m.groups()
            k = "method" if dot else kind
            entries.append(Entry(group, k, name, sig.strip(), doc))
            continue
        m = CONST_RE.match(line)
        if m and kind == "function":
            name, sig, doc = m.groups()
            entries.append(Entry(group, "constant", name, sig.strip(), doc))
    return entries


def read_registry(exe):
    try:
        p = subprocess.run([exe, "repl"], input=":modules\n:types\n:q\n", capture_output=True,
                           text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as e:
        sys.exit("registry_coverage: cannot run %s repl: %s" % (exe, e))
    if p.returncode != 0:
        sys.exit("registry_coverage: %s repl exited %d:\n%s" % (exe, p.returncode, p.stderr))
    return p.stdout


# ---------------------------------------------------------------- tgLang scanning

TOKEN_RE = re.compile(r"""
    (?P<ws>\s+)
  | (?P<lcomment>//[^\n]*)
  | (?P<bcomment>/\*.*?(?:\*/|\Z))
  | (?P<string>"(?:[^"\\\n]|\\.)*"?)
  | (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
  | (?P<ident>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<punct>::|->|.)
""", re.S | re.X)


def tokenize(text):
    """(kind, text) tokens without whitespace and comments; kind is string/number/ident/punct."""
    toks = []
    for m in TOKEN_RE.finditer(text):
        kind = m.lastgroup
        if kind in ("ws", "lcomment", "bcomment"):
            continue
        val = m.group()
        if kind == "string":
            val = val[1:-1] if len(val) >= 2 and val.endswith('"') else val[1:]
        toks.append((kind, val))
    return toks


def count_args(toks, i):
    """toks[i] is '(': number of top-level arguments up to the matching ')'."""
    depth, n, seen = 0, 0, False
    for k in range(i, len(toks)):
        kind, v = toks[k]
        if kind == "punct" and v in "([{":
            depth += 1
            if depth == 1:
                continue
        elif kind == "punct" and v in ")]}":
            depth -= 1
            if depth == 0:
                return n + 1 if seen else 0
        if depth == 1 and kind == "punct" and v == ",":
            n += 1
            continue
        seen = True
    return n + 1 if seen else 0


def default_alias(path):
    base = path.rsplit("/", 1)[-1]
    if len(base) > 3 and base.endswith(".tg"):
        base = base[:-3]
    return base


def scan_file(text):
    """Returns uses: set of (kind, module, name, arity) with kind function/constant/global/method."""
    toks = tokenize(text)
    aliases = {}
    declared = set()
    for i, (kind, v) in enumerate(toks):
        if kind == "ident" and v == "import" and i + 1 < len(toks):
            k2, path = toks[i + 1]
            if k2 not in ("string", "ident"):
                continue
            alias = default_alias(path)
            if i + 3 < len(toks) and toks[i + 2] == ("ident", "as") and toks[i + 3][0] == "ident":
                alias = toks[i + 3][1]
            if not path.endswith(".tg"):
                aliases[alias] = path
        elif kind == "ident" and v == "func" and i + 1 < len(toks):
            j = i + 1
            if toks[j] == ("ident", "cached"):
                j += 1
            if j < len(toks) and toks[j][0] == "ident":
                declared.add(toks[j][1])
    uses = set()
    n = len(toks)
    for i, (kind, v) in enumerate(toks):
        if kind != "ident":
            continue
        nxt = toks[i + 1] if i + 1 < n else (None, None)
        prev = toks[i - 1] if i > 0 else (None, None)
        if nxt == ("punct", "::") and v in aliases and i + 2 < n and toks[i + 2][0] == "ident":
            name = toks[i + 2][1]
            if i + 3 < n and toks[i + 3] == ("punct", "("):
                uses.add(("function", aliases[v], name, count_args(toks, i + 3)))
            else:
                uses.add(("constant", aliases[v], name, None))
        elif nxt == ("punct", "(") and prev == ("punct", "."):
            uses.add(("method", None, v, count_args(toks, i + 1)))
        elif (nxt[0] == "ident" and i + 2 < n and toks[i + 2] == ("punct", "(")
              and prev not in (("punct", "."), ("punct", "::"))):
            # `T x(args);`: the constructor form of a declaration
            uses.add(("ctor", v, "init", count_args(toks, i + 2)))
        elif (nxt == ("punct", "(") and prev not in (("punct", "::"), ("ident", "func"), ("ident", "cached"))
              and v not in declared):
            uses.add(("global", GLOBAL, v, count_args(toks, i + 1)))
            uses.add(("ctor", v, "init", count_args(toks, i + 1)))  # `T(args)`
    return uses


def find_tests(roots):
    files = []
    for root in roots:
        if os.path.isfile(root):
            files.append(root)
            continue
        for d, dirs, names in os.walk(root):
            dirs.sort()
            files.extend(os.path.join(d, x) for x in sorted(names) if x.endswith(".tg"))
    return files


def arity_ok(entry, arity, strict):
    return not strict or entry.arity is None or arity is None or entry.arity == arity


def mark_uses(entries, path, uses, strict):
    for kind, module, name, arity in uses:
        for e in entries:
            if e.name != name:
                continue
            if kind == "method":
                ok = e.kind == "method"
            elif kind == "ctor":
                ok = e.kind == "method" and e.group == module
            elif kind == "global":
                ok = e.kind == "function" and e.group == GLOBAL
            elif kind == "constant":
                ok = e.kind == "constant" and e.group == module
            else:
                ok = e.kind == "function" and e.group == module
            if ok and arity_ok(e, arity, strict) and path not in e.uses:
                e.uses.append(path)


# ---------------------------------------------------------------- report

def group_title(e_or_group, kind=None):
    g = e_or_group
    if kind == "method":
        return "methods of %s" % g
    if g == GLOBAL:
        return "global functions"
    return 'module "%s"' % g


def normalise_mod(m):
    return GLOBAL if m in ("", '""', "globals", "global") else m


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--exe", default="build/native/tglang", help="tglang executable (default build/native/tglang)")
    ap.add_argument("--listing", metavar="FILE",
                    help="read the :modules/:types output from FILE ('-' = stdin) instead of running the REPL")
    ap.add_argument("--tests", nargs="+", metavar="DIR", default=["tests/conformance"],
                    help="test folders or files to scan (default tests/conformance)")
    ap.add_argument("--fail-under-module", nargs="+", metavar="MOD", default=[],
                    help="exit 1 if an entry of one of these modules/receivers is uncovered")
    ap.add_argument("--only", nargs="+", metavar="MOD", default=[],
                    help="report only these modules/receivers")
    ap.add_argument("--arity", action="store_true",
                    help="a use must also pass the overload's number of arguments")
    ap.add_argument("-v", "--verbose", action="store_true", help="also list covered entries and one file using each")
    opts = ap.parse_args(argv)

    if opts.listing:
        text = sys.stdin.read() if opts.listing == "-" else open(opts.listing, encoding="utf-8").read()
    else:
        text = read_registry(opts.exe)
    entries = parse_listing(text)
    if not entries:
        print("registry_coverage: no registry entries found in the REPL output", file=sys.stderr)
        return 2

    groups = OrderedDict()
    for e in entries:
        key = (e.group, "method" if e.kind == "method" else "module")
        groups.setdefault(key, []).append(e)
    known = {g for g, _ in groups}
    for m in opts.fail_under_module + opts.only:
        if normalise_mod(m) not in known:
            print("registry_coverage: unknown module or receiver %r (known: %s)"
                  % (m, ", ".join(sorted('""' if g == GLOBAL else g for g in known))), file=sys.stderr)
            return 2
    only = {normalise_mod(m) for m in opts.only}
    fail_mods = {normalise_mod(m) for m in opts.fail_under_module}

    files = find_tests(opts.tests)
    for path in files:
        try:
            with open(path, encoding="utf-8", errors="replace") as f:
                uses = scan_file(f.read())
        except OSError as e:
            print("registry_coverage: cannot read %s: %s" % (path, e), file=sys.stderr)
            continue
        mark_uses(entries, path, uses, opts.arity)

    shown = [(k, es) for k, es in groups.items() if not only or k[0] in only]
    total = sum(len(es) for _, es in shown)
    covered = sum(1 for _, es in shown for e in es if e.uses)
    print("registry coverage: %d of %d entries used by %d test files under %s%s"
          % (covered, total, len(files), " ".join(opts.tests), " (arity-checked)" if opts.arity else ""))
    print()
    print("%-26s %8s  %s" % ("module / receiver", "covered", "uncovered"))
    for (g, kind), es in shown:
        c = sum(1 for e in es if e.uses)
        print("%-26s %4d/%-4d %s" % (group_title(g, kind), c, len(es), len(es) - c or ""))
    uncovered_any = False
    for (g, kind), es in shown:
        miss = [e for e in es if not e.uses]
        if miss or opts.verbose:
            print()
            print("%s:" % group_title(g, kind))
        for e in es:
            if not e.uses:
                uncovered_any = True
                print("  UNCOVERED %s" % e.label())
            elif opts.verbose:
                print("  covered   %-50s %s%s" % (e.label(), os.path.relpath(e.uses[0]),
                                                  " (+%d)" % (len(e.uses) - 1) if len(e.uses) > 1 else ""))
    if not uncovered_any:
        print()
        print("every entry is covered")

    if fail_mods:
        bad = [(g, kind) for (g, kind), es in groups.items() if g in fail_mods and any(not e.uses for e in es)]
        if bad:
            print()
            print("FAIL: uncovered entries in %s" % ", ".join(group_title(g, k) for g, k in bad))
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
