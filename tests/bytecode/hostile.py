#!/usr/bin/env python3
"""Hostile .tgb files: hand-made bytecode that must be rejected cleanly.

    hostile.py --exe TGLANG [--out DIR]

Writes every case to DIR (default: a temporary directory) as NAME.tgb, runs
`TGLANG run NAME.tgb` on it and checks exit code 2 and a stderr line
"NAME.tgb: invalid bytecode: ..." containing the case's expected text (the function and
pc for instruction-level defects). Exit 0 if every case passes. Standard library only:
the CBOR subset of .tgb files (compiler/tgb.h) is encoded here.
"""
import argparse
import os
import struct
import subprocess
import sys
import tempfile

# Opcode numbers: the order of TG_OPCODES in core/bytecode/opcodes.h, read from the header
# so that this file never disagrees with the build.
HERE = os.path.dirname(os.path.abspath(__file__))
OPCODES_H = os.path.join(HERE, "..", "..", "core", "bytecode", "opcodes.h")


def load_opcodes():
    import re
    text = open(OPCODES_H).read()
    body = text[text.index("#define TG_OPCODES(X)"):text.index("enum class Op")]
    names = re.findall(r"^\s*X\((\w+),", body, re.M)
    return {n: i for i, n in enumerate(names)}


OP = load_opcodes()

# ---------------------------------------------------------------- CBOR (definite lengths)


def head(major, n):
    if n < 24:
        return bytes([major << 5 | n])
    for ai, fmt in ((24, ">B"), (25, ">H"), (26, ">I"), (27, ">Q")):
        if n < 1 << (8 * struct.calcsize(fmt)):
            return bytes([major << 5 | ai]) + struct.pack(fmt, n)
    raise ValueError(n)


class Raw(bytes):
    """Pre-encoded CBOR, spliced in as is (for malformed pieces)."""


def cbor(v):
    if isinstance(v, Raw):
        return bytes(v)
    if isinstance(v, bool):
        return b"\xf5" if v else b"\xf4"
    if isinstance(v, int):
        return head(0, v) if v >= 0 else head(1, -1 - v)
    if isinstance(v, float):
        return b"\xfb" + struct.pack(">d", v)
    if isinstance(v, str):
        b = v.encode()
        return head(3, len(b)) + b
    if isinstance(v, (bytes, bytearray)):
        return head(2, len(v)) + bytes(v)
    if isinstance(v, list):
        return head(4, len(v)) + b"".join(cbor(x) for x in v)
    if isinstance(v, dict):
        return head(5, len(v)) + b"".join(cbor(k) + cbor(x) for k, x in v.items())
    raise TypeError(type(v))


def words(code):
    return struct.pack("<%di" % len(code), *code)


def asm(*instrs):
    """asm(("PUSH_INT", 1), "POP", ...) -> list of int32 words."""
    out = []
    for ins in instrs:
        if isinstance(ins, int):  # a raw word
            out.append(ins)
            continue
        if isinstance(ins, str):
            ins = (ins,)
        out.append(OP[ins[0]])
        out.extend(ins[1:])
    return out


def function(name, code, num_params=0, num_locals=0, max_stack=4, **extra):
    f = {"name": name, "numParams": num_params, "numLocals": num_locals, "maxStack": max_stack,
         "cached": False, "returnsValue": False, "paramTypes": ["int"] * num_params,
         "code": words(code), "locs": b"", "localNames": [""] * min(num_locals, 16), "file": 0, "line": 0}
    f.update(extra)
    return f


def program(functions, **extra):
    p = {"magic": "TGBC", "version": 2,
         "constants": [[0, 7], [1, 2.5], [2, "text"]],  # K0 int, K1 double, K2 string
         "strings": ["ValueError"], "types": ["int"], "natives": [], "functions": functions,
         "specials": [], "globals": [["g", "int"]], "tests": [], "files": [],
         "scriptFunction": 0, "mainFunction": -1, "mainTakesArgs": False}
    p.update(extra)
    return cbor(p)


def script(*instrs, **kw):
    return program([function("<script>", asm(*instrs), **kw)])


OK_SCRIPT = asm(("PUSH_INT", 1), ("STORE_GLOBAL", 0), "RETURN_NONE")


def nested_constant(depth):
    return Raw(head(4, 1) * depth + cbor(1))  # [[[...[1]...]]]


# (name, file bytes, expected stderr text)
CASES = [
    # the bug report: a top-level loop whose STORE_GLOBAL became NOP NOP
    ("store_global_nopped",
     script(("PUSH_INT", 0), ("STORE_LOCAL", 0), ("LOAD_LOCAL", 0), ("PUSH_INT", 3), "LT_I",
            ("JUMP_IF_FALSE", 20), ("LOAD_LOCAL", 0), "NOP", "NOP", ("INC_LOCAL_I", 0, 1),
            ("JUMP", 4), "RETURN_NONE", num_locals=1),
     "function <script> pc 18: stack depth 1 on this path to pc 4, 0 on another"),
    ("stack_underflow", script("POP", "RETURN_NONE"),
     "function <script> pc 0: stack underflow: POP pops 1 value(s) but the stack holds 0"),
    ("return_on_empty_stack", script("RETURN"), "function <script> pc 0: stack underflow: RETURN pops 1"),
    ("call_args_underflow",
     program([function("<script>", asm(("CALL", 1, 2), "POP", "RETURN_NONE")),
              function("f", asm(("LOAD_LOCAL", 0), "RETURN"), num_params=2, num_locals=2)]),
     "function <script> pc 0: stack underflow: CALL pops 2"),
    ("stack_overflow", script(("PUSH_INT", 1), ("PUSH_INT", 2), "POP", "POP", "RETURN_NONE", max_stack=1),
     "function <script> pc 2: stack overflow: PUSH_INT leaves 2 value(s) on the stack, above the function's maxStack 1"),
    ("handler_overflows",
     script(("TRY", 4), "END_TRY", "RETURN_NONE", "RETURN_NONE", max_stack=0),
     "function <script> pc 0: stack overflow: the handler at pc 4 starts with 1 value(s)"),
    ("growing_loop", script(("PUSH_INT", 1), ("JUMP", 0)),
     "function <script> pc 2: stack depth 1 on this path to pc 0, 0 on another"),
    ("jump_into_operand", script(("JUMP", 1), "RETURN_NONE"),
     "function <script> pc 0: JUMP: jump target 1 is not an instruction start"),
    ("jump_out_of_code", script(("JUMP", 1000), "RETURN_NONE"),
     "function <script> pc 0: JUMP: jump target 1000 is not an instruction start"),
    ("falls_off_the_end", script(("PUSH_INT", 1), "POP"),
     "function <script> pc 2: control falls off the end of the code"),
    ("jump_to_the_end", script(("JUMP", 2)), "function <script> pc 0: control falls off the end of the code"),
    ("empty_code", script(), "function <script>: empty code"),
    ("backward_conditional_jump", script("PUSH_TRUE", ("JUMP_IF_TRUE", 0), "RETURN_NONE"),
     "function <script> pc 1: JUMP_IF_TRUE jumps back to pc 0"),
    ("backward_handler", script("NOP", ("TRY", 0), "RETURN_NONE"),
     "function <script> pc 1: TRY jumps back to pc 0"),
    ("add_i_on_string", script(("PUSH_CONST", 2), ("PUSH_INT", 1), "ADD_I", "POP", "RETURN_NONE"),
     "function <script> pc 4: ADD_I needs an int at stack slot top-1 but finds a string"),
    ("add_d_on_int", script(("PUSH_INT", 1), ("PUSH_CONST", 1), "ADD_D", "POP", "RETURN_NONE"),
     "function <script> pc 4: ADD_D needs a double at stack slot top-1 but finds an int"),
    ("not_on_int", script(("PUSH_INT", 1), "NOT", "POP", "RETURN_NONE"),
     "function <script> pc 2: NOT needs a bool on top of the stack but finds an int"),
    ("jump_if_on_string", script(("PUSH_CONST", 2), ("JUMP_IF_FALSE", 4), "RETURN_NONE"),
     "function <script> pc 2: JUMP_IF_FALSE needs a bool on top of the stack but finds a string"),
    ("add_k_d_int_constant", script(("PUSH_CONST", 1), ("ADD_K_D", 0), "POP", "RETURN_NONE"),
     "function <script> pc 2: ADD_K_D: constant K0 is not a double"),
    ("end_try_without_try", script("END_TRY", "RETURN_NONE"),
     "function <script> pc 0: END_TRY without an open TRY in this function"),
    ("try_depth_differs",
     script("PUSH_TRUE", ("JUMP_IF_FALSE", 5), ("TRY", 7), "NOP", "RETURN_NONE", "POP", "RETURN_NONE"),
     "function <script> pc 3: 1 open try region(s) on this path to pc 5, 0 on another"),
    ("call_wrong_arity",
     program([function("<script>", asm(("PUSH_INT", 1), ("CALL", 1, 1), "POP", "RETURN_NONE")),
              function("f", asm(("LOAD_LOCAL", 0), "RETURN"), num_params=2, num_locals=2)]),
     "function <script> pc 2: CALL passes 1 argument(s) to f, which takes 2"),
    ("parfor_wrong_arity",
     program([function("<script>", asm(("PUSH_INT", 0), ("PUSH_INT", 9), ("PUSH_INT", 1),
                                      ("PARFOR", 1, 0, 0), "RETURN_NONE")),
              function("body", asm("RETURN_NONE"), num_params=2, num_locals=2)]),
     "function <script> pc 6: PARFOR passes 3 + 0 argument(s) to body, which takes 2"),
    ("invalid_opcode", script(999), "function <script> pc 0: invalid opcode 999"),
    ("truncated_instruction", script("PUSH_INT"),
     "function <script> pc 0: PUSH_INT needs 1 operand(s) but only 0 word(s) remain"),
    ("constant_out_of_range", script(("PUSH_CONST", 3), "POP", "RETURN_NONE"),
     "function <script> pc 0: PUSH_CONST: constant operand K3 out of range"),
    ("local_out_of_range", script(("LOAD_LOCAL", 5), "POP", "RETURN_NONE", num_locals=1),
     "function <script> pc 0: LOAD_LOCAL: local L5 out of range"),
    ("global_out_of_range", script(("PUSH_INT", 1), ("STORE_GLOBAL", 1), "RETURN_NONE"),
     "function <script> pc 2: STORE_GLOBAL: global operand G1 out of range"),
    ("function_out_of_range", script(("CALL", 7, 0), "POP", "RETURN_NONE"),
     "function <script> pc 0: CALL: function operand F7 out of range"),
    ("string_out_of_range", script(("PUSH_CONST", 2), ("THROW", 4)),
     "function <script> pc 2: THROW: string operand S4 out of range"),
    ("count_too_big", script(("PRINT", 70000), "RETURN_NONE"), "function <script> pc 0: PRINT: count 70000 out of range"),
    ("for_locals_out_of_range", script(("FOR_PREP", 0, 3), "RETURN_NONE", num_locals=2),
     "function <script> pc 0: FOR_PREP uses locals L0..L2 but the function has 2 local(s)"),
    ("huge_num_locals", program([function("<script>", OK_SCRIPT, num_locals=1 << 30, localNames=[])]),
     "function <script>: numLocals 1073741824 exceeds the limit"),
    ("huge_max_stack", program([function("<script>", OK_SCRIPT, max_stack=1 << 30)]),
     "function <script>: maxStack 1073741824 out of range"),
    ("main_out_of_range", program([function("<script>", OK_SCRIPT)], mainFunction=3),
     "program: mainFunction 3 out of range"),
    # file-level defects name what is wrong
    ("truncated_file", program([function("<script>", OK_SCRIPT)])[:-9], "tgb: malformed file: CBOR: at byte"),
    ("code_not_words", program([dict(function("<script>", OK_SCRIPT), code=b"\x01\x02\x03")]),
     "tgb: functions[0].code: byte string length 3 is not a multiple of 4"),
    ("huge_array_count", program([function("<script>", OK_SCRIPT)], constants=Raw(b"\x9b" + struct.pack(">Q", 1 << 60))),
     "tgb: malformed file: CBOR: at byte"),
    ("huge_text_length", program([function("<script>", OK_SCRIPT)], strings=Raw(b"\x81\x7b" + struct.pack(">Q", 1 << 62))),
     "text string length 4611686018427387904 exceeds the remaining"),
    ("deeply_nested_constant", program([function("<script>", OK_SCRIPT)], constants=Raw(head(4, 1) + cbor(nested_constant(100000)))),
     "nesting deeper than 64"),
    ("missing_key", cbor({"magic": "TGBC", "version": 2}), "tgb: file: missing key"),
    ("not_tgb", b"\x00", "not a .tgb file"),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True, help="tglang command (split on spaces)")
    ap.add_argument("--out", help="directory for the .tgb files (default: temporary)")
    args = ap.parse_args()
    out = args.out or tempfile.mkdtemp(prefix="tg-hostile-")
    os.makedirs(out, exist_ok=True)
    failed = 0
    names = set()
    for name, data, expect in CASES:
        assert name not in names, name
        names.add(name)
        path = os.path.join(out, name + ".tgb")
        with open(path, "wb") as fh:
            fh.write(data)
        p = subprocess.run(args.exe.split() + ["run", path], capture_output=True, text=True, timeout=60)
        want = name + ".tgb: invalid bytecode: "
        ok = p.returncode == 2 and want in p.stderr and expect in p.stderr
        if not ok:
            failed += 1
            print(f"FAIL {name}: exit {p.returncode}, expected 2 and stderr containing\n"
                  f"     {want}...{expect}\n     stderr: {p.stderr.strip()[:500]}")
        else:
            print(f"ok   {name}")
    print(f"{len(CASES) - failed} passed, {failed} failed ({out})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
