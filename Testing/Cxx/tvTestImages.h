// Shared helpers of the rendering tests: the bounding-box diagonal, the 8-bit
// RGBA difference of two renderer images ("RGBA8" arrays, as RenderToImage
// and tvReferenceVolumeRenderer write them) and PNG output of their colour.
#pragma once

#include "tvTestData.h"

#include <vtkDataSet.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

namespace tvtest
{
inline double diagonalOf(vtkDataSet* ds)
{
  double b[6];
  ds->GetBounds(b);
  return std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
}

/// RMSE (over all pixels and over the covered ones), max error and share of
/// covered pixels off by more than 2/255, on the 8-bit RGBA, in [0, 1] units.
struct ImageDiff
{
  double rmse = 0, maxErr = 0, above2 = 0, rmseCovered = 0;
  vtkIdType covered = 0; // pixels either image covers (alpha > 0)
};

inline ImageDiff compareRGBA8(vtkImageData* a, vtkImageData* b)
{
  auto* qa = vtkUnsignedCharArray::SafeDownCast(a->GetPointData()->GetArray("RGBA8"));
  auto* qb = vtkUnsignedCharArray::SafeDownCast(b->GetPointData()->GetArray("RGBA8"));
  ImageDiff d;
  if (!qa || !qb || qa->GetNumberOfTuples() != qb->GetNumberOfTuples())
  {
    ADD_FAILURE() << "images missing or of different sizes";
    return d;
  }
  const vtkIdType n = qa->GetNumberOfTuples();
  double sum = 0;
  vtkIdType above = 0;
  int mx = 0;
  for (vtkIdType p = 0; p < n; ++p)
  {
    int pm = 0;
    for (int c = 0; c < 4; ++c)
    {
      const int e = std::abs(int(qa->GetValue(4 * p + c)) - int(qb->GetValue(4 * p + c)));
      sum += double(e) * e;
      pm = std::max(pm, e);
    }
    mx = std::max(mx, pm);
    above += pm > 2;
    d.covered += qa->GetValue(4 * p + 3) > 0 || qb->GetValue(4 * p + 3) > 0;
  }
  d.rmse = std::sqrt(sum / (4.0 * n)) / 255;
  d.rmseCovered = d.covered ? std::sqrt(sum / (4.0 * d.covered)) / 255 : 0;
  d.maxErr = mx / 255.0;
  d.above2 = d.covered ? double(above) / d.covered : 0;
  return d;
}

/// Writes the colour of an image's "RGBA8" array (over black) to a PNG file.
inline void writeRGBA8Png(vtkImageData* img, const std::string& file)
{
  auto* q = vtkUnsignedCharArray::SafeDownCast(img->GetPointData()->GetArray("RGBA8"));
  int dims[3];
  img->GetDimensions(dims);
  vtkNew<vtkImageData> rgb;
  rgb->SetDimensions(dims[0], dims[1], 1);
  rgb->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* out = static_cast<unsigned char*>(rgb->GetScalarPointer());
  for (vtkIdType p = 0; p < q->GetNumberOfTuples(); ++p)
    for (int c = 0; c < 3; ++c)
      out[3 * p + c] = q->GetValue(4 * p + c);
  vtkNew<vtkPNGWriter> w;
  w->SetFileName(file.c_str());
  w->SetInputData(rgb);
  w->Write();
}
} // namespace tvtest
