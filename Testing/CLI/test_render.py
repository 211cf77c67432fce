#!/usr/bin/env python3
"""End-to-end tests of `tetviz render` (issue 5).

Usage: test_render.py TETVIZ_EXE CASE    (exit 0 pass, 1 fail, 77 skipped)
Cases:
  render        embedded C60: PNG written, JSON figures, mapper == reference (--compare)
  paraview      a ParaView colour-map preset as the transfer function
  bluntfin      real Blunt Fin (skipped without the data): RMSE <= 1/255, max <= 4/255
  badtf         a malformed transfer function (also values of the wrong JSON type): exit code 2,
                one-line message
  defaulttf     no --tf (issue 15): ParaView's "Cool to Warm" over the data range, linear opacity ramp,
                unit distance diagonal/50, said in JSON and text; the same image as that TF written as a file
  iso           --iso values inside the volume (issue 6): split == reference, trivial worse, figures in JSON
  dtf           a DTF file with two jumps and its own base (no --tf): split == reference, trivial worse;
                bad --iso / DTF input gives exit code 2
  lod           --lod-budget (issue 13) on a decimation model of a 12^3 image: a turntable of moving frames,
                each within the tet count it was given and below the full resolution's, their times recorded;
                the still frame is the full resolution and its PNG equals a plain render of the full mesh;
                a dataset that is not a model and a budget <= 0 give exit code 2
"""
import json
import os
import subprocess
import sys
import tempfile

SKIP = 77
EXE, CASE = sys.argv[1], sys.argv[2]
SRC = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(SRC))
TF = os.path.join(ROOT, "Examples", "TransferFunctions")
EMBEDDED = os.environ.get("TETVIZ_EMBEDDED_DATA_DIR", os.path.join(ROOT, "Data"))


def run(*args):
    p = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=900)
    return p.returncode, p.stdout, p.stderr


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    check(head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG")
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def data(name):
    d = os.environ.get("TETVIZ_DATA") or os.environ.get("TETVIZ_DEFAULT_DATA_DIR", "")
    p = os.path.join(d, name)
    if d and os.path.exists(p):
        return p
    if os.environ.get("CI") == "true":
        print(f"FAIL: real dataset {name} missing in CI")
        sys.exit(1)
    print(f"SKIPPED: real dataset {name} not found")
    sys.exit(SKIP)


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "out.png")
    if CASE == "render":
        code, so, se = run("--json", "render", os.path.join(EMBEDDED, "c60.vti"), "--tf",
                           os.path.join(TF, "relative-peaks.json"), "--size", "96x80", "--azimuth", "30",
                           "--elevation", "20", "--compare", "-o", out)
        check(code == 0, f"exit {code}: {se}")
        j = json.loads(so)
        check(png_size(out) == (96, 80), "image size")
        check(os.path.exists(os.path.join(tmp, "out-reference.png")), "reference image written")
        check(j["tets"] == 6 * 31 ** 3, f"tets {j['tets']}")
        check(j["projected_tetrahedra"]["fragments"] > 1000, "fragments")
        check(j["transfer_function"]["opacity_nodes"] == 5, "opacity nodes")
        c = j["compare"]
        check(c["rmse"] <= 1 / 255 and c["max_error"] <= 4 / 255, f"mapper vs reference {c}")
        check(c["covered_pixels"] > 1000, "covered pixels")
    elif CASE == "accumulated":
        # Issue 15: opacity nodes 2.0 and 1.5 read in the ACCUMULATED model
        # (opaque where a >= 1 - 1e-6): mapper and reference (VTK's own
        # functions) must agree; they were 12.3/255 RMSE apart.
        code, so, se = run("--json", "render", os.path.join(EMBEDDED, "c60.vti"), "--tf",
                           os.path.join(TF, "relative-peaks.json"), "--opacity-model", "accumulated", "--size",
                           "96x80", "--azimuth", "30", "--elevation", "20", "--compare", "-o", out)
        check(code == 0, f"exit {code}: {se}")
        j = json.loads(so)
        c = j["compare"]
        check(c["covered_pixels"] > 1000, "covered pixels")
        check(c["rmse"] <= 1 / 255 and c["max_error"] <= 4 / 255, f"mapper vs reference {c}")
    elif CASE == "paraview":
        code, so, se = run("--json", "render", os.path.join(EMBEDDED, "c60.vti"), "--tf",
                           os.path.join(TF, "paraview-cool-to-warm.json"), "--size", "64x64", "--alpha", "-o", out)
        check(code == 0, f"exit {code}: {se}")
        j = json.loads(so)
        check(j["transfer_function"]["format"] == "paraview-preset", "preset detected")
        check(j["transfer_function"]["name"] == "Cool to Warm", "preset name")
        check(png_size(out) == (64, 64), "image size")
    elif CASE == "bluntfin":
        f = data("bluntfinxyz.bin")
        code, so, se = run("--json", "render", f, "--tf", os.path.join(TF, "bluntfin-density.json"), "--size",
                           "128x128", "--azimuth", "30", "--elevation", "20", "--zoom", "1.2", "--compare", "-o", out)
        check(code == 0, f"exit {code}: {se}")
        j = json.loads(so)
        check(j["tets"] == 224874, f"tets {j['tets']}")
        c = j["compare"]
        check(c["rmse"] <= 1 / 255 and c["max_error"] <= 4 / 255, f"mapper vs reference {c}")
    elif CASE == "defaulttf":
        c60 = os.path.join(EMBEDDED, "c60.vti")
        code, so, se = run("--json", "render", c60, "--size", "64x56", "--azimuth", "25", "--compare", "-o", out)
        check(code == 0, f"exit {code}: {se}")
        j = json.loads(so)
        tf = j["transfer_function"]
        check(tf["format"] == "default" and tf["name"] == "Cool to Warm", f"default named: {tf}")
        check(tf["color_space"] == "diverging" and tf["opacity_nodes"] == 2 and tf["color_nodes"] == 3, f"{tf}")
        lo, hi = j["scalar_range"]
        check(tf["range"] == [lo, hi], f"range {tf['range']} vs {j['scalar_range']}")
        # c60.vti: 32^3 points, spacing 1 -> diagonal 31*sqrt(3)
        check(abs(tf["unit_distance"] - 31 * 3 ** 0.5 / 50) < 1e-9, f"unit distance {tf['unit_distance']}")
        check(png_size(out) == (64, 56), "image size")
        c = j["compare"]
        check(c["covered_pixels"] > 500 and c["max_error"] <= 4 / 255, f"mapper vs reference {c}")
        # The same transfer function spelt out as a TetViz file gives the same image.
        spelt = os.path.join(tmp, "cool-to-warm.json")
        with open(spelt, "w") as fh:
            json.dump({"color": [[lo, 0.23137254902, 0.298039215686, 0.752941176471],
                                 [0.5 * (lo + hi), 0.865, 0.865, 0.865],
                                 [hi, 0.705882352941, 0.0156862745098, 0.149019607843]],
                       "opacity": [[lo, 0], [hi, 1]], "color_space": "diverging",
                       "unit_distance": tf["unit_distance"]}, fh)
        out2 = os.path.join(tmp, "out2.png")
        code, so2, se = run("--json", "render", c60, "--tf", spelt, "--size", "64x56", "--azimuth", "25", "-o", out2)
        check(code == 0, f"exit {code}: {se}")
        with open(out, "rb") as a, open(out2, "rb") as b:
            check(a.read() == b.read(), "default TF and the same TF as a file give the same PNG")
        # Text mode says which one was used.
        code, so, se = run("render", c60, "--size", "32x32", "-o", out)
        check(code == 0 and "default" in so and "Cool to Warm" in so, f"text: {so!r}")
    elif CASE == "badtf":
        bad = os.path.join(tmp, "bad.json")
        with open(bad, "w") as fh:
            fh.write('{"color": [[0, 1, 1]], "opacity": [[0, 1]]}')
        code, so, se = run("render", os.path.join(EMBEDDED, "c60.vti"), "--tf", bad, "-o", out)
        check(code == 2, f"exit {code}")
        check("colour node" in se and se.count("\n") == 1, f"message: {se!r}")
        code, so, se = run("render", os.path.join(EMBEDDED, "c60.vti"), "--tf", bad, "--size", "12", "-o", out)
        check(code == 2 and "--size" in se, f"bad size: {code} {se!r}")
        # a value of the wrong JSON type (a string for an opacity, for a DTF position):
        # exit 2 and one line naming the file, no JSON-library jargon, no PNG
        for name, text, opt in (("wrongtype.json", '{"color": [[0, 1, 1, 1]], "opacity": [[0, "high"]]}', "--tf"),
                                ("wrongtype-dtf.json", '{"discontinuities": [{"x": "a"}]}', "--dtf")):
            wrong = os.path.join(tmp, name)
            with open(wrong, "w") as fh:
                fh.write(text)
            code, so, se = run("render", os.path.join(EMBEDDED, "c60.vti"), opt, wrong, "-o", out)
            check(code == 2 and name in se and "json.exception" not in se and se.count("\n") == 1,
                  f"{name}: exit {code} {se!r}")
            check(not os.path.exists(out), f"{name}: a PNG was written")
    elif CASE in ("iso", "dtf"):
        c60 = os.path.join(EMBEDDED, "c60.vti")
        if CASE == "iso":
            args = ["--tf", os.path.join(TF, "relative-peaks.json"), "--iso", "0.3:1,0.8,0.2,0.6",
                    "--iso", "0.55:0.9,0.2,0.2,0.8", "--shade"]
        else:
            args = ["--dtf", os.path.join(TF, "c60-two-jumps.json")]
        rmse = {}
        for mode in ("split", "trivial-behind", "trivial-front"):
            code, so, se = run("--json", "render", c60, *args, "--size", "96x80", "--azimuth", "20",
                               "--elevation", "30", "--compare", "--dtf-mode", mode, "--c1-threshold", "0.01",
                               "--c1-budget", "100", "-o", out)
            check(code == 0, f"exit {code}: {se}")
            j = json.loads(so)
            d = j["projected_tetrahedra"]["dtf"]
            check(d["tets_crossed"] > 1000, f"crossed tets {d}")
            check(d["isosurface_triangles"] > 1000, f"isosurface size {d}")
            check(d["c1_split"] <= 100 and d["c1_candidates"] >= d["c1_split"], f"C1 budget {d}")
            check(j["dtf"]["discontinuities"] == (2 if CASE == "iso" else 3), f"discontinuities {j['dtf']}")
            if mode == "split":
                check(d["split_pieces"] > 2 * d["tets_crossed"], f"pieces {d}")
                check(d["local_order_violations"] == 0, f"local order {d}")
                check(d["tets_rendered"] == j["projected_tetrahedra"]["tets_drawn"] - d["tets_crossed"]
                      + d["split_pieces"], f"tets rendered {d}")
            rmse[mode] = j["compare"]["rmse"]
        print("rmse vs reference (1/255):", {k: round(255 * v, 3) for k, v in rmse.items()})
        check(rmse["split"] <= 1 / 255, f"split rmse {rmse}")
        check(rmse["trivial-behind"] > rmse["split"] and rmse["trivial-front"] > rmse["split"], f"trivial {rmse}")
        if CASE == "dtf":
            check(rmse["trivial-behind"] > rmse["split"] + 2 / 255, f"trivial with jumps {rmse}")
            # Vertex colours (thesis 4.3): the C1 splitting of every tet with an error brings the image
            # towards the reference; without it the kinks are lost.
            vertex = {}
            for threshold in ("-1", "0"):
                code, so, se = run("--json", "render", c60, *args, "--size", "96x80", "--azimuth", "20",
                                   "--elevation", "30", "--compare", "--dtf-mode", "vertex", "--c1-threshold",
                                   threshold, "-o", out)
                check(code == 0, f"exit {code}: {se}")
                j = json.loads(so)
                d = j["projected_tetrahedra"]["dtf"]
                if threshold == "0":
                    check(d["c1_candidates"] > 100 and d["c1_split"] == d["c1_candidates"], f"C1 split {d}")
                vertex[threshold] = j["compare"]["rmse"]
            print("vertex colours rmse vs reference (1/255), without / with C1 splitting:",
                  round(255 * vertex["-1"], 3), round(255 * vertex["0"], 3))
            check(vertex["0"] < vertex["-1"], f"C1 splitting must help: {vertex}")
            code, so, se = run("render", c60, "--iso", "0.3", "-o", out)
            check(code == 2 and "--tf" in se and se.count("\n") == 1, f"--iso without --tf: {code} {se!r}")
            code, so, se = run("render", c60, "--tf", os.path.join(TF, "relative-peaks.json"), "--iso", "0.3:1,1",
                               "-o", out)
            check(code == 2 and "--iso" in se, f"bad --iso: {code} {se!r}")
            bad = os.path.join(tmp, "bad-dtf.json")
            with open(bad, "w") as fh:
                fh.write('{"discontinuities": [{"x": 0.3, "left": [1, 1, 1, 0.5]}]}')
            code, so, se = run("render", c60, "--tf", os.path.join(TF, "relative-peaks.json"), "--dtf", bad, "-o",
                               out)
            check(code == 2 and "left" in se and se.count("\n") == 1, f"bad DTF: {code} {se!r}")
    elif CASE == "lod":
        from vtkmodules.vtkCommonCore import vtkDoubleArray
        from vtkmodules.vtkCommonDataModel import vtkImageData
        from vtkmodules.vtkIOImage import vtkPNGReader
        from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
        import math

        n = 12
        img = vtkImageData()
        img.SetDimensions(n, n, n)
        img.SetSpacing(1 / (n - 1), 1 / (n - 1), 1 / (n - 1))
        f = vtkDoubleArray()
        f.SetName("f")
        for i in range(img.GetNumberOfPoints()):
            x, y, z = img.GetPoint(i)
            noise = math.sin(12.9898 * i + 78.233) * 43758.5453  # no collapse of zero error: level 0 = the mesh
            f.InsertNextValue(math.sin(3 * x) * math.cos(2 * y) + 0.5 * z * z + 0.3 * x * y + 0.01 * (noise % 1.0))
        img.GetPointData().SetScalars(f)
        vti = os.path.join(tmp, "f.vti")
        w = vtkXMLImageDataWriter()
        w.SetFileName(vti)
        w.SetInputData(img)
        w.Write()
        full_tets = 6 * (n - 1) ** 3
        model = os.path.join(tmp, "model.vtu")
        code, so, se = run("multires", "build", vti, "--method", "decimate", "--limit", "20", "-o", model)
        check(code == 0, f"build: exit {code}: {se}")
        tf = os.path.join(TF, "relative-peaks.json")
        code, so, se = run("--json", "render", model, "--tf", tf, "--size", "64x64", "--azimuth", "30", "--elevation",
                           "20", "--lod-budget", "0.002", "--lod-frames", "6", "--lod-initial-tets", "300",
                           "--lod-write-frames", "-o", out)
        check(code == 0, f"lod: exit {code}: {se}")
        lod = json.loads(so)["lod"]
        frames = lod["frames"]
        check(len(frames) == 7 and lod["moving_frames"] == 6, f"frames {len(frames)}")
        check(frames[0]["max_tets"] == 300 and 0 < frames[0]["tets"] <= 300, f"first frame {frames[0]}")
        for fr in frames[:-1]:
            check(fr["moving"] and 0 < fr["tets"] < full_tets, f"moving frame {fr}")
            check(fr["tets"] <= fr["max_tets"], f"a moving frame over its tet count {fr}")
            check(fr["seconds_render"] > 0 and fr["error_percent"] > 0, f"moving frame figures {fr}")
            check(os.path.exists(os.path.join(tmp, "out-%03d.png" % fr["frame"])), "moving frame PNG")
        still = frames[-1]
        check(not still["moving"] and still["max_tets"] == 0 and still["tets"] == full_tets, f"still frame {still}")
        check(still["error_percent"] == 0 and still["seconds_render"] > 0, f"still frame {still}")
        plain = os.path.join(tmp, "plain.png")
        code, so, se = run("render", vti, "--tf", tf, "--size", "64x64", "--azimuth", "30", "--elevation", "20",
                           "-o", plain)
        check(code == 0, f"plain render: exit {code}: {se}")

        def pixels(path):
            r = vtkPNGReader()
            r.SetFileName(path)
            r.Update()
            s = r.GetOutput().GetPointData().GetScalars()
            return [s.GetValue(k) for k in range(s.GetNumberOfValues())]

        a, b = pixels(out), pixels(plain)
        check(len(a) == len(b) and max(abs(x - y) for x, y in zip(a, b)) <= 1, "still frame != plain render")
        check(sum(1 for x in b if x > 0) > len(b) // 20, "the plain render is almost empty")
        c = pixels(os.path.join(tmp, "out-000.png"))
        check(max(abs(x - y) for x, y in zip(c, b)) > 1, "the coarse first frame equals the full resolution")
        code, so, se = run("render", vti, "--lod-budget", "0.1", "-o", out)
        check(code == 2 and "not a multiresolution model" in se and se.count("\n") == 1, f"not a model: {code} {se!r}")
        code, so, se = run("render", model, "--lod-budget", "-1", "-o", out)
        check(code == 2 and "--lod-budget" in se, f"bad budget: {code} {se!r}")
    else:
        print("unknown case", CASE)
        sys.exit(2)
print("PASS")
