#!/usr/bin/env python3
"""Example: a TetViz pipeline in Python.

    PYTHONPATH=build/python /usr/bin/python3 Examples/Python/tetrahedralize.py [INPUT] [OUTPUT.vtu]

Reads a dataset (default: the embedded analytic C60 field), splits it into
tetrahedra, validates it and writes the mesh.
"""
import sys

import tetviz
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

src = sys.argv[1] if len(sys.argv) > 1 else tetviz.embedded_data("c60.vti")

reader = tetviz.tvDatasetReader()
reader.SetFileName(src)

tets = tetviz.tvTetrahedralize()
tets.SetInputConnection(reader.GetOutputPort())
tets.SetTetsPerHex(6)

quality = tetviz.tvMeshQuality()
quality.SetInputConnection(tets.GetOutputPort())
quality.Update()
print(quality.GetSummary())

if len(sys.argv) > 2:
    w = vtkXMLUnstructuredGridWriter()
    w.SetInputConnection(tets.GetOutputPort())
    w.SetFileName(sys.argv[2])
    w.Write()

# a split grid is a valid complex: no inverted tets, no non-manifold faces
sys.exit(0 if quality.GetNumberOfInvertedTets() == 0 and quality.GetNumberOfNonManifoldFaces() == 0 else 1)
