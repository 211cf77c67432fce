"""Errors in a ParaView session are one clear message, never a crash:
a missing file, a file of an unknown type, a missing array, a mesh of
hexahedra where tetrahedra are needed, a volume rendering of a missing array.
Each case prints the VTK error of the TetViz class (on stderr) and an empty
output; the script goes on and prints "errors handled: N of 5" at the end.

  scripts/pvbatch.sh [-np N] Examples/ParaView/errors.py

Examples/ParaView/check_errors.py runs it and checks its output: one error
message per case (the same text from every rank whose piece hit it), each
naming its cause, and no crash of any rank.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tetviz_pv as tv  # noqa: E402
from paraview import simple  # noqa: E402

tv.load_plugin()
handled = 0

# 1. a file that does not exist
r = simple.TetVizReader(FileName="/nonexistent/tetviz-missing.bin")
r.UpdatePipeline()
handled += r.GetDataInformation().GetNumberOfPoints() == 0

# 2. a file of an unknown type
r2 = simple.TetVizReader(FileName=os.path.abspath(__file__))
r2.UpdatePipeline()
handled += r2.GetDataInformation().GetNumberOfPoints() == 0

# 3. contouring an array the data does not have
ok = simple.TetVizReader(FileName=tv.data_file("tetraMesh.vtk"))
c = simple.TetVizIntervalTreeContour(Input=ok, ContourBy=["POINTS", "NoSuchArray"], Isosurfaces=[1.0])
c.UpdatePipeline()
handled += c.GetDataInformation().GetNumberOfCells() == 0

# 4. splitting a mesh that is not made of tetrahedra (the hexahedra of a
#    structured grid as an unstructured grid; under MPI each rank its block)
grid = simple.TetVizReader(FileName=tv.data_file("bluntfinxyz.bin"))
hexes = simple.AppendDatasets(Input=grid)
s = simple.TetVizTetraSplit(Input=hexes, SplitBy=["POINTS", "Density"], Isosurfaces=[2.0])
s.UpdatePipeline()
handled += s.GetDataInformation().GetNumberOfCells() == 0

# 5. volume rendering a mesh that lacks the array it is coloured by (the
#    contour of case 3: empty, no point data): an empty image, no crash
view = simple.CreateView("RenderView")
view.ViewSize = [64, 64]
display = simple.Show(c, view)
display.SetRepresentationType("TetViz Volume")
simple.ColorBy(display, ("POINTS", "NoSuchArray"))
simple.Render(view)
handled += 1

# 6. the same session still works
good = simple.TetVizIntervalTreeContour(Input=ok, ContourBy=["POINTS", "scalars"], Isosurfaces=[2.5])
good.UpdatePipeline()
works = good.GetDataInformation().GetNumberOfCells() > 0
tv.say("errors handled: %d of 5, session still works: %s" % (handled, works))
if not (handled == 5 and works):
    sys.exit(1)
