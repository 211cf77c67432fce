// Example: exact visibility order of a tetrahedral complex (thesis chapter 3).
//   VisibilitySort INPUT [OUTPUT.vtu]
// Reads INPUT, splits it into tetrahedra, lifts it once with tvPowerLifting
// (the per-cell power spheres are stored as the cell array "PowerSphere" in
// OUTPUT), then sorts the cells back to front from a few viewpoints with
// tvPowerDiagramSort and with VTK's vtkCellCenterDepthSort, the way
// vtkProjectedTetrahedraMapper drives a vtkVisibilitySort, and counts the
// face-adjacent pairs each order gets wrong.
#include "tvDatasetReader.h"
#include "tvPowerDiagramSort.h"
#include "tvPowerLifting.h"
#include "tvTetrahedralize.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/sort/VisibilitySort.h"

#include <vtkCamera.h>
#include <vtkCellCenterDepthSort.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <iostream>
#include <vector>

namespace
{
std::vector<tetviz::Id> sortFrom(vtkVisibilitySort* sort, vtkUnstructuredGrid* grid, vtkCamera* camera)
{
  vtkNew<vtkMatrix4x4> identity;
  sort->SetInput(grid);
  sort->SetCamera(camera);
  sort->SetModelTransform(identity);
  sort->SetDirectionToBackToFront();
  sort->InitTraversal();
  std::vector<tetviz::Id> order;
  for (vtkIdTypeArray* cells = sort->GetNextCells(); cells; cells = sort->GetNextCells())
    for (vtkIdType i = 0; i < cells->GetNumberOfValues(); ++i)
      order.push_back(cells->GetValue(i));
  return order;
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0] << " INPUT [OUTPUT.vtu]\n";
    return 2;
  }
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(argv[1]);
  vtkNew<tvTetrahedralize> tets;
  tets->SetInputConnection(reader->GetOutputPort());
  vtkNew<tvPowerLifting> lifting;
  lifting->SetInputConnection(tets->GetOutputPort());
  lifting->Update();
  if (reader->GetErrorCode() || tets->GetErrorCode() || lifting->GetErrorCode())
    return 1;
  vtkUnstructuredGrid* grid = lifting->GetOutput();
  std::cout << grid->GetNumberOfCells() << " tetrahedra: "
            << (lifting->GetProjectivity() == 1 ? "projective" : "not proved projective")
            << (lifting->GetCertified() ? " (certified exactly)" : "") << ", lifting " << lifting->GetSeconds()
            << " s\n  " << lifting->GetMessage() << "\n";
  if (argc > 2)
  {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetInputData(grid);
    writer->SetFileName(argv[2]);
    if (writer->Write() != 1)
      return 1;
  }

  // The checker's view of the mesh.
  std::vector<double> xyz(static_cast<size_t>(3 * grid->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    grid->GetPoint(i, xyz.data() + 3 * i);
  std::vector<tetviz::Id> ids;
  vtkNew<vtkIdList> pts;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    grid->GetCellPoints(c, pts);
    for (int k = 0; k < 4; ++k)
      ids.push_back(pts->GetId(k));
  }
  tetviz::MeshView view;
  view.points = tetviz::PointsView(xyz.data(), grid->GetNumberOfPoints());
  view.tets = tetviz::TetsView(ids.data(), grid->GetNumberOfCells());
  const tetviz::FaceAdjacency adj = tetviz::buildFaceAdjacency(view.tets, view.numberOfPoints());

  double b[6];
  grid->GetBounds(b);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double r = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  vtkNew<tvPowerDiagramSort> power; // reads the stored "PowerSphere" array: nothing is solved again
  vtkNew<vtkCellCenterDepthSort> centroid;
  tetviz::Id powerBad = 0;
  for (int k = 0; k < 4; ++k)
  {
    const double a = 0.9 * k + 0.3;
    vtkNew<vtkCamera> camera;
    camera->SetFocalPoint(c);
    camera->SetPosition(c[0] + r * std::cos(a), c[1] + r * std::sin(a), c[2] + 0.4 * r);
    const tetviz::View eye = tetviz::View::perspective({ camera->GetPosition()[0], camera->GetPosition()[1],
      camera->GetPosition()[2] });
    const std::vector<tetviz::Id> p = sortFrom(power, grid, camera);
    const std::vector<tetviz::Id> q = sortFrom(centroid, grid, camera);
    const auto vp = tetviz::countFaceViolations(view, adj, eye, p.data(), static_cast<tetviz::Id>(p.size()));
    const auto vq = tetviz::countFaceViolations(view, adj, eye, q.data(), static_cast<tetviz::Id>(q.size()));
    std::cout << "  view " << k << ": tvPowerDiagramSort " << vp.violations << " of " << vp.faces
              << " adjacent pairs misordered, vtkCellCenterDepthSort " << vq.violations << " ("
              << 100.0 * vq.fraction() << "%)\n";
    powerBad += vp.violations;
  }
  // Honest as a test: a projective mesh sorts with no violation at all.
  return lifting->GetProjectivity() == 1 && powerBad == 0 ? 0 : 1;
}
