#!/usr/bin/env python3
"""End-to-end tests of `tetviz simplify` (thesis chapter 5, issue 12).

Usage: test_simplify.py TETVIZ_EXE CASE   (exit 0 pass, 1 fail, 77 skipped)
The accuracy the CLI reports is measured at every input datum (exact
location); these tests check it against the requested bound, and check the
counts against the input's.
"""
import json
import os
import subprocess
import sys
import tempfile

SKIP = 77
EXE, CASE = sys.argv[1], sys.argv[2]
EMBEDDED = os.environ.get("TETVIZ_EMBEDDED_DATA_DIR", "")


def run(*args):
    p = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=900)
    return p.returncode, p.stdout, p.stderr


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def need(name):
    d = os.environ.get("TETVIZ_DATA") or os.environ.get("TETVIZ_DEFAULT_DATA_DIR", "")
    p = os.path.join(d, name)
    if os.path.exists(p):
        return p
    if os.environ.get("CI") == "true":
        print(f"FAIL: real dataset {name} missing in CI")
        sys.exit(1)
    print(f"SKIPPED: real dataset {name} not found (set TETVIZ_DATA or place it in ../shared/data)")
    sys.exit(SKIP)


def simplify(path, method, error, *extra):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "s.vtu")
        code, so, se = run("--json", "simplify", path, "--method", method, "--error", str(error),
                           "--warping", str(error), "-o", out, *extra)
        check(code == 0, f"simplify {method} {error} exited {code}: {se.strip()}")
        j = json.loads(so)
        check(os.path.getsize(out) > 0, "no output file")
    for k in ("vertices", "tetrahedra", "seconds", "max_error", "max_warping", "measured_error", "measured_warping"):
        check(k in j, f"no '{k}' in the JSON")
    check(0 <= j["measured_error"] <= error / 100 + 1e-12, f"measured error {j['measured_error']} above {error} %")
    check(0 <= j["measured_warping"] <= error / 100 + 1e-12, f"measured warping {j['measured_warping']} above {error} %")
    check(0 < j["vertices"] < j["input_vertices"], f"{j['vertices']} vertices of {j['input_vertices']}")
    check(j["tetrahedra"] > 0, "no tetrahedra")
    return j


if CASE == "refine":
    c60 = os.path.join(EMBEDDED, "c60.vti")
    coarse, fine = simplify(c60, "refine", 4), simplify(c60, "refine", 1)
    check(coarse["vertices"] < fine["vertices"], "4 % keeps no fewer vertices than 1 %")
    blocks = simplify(c60, "refine", 2, "--blocks", "2,2,2")
    print("PASS", coarse["vertices"], fine["vertices"], blocks["vertices"])
elif CASE == "decimate":
    c60 = os.path.join(EMBEDDED, "c60.vti")
    j = simplify(c60, "decimate", 2)
    print("PASS", j["vertices"], j["tetrahedra"])
elif CASE == "bluntfin":
    j = simplify(need("bluntfinxyz.bin"), "refine", 1)
    check(j["vertices"] < 14162, f"{j['vertices']} vertices at 1 %: not fewer than the thesis's 14,162")
    print("PASS", j["vertices"])
elif CASE == "errors":
    c60 = os.path.join(EMBEDDED, "c60.vti")
    for args, code in (((c60, "--error", "-1"), 2), (("missing.vti",), 3),
                       ((c60, "--method", "decimate", "--blocks", "2,2,2"), 2)):
        c, so, se = run("simplify", *args)
        check(c == code, f"simplify {args} exited {c}, expected {code}: {se.strip()}")
        check(len(se.strip().splitlines()) == 1 and "error" in se, f"not one error line: {se!r}")
    c, so, se = run("simplify", c60, "--method", "nope")  # refused by the option parser
    check(c == 2 and "--method" in se, f"--method nope exited {c}: {se.strip()}")
    print("PASS")
else:
    print("unknown case", CASE)
    sys.exit(1)
