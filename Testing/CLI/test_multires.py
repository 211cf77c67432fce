#!/usr/bin/env python3
"""End-to-end tests of `tetviz multires` (thesis chapter 6, issue 13).

Usage: test_multires.py TETVIZ_EXE CASE   (exit 0 pass, 1 fail, 77 skipped)
A level of detail extracted from the refinement model (and from its compact
and streamed forms) at E % has exactly the
vertex and tet counts of `tetviz simplify --method refine` run to E % (the
model's uniform levels are the simplification run to their accuracy); finer
levels are larger; the tet budget is met; bad input gives one error line.
"""
import json
import os
import subprocess
import sys
import tempfile

EXE, CASE = sys.argv[1], sys.argv[2]
EMBEDDED = os.environ.get("TETVIZ_EMBEDDED_DATA_DIR", "")
C60 = os.path.join(EMBEDDED, "c60.vti")


def run(*args):
    p = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=900)
    return p.returncode, p.stdout, p.stderr


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def jrun(*args):
    code, so, se = run("--json", *args)
    check(code == 0, f"{args} exited {code}: {se.strip()}")
    return json.loads(so)


def fnv1a(b):
    h = 2166136261
    for c in b:
        h = ((h ^ c) * 16777619) & 0xFFFFFFFF
    return h


def records(data):
    """Offsets of the stream's records (header, then chunks/fragments)."""
    out, at = [], 8
    while at + 4 <= len(data):
        n = int.from_bytes(data[at:at + 4], "little")
        if n == 0xFFFFFFFF:
            break
        out.append(at)
        at += 8 + n
    return out


def one_error_line(args, code):
    c, so, se = run(*args)
    check(c == code, f"{args} exited {c}, expected {code}: {se.strip()}")
    check(len(se.strip().splitlines()) == 1 and "error" in se, f"not one error line: {se!r}")
    return se


with tempfile.TemporaryDirectory() as tmp:
    model = os.path.join(tmp, "model.vtu")
    if CASE == "refine":
        b = jrun("multires", "build", C60, "-o", model, "--method", "refine", "--limit", "0.5")
        check(b["model_tetrahedra"] > 0 and b["steps"] > 0, f"empty model {b}")
        check(b["model_bytes"] == os.path.getsize(model), "model_bytes is not the file size")

        previous = -1
        for e in (4, 2, 1, 0.5):
            out = os.path.join(tmp, f"level{e}.vtu")
            x = jrun("multires", "extract", model, "--error", str(e), "-o", out)
            s = jrun("simplify", C60, "--method", "refine", "--error", str(e), "--warping", str(e), "--no-verify")
            check(x["tetrahedra"] == s["tetrahedra"] and x["vertices"] == s["vertices"],
                  f"level {e} %: {x['vertices']} vertices / {x['tetrahedra']} tets; simplify: "
                  f"{s['vertices']} / {s['tetrahedra']}")
            check(x["error"] == e / 100, f"level error {x['error']} for {e} %")
            check(x["tetrahedra"] >= previous, f"finer level {e} % has fewer tets")
            check(os.path.getsize(out) > 0, "no output file")
            previous = x["tetrahedra"]
        budget = previous // 2
        x = jrun("multires", "extract", model, "--error", "0", "--max-tets", str(budget))
        check(0 < x["tetrahedra"] <= budget, f"budget {budget}: {x['tetrahedra']} tets")
        print("PASS", b["model_tetrahedra"], b["model_bytes"], previous)
    elif CASE == "decimate":
        b = jrun("multires", "build", C60, "-o", model, "--method", "decimate", "--limit", "3")
        previous = None
        for e in (0, 1, 3):
            x = jrun("multires", "extract", model, "--error", str(e))
            check(previous is None or x["tetrahedra"] <= previous, f"coarser level {e} % has more tets")
            previous = x["tetrahedra"]
        check(previous < b["model_tetrahedra"], "the coarsest level is the whole model")
        print("PASS", b["model_tetrahedra"], previous)
    elif CASE == "focus":
        jrun("multires", "build", C60, "-o", model, "--limit", "0.5")
        fine = jrun("multires", "extract", model, "--error", "0.5")["tetrahedra"]
        coarse = jrun("multires", "extract", model, "--error", "4")["tetrahedra"]
        out = os.path.join(tmp, "focus.vtu")
        x = jrun("multires", "extract", model, "--error", "4", "--focus", "15,15,15,6", "--focus-error", "0.5",
                 "-o", out)
        check(coarse < x["tetrahedra"] < fine, f"focus {x['tetrahedra']} tets, uniform 4 %: {coarse}, 0.5 %: {fine}")
        check(x["focus_error"] == 0.005 and x["error"] == 0.04, f"accuracies {x}")
        check(x["applied_fragments"] > 0 and os.path.getsize(out) > 0, f"{x}")
        budget = (x["tetrahedra"] + coarse) // 2
        y = jrun("multires", "extract", model, "--error", "4", "--focus", "15,15,15,6", "--focus-error", "0.5",
                 "--max-tets", str(budget))
        check(0 < y["tetrahedra"] <= budget and y["focus_error"] > 0.005, f"budget {budget}: {y}")
        se = one_error_line(("multires", "extract", model, "--focus", "15,15,15,0"), 2)
        check("radius" in se, se)
        one_error_line(("multires", "extract", model, "--focus", "15,15,15,-2"), 2)
        se = one_error_line(("multires", "extract", model, "--focus", "15,15,15,6", "--focus-error", "101"), 2)
        check("out of range" in se, se)
        c, so, se = run("multires", "extract", model, "--focus", "15,15,6")  # the option parser
        check(c == 2 and "--focus" in se, f"--focus with 3 numbers exited {c}: {se.strip()}")
        print("PASS", coarse, x["tetrahedra"], fine, y["tetrahedra"])
    elif CASE == "stream":
        stream = os.path.join(tmp, "model.tvstream")
        jrun("multires", "build", C60, "-o", model, "--limit", "0.5")
        b = jrun("multires", "build", C60, "-o", stream, "--limit", "0.5")
        check(b["model_bytes"] == os.path.getsize(stream), "model_bytes is not the stream's size")
        check(b["stream_version"] == 3 and b["stream_chunks"] > 3, f"the default stream is not compact: {b}")
        plain = os.path.join(tmp, "plain.tvstream")
        pb = jrun("multires", "build", C60, "-o", plain, "--limit", "0.5", "--plain-stream")
        check(pb["stream_version"] == 2 and pb["model_bytes"] > 3 * b["model_bytes"],
              f"plain {pb['model_bytes']} B, compact {b['model_bytes']} B")
        se = one_error_line(("multires", "build", C60, "-o", model, "--plain-stream"), 2)
        check("--plain-stream needs" in se, se)
        compact = os.path.join(tmp, "compact.vtu")
        cb = jrun("multires", "build", C60, "-o", compact, "--limit", "0.5", "--compact")
        check(cb["compact"] and cb["model_bytes"] < os.path.getsize(model), f"compact {cb['model_bytes']} bytes")
        for e in (4, 1, 0.5):
            x = jrun("multires", "extract", model, "--error", str(e))
            z = jrun("multires", "extract", compact, "--error", str(e))
            check((x["tetrahedra"], x["vertices"]) == (z["tetrahedra"], z["vertices"]), f"compact level {e} %: {z}")
            y = jrun("multires", "extract", stream, "--error", str(e))
            check(y["stream_complete"] and (x["tetrahedra"], x["vertices"]) == (y["tetrahedra"], y["vertices"]),
                  f"level {e} %: model {x['tetrahedra']} tets, stream {y}")
            p = jrun("multires", "extract", plain, "--error", str(e))
            check(y["stream_version"] == 3 and p["stream_version"] == 2, f"versions {y} {p}")
            check((p["tetrahedra"], p["vertices"]) == (y["tetrahedra"], y["vertices"]), f"plain {p}, compact {y}")
        data = open(stream, "rb").read()
        half = os.path.join(tmp, "half.tvstream")
        open(half, "wb").write(data[: len(data) // 2])
        h = jrun("multires", "extract", half, "--error", "0", "--focus", "15,15,15,6", "--focus-error", "0")
        check(not h["stream_complete"] and 0 < h["stream_fragments"] and h["tetrahedra"] > 0, f"half: {h}")
        bad = bytearray(data)
        bad[len(data) // 2] ^= 0x21
        damaged = os.path.join(tmp, "damaged.tvstream")
        open(damaged, "wb").write(bytes(bad))
        se = one_error_line(("multires", "extract", damaged), 2)
        check("damaged record at byte" in se, se)
        # a chunk changed with its checksum made to match: the decoder refuses it
        rec = records(data)
        at = rec[len(rec) // 2]
        n = int.from_bytes(data[at:at + 4], "little")
        for where in (at + 4 + 4, at + 4 + 12 + 30, at + 4 + n - 3):  # the record count, compressed bytes
            bad = bytearray(data)
            bad[where] ^= 0x08
            bad[at + 4 + n:at + 8 + n] = fnv1a(bytes(bad[at + 4:at + 4 + n])).to_bytes(4, "little")
            open(damaged, "wb").write(bytes(bad))
            se = one_error_line(("multires", "extract", damaged), 2)
            check(f"damaged record at byte {at}" in se, se)
        print("PASS", len(data), h["stream_fragments"])
    elif CASE == "errors":
        jrun("multires", "build", C60, "-o", model, "--limit", "4")
        se = one_error_line(("multires", "extract", model, "--error", "101"), 2)
        check("out of range" in se, se)
        one_error_line(("multires", "extract", model, "--error", "-1"), 2)
        se = one_error_line(("multires", "extract", C60, "--error", "1"), 2)
        check("not a multiresolution model" in se, se)
        one_error_line(("multires", "extract", os.path.join(tmp, "missing.vtu")), 3)
        one_error_line(("multires", "build", os.path.join(tmp, "missing.vti"), "-o", model), 3)
        c, so, se = run("multires", "build", C60, "-o", model, "--method", "nope")  # the option parser
        check(c == 2 and "--method" in se, f"--method nope exited {c}: {se.strip()}")
        print("PASS")
    elif CASE == "tf":
        # range-based acceptance: fine (0.5 %) where a relative opacity band
        # shows the field, 4 % elsewhere; a DTF surface adds fine tets
        jrun("multires", "build", C60, "-o", model, "--limit", "0.5")
        fine = jrun("multires", "extract", model, "--error", "0.5")["tetrahedra"]
        coarse = jrun("multires", "extract", model, "--error", "4")["tetrahedra"]
        band = os.path.join(tmp, "band.json")
        with open(band, "w") as f:
            json.dump({"scale": "relative", "color": [[0, 1, 1, 1], [1, 1, 0, 0]],
                       "opacity": [[0, 0], [0.4, 0], [0.5, 0.8], [0.6, 0]]}, f)
        iso = os.path.join(tmp, "iso.json")
        with open(iso, "w") as f:
            json.dump({"scale": "relative", "isosurfaces": [{"x": 0.2, "color": [1, 1, 1, 0.6]}]}, f)
        out = os.path.join(tmp, "tf.vtu")
        x = jrun("multires", "extract", model, "--error", "4", "--tf", band, "--tf-error", "0.5", "-o", out,
                 "--data", C60, "--measure")
        check(coarse < x["tetrahedra"] < fine, f"tf {x['tetrahedra']} tets, uniform 4 %: {coarse}, 0.5 %: {fine}")
        check(x["tf_error"] == 0.005 and x["error"] == 0.04, f"accuracies {x}")
        check(0 < x["measured_error"] <= 0.04 and x["measured_warping"] <= 0.04, f"measured {x}")
        d = jrun("multires", "extract", model, "--error", "4", "--tf", band, "--dtf", iso, "--tf-error", "0.5")
        check(x["tetrahedra"] < d["tetrahedra"] < fine, f"with the surface {d['tetrahedra']} tets, band {x}")
        # a ParaView preset with its opacity points works as well
        preset = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                              "Examples", "TransferFunctions", "paraview-cool-to-warm.json")
        p = jrun("multires", "extract", model, "--error", "4", "--tf", preset, "--tf-error", "0.5")
        check(coarse <= p["tetrahedra"] <= fine, f"preset {p}")
        se = one_error_line(("multires", "extract", model, "--tf", band, "--tf-error", "101"), 2)
        check("--tf-error" in se, se)
        se = one_error_line(("multires", "extract", model, "--dtf", iso), 2)
        check("give --tf too" in se, se)
        one_error_line(("multires", "extract", model, "--tf", os.path.join(tmp, "missing.json")), 3)
        # the transfer function is read as `tetviz render` reads it: the same errors
        nocolor = os.path.join(tmp, "nocolor.json")
        with open(nocolor, "w") as f:
            json.dump({"opacity": [[0, 0], [1, 1]]}, f)
        se = one_error_line(("multires", "extract", model, "--tf", nocolor), 2)
        c2, so2, se2 = run("render", C60, "--tf", nocolor, "-o", os.path.join(tmp, "nocolor.png"))
        check(c2 == 2 and se2.strip() == se.strip(), f"render says {se2!r}, multires says {se!r}")
        print("PASS", coarse, x["tetrahedra"], d["tetrahedra"], fine)
    elif CASE == "data":
        # the model applied to its own data (also converted, and from a stream):
        # fine; to other data: one clear error
        stream = os.path.join(tmp, "model.tvstream")
        jrun("multires", "build", C60, "-o", model, "--limit", "1")
        jrun("multires", "build", C60, "-o", stream, "--limit", "1")
        copy = os.path.join(tmp, "c60.vtu")
        jrun("convert", C60, copy)
        for m in (model, stream):
            for d in (C60, copy):
                x = jrun("multires", "extract", m, "--error", "2", "--data", d, "--measure")
                check(0 < x["measured_error"] <= 0.02 and x["measured_warping"] <= 0.02, f"{m} on {d}: {x}")
            other = os.path.join(EMBEDDED, "sphere_field.vti")
            se = one_error_line(("multires", "extract", m, "--data", other), 2)
            check("built from other data than the one it is applied to" in se, se)
        se = one_error_line(("multires", "extract", model, "--measure"), 2)
        check("--measure needs --data" in se, se)
        print("PASS")
    else:
        print("unknown case", CASE)
        sys.exit(1)
