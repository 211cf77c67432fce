// tvDatasetReader's PLOT3D reader: grid (xyz) + solution (q) through
// vtkMultiBlockPLOT3DReader (AutoDetectFormatOn), block 0 as a
// vtkStructuredGrid.
#include "tvDatasetReaderInternal.h"

#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGrid.h"

#include <string>

using tvDatasetReaderDetail::extensionOf;
using tvDatasetReaderDetail::isRegularFile;
using tvDatasetReaderDetail::ReadFailure;

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadPLOT3D(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  if (extensionOf(self->FileName) == ".q")
  {
    throw ReadFailure(file +
      " is a PLOT3D solution (q) file: set FileName to the grid (xyz) file and QFileName to this one");
  }
  std::string q = self->QFileName ? self->QFileName : "";
  if (!q.empty())
  {
    if (!isRegularFile(q))
    {
      throw ReadFailure("PLOT3D solution file not found: " + q);
    }
  }
  else
  {
    q = DefaultQFileName(file);
    if (q.empty() || !isRegularFile(q))
    {
      vtkWarningWithObjectMacro(self, << "no PLOT3D solution file " << (q.empty() ? "(no 'xyz' in the name)" : q)
                                      << " for " << file << ": reading the grid only");
      q.clear();
    }
  }

  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(file.c_str());
  if (!q.empty())
  {
    reader->SetQFileName(q.c_str());
  }
  reader->AutoDetectFormatOn();
  reader->SetScalarFunctionNumber(self->ScalarFunctionNumber);
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the PLOT3D reader failed on " + file + (q.empty() ? "" : " + " + q) + ":");
  ForwardWarnings(self, *catcher);

  vtkMultiBlockDataSet* mb = reader->GetOutput();
  if (!mb || mb->GetNumberOfBlocks() == 0)
  {
    throw ReadFailure("the PLOT3D file " + file + " holds no grid");
  }
  if (mb->GetNumberOfBlocks() > 1)
  {
    vtkWarningWithObjectMacro(
      self, << file << " holds " << mb->GetNumberOfBlocks() << " grids: only the first is read");
  }
  auto* grid = vtkStructuredGrid::SafeDownCast(mb->GetBlock(0));
  if (!grid || grid->GetNumberOfPoints() == 0)
  {
    throw ReadFailure("the PLOT3D file " + file + " gave an empty first grid");
  }
  if (!q.empty() && self->ScalarFunctionNumber >= 0 && !grid->GetPointData()->GetScalars())
  {
    throw ReadFailure("the PLOT3D reader computed no scalars for function number " +
      std::to_string(self->ScalarFunctionNumber) + " on " + q);
  }
  vtkSmartPointer<vtkStructuredGrid> out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->ShallowCopy(grid);
  return out;
}
