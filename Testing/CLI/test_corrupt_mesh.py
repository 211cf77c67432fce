#!/usr/bin/env python3
"""Corrupt .vtu files through every tetviz command (issue 16).

Usage: test_corrupt_mesh.py TETVIZ_EXE CASE
CASE: one of the corruptions below, or "valid" (the uncorrupted mesh works in
every command: the generator is right), "nan-scalars" (contour refuses NaN
scalars, info reports them), "atomic" (a failed write leaves no file: an
existing output is kept intact and no temporary file is left behind).

The generator writes an ASCII VTK XML unstructured grid: a 3x3x3 lattice of
points, each of its 8 cubes split into 6 tetrahedra, with the point scalar
s = x + y + z. Each corruption changes one thing. Every command (info,
contour, render, sort, split, simplify) must exit with code 2 and print
exactly one line on stderr, "tetviz: error: ...", naming what is wrong;
a crash (signal) or any other outcome fails.
"""
import math
import os
import subprocess
import sys
import tempfile

EXE = sys.argv[1]
CASE = sys.argv[2]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TF = os.path.join(ROOT, "Examples", "TransferFunctions", "paraview-cool-to-warm.json")

KUHN = [(0, 1, 3, 7), (0, 3, 2, 7), (0, 2, 6, 7), (0, 6, 4, 7), (0, 4, 5, 7), (0, 5, 1, 7)]


def lattice(n=3):
    pts = [(float(i), float(j), float(k)) for k in range(n) for j in range(n) for i in range(n)]
    idx = lambda i, j, k: i + n * (j + n * k)
    tets = []
    for k in range(n - 1):
        for j in range(n - 1):
            for i in range(n - 1):
                c = [idx(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1)) for b in range(8)]
                for t in KUHN:
                    tets.append([c[v] for v in t])
    # positive orientation (VTK_TETRA convention)
    out = []
    for t in tets:
        a, b, c, d = (pts[v] for v in t)
        u = [b[q] - a[q] for q in range(3)]
        v = [c[q] - a[q] for q in range(3)]
        w = [d[q] - a[q] for q in range(3)]
        det = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
               u[2] * (v[0] * w[1] - v[1] * w[0]))
        out.append(t if det > 0 else [t[0], t[2], t[1], t[3]])
    return pts, out


def fmt(x):
    if isinstance(x, float) and math.isnan(x):
        return "nan"
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(x)


def write_vtu(path, pts, tets, scalars, offsets=None, types=None):
    offsets = offsets if offsets is not None else [4 * (c + 1) for c in range(len(tets))]
    types = types if types is not None else [10] * len(tets)
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
                'header_type="UInt64">\n<UnstructuredGrid>\n')
        f.write(f'<Piece NumberOfPoints="{len(pts)}" NumberOfCells="{len(tets)}">\n')
        f.write('<PointData Scalars="s"><DataArray type="Float64" Name="s" format="ascii">')
        f.write(" ".join(fmt(v) for v in scalars))
        f.write("</DataArray></PointData>\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
                "format=\"ascii\">")
        f.write(" ".join(fmt(c) for p in pts for c in p))
        f.write("</DataArray></Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">")
        f.write(" ".join(str(v) for t in tets for v in t))
        f.write('</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">')
        f.write(" ".join(str(o) for o in offsets))
        f.write('</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">')
        f.write(" ".join(str(t) for t in types))
        f.write("</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n")


def corrupt(case):
    """(points, tets, scalars, offsets, types, word expected in the message)"""
    pts, tets = lattice()
    s = [p[0] + p[1] + p[2] for p in pts]
    n = len(pts)
    off = None
    types = None
    word = None
    if case == "id-too-large":
        tets[17][2] = n + 1000
        word = "cell 17"
    elif case == "id-negative":
        tets[5][0] = -3
        word = "cell 5"
    elif case == "nan-point":
        pts[11] = (1.0, float("nan"), 0.0)
        word = "point 11"
    elif case == "inf-point":
        pts[20] = (float("inf"), 2.0, 2.0)
        word = "point 20"
    elif case == "short-scalars":
        s = s[:-4]
        word = None  # VTK's XML reader refuses the short array: its message names it
    elif case == "offsets-decreasing":
        off = [4 * (c + 1) for c in range(len(tets))]
        off[9], off[10] = off[10], off[9]
        word = None
    elif case == "offsets-past-end":
        off = [4 * (c + 1) for c in range(len(tets))]
        off[-1] += 8
        word = None
    elif case in ("valid", "nan-scalars", "atomic"):
        if case == "nan-scalars":
            s[13] = float("nan")
            word = "NaN"
    else:
        raise SystemExit(f"unknown case {case}")
    return pts, tets, s, off, types, word


def commands(path, d):
    return {
        "info": ["info", path],
        "contour": ["contour", path, "--value", "3", "-o", os.path.join(d, "c.vtp")],
        "render": ["render", path, "--tf", TF, "--size", "32x32", "-o", os.path.join(d, "r.png")],
        "sort": ["sort", path, "--direction", "0,0,1"],
        "split": ["split", path, "--iso", "3", "-o", os.path.join(d, "s.vtu")],
        "simplify": ["simplify", path, "--method", "decimate", "-o", os.path.join(d, "d.vtu")],
    }


def run(args):
    p = subprocess.run([EXE, "--quiet", *args], capture_output=True, text=True, errors="replace", timeout=300)
    return p.returncode, p.stdout, p.stderr


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def main():
    with tempfile.TemporaryDirectory() as d:
        pts, tets, s, off, types, word = corrupt(CASE)
        path = os.path.join(d, f"{CASE}.vtu")
        write_vtu(path, pts, tets, s, off, types)
        cmds = commands(path, d)
        if CASE == "valid":
            for name, args in cmds.items():
                code, _, err = run(args)
                if code != 0:
                    fail(f"{name} on the valid mesh exited {code}: {err.strip()}")
            print(f"{len(cmds)} passed, 0 failed")
            return 0
        if CASE == "atomic":
            # an existing output survives a failed run intact, and no temporary file stays
            out = os.path.join(d, "c.vtp")
            with open(out, "w") as f:
                f.write("previous content\n")
            bad = os.path.join(d, "bad.vtu")
            p2, t2, s2, _, _, _ = corrupt("id-too-large")
            write_vtu(bad, p2, t2, s2)
            code, _, err = run(["contour", bad, "--value", "3", "-o", out])
            if code != 2 or open(out).read() != "previous content\n":
                fail(f"failed contour changed its output (exit {code}): {err.strip()}")
            # a write that fails (the folder is a file) leaves nothing
            code, _, err = run(["contour", path, "--value", "3", "-o", os.path.join(path, "x.vtp")])
            if code == 0:
                fail("writing into a file as a folder succeeded")
            # a good run replaces the file completely, leaving no temporary next to it
            for name in ("contour", "render", "split", "simplify"):
                code, _, err = run(cmds[name])
                if code != 0:
                    fail(f"{name} exited {code}: {err.strip()}")
            left = [f for f in os.listdir(d) if ".tmp" in f]
            if left:
                fail(f"temporary files left: {left}")
            if not open(out, "rb").read().startswith(b"<?xml"):
                fail("contour output not replaced")
            print("4 passed, 0 failed")
            return 0
        if CASE == "nan-scalars":
            code, _, err = run(cmds["contour"])
            lines = err.strip().splitlines()
            if code != 2 or len(lines) != 1 or "NaN" not in err or "point 13" not in err:
                fail(f"contour on NaN scalars: exit {code}, stderr {err!r}")
            code, out, err = run(["--json", "info", path])
            import json
            if code != 0 or json.loads(out)["validation"]["non_finite_scalars"] != 1:
                fail(f"info on NaN scalars: exit {code} {out[:200]} {err!r}")
            print("2 passed, 0 failed")
            return 0
        passed = 0
        for name, args in cmds.items():
            code, _, err = run(args)
            lines = [l for l in err.splitlines() if l.strip()]
            if code < 0:
                fail(f"{name}: crashed (signal {-code})")
            if code != 2:
                fail(f"{name}: exit code {code} (2 expected), stderr {err!r}")
            if len(lines) != 1 or not lines[0].startswith("tetviz: error:"):
                fail(f"{name}: {len(lines)} stderr lines: {err!r}")
            if word and word not in lines[0]:
                fail(f"{name}: the message does not name '{word}': {lines[0]}")
            print(f"{name}: {lines[0]}")
            passed += 1
        print(f"{passed} passed, 0 failed")
        return 0


if __name__ == "__main__":
    sys.exit(main())
