// TetViz kernel: what a direct volume renderer of a tetrahedral complex takes
// and gives (thesis section 2.3): settings, the RGBA image with per-pixel
// segment counts, and the 8-bit image comparison used to say how close two
// renderers are.
//
// Image convention: width x height pixels, row 0 at the bottom; RGBA floats,
// premultiplied (colour already multiplied by coverage), over a transparent
// black background: rgb = int C tau T dt, alpha = 1 - T(exit). Compositing
// over a background colour B is rgb + (1 - alpha) B.
#pragma once

#include "tetviz/render/Camera.h"
#include "tetviz/Core.h"
#include "tetviz/split/DiscontinuousTransferFunction.h"
#include "tetviz/render/TransferFunction.h"

#include <cstdint>
#include <vector>

namespace tetviz
{
class PointTransferFunction;

struct VolumeRenderSettings
{
  Camera camera;
  int width = 256;
  int height = 256;
  TransferFunction transferFunction;
  /// vtkVolumeProperty::ScalarOpacityUnitDistance u: the extinction is
  /// -ln(1 - a) / u or a / u (TransferFunction.h's optical models).
  double unitDistance = 1.0;
  /// Reference renderer only (optional, not owned): the transfer function
  /// point by point (PointTransferFunction.h), integrated instead of
  /// transferFunction when there is no dtf.
  const PointTransferFunction* pointFunction = nullptr;
  /// Optional opaque geometry: width*height depths along the view direction
  /// (the ray parameter of PixelRays: eye depth, same units as the clipping
  /// range), row 0 at the bottom. Segments are clipped at that depth; +inf
  /// (or any value >= the far plane) means no geometry. Not owned.
  const float* opaqueDepth = nullptr;
  /// Optional Discontinuous Transfer Function (thesis 4.3; isosurfaces inside
  /// the volume are DTFs too). When set it replaces transferFunction: the
  /// volume between its discontinuities takes the block functions (one-sided
  /// limits), and where a ray crosses a discontinuity the surface colour and
  /// opacity are composited (DiscontinuousTransferFunction.h). Not owned.
  const DiscontinuousTransferFunction* dtf = nullptr;
  /// Shading of the DTF's surfaces (the same model in every renderer).
  SurfaceShading shading;
  /// 3 doubles per mesh point (Gradient.h's vertexGradients): the normals
  /// shading interpolates. Required when shading.enabled and the DTF has
  /// surfaces; not owned.
  const double* gradients = nullptr;
};

struct VolumeImage
{
  int width = 0;
  int height = 0;
  std::vector<float> rgba;            // 4 per pixel, premultiplied
  std::vector<std::int32_t> segments; // per pixel: ray segments integrated

  void resize(int w, int h);
  std::size_t pixels() const { return static_cast<std::size_t>(this->width) * this->height; }
  const float* pixel(int i, int j) const { return this->rgba.data() + 4 * (static_cast<std::size_t>(j) * this->width + i); }
  /// 8-bit RGBA, each channel round(255 v) clamped to [0,255] (premultiplied).
  std::vector<std::uint8_t> toRGBA8() const;
  /// 8-bit RGB of the image composited over an opaque background colour.
  std::vector<std::uint8_t> toRGB8(const double background[3]) const;
};

/// Difference of two images of the same size on the 8-bit channels of
/// toRGBA8() (all four channels), in units of 1/255 fractions: rmse and
/// maxError in [0,1]; fractionAbove2 = share of pixels where some channel
/// differs by more than 2/255. rmseCovered and fractionAbove2Covered are the
/// same over the covered pixels only (8-bit alpha > 0 in either image), so
/// that empty background does not dilute them.
struct ImageDifference
{
  double rmse = 0.0;
  double rmseCovered = 0.0;
  double fractionAbove2Covered = 0.0;
  std::size_t coveredPixels = 0;
  double maxError = 0.0;
  double fractionAbove2 = 0.0;
  std::size_t pixels = 0;
};
ImageDifference compareImages(const VolumeImage& a, const VolumeImage& b);

} // namespace tetviz
