// Example: direct volume rendering of a tetrahedral complex without a window.
//   VolumeRender INPUT [OUTPUT] [SIZE]
// Reads INPUT with tvDatasetReader, tetrahedralizes it (tvTetrahedralize, 6
// per hexahedron), renders it with tvProjectedTetrahedraMapper::RenderToImage
// (exact projected tetrahedra) and with tvReferenceVolumeRenderer (the
// reference ray tracer), prints how far apart the two images are, and writes
// the mapper's image as OUTPUT with the extension replaced by .png.
// Exit code 1 when the images differ by more than 1/255 RMSE or 4/255.
#include "tvDatasetReader.h"
#include "tvProjectedTetrahedraMapper.h"
#include "tvReferenceVolumeRenderer.h"
#include "tvTetrahedralize.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0] << " INPUT [OUTPUT] [SIZE]\n";
    return 2;
  }
  const int size = argc > 3 ? std::atoi(argv[3]) : 160;
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(argv[1]);
  vtkNew<tvTetrahedralize> tets;
  tets->SetInputConnection(reader->GetOutputPort());
  tets->Update();
  vtkUnstructuredGrid* grid = tets->GetOutput();
  if (tets->GetErrorCode() || reader->GetErrorCode() || !grid->GetPointData()->GetScalars())
  {
    return 1;
  }

  // Transfer functions: independent colour and opacity nodes.
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);
  const double w = range[1] - range[0];
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.1, 0.2, 0.9);
  color->AddRGBPoint(range[0] + 0.5 * w, 0.2, 0.9, 0.5);
  color->AddRGBPoint(range[1], 1.0, 0.3, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.0);
  opacity->AddPoint(range[0] + 0.3 * w, 0.5);
  opacity->AddPoint(range[0] + 0.45 * w, 0.02);
  opacity->AddPoint(range[1], 1.0);
  double b[6];
  grid->GetBounds(b);
  const double diag =
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(diag / 30);

  // A camera framing the bounding sphere, turned a little.
  vtkNew<vtkCamera> camera;
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  camera->SetFocalPoint(c);
  camera->SetPosition(c[0], c[1], c[2] + 0.5 * diag / std::sin(0.5 * camera->GetViewAngle() * M_PI / 180));
  camera->Azimuth(30);
  camera->Elevation(20);
  camera->OrthogonalizeViewUp();

  vtkNew<tvProjectedTetrahedraMapper> mapper;
  mapper->SetInputData(grid);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkImageData> image;
  if (!mapper->RenderToImage(camera, volume, size, size, image))
  {
    return 1;
  }

  vtkNew<tvReferenceVolumeRenderer> reference;
  reference->SetInputData(grid);
  reference->SetCamera(camera);
  reference->SetVolumeProperty(property);
  reference->SetSize(size, size);
  reference->Update();
  if (reference->GetErrorCode())
  {
    return 1;
  }

  auto* a = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetArray("RGBA8"));
  auto* r = vtkUnsignedCharArray::SafeDownCast(reference->GetOutput()->GetPointData()->GetArray("RGBA8"));
  double sum = 0;
  int maxDiff = 0;
  for (vtkIdType k = 0; k < a->GetNumberOfValues(); ++k)
  {
    const int d = std::abs(int(a->GetValue(k)) - int(r->GetValue(k)));
    sum += double(d) * d;
    maxDiff = maxDiff > d ? maxDiff : d;
  }
  const double rmse = std::sqrt(sum / a->GetNumberOfValues());
  std::cout << grid->GetNumberOfCells() << " tetrahedra, " << size << "x" << size << ": projected tetrahedra "
            << mapper->GetLastRenderTime() << " s (" << mapper->GetLastNumberOfFragments() << " fragments), reference "
            << reference->GetLastRenderTime() << " s; RMSE " << rmse << "/255, max " << maxDiff << "/255\n";

  if (argc > 2)
  {
    std::string out = argv[2];
    const auto dot = out.rfind('.');
    out = (dot == std::string::npos ? out : out.substr(0, dot)) + ".png";
    vtkNew<vtkImageData> rgb;
    rgb->SetDimensions(size, size, 1);
    rgb->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* q = static_cast<unsigned char*>(rgb->GetScalarPointer());
    for (vtkIdType p = 0; p < a->GetNumberOfTuples(); ++p)
      for (int k = 0; k < 3; ++k)
        q[3 * p + k] = a->GetValue(4 * p + k);
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(out.c_str());
    writer->SetInputData(rgb);
    writer->Write();
    std::cout << "wrote " << out << "\n";
  }
  return rmse <= 1.0 && maxDiff <= 4 ? 0 : 1;
}
