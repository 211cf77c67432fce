#!/usr/bin/env python3
"""Damaged copies of ordinary files through `tetviz info` and `tetviz contour` (issue 16).

Usage: test_damaged.py TETVIZ_EXE [--count N] [--seed S] [--keep DIR] [--timeout T]

Sources: the embedded Data/ files (.vti, .vtp) and the real datasets of
shared/data (legacy .vtk ASCII and binary, .vti, .slc) when present, plus a
.vtu, a binary legacy .vtk and an ASCII .vtu made from tetraMesh.vtk (or from
a small mesh written here when the real data are absent). Each damaged copy is
cut short, has bytes changed (random bytes, or digits changed into other
digits so that ASCII counts and ids change), has a block zeroed, or has a block
repeated; the choice and the positions come from random.Random(seed), so a run
is reproducible. Every copy goes through `tetviz info` and `tetviz contour`
under a timeout.

A crash (the process died of a signal), a hang (the timeout), an exit code
other than 0/2/3/4, or a failure that does not print exactly one line
"tetviz: error: ..." on stderr fails the test. Prints the counts per format
and a closing "N passed, N failed" line.
"""
import argparse
import collections
import concurrent.futures
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def data_dir():
    for d in (os.environ.get("TETVIZ_DATA"), os.environ.get("TETVIZ_DEFAULT_DATA_DIR"),
              os.path.join(ROOT, "..", "shared", "data")):
        if d and os.path.isdir(d):
            return d
    return None


SMALL_VTU = """<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
<UnstructuredGrid><Piece NumberOfPoints="5" NumberOfCells="2">
<PointData Scalars="s"><DataArray type="Float64" Name="s" format="ascii">0 1 2 3 4</DataArray></PointData>
<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">
0 0 0 1 0 0 0 1 0 0 0 1 1 1 1</DataArray></Points>
<Cells>
<DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3 1 2 3 4</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">4 8</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">10 10</DataArray>
</Cells></Piece></UnstructuredGrid></VTKFile>
"""


def run(exe, args, timeout):
    try:
        p = subprocess.run([exe, "--quiet", *args], capture_output=True, text=True, errors="replace",
                           timeout=timeout)
        return p.returncode, p.stderr
    except subprocess.TimeoutExpired:
        return None, "timeout"


def sources(exe, work):
    out = []
    embedded = os.environ.get("TETVIZ_EMBEDDED_DATA_DIR") or os.path.join(ROOT, "Data")
    for n in ("c60.vti", "sphere_field.vti", "scattered.vtp"):
        p = os.path.join(embedded, n)
        if os.path.exists(p):
            out.append(p)
    d = data_dir()
    tetra = None
    if d:
        for n in ("tetraMesh.vtk", "ironProt.vtk", "hydrogen.vti", "neghip.slc"):
            p = os.path.join(d, n)
            if os.path.exists(p):
                out.append(p)
                if n == "tetraMesh.vtk":
                    tetra = p
    small = os.path.join(work, "small_ascii.vtu")
    with open(small, "w") as f:
        f.write(SMALL_VTU)
    out.append(small)
    base = tetra or small
    for name in ("tetra.vtu", "tetra_binary.vtk"):
        dst = os.path.join(work, name)
        code, err = run(exe, ["convert", base, dst], 120)
        if code == 0 and os.path.exists(dst):
            out.append(dst)
        else:
            print(f"note: could not make {name}: {err.strip()}")
    return out


def damage(data, rng):
    """One damaged copy of `data` (bytes) and a description."""
    n = len(data)
    kind = rng.choice(["cut", "bytes", "digits", "zero", "repeat"])
    b = bytearray(data)
    if kind == "cut":
        at = rng.randint(n // 20, n - 1)
        return bytes(b[:at]), f"cut at {at}/{n}"
    if kind == "bytes":
        k = rng.randint(1, 8)
        where = sorted(rng.randrange(n) for _ in range(k))
        for w in where:
            b[w] = rng.randrange(256)
        return bytes(b), f"bytes changed at {where}"
    if kind == "digits":
        digits = [i for i, c in enumerate(b) if 48 <= c <= 57]
        if not digits:
            return damage(data, rng)
        k = rng.randint(1, 6)
        where = sorted(rng.choice(digits) for _ in range(k))
        for w in where:
            b[w] = 48 + (b[w] - 48 + rng.randint(1, 9)) % 10
        return bytes(b), f"digits changed at {where}"
    size = rng.randint(16, max(16, min(4096, n // 4)))
    start = rng.randrange(max(1, n - size))
    if kind == "zero":
        b[start:start + size] = bytes(min(size, n - start))
        return bytes(b), f"zeroed [{start},{start + size})"
    block = bytes(b[start:start + size])
    at = rng.randrange(n)
    return bytes(b[:at]) + block + bytes(b[at:]), f"block [{start},{start + size}) repeated at {at}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("--count", type=int, default=150)
    ap.add_argument("--seed", type=int, default=16)
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--jobs", type=int, default=2, help="files checked at once")
    ap.add_argument("--keep", help="keep the damaged files (and a list of the crashes) in this folder")
    a = ap.parse_args()

    work = a.keep or tempfile.mkdtemp(prefix="tetviz-damaged-")
    os.makedirs(work, exist_ok=True)
    try:
        srcs = sources(a.exe, work)
        rng = random.Random(a.seed)
        stats = collections.defaultdict(lambda: collections.Counter())
        passed = failed = 0
        jobs = []
        for i in range(a.count):
            src = srcs[i % len(srcs)]
            ext = os.path.splitext(src)[1]
            with open(src, "rb") as f:
                data = f.read()
            bad, what = damage(data, rng)
            path = os.path.join(work, f"damaged_{i:03d}{ext}")
            with open(path, "wb") as f:
                f.write(bad)
            jobs.append((path, os.path.basename(src), what))

        def check(job):
            path, label, what = job
            results = []
            for cmd in (["info", path], ["contour", path, "--value", "0.5", "-o", path + ".out.vtp"]):
                code, err = run(a.exe, cmd, a.timeout)
                results.append((cmd[0], code, err))
            if os.path.exists(path + ".out.vtp") and not a.keep:
                os.remove(path + ".out.vtp")
            return job, results

        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
            for (path, label, what), results in pool.map(check, jobs):
                for name, code, err in results:
                    lines = [l for l in err.splitlines() if l.strip()]
                    problem = None
                    if code is None:
                        problem = "hang (timeout)"
                        stats[label]["hang"] += 1
                    elif code < 0:
                        problem = f"crash: signal {signal.Signals(-code).name}"
                        stats[label]["crash"] += 1
                    elif code == 0:
                        stats[label]["ok"] += 1
                    elif code not in (2, 3, 4):
                        problem = f"exit code {code}"
                        stats[label]["bad exit"] += 1
                    elif len(lines) != 1 or not lines[0].startswith("tetviz: error:"):
                        problem = f"{len(lines)} stderr lines"
                        stats[label]["not one line"] += 1
                    else:
                        stats[label]["error"] += 1
                    if problem:
                        failed += 1
                        tail = " | ".join(lines[-3:])[:300]
                        print(f"FAIL {path} ({label}, {what}) tetviz {name}: {problem}: {tail}", flush=True)
                    else:
                        passed += 1
        total = collections.Counter()
        for label in sorted(stats):
            print(f"{label:22s} " + " ".join(f"{k}={v}" for k, v in sorted(stats[label].items())))
            total.update(stats[label])
        print(f"{a.count} damaged files, {2 * a.count} runs: " + " ".join(f"{k}={v}" for k, v in sorted(total.items())))
        print(f"{passed} passed, {failed} failed")
        return 1 if failed else 0
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
