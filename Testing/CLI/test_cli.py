#!/usr/bin/env python3
"""End-to-end tests of the `tetviz` command line.

Usage: test_cli.py TETVIZ_EXE CASE
Each CASE is one ctest. Exit 0 pass, 1 fail, 77 skipped (real data absent
outside CI). The expected counts are properties of the datasets (grid sizes,
5 or 6 tetrahedra per hexahedron), not outputs copied from a run.
"""
import json
import os
import subprocess
import sys
import tempfile

SKIP = 77
EXE = sys.argv[1]
CASE = sys.argv[2]
SRC = os.path.dirname(os.path.abspath(__file__))


def data_dir():
    env = os.environ.get("TETVIZ_DATA")
    if env and os.path.isdir(env):
        return env
    d = os.environ.get("TETVIZ_DEFAULT_DATA_DIR", "")
    return d if os.path.isdir(d) else None


def need(name):
    d = data_dir()
    p = os.path.join(d, name) if d else None
    if p and os.path.exists(p):
        return p
    if os.environ.get("CI") == "true":
        print(f"FAIL: real dataset {name} missing in CI")
        sys.exit(1)
    print(f"SKIPPED: real dataset {name} not found (set TETVIZ_DATA or place it in ../shared/data)")
    sys.exit(SKIP)


def run(*args):
    p = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


def info(path, *extra):
    code, out, err = run("--json", "info", path, *extra)
    if code != 0:
        print(f"FAIL: tetviz info {path} exited {code}: {err.strip()}")
        sys.exit(1)
    return json.loads(out)


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def grid_case(name, dims, scalar_range=None, extra=()):
    j = info(need(name), *extra)
    hexes = (dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1)
    check(j["points"] == dims[0] * dims[1] * dims[2], f"points {j['points']}")
    check(j["tets"] == 6 * hexes, f"tets {j['tets']} != 6*{hexes}")
    # boundary of a box of hexahedra: 2 triangles per boundary quad
    quads = 2 * ((dims[0] - 1) * (dims[1] - 1) + (dims[1] - 1) * (dims[2] - 1) + (dims[0] - 1) * (dims[2] - 1))
    check(j["boundary_faces"] == 2 * quads, f"boundary faces {j['boundary_faces']} != {2 * quads}")
    check(4 * j["tets"] == 2 * j["internal_faces"] + j["boundary_faces"], "face count identity")
    check(j["validation"]["inverted_tets"] == 0, "inverted tets")
    if scalar_range:
        act = [a for a in j["point_arrays"] if a["active"]]
        check(act and act[0]["range"] == list(scalar_range), f"scalar range {act}")
    return j


def main():
    if CASE == "bucky":
        grid_case("Bucky.raw", (32, 32, 32), (1.0, 248.0))
    elif CASE == "ironprot":
        grid_case("ironProt.vtk", (68, 68, 68))
    elif CASE == "neghip":
        grid_case("neghip.slc", (66, 66, 66))
    elif CASE == "hydrogen":
        grid_case("hydrogen.vti", (64, 64, 64))
    elif CASE == "tetramesh":
        j = info(need("tetraMesh.vtk"))
        check(j["points"] == 55 and j["tets"] == 160, f"{j['points']} points {j['tets']} tets")
        check(j["input_cells"] == 160, "tets pass through unchanged")
    elif CASE == "bluntfin":
        f = need("bluntfinxyz.bin")
        j6 = info(f)
        j5 = info(f, "--tets-per-hex", "5")
        check(j6["points"] == 40960, f"points {j6['points']}")
        check(j6["tets"] == 224874, f"6-split tets {j6['tets']}")
        check(j5["tets"] == 187395, f"5-split tets {j5['tets']}")
        check(j6["validation"]["duplicate_points"] == 39, f"duplicates {j6['validation']['duplicate_points']}")
        act = [a for a in j6["point_arrays"] if a["active"]]
        check(act and abs(act[0]["range"][0] - 0.1926) < 1e-3 and abs(act[0]["range"][1] - 4.9775) < 1e-3,
              f"density range {act}")
    elif CASE == "post":
        f = need("postxyz.bin")
        j6 = info(f, "--function", "153")
        j5 = info(f, "--function", "153", "--tets-per-hex", "5")
        check(j6["tets"] == 616050, f"6-split tets {j6['tets']}")
        check(j5["tets"] == 513375, f"5-split tets {j5['tets']}")
        check(j6["validation"]["duplicate_points"] >= 38 * 38 - 1, "Post's seam plane of duplicated points")
    elif CASE == "convert":
        src = os.path.join(os.environ["TETVIZ_EMBEDDED_DATA_DIR"], "c60.vti")
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "c60.vtu")
            code, _, err = run("--quiet", "convert", src, out, "--tets-per-hex", "5")
            check(code == 0, f"convert exited {code}: {err}")
            j = info(out)
            check(j["tets"] == 5 * 31 ** 3, f"tets {j['tets']}")
            check(j["input_type"] == "vtkUnstructuredGrid", j["input_type"])
            check(j["validation"]["clean"], "a split grid is a clean complex")
    elif CASE == "contour":
        src = os.path.join(os.environ["TETVIZ_EMBEDDED_DATA_DIR"], "c60.vti")
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "iso.vtp")
            code, o, err = run("--json", "contour", src, "--value", "0.3", "--value", "0.6", "-o", out)
            check(code == 0, f"contour exited {code}: {err}")
            j = json.loads(o)
            check(len(j["values"]) == 2 and all(v["triangles"] > 0 for v in j["values"]), str(j["values"]))
            check(sum(v["triangles"] for v in j["values"]) == j["triangles"], "per-value counts add up")
            check(os.path.getsize(out) > 0, "surface written")
            # the 0.6 surface lies inside the 0.3 one: fewer triangles
            check(j["values"][1]["triangles"] < j["values"][0]["triangles"], "nested surfaces")
            code, _, err = run("contour", src, "-o", out)
            check(code == 2, f"contour without --value: exit {code}")
            # --normals triangle-average (issue 18): VTK's normals, the same surface
            check(j["normals"] == "vertex-gradients", str(j.get("normals")))
            code, o2, err = run("--json", "contour", src, "--value", "0.3", "--value", "0.6",
                                "--normals", "triangle-average")
            check(code == 0, f"contour --normals triangle-average exited {code}: {err}")
            j2 = json.loads(o2)
            check(j2["normals"] == "triangle-average", str(j2.get("normals")))
            check(j2["triangles"] == j["triangles"] and j2["points"] == j["points"], "same surface in both modes")
            code, _, err = run("contour", src, "--value", "0.3", "--normals", "flat")
            check(code == 2, f"bad --normals: exit {code}")
    elif CASE == "contour-bluntfin":
        f = need("bluntfinxyz.bin")
        code, o, err = run("--json", "contour", f, "--value", "0.5371", "--value", "4.8722")
        check(code == 0, f"exit {code}: {err}")
        j = json.loads(o)
        check(j["tets"] == 224874, str(j["tets"]))
        # two isovalues of a new mesh: a direct scan, no tree built; with the
        # tree, it must be a real one
        check(j["search"] == "direct scan" or (j["tree"]["nodes"] > 0 and j["tree"]["depth"] > 0), str(j))
        check(all(v["triangles"] > 0 for v in j["values"]), str(j["values"]))
    elif CASE == "mesh":
        # a closed sphere surface written with VTK's Python (Debian's python3-vtk9)
        from vtkmodules.vtkFiltersSources import vtkSphereSource
        from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
        field = os.path.join(os.environ["TETVIZ_EMBEDDED_DATA_DIR"], "c60.vti")
        with tempfile.TemporaryDirectory() as d:
            sph = vtkSphereSource()
            sph.SetCenter(15.5, 15.5, 15.5)
            sph.SetRadius(10)
            sph.SetThetaResolution(24)
            sph.SetPhiResolution(16)
            w = vtkXMLPolyDataWriter()
            w.SetInputConnection(sph.GetOutputPort())
            surf = os.path.join(d, "sphere.vtp")
            w.SetFileName(surf)
            w.Write()
            out = os.path.join(d, "ball.vtu")
            code, o, err = run("--json", "mesh", surf, "-o", out, "--field", field, "--max-volume", "5")
            check(code == 0, f"mesh exited {code}: {err}")
            j = json.loads(o)
            check(j["tets"] > 100 and j["points"] > sph.GetOutput().GetNumberOfPoints(), str(j))
            mi = info(out)
            check(mi["validation"]["inverted_tets"] == 0 and mi["validation"]["zero_volume_tets"] == 0, str(mi["validation"]))
            # the polyhedral ball's volume is below the sphere's and close to it
            vol = 4.0 / 3.0 * 3.141592653589793 * 10 ** 3
            check(0.9 * vol < mi["volume"] < vol, f"volume {mi['volume']} vs sphere {vol}")
            names = [a["name"] for a in mi["point_arrays"]]
            check("density" in names, f"field sampled onto the mesh: {names}")
            # an open surface (a hemisphere cap) is refused with one error line
            sph.SetEndTheta(180)
            w.SetFileName(os.path.join(d, "open.vtp"))
            w.Write()
            code, o, err = run("mesh", os.path.join(d, "open.vtp"), "-o", out)
            check(code == 4 and "not closed" in err and err.count("tetviz: error:") == 1, f"{code} {err!r}")
    elif CASE == "missing":
        code, out, err = run("info", "/nonexistent/file.vti")
        check(code == 3, f"exit code {code}")
        check(err.startswith("tetviz: error:") and "no such file" in err and err.count("\n") == 1, repr(err))
    elif CASE == "corrupt":
        with tempfile.TemporaryDirectory() as d:
            for name, data in (("bad.vtk", b"# vtk DataFile Version 3.0\ngarbage\nBINARY\nDATASET NOPE\n\x00\xff" * 20),
                               ("bad.vti", b"<?xml version='1.0'?><VTKFile type='ImageData'><Image"),
                               ("bad.raw", b"\x01\x02\x03")):
                p = os.path.join(d, name)
                with open(p, "wb") as f:
                    f.write(data)
                code, out, err = run("info", p)
                check(code in (2, 4), f"{name}: exit code {code}, stderr {err!r}")
                lines = [l for l in err.splitlines() if l.startswith("tetviz: error:")]
                check(len(lines) == 1, f"{name}: one error line expected, got {err!r}")
    elif CASE == "badargs":
        code, _, err = run("info")
        check(code == 2, f"missing argument: exit {code}")
        code, _, err = run("info", "x.vti", "--tets-per-hex", "7")
        check(code == 2, f"bad --tets-per-hex: exit {code}")
        code, _, _ = run("--help")
        check(code == 0, "--help exits 0")
    elif CASE in ("split", "split-bluntfin"):
        # tetviz split (issue 6): the mesh split along isosurfaces (thesis chapter 4)
        if CASE == "split":
            src = os.path.join(os.environ.get("TETVIZ_EMBEDDED_DATA_DIR", os.path.join(SRC, "..", "..", "Data")), "c60.vti")
            values = ["0.3", "0.6"]
        else:
            src = need("bluntfinxyz.bin")
            values = ["0.5371", "2.1305"]
        j0 = info(src)
        with tempfile.TemporaryDirectory() as d:
            out, facets = os.path.join(d, "split.vtu"), os.path.join(d, "facets.vtp")
            args = ["--json", "split", src]
            for v in values:
                args += ["--iso", v]
            code, o, err = run(*args, "-o", out, "--facets", facets)
            check(code == 0, f"split exited {code}: {err}")
            j = json.loads(o)
            check(j["tets"] == j0["tets"], f"tets {j['tets']} != info's {j0['tets']}")
            check(0 < j["split_tets"] < j["tets"], f"split tets {j['split_tets']}")
            # every crossed tet gives at least two pieces, the others one
            check(j["pieces"] >= j["tets"] + j["split_tets"], f"pieces {j['pieces']}")
            check(sum(j["pieces_per_block"]) == j["pieces"], "pieces per block sum")
            check(len(j["pieces_per_block"]) == len(values) + 1, "one block per interval")
            check(all(n > 0 for n in j["pieces_per_block"]), f"empty block {j['pieces_per_block']}")
            check(abs(j["volume_out"] - j["volume_in"]) <= 1e-9 * abs(j["volume_in"]), "volume conserved")
            check(j["points"] == j0["points"] + j["new_points"], "points = input points + edge points")
            check(all(v["facets"] > 0 for v in j["values"]), f"facets per value {j['values']}")
            check(os.path.getsize(out) > 0 and os.path.getsize(facets) > 0, "outputs written")
            # the written file, read back with VTK
            from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLPolyDataReader
            r = vtkXMLUnstructuredGridReader()
            r.SetFileName(out)
            r.Update()
            g = r.GetOutput()
            check(g.GetNumberOfCells() == j["pieces"], f"written cells {g.GetNumberOfCells()}")
            blocks = g.GetCellData().GetArray("tvBlock")
            check(blocks is not None and g.GetCellData().GetArray("tvSourceCell") is not None, "cell arrays")
            counts = [0] * (len(values) + 1)
            for c in range(blocks.GetNumberOfTuples()):
                counts[int(blocks.GetValue(c))] += 1
            check(counts == j["pieces_per_block"], f"blocks in the file {counts}")
            rp = vtkXMLPolyDataReader()
            rp.SetFileName(facets)
            rp.Update()
            check(rp.GetOutput().GetNumberOfCells() == j["facets"], "written facets")
            # the values' order does not matter
            code, o2, err = run("--json", "split", src, *sum((["--iso", v] for v in reversed(values)), []))
            check(code == 0, f"split (reversed values) exited {code}: {err}")
            j2 = json.loads(o2)
            check(j2["pieces"] == j["pieces"] and j2["pieces_per_block"] == j["pieces_per_block"], "order of --iso")
    elif CASE == "split-errors":
        src = os.path.join(os.environ.get("TETVIZ_EMBEDDED_DATA_DIR", os.path.join(SRC, "..", "..", "Data")), "c60.vti")
        code, _, err = run("split", src, "-o", "x.vtu")
        check(code == 2, f"split without --iso: exit {code}")
        code, _, err = run("split", "/nonexistent/file.vti", "--iso", "1")
        check(code == 3, f"split of a missing file: exit {code}")
        code, _, err = run("split", src, "--iso", "nan")
        check(code == 2 and err.startswith("tetviz: error:"), f"split --iso nan: exit {code}, {err!r}")
    else:
        print("unknown case", CASE)
        sys.exit(1)
    print("PASS", CASE)


main()
