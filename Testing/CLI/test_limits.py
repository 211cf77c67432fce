#!/usr/bin/env python3
"""Resource limits (issue 16): headers that declare more than a file holds or
than the memory allows, and isovalue sweeps of 10^6 values.

Usage: test_limits.py TETVIZ_EXE CASE

Each case runs tetviz in a child limited to 4 GiB of address space
(RLIMIT_AS: should a check regress, the child fails alone, the machine stays
up) and with a wall-clock timeout, and requires the documented outcome:

  huge-legacy   .vtk headers claiming 10^12 points / cells / attribute values
                (ASCII and binary): exit 2, one line, "corrupt" (the legacy scan names the section)
  huge-xml      .vtu/.vti headers claiming 10^12 points (ASCII, appended raw):
                exit 2 "truncated or corrupt"; a zlib-compressed .vtu claiming
                10^12 points (no file-length bound): exit 2 "too large" (the
                memory budget)
  huge-slc      .slc header of 10^4 x 10^4 x 10^4 voxels: exit 2 "too large";
                uncompressed 2000^3 on 1 KiB: "truncated"
  huge-plot3d   PLOT3D grid header of 10^4 x 10^4 x 10^4 points: exit 2
  huge-image    .vti of 10^4^3 points without arrays (nothing to read, so the
                header is consistent): contour refuses the tetrahedralization
                (exit 2 "memory limit"), info completes
  budget        TETVIZ_MEMORY_LIMIT_MB=1 and an honest 200000-point .vtk:
                exit 2 "too large ... TETVIZ_MEMORY_LIMIT_MB"; without it the
                file reads
  sweep-completes  contour --range over 10^6 isovalues on one tetrahedron:
                exit 0, the JSON has 10^6 values and each value crossing the
                tet gives one triangle (checked against the scalar range)
  sweep-capped  contour --range over 10^6 isovalues on Data/sphere_field.vti
                with TETVIZ_MEMORY_LIMIT_MB=256: exit 4, one line naming the
                memory limit, no output file; with 50 values it completes
"""
import json
import os
import resource
import struct
import subprocess
import sys
import tempfile

EXE = sys.argv[1]
CASE = sys.argv[2]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.join(ROOT, "Data")
BIG = 10 ** 12
failures = []


# Under AddressSanitizer (scripts/sanitize.sh sets TETVIZ_SANITIZER=1) RLIMIT_AS
# cannot be used (ASan's shadow memory reserves terabytes of address space):
# the child is bounded by ASan's own hard_rss_limit_mb (4 GiB of resident
# memory) instead.
SANITIZER = os.environ.get("TETVIZ_SANITIZER") == "1"


def limit():
    if not SANITIZER:
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))


def run(args, env=None, timeout=300):
    e = dict(os.environ)
    e.update(env or {})
    if SANITIZER:
        e["ASAN_OPTIONS"] = e.get("ASAN_OPTIONS", "") + ":hard_rss_limit_mb=4096"
    p = subprocess.run([EXE] + args, capture_output=True, text=True, timeout=timeout, env=e, preexec_fn=limit)
    return p.returncode, p.stdout, p.stderr


def expect(what, args, code, words=(), env=None, timeout=300):
    rc, out, err = run(args, env, timeout)
    # warnings (e.g. "no PLOT3D solution file") may precede the one error line
    lines = [l for l in err.splitlines() if l.strip() and not l.startswith("tetviz: warning:")]
    ok = rc == code
    if code != 0:
        ok = ok and len(lines) == 1 and lines[0].startswith("tetviz: error:") and all(w in err for w in words)
    status = "ok" if ok else "FAIL"
    print("%s %s: exit %d, %s" % (status, what, rc, (lines[0] if lines else "(no stderr)")[:300]))
    if not ok:
        failures.append(what)
        print(err[-2000:])
    return rc, out, err


def write(d, name, data):
    p = os.path.join(d, name)
    with open(p, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)
    return p


def huge_legacy(d):
    head = "# vtk DataFile Version 4.2\nhuge\n%s\nDATASET UNSTRUCTURED_GRID\n"
    files = {
        "points-ascii.vtk": head % "ASCII" + "POINTS %d float\n0 0 0 1 0 0 0 1 0 0 0 1\n" % BIG,
        "cells-ascii.vtk": head % "ASCII" + "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS %d %d\n4 0 1 2 3\n" % (BIG, 5 * BIG),
        "types-ascii.vtk": head % "ASCII" + "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES %d\n10\n" % BIG,
        "scalars-ascii.vtk": head % "ASCII" + "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\n"
        "CELL_TYPES 1\n10\nPOINT_DATA 4\nSCALARS s float %d\nLOOKUP_TABLE default\n0 1 2 3\n" % (BIG // 4),
        "field-ascii.vtk": head % "ASCII" + "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\n"
        "CELL_TYPES 1\n10\nPOINT_DATA 4\nFIELD FieldData 1\nf 1 %d double\n0 1 2 3\n" % BIG,
    }
    for name, text in files.items():
        expect("huge-legacy " + name, ["info", write(d, name, text)], 2, ["corrupt"])
    binary = (head % "BINARY").encode() + b"POINTS %d float\n" % BIG + struct.pack(">12f", *([0.0] * 12)) + b"\n"
    expect("huge-legacy points-binary.vtk", ["info", write(d, "points-binary.vtk", binary)], 2, ["corrupt"])


def huge_xml(d):
    vtu = ('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
           'header_type="UInt64">\n<UnstructuredGrid>\n<Piece NumberOfPoints="%d" NumberOfCells="1">\n'
           '<Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1'
           '</DataArray></Points>\n<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3'
           '</DataArray><DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>'
           '<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n</Piece>\n'
           '</UnstructuredGrid>\n</VTKFile>\n') % BIG
    expect("huge-xml points-ascii.vtu", ["info", write(d, "points-ascii.vtu", vtu)], 2, ["truncated or corrupt"])
    vti = ('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian">\n'
           '<ImageData WholeExtent="0 9999 0 9999 0 9999" Origin="0 0 0" Spacing="1 1 1">\n'
           '<Piece Extent="0 9999 0 9999 0 9999"><PointData Scalars="s">'
           '<DataArray type="Float32" Name="s" format="ascii">0 1 2 3</DataArray></PointData>\n'
           '</Piece>\n</ImageData>\n</VTKFile>\n')
    expect("huge-xml image-ascii.vti", ["info", write(d, "image-ascii.vti", vti)], 2, ["truncated or corrupt"])
    # appended raw and compressed: written by VTK, then the point count raised
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(write(d, "small.vtu", vtu.replace('NumberOfPoints="%d"' % BIG, 'NumberOfPoints="4"')))
    r.Update()
    for mode in ("raw", "zlib"):
        w = vtkXMLUnstructuredGridWriter()
        w.SetInputData(r.GetOutput())
        w.SetDataModeToAppended()
        w.EncodeAppendedDataOff()
        if mode == "raw":
            w.SetCompressorTypeToNone()
        else:
            w.SetCompressorTypeToZLib()
        name = os.path.join(d, "appended-%s.vtu" % mode)
        w.SetFileName(name)
        w.Write()
        b = open(name, "rb").read().replace(b'NumberOfPoints="4"', b'NumberOfPoints="%d"' % BIG)
        open(name, "wb").write(b)
        expect("huge-xml appended-%s.vtu" % mode, ["info", name], 2,
               ["truncated or corrupt"] if mode == "raw" else ["too large", "memory limit"])


def huge_slc(d):
    rle = b"11111 10000 10000 10000 8\n1.0 1.0 1.0\n0 0 0 1\n0 0 X" + b"3 X\x7f\x01\x00"
    expect("huge-slc rle.slc", ["info", write(d, "rle.slc", rle)], 2, ["too large", "memory limit"])
    plain = b"11111 2000 2000 2000 8\n1.0 1.0 1.0\n0 0 0 0\n0 0 X" + bytes(1024)
    expect("huge-slc plain.slc", ["info", write(d, "plain.slc", plain)], 2, ["truncated"])


def huge_plot3d(d):
    g = struct.pack("<3i", 10000, 10000, 10000) + struct.pack("<12f", *([0.0] * 12))
    expect("huge-plot3d grid.xyz (no q file)", ["info", write(d, "hugexyz.bin", g)], 2)


def huge_image(d):
    vti = ('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian">\n'
           '<ImageData WholeExtent="0 9999 0 9999 0 9999" Origin="0 0 0" Spacing="1 1 1">\n'
           '<Piece Extent="0 9999 0 9999 0 9999"></Piece>\n</ImageData>\n</VTKFile>\n')
    f = write(d, "empty-image.vti", vti)
    rc, out, err = run(["info", f])
    print("huge-image info: exit %d %s" % (rc, (err.strip().splitlines() or [""])[0][:200]))
    if rc not in (0, 2) or len(err.strip().splitlines()) > 1:
        failures.append("huge-image info")
    expect("huge-image contour", ["contour", f, "--value", "0.5"], 2, ["memory limit"])


def budget(d):
    n = 200000
    lines = ["# vtk DataFile Version 4.2", "points", "ASCII", "DATASET POLYDATA", "POINTS %d float" % n]
    lines += ["%d %d %d" % (i % 97, (i // 97) % 89, i // 8633) for i in range(n)]
    lines += ["VERTICES %d %d" % (n, 2 * n)] + ["1 %d" % i for i in range(n)]
    f = write(d, "points.vtk", "\n".join(lines) + "\n")
    expect("budget 1 MB", ["info", f], 2, ["too large", "TETVIZ_MEMORY_LIMIT_MB"], env={"TETVIZ_MEMORY_LIMIT_MB": "1"})
    expect("budget default", ["info", f], 0)


def sweep_completes(d):
    vtu = ('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian">\n'
           '<UnstructuredGrid>\n<Piece NumberOfPoints="4" NumberOfCells="1">\n'
           '<PointData Scalars="s"><DataArray type="Float64" Name="s" format="ascii">0 1 2 3</DataArray></PointData>\n'
           '<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1'
           '</DataArray></Points>\n<Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3'
           '</DataArray><DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>'
           '<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>\n</Piece>\n'
           '</UnstructuredGrid>\n</VTKFile>\n')
    f = write(d, "tet.vtu", vtu)
    n = 10 ** 6
    rc, out, err = expect("sweep-completes 10^6 values", ["--json", "contour", f, "--range", "-1", "4", str(n),
                                                          "-o", os.path.join(d, "sweep.vtp")], 0, timeout=900)
    if rc == 0:
        j = json.loads(out)
        vals = j["values"]
        # each isovalue strictly inside (0, 3) and not a vertex value crosses the tet in one triangle
        # (class 1, one vertex apart) or two (class 2, a quad); vertex values give one triangle (class 3)
        lo, hi = 0.0, 3.0
        inside = [v for v in vals if lo < v["value"] < hi]
        outside = [v for v in vals if not (lo <= v["value"] <= hi)]
        bad = [v for v in outside if v["triangles"] != 0] + [v for v in inside if v["triangles"] not in (1, 2)]
        ok = len(vals) == n and not bad and j["triangles"] == sum(v["triangles"] for v in vals)
        print("%s sweep-completes: %d values, %d inside the range, %d triangles, %d wrong" %
              ("ok" if ok else "FAIL", len(vals), len(inside), j["triangles"], len(bad)))
        if not ok:
            failures.append("sweep-completes counts")


def sweep_capped(d):
    f = os.path.join(DATA, "sphere_field.vti")
    out = os.path.join(d, "capped.vtp")
    expect("sweep-capped 10^6 values, 256 MB", ["contour", f, "--range", "0", "1", str(10 ** 6), "-o", out], 4,
           ["memory limit", "isovalues"], env={"TETVIZ_MEMORY_LIMIT_MB": "256"}, timeout=900)
    # the value list alone past the limit: refused before reading
    expect("sweep-capped 10^6 values, 64 MB", ["contour", f, "--range", "0", "1", str(10 ** 6)], 2,
           ["--range", "memory limit"], env={"TETVIZ_MEMORY_LIMIT_MB": "64"})
    if os.path.exists(out):
        failures.append("sweep-capped left an output")
    expect("sweep-capped 50 values", ["contour", f, "--range", "0", "1", "50", "-o", out], 0)


CASES = {"huge-legacy": huge_legacy, "huge-xml": huge_xml, "huge-slc": huge_slc, "huge-plot3d": huge_plot3d,
         "huge-image": huge_image, "budget": budget, "sweep-completes": sweep_completes, "sweep-capped": sweep_capped}

with tempfile.TemporaryDirectory() as d:
    CASES[CASE](d)
if failures:
    print("FAILED:", ", ".join(failures))
    sys.exit(1)
