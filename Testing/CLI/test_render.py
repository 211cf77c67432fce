#!/usr/bin/env python3
"""End-to-end tests of `tetviz render` (issue 5).

Usage: test_render.py TETVIZ_EXE CASE    (exit 0 pass, 1 fail, 77 skipped)
Cases:
  render        embedded C60: PNG written, JSON figures, mapper == reference (--compare)
  paraview      a ParaView colour-map preset as the transfer function
  bluntfin      real Blunt Fin (skipped without the data): RMSE <= 1/255, max <= 4/255
  badtf         a malformed transfer function: exit code 2, one-line message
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
    elif CASE == "badtf":
        bad = os.path.join(tmp, "bad.json")
        with open(bad, "w") as fh:
            fh.write('{"color": [[0, 1, 1]], "opacity": [[0, 1]]}')
        code, so, se = run("render", os.path.join(EMBEDDED, "c60.vti"), "--tf", bad, "-o", out)
        check(code == 2, f"exit {code}")
        check("colour node" in se and se.count("\n") == 1, f"message: {se!r}")
        code, so, se = run("render", os.path.join(EMBEDDED, "c60.vti"), "--tf", bad, "--size", "12", "-o", out)
        check(code == 2 and "--size" in se, f"bad size: {code} {se!r}")
    else:
        print("unknown case", CASE)
        sys.exit(2)
print("PASS")
