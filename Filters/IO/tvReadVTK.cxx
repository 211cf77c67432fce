// tvDatasetReader's VTK readers: legacy .vtk files through the vtkDataReader
// subclass their header names (all attributes, truncated binary files
// detected), and VTK XML files through the reader
// vtkXMLGenericDataObjectReader picks (composite files rejected).
#include "tvDatasetReaderInternal.h"

#include "vtkAbstractArray.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataReader.h"
#include "vtkDataSetReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataReader.h"
#include "vtkRectilinearGrid.h"
#include "vtkRectilinearGridReader.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGridReader.h"
#include "vtkStructuredPointsReader.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkXMLGenericDataObjectReader.h"
#include "vtkXMLReader.h"

#include <algorithm>
#include <cstdint>
#include <string>

using tvDatasetReaderDetail::fileSize;
using tvDatasetReaderDetail::ReadFailure;

namespace
{
/// Bytes a legacy binary file needs at least for the arrays read from it.
std::uintmax_t legacyPayloadLowerBound(vtkDataSet* ds)
{
  std::uintmax_t bytes = 0;
  auto add = [&bytes](vtkAbstractArray* a) {
    if (!a || !vtkDataArray::SafeDownCast(a))
    {
      return;
    }
    const std::uintmax_t n = static_cast<std::uintmax_t>(a->GetNumberOfValues());
    if (a->GetDataType() == VTK_BIT)
    {
      bytes += (n + 7) / 8;
      return;
    }
    // 64-bit integers may be stored as 32-bit ones: count 4 bytes.
    const int size = a->GetDataTypeSize();
    const bool integral = a->GetDataType() != VTK_FLOAT && a->GetDataType() != VTK_DOUBLE;
    bytes += n * static_cast<std::uintmax_t>(integral ? std::min(size, 4) : size);
  };
  if (auto* ps = vtkPointSet::SafeDownCast(ds))
  {
    if (ps->GetPoints())
    {
      add(ps->GetPoints()->GetData());
    }
  }
  if (auto* rg = vtkRectilinearGrid::SafeDownCast(ds))
  {
    add(rg->GetXCoordinates());
    add(rg->GetYCoordinates());
    add(rg->GetZCoordinates());
  }
  for (vtkDataSetAttributes* attrs : { static_cast<vtkDataSetAttributes*>(ds->GetPointData()),
         static_cast<vtkDataSetAttributes*>(ds->GetCellData()) })
  {
    for (int i = 0; i < attrs->GetNumberOfArrays(); ++i)
    {
      add(attrs->GetAbstractArray(i));
    }
  }
  if (auto* ug = vtkUnstructuredGrid::SafeDownCast(ds))
  {
    bytes += 4u * static_cast<std::uintmax_t>(ug->GetNumberOfCells()); // cell types
    if (ug->GetCells())
    {
      bytes += 4u * static_cast<std::uintmax_t>(ug->GetCells()->GetNumberOfConnectivityIds());
    }
  }
  if (auto* pd = vtkPolyData::SafeDownCast(ds))
  {
    for (vtkCellArray* ca : { pd->GetVerts(), pd->GetLines(), pd->GetPolys(), pd->GetStrips() })
    {
      if (ca)
      {
        bytes += 4u * static_cast<std::uintmax_t>(ca->GetNumberOfConnectivityIds());
      }
    }
  }
  return bytes;
}
} // namespace

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadLegacy(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  // The type is in the header; vtkDataSetReader's own sub-readers would not
  // let us see their errors, so the matching reader is created here.
  vtkNew<vtkDataSetReader> probe;
  probe->SetFileName(file.c_str());
  vtkNew<MessageCatcher> probeCatcher;
  probeCatcher->Watch(probe);
  const int type = probe->ReadOutputType();
  probeCatcher->ThrowIfErrors(file + " is not a readable legacy VTK file:");
  vtkSmartPointer<vtkDataReader> reader;
  switch (type)
  {
    case VTK_POLY_DATA:
      reader = vtkSmartPointer<vtkPolyDataReader>::New();
      break;
    case VTK_STRUCTURED_POINTS:
    case VTK_IMAGE_DATA:
      reader = vtkSmartPointer<vtkStructuredPointsReader>::New();
      break;
    case VTK_STRUCTURED_GRID:
      reader = vtkSmartPointer<vtkStructuredGridReader>::New();
      break;
    case VTK_RECTILINEAR_GRID:
      reader = vtkSmartPointer<vtkRectilinearGridReader>::New();
      break;
    case VTK_UNSTRUCTURED_GRID:
      reader = vtkSmartPointer<vtkUnstructuredGridReader>::New();
      break;
    default:
      throw ReadFailure(file + " is not a legacy VTK dataset file (unrecognized or unsupported DATASET type)");
  }
  reader->SetFileName(file.c_str());
  reader->ReadAllScalarsOn();
  reader->ReadAllVectorsOn();
  reader->ReadAllNormalsOn();
  reader->ReadAllTensorsOn();
  reader->ReadAllColorScalarsOn();
  reader->ReadAllTCoordsOn();
  reader->ReadAllFieldsOn();
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the legacy VTK reader failed on " + file + ":");
  ForwardWarnings(self, *catcher);
  auto* ds = vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
  if (!ds)
  {
    throw ReadFailure(file + " gave no dataset");
  }
  // Truncated binary data only raise a generic warning inside VTK: compare the
  // bytes the arrays need with the file size.
  if (reader->GetFileType() == VTK_BINARY)
  {
    const std::uintmax_t need = legacyPayloadLowerBound(ds);
    const std::uintmax_t have = fileSize(file);
    if (have < need)
    {
      throw ReadFailure(file + " is truncated: its arrays need at least " + std::to_string(need) +
        " bytes, the file has " + std::to_string(have));
    }
  }
  vtkSmartPointer<vtkDataSet> out;
  out.TakeReference(ds->NewInstance());
  out->ShallowCopy(ds);
  return out;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadXML(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  // The generic reader finds the type; the actual reader is created here so
  // that its errors are observed too (the generic one's inner reader is not).
  vtkNew<vtkXMLGenericDataObjectReader> probe;
  vtkNew<MessageCatcher> probeCatcher;
  probeCatcher->Watch(probe);
  bool parallel = false;
  const int type = probe->ReadOutputType(file.c_str(), parallel);
  probeCatcher->ThrowIfErrors(file + " is not a readable VTK XML file:");
  vtkSmartPointer<vtkXMLReader> reader = vtkXMLGenericDataObjectReader::CreateReader(type, parallel);
  if (!reader || type < 0)
  {
    throw ReadFailure(file + " is not a VTK XML dataset file (unrecognized type)");
  }
  reader->SetFileName(file.c_str());
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the VTK XML reader failed on " + file + ":");
  ForwardWarnings(self, *catcher);
  vtkDataObject* obj = reader->GetOutputDataObject(0);
  auto* ds = vtkDataSet::SafeDownCast(obj);
  if (!ds)
  {
    throw ReadFailure(file + " holds " + (obj ? obj->GetClassName() : std::string("nothing")) +
      ", not a single vtkDataSet");
  }
  vtkSmartPointer<vtkDataSet> out;
  out.TakeReference(ds->NewInstance());
  out->ShallowCopy(ds);
  return out;
}
