#!/usr/bin/env python3
"""End-to-end tests of `tetviz sort` (issue 4: visibility sorting).

Usage: test_sort.py TETVIZ_EXE CASE. Exit 0 pass, 1 fail, 77 skipped.
The properties asserted are those of the methods: the power sort of a mesh
with a certified lifting and MPVO without cycles have no misordered
face-adjacent pair (the exact checker counts them); VTK's centroid sort
misorders some on the same views (so the checker can fail).
"""
import json
import os
import subprocess
import sys
import tempfile

SKIP = 77
EXE = sys.argv[1]
CASE = sys.argv[2]
EMBEDDED = os.environ.get("TETVIZ_EMBEDDED_DATA_DIR", "")


def run(*args):
    p = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def sort_json(*args):
    code, out, err = run("--json", "sort", *args)
    check(code == 0, f"tetviz sort {' '.join(args)} exited {code}: {err.strip()}")
    return json.loads(out)


def by_method(j):
    return {r["method"]: r for r in j["results"]}


def exact_methods(j, name, centroid_fails=True):
    r = by_method(j)
    check(set(r) == {"auto", "mpvo", "centroid"}, f"{name}: methods {sorted(r)}")
    lift = r["auto"]["lifting"]
    check(lift["projectivity"] == "projective" and lift["certified"], f"{name}: lifting {lift}")
    check(r["auto"]["used"] == "power", f"{name}: auto used {r['auto']['used']}")
    for m in ("auto",):
        check(r[m]["check"]["violations"] == 0, f"{name}: {m} has {r[m]['check']['violations']} violations")
        check(r[m]["check"]["ray_violations"] == 0, f"{name}: {m} ray violations {r[m]['check']['ray_violations']}")
    check(r["mpvo"]["cycles_broken"] == 0, f"{name}: MPVO broke cycles on a projective mesh")
    check(r["mpvo"]["check"]["violations"] == 0, f"{name}: MPVO violations")
    if centroid_fails:
        check(r["centroid"]["check"]["violations"] > 0, f"{name}: centroid sort has no violation: the checker cannot fail?")
    check(r["auto"]["check"]["faces"] > 1000, f"{name}: only {r['auto']['check']['faces']} faces checked")
    return r


if CASE == "sort":
    # Kuhn split of a regular grid (cospherical: the lifting is needed) and a
    # Delaunay mesh (fast path or a few repaired rows), perspective and parallel.
    c60 = os.path.join(EMBEDDED, "c60.vti")
    pts = os.path.join(EMBEDDED, "scattered.vtp")
    j = sort_json(c60, "--eye", "40,30,50", "--method", "all", "--check", "--rays", "500")
    check(j["tets"] == 31 ** 3 * 6, f"c60: {j['tets']} tets")
    exact_methods(j, "c60 perspective")
    # Parallel projection of a regular grid: the centroid order happens to be
    # right too, so only the exact methods are asserted.
    exact_methods(sort_json(c60, "--direction", "-1,-0.5,-0.3", "--method", "all", "--check", "--rays", "200"),
                  "c60 parallel", centroid_fails=False)
    exact_methods(sort_json(pts, "--eye", "2,1.5,3", "--method", "all", "--check", "--rays", "200"), "scattered")
elif CASE == "sort-save":
    # The lifting stored as a cell array sorts again without solving.
    c60 = os.path.join(EMBEDDED, "c60.vti")
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "lifted.vtu")
        j = sort_json(c60, "--eye", "40,30,50", "--method", "all", "--save", out)
        check(os.path.exists(out) and j.get("saved") == out, "no saved mesh")
        k = sort_json(out, "--eye", "-20,45,10", "--check")
        r = by_method(k)["auto"]
        check(r["lifting"]["stored_spheres"], f"stored spheres not used: {r['lifting']}")
        check(r["used"] == "power" and r["check"]["violations"] == 0, f"stored-sphere order: {r}")
        # tetviz render draws one frame: the power sort from stored spheres,
        # MPVO at once without them (no lifting for a single frame).
        for mesh, method in ((out, "power"), (c60, "MPVO")):
            png = os.path.join(d, "frame.png")
            code, so, err = run("render", mesh, "-o", png, "--size", "64x64", "--json")
            check(code == 0, f"render {mesh}: exit {code}, '{err.strip()}'")
            pt = json.loads(so)["projected_tetrahedra"]
            check(pt["sort_method"] == method, f"render {mesh}: sorted by {pt['sort_method']}, not {method}")
            if method == "power":
                check(pt["order_violations"] == 0, f"render {mesh}: {pt['order_violations']} order violations")
elif CASE == "sort-errors":
    c60 = os.path.join(EMBEDDED, "c60.vti")
    code, _, err = run("sort", "/nonexistent/mesh.vtu", "--eye", "1,2,3")
    check(code == 3 and err.strip(), f"missing file: exit {code}, '{err.strip()}'")
    code, _, err = run("sort", c60)
    check(code == 2 and "eye" in err, f"no viewpoint: exit {code}, '{err.strip()}'")
    code, _, err = run("sort", c60, "--eye", "1,2")
    check(code == 2, f"bad eye: exit {code}")
    code, _, err = run("sort", c60, "--eye", "1,2,3", "--method", "bogus")
    check(code == 2, f"bad method: exit {code}")
    with tempfile.TemporaryDirectory() as d:
        bad = os.path.join(d, "bad.vtu")
        with open(bad, "w") as f:
            f.write("<VTKFile>not really</VTKFile>")
        code, _, err = run("sort", bad, "--eye", "1,2,3")
        check(code in (2, 4) and err.strip(), f"corrupt file: exit {code}")
else:
    print("unknown case", CASE)
    sys.exit(1)
print("PASS")
