// tvDatasetReader's raw volume reader: dimensions given or inferred as a cube
// from the file size, the size checked against them, then vtkImageReader2.
#include "tvDatasetReaderInternal.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkImageReader2.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <cmath>
#include <cstdint>
#include <string>

using tvDatasetReaderDetail::fileSize;
using tvDatasetReaderDetail::ReadFailure;

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadRaw(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  vtkNew<vtkImageData> probe;
  const int typeSize = vtkDataArray::GetDataTypeSize(self->RawScalarType);
  if (typeSize <= 0 || self->RawScalarType == VTK_BIT || self->RawScalarType == VTK_STRING ||
    self->RawScalarType > VTK_UNSIGNED_LONG_LONG)
  {
    throw ReadFailure("RawScalarType " + std::to_string(self->RawScalarType) + " is not a numeric VTK type");
  }
  const std::uintmax_t voxelBytes = static_cast<std::uintmax_t>(typeSize) * self->RawNumberOfComponents;
  const std::uintmax_t size = fileSize(file);
  const std::uintmax_t header = static_cast<std::uintmax_t>(self->RawHeaderSize);
  if (size <= header)
  {
    throw ReadFailure(file + " has " + std::to_string(size) + " bytes: nothing after the " +
      std::to_string(header) + "-byte header");
  }
  int dims[3] = { self->RawDimensions[0], self->RawDimensions[1], self->RawDimensions[2] };
  if (dims[0] == 0 && dims[1] == 0 && dims[2] == 0)
  {
    const std::uintmax_t data = size - header;
    const std::uintmax_t count = data / voxelBytes;
    std::uintmax_t n = static_cast<std::uintmax_t>(std::llround(std::cbrt(static_cast<double>(count))));
    bool cube = false;
    for (std::uintmax_t c = (n > 0 ? n - 1 : 0); c <= n + 1 && !cube; ++c)
    {
      if (c * c * c == count)
      {
        n = c;
        cube = true;
      }
    }
    if (data % voxelBytes != 0 || !cube || n < 1)
    {
      throw ReadFailure("cannot infer the dimensions of the raw volume " + file + ": " + std::to_string(data) +
        " bytes of " + std::to_string(voxelBytes) + "-byte voxels is not a cube n^3 (set RawDimensions)");
    }
    dims[0] = dims[1] = dims[2] = static_cast<int>(n);
  }
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1)
  {
    throw ReadFailure("RawDimensions must be positive (or all 0 to infer a cube)");
  }
  const std::uintmax_t need =
    header + voxelBytes * static_cast<std::uintmax_t>(dims[0]) * dims[1] * static_cast<std::uintmax_t>(dims[2]);
  if (size < need)
  {
    throw ReadFailure("the raw volume " + file + " is truncated: " + std::to_string(dims[0]) + "x" +
      std::to_string(dims[1]) + "x" + std::to_string(dims[2]) + " voxels need " + std::to_string(need) +
      " bytes, the file has " + std::to_string(size));
  }
  if (size > need)
  {
    vtkWarningWithObjectMacro(self, << file << " has " << (size - need) << " bytes after the " << dims[0] << "x"
                                    << dims[1] << "x" << dims[2] << " voxels; they are ignored");
  }

  vtkNew<vtkImageReader2> reader;
  reader->SetFileName(file.c_str());
  reader->SetFileDimensionality(3);
  reader->SetDataScalarType(self->RawScalarType);
  reader->SetNumberOfScalarComponents(self->RawNumberOfComponents);
  reader->SetDataExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1);
  reader->SetHeaderSize(static_cast<unsigned long>(header));
  reader->SetDataSpacing(self->RawSpacing);
  reader->SetDataOrigin(self->RawOrigin);
  if (self->RawBigEndian)
  {
    reader->SetDataByteOrderToBigEndian();
  }
  else
  {
    reader->SetDataByteOrderToLittleEndian();
  }
  reader->FileLowerLeftOn();
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the raw reader failed on " + file + ":");
  ForwardWarnings(self, *catcher);
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->ShallowCopy(reader->GetOutput());
  if (vtkDataArray* scalars = out->GetPointData()->GetScalars())
  {
    scalars->SetName("scalars"); // vtkImageReader2 calls it "ImageFile"
  }
  return out;
}
