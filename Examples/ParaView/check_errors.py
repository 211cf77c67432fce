"""Runs Examples/ParaView/errors.py under pvbatch (serially or with -np N)
and checks what a user sees: every bad input gives one clear error message
naming its cause (under MPI one from each rank whose piece hit it, never two
from a rank), no other error message (VTK's executive's second "returned
failure for request" message is dropped by the plugin's tvPVQuietExecutive), the script's own report says every case was handled and the session
still works, and no rank crashed or aborted (exit status 0, no signal, no
MPI abort).

  /usr/bin/python3 Examples/ParaView/check_errors.py [-np N]
"""
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
np_ = sys.argv[2] if len(sys.argv) > 2 and sys.argv[1] == "-np" else "1"

# Each case: what its one message must name.
CASES = {
    "missing file": r"tetviz-missing\.bin",
    "unknown file type": r"errors\.py",
    "missing array (contour)": r'no point array "NoSuchArray"',
    "hexahedra into the split": r"tetrahedra only",
}
CRASH = re.compile(r"Segmentation fault|signal [0-9]+|Traceback|MPI_ABORT|mpirun noticed|core dumped|"
                   r"terminate called|Aborted", re.I)

run = subprocess.run(["bash", os.path.join(ROOT, "scripts", "pvbatch.sh"), "-np", np_,
                      os.path.join(HERE, "errors.py")],
                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
out = run.stdout
print(out)

# VTK's error messages, as ParaView's logger prints them ("( 1.2s)
# [pvbatch.R ] file:line ERR| Class (0x...): text", R the rank) or as
# vtkOutputWindow does ("ERROR: In file, line N" then "Class (0x...): text"):
# the rank and the text after the object's address, colour codes removed.
lines = [re.sub(r"\x1b\[[0-9;]*m", "", l) for l in out.splitlines()]
messages = []  # (rank, text)
for i, line in enumerate(lines):
    if "ERR|" in line or line.startswith("ERROR:"):
        text = line
        if line.startswith("ERROR:") and i + 1 < len(lines):
            text = lines[i + 1]
        r = re.search(r"\[pvbatch\.(\d+)", line)
        m = re.search(r"\(0x[0-9a-fA-F]+\):\s*(.*)$", text)
        messages.append((int(r.group(1)) if r else 0, m.group(1).strip() if m else text.strip()))
print("check_errors: %d error messages:" % len(messages))
for rank, text in messages:
    print("  rank %d: %s" % (rank, text))

ok = True
if run.returncode != 0:
    print("FAIL: exit status %d" % run.returncode)
    ok = False
if CRASH.search(out):
    print("FAIL: a crash or abort: %s" % CRASH.search(out).group(0))
    ok = False
if not re.search(r"errors handled: 5 of 5, session still works: True", out):
    print("FAIL: the script did not handle every case")
    ok = False
# One message per case: from rank 0 serially; under MPI from each rank whose
# piece hit it (a rank's message says what its piece holds), never two from
# one rank; and no error message that is not one of the cases'.
claimed = set()
for case, pattern in CASES.items():
    hits = [(r, t) for r, t in messages if re.search(pattern, t)]
    per_rank = {}
    for r, _ in hits:
        per_rank[r] = per_rank.get(r, 0) + 1
    if not hits or max(per_rank.values()) != 1:
        print("FAIL: %s: messages per rank %s, expected exactly one from a rank" % (case, per_rank))
        ok = False
    claimed.update(hits)
extra = [m for m in messages if m not in claimed]
if extra:
    print("FAIL: error messages beyond the cases' own: %s" % extra)
    ok = False
print("check_errors: %s" % ("ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
