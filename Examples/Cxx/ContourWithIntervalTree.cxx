// Example: isosurfaces of a tetrahedral complex, two ways.
//   ContourWithIntervalTree INPUT [OUTPUT.vtp]
// 1. tvIntervalTreeContour: interval-tree search + marching tetrahedra with
//    three-value classification, normals, source-cell ids (thesis 2.2);
// 2. VTK's own vtkContour3DLinearGrid using TetViz's interval tree through
//    SetScalarTree (the vtkScalarTree hook).
// Prints both triangle counts for a few isovalues; exits 1 if they differ.
#include "tvDatasetReader.h"
#include "tvIntervalTree.h"
#include "tvIntervalTreeContour.h"
#include "tvTetrahedralize.h"

#include <vtkContour3DLinearGrid.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>

#include <iostream>

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0] << " INPUT [OUTPUT.vtp]\n";
    return 2;
  }
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(argv[1]);
  vtkNew<tvTetrahedralize> tets;
  tets->SetInputConnection(reader->GetOutputPort());
  tets->Update();
  vtkUnstructuredGrid* mesh = tets->GetOutput();
  double range[2];
  mesh->GetPointData()->GetScalars()->GetRange(range);

  vtkNew<tvIntervalTreeContour> contour; // the tree is built once, kept across values
  contour->SetInputData(mesh);
  vtkNew<tvIntervalTree> tree;
  vtkNew<vtkContour3DLinearGrid> vtkContour;
  vtkContour->SetInputData(mesh);
  vtkContour->UseScalarTreeOn();
  vtkContour->SetScalarTree(tree);

  int status = 0;
  for (double f : { 0.2, 0.4, 0.6, 0.8 })
  {
    // off the data values, so VTK's two-value classification makes no
    // zero-area triangles to compare against
    const double q = range[0] + f * (range[1] - range[0]) + 1e-7 * (range[1] - range[0]);
    contour->SetValue(0, q);
    contour->Update();
    vtkContour->SetValue(0, q);
    vtkContour->Update();
    const vtkIdType ours = contour->GetOutput()->GetNumberOfPolys();
    const vtkIdType theirs = vtkPolyData::SafeDownCast(vtkContour->GetOutput())->GetNumberOfPolys();
    std::cout << "isovalue " << q << ": tvIntervalTreeContour " << ours << " triangles ("
              << contour->GetLastNumberOfActiveCells() << " active cells), vtkContour3DLinearGrid + tvIntervalTree "
              << theirs << "\n";
    status |= ours != theirs;
  }
  std::cout << "interval tree: " << tree->GetNumberOfNodes() << " nodes, depth " << tree->GetDepth()
            << ", built " << contour->GetNumberOfTreeBuilds() << " time(s) by tvIntervalTreeContour\n";
  if (argc > 2)
  {
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetInputConnection(contour->GetOutputPort());
    w->SetFileName(argv[2]);
    w->Write();
  }
  return status;
}
