// Example: turn any dataset into a tetrahedral complex and validate it.
//   TetrahedralizeAndValidate INPUT [OUTPUT.vtu] [5|6]
// Reads INPUT with tvDatasetReader, splits it with tvTetrahedralize, prints
// tvMeshQuality's summary and writes the tetrahedra.
#include "tvDatasetReader.h"
#include "tvMeshQuality.h"
#include "tvTetrahedralize.h"

#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdlib>
#include <iostream>

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0] << " INPUT [OUTPUT.vtu] [5|6]\n";
    return 2;
  }
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(argv[1]);

  vtkNew<tvTetrahedralize> tets;
  tets->SetInputConnection(reader->GetOutputPort());
  tets->SetTetsPerHex(argc > 3 ? std::atoi(argv[3]) : 6);

  vtkNew<tvMeshQuality> quality;
  quality->SetInputConnection(tets->GetOutputPort());
  quality->Update();
  if (quality->GetErrorCode() || tets->GetErrorCode() || reader->GetErrorCode())
  {
    return 1;
  }
  std::cout << quality->GetSummary();

  if (argc > 2)
  {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetInputConnection(tets->GetOutputPort());
    writer->SetFileName(argv[2]);
    if (writer->Write() != 1)
    {
      return 1;
    }
  }
  // An analytic check keeps the example honest when it runs as a test: a
  // split grid has no inverted tetrahedra and no non-manifold faces.
  return quality->GetNumberOfInvertedTets() == 0 && quality->GetNumberOfNonManifoldFaces() == 0 ? 0 : 1;
}
