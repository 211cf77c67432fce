// tetviz_bench datasets: the embedded analytic files of Data/ and the real
// datasets of $TETVIZ_DATA (../shared/data). Each loader returns the dataset
// reduced to its geometry and ONE point scalar field (active scalars), so the
// measured filters of both sides copy the same attributes.
//
// The PLOT3D files are read with TetViz's tvDatasetReader (Filters/IO), or
// with vtkMultiBlockPLOT3DReader directly in a build without it.
#include "Bench.h"

#if __has_include("tvDatasetReader.h")
#include "tvDatasetReader.h"
#define TVBENCH_HAVE_READER 1
#else
#define TVBENCH_HAVE_READER 0
#endif

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkMultiBlockPLOT3DReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStructuredGrid.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <stdexcept>

namespace tvbench
{
namespace
{

std::string missingFiles(const std::string& dir, std::initializer_list<const char*> names)
{
  if (dir.empty())
  {
    return "no real data folder (set TETVIZ_DATA or place the data in " TETVIZ_DEFAULT_DATA_DIR ")";
  }
  for (const char* n : names)
  {
    if (!fileExists(dir + "/" + n))
      return dir + "/" + n + " not found";
  }
  return {};
}

vtkDataArray* requireScalars(vtkDataSet* d, const char* name, const std::string& file)
{
  vtkDataArray* a = name ? d->GetPointData()->GetArray(name) : d->GetPointData()->GetScalars();
  if (!a)
    throw std::runtime_error(file + ": no point array " + (name ? name : "(scalars)"));
  return a;
}

/// A structured grid with the same geometry and only `scalars`.
vtkSmartPointer<vtkStructuredGrid> stripped(vtkStructuredGrid* g, vtkDataArray* scalars)
{
  auto out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->SetDimensions(g->GetDimensions());
  out->SetPoints(g->GetPoints());
  out->GetPointData()->SetScalars(scalars);
  return out;
}

vtkSmartPointer<vtkDataSet> loadPlot3D(const char* xyz, const char* q, int function, const char* arrayName)
{
  const std::string dir = realDataDir();
#if TVBENCH_HAVE_READER
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName((dir + "/" + xyz).c_str());
  reader->SetQFileName((dir + "/" + q).c_str());
  reader->SetScalarFunctionNumber(function);
  reader->Update();
  auto* grid = vtkStructuredGrid::SafeDownCast(reader->GetOutputDataObject(0));
#else
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName((dir + "/" + xyz).c_str());
  reader->SetQFileName((dir + "/" + q).c_str());
  reader->AutoDetectFormatOn();
  reader->SetScalarFunctionNumber(function);
  reader->Update();
  vtkMultiBlockDataSet* mb = reader->GetOutput();
  auto* grid = mb && mb->GetNumberOfBlocks() > 0 ? vtkStructuredGrid::SafeDownCast(mb->GetBlock(0)) : nullptr;
#endif
  if (!grid || grid->GetNumberOfPoints() == 0)
    throw std::runtime_error(std::string("cannot read ") + xyz);
  return stripped(grid, requireScalars(grid, arrayName, xyz));
}

vtkSmartPointer<vtkDataSet> loadEmbeddedImage(const char* name, const char* arrayName)
{
  const std::string path = embeddedDataDir() + "/" + name;
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  if (!image || image->GetNumberOfPoints() == 0)
    throw std::runtime_error("cannot read " + path);
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->CopyStructure(image);
  out->GetPointData()->SetScalars(requireScalars(image, arrayName, path));
  return out;
}

vtkSmartPointer<vtkDataSet> loadEmbeddedPoints(const char* name, const char* arrayName)
{
  const std::string path = embeddedDataDir() + "/" + name;
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  if (!poly || poly->GetNumberOfPoints() == 0)
    throw std::runtime_error("cannot read " + path);
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(poly->GetPoints());
  out->SetVerts(poly->GetVerts());
  out->GetPointData()->SetScalars(requireScalars(poly, arrayName, path));
  return out;
}

std::string missingEmbedded(const char* name)
{
  const std::string p = embeddedDataDir() + "/" + name;
  return fileExists(p) ? std::string() : p + " not found";
}

} // namespace

TVBENCH_REGISTER(registerDatasets)
{
  {
    DatasetInfo d;
    d.name = "c60";
    d.group = "embedded";
    d.kind = DatasetKind::Grid;
    d.description = "Data/c60.vti: analytic buckyball density, regular 32^3 (29,791 hexahedra)";
    d.missing = [] { return missingEmbedded("c60.vti"); };
    d.load = [] { return loadEmbeddedImage("c60.vti", "density"); };
    registerDataset(d);
  }
  {
    DatasetInfo d;
    d.name = "scattered";
    d.group = "embedded";
    d.kind = DatasetKind::Points;
    d.description = "Data/scattered.vtp: 2,000 scattered points in the unit cube, analytic scalar f";
    d.missing = [] { return missingEmbedded("scattered.vtp"); };
    d.load = [] { return loadEmbeddedPoints("scattered.vtp", "f"); };
    registerDataset(d);
  }
  {
    DatasetInfo d;
    d.name = "bluntfin";
    d.group = "real";
    d.kind = DatasetKind::Grid;
    d.description = "NASA Blunt Fin, curvilinear 40x32x32 (37,479 hexahedra), density (PLOT3D function 100)";
    d.missing = [] { return missingFiles(realDataDir(), { "bluntfinxyz.bin", "bluntfinq.bin" }); };
    d.load = [] { return loadPlot3D("bluntfinxyz.bin", "bluntfinq.bin", 100, "Density"); };
    registerDataset(d);
  }
  {
    DatasetInfo d;
    d.name = "post";
    d.group = "real";
    d.kind = DatasetKind::Grid;
    d.description =
      "NASA Oxygen Post, curvilinear 38x76x38 (102,675 hexahedra), velocity magnitude (PLOT3D function 153)";
    d.missing = [] { return missingFiles(realDataDir(), { "postxyz.bin", "postq.bin" }); };
    d.load = [] { return loadPlot3D("postxyz.bin", "postq.bin", 153, "VelocityMagnitude"); };
    registerDataset(d);
  }
}

} // namespace tvbench
