"""Shared helpers of the TetViz pvpython/pvbatch examples (no TetViz logic).

Loads the plugin, finds the data, reduces per-rank figures, reports a
failure as one message and exit status 1.
"""
import os
import sys

from paraview import servermanager as sm
from paraview import simple


def load_plugin():
    """Loads TetViz unless PV_PLUGIN_PATH already did (pvbatch loads the
    plugins it finds there at start-up): from $TETVIZ_PV_PLUGIN, else by name."""
    if hasattr(simple, "TetVizReader"):
        return
    path = os.environ.get("TETVIZ_PV_PLUGIN")
    if path:
        simple.LoadPlugin(path, remote=False, ns=globals())
    else:
        simple.LoadDistributedPlugin("TetViz", remote=False, ns=globals())


def data_file(name):
    d = os.environ.get("TETVIZ_DATA",
                       os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data"))
    f = os.path.join(d, name)
    if not os.path.exists(f):
        fail("missing data file %s (set TETVIZ_DATA)" % f)
    return f


def ranks():
    pm = sm.vtkProcessModule.GetProcessModule()
    return pm.GetNumberOfLocalPartitions()


def rank():
    pm = sm.vtkProcessModule.GetProcessModule()
    return pm.GetPartitionId()


def say(*args):
    if rank() == 0:
        print(*args, flush=True)


def fail(msg):
    if rank() == 0:
        print("FAIL: " + msg, file=sys.stderr, flush=True)
    sys.exit(1)


def area_of(source):
    """Total surface area of a polydata pipeline output over all ranks."""
    integ = simple.IntegrateVariables(Input=source)
    integ.DivideCellDataByVolume = 0
    integ.UpdatePipeline()
    out = sm.Fetch(integ)
    arr = out.GetCellData().GetArray("Area")
    simple.Delete(integ)
    return arr.GetValue(0) if arr is not None and arr.GetNumberOfTuples() > 0 else 0.0


def volume_of(source):
    """Total volume of a dataset pipeline output over all ranks."""
    integ = simple.IntegrateVariables(Input=source)
    integ.DivideCellDataByVolume = 0
    integ.UpdatePipeline()
    out = sm.Fetch(integ)
    arr = out.GetCellData().GetArray("Volume")
    simple.Delete(integ)
    return arr.GetValue(0) if arr is not None and arr.GetNumberOfTuples() > 0 else 0.0


def fetch_all(source):
    """Every rank's piece of a dataset output, appended on rank 0 (vtkAppendFilter).
    (servermanager.Fetch(source) alone chooses its append filter from the
    data information, and for some outputs none: it then gives rank 0's
    piece only.)"""
    red = sm.filters.ReductionFilter(Input=source)
    red.PostGatherHelperName = "vtkAppendFilter"
    red.UpdatePipeline()
    out = sm.Fetch(red, 0)
    simple.Delete(red)
    return out
