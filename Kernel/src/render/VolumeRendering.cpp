#include "tetviz/render/VolumeRendering.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace tetviz
{
namespace
{
inline std::uint8_t to8(double v)
{
  const double x = std::floor(255.0 * v + 0.5);
  return static_cast<std::uint8_t>(x < 0.0 ? 0.0 : (x > 255.0 ? 255.0 : x));
}
} // namespace

void VolumeImage::resize(int w, int h)
{
  if (w < 0 || h < 0)
  {
    throw Error("image size must not be negative");
  }
  this->width = w;
  this->height = h;
  this->rgba.assign(4 * this->pixels(), 0.0f);
  this->segments.assign(this->pixels(), 0);
}

std::vector<std::uint8_t> VolumeImage::toRGBA8() const
{
  std::vector<std::uint8_t> out(this->rgba.size());
  for (std::size_t k = 0; k < this->rgba.size(); ++k)
  {
    out[k] = to8(this->rgba[k]);
  }
  return out;
}

std::vector<std::uint8_t> VolumeImage::toRGB8(const double background[3]) const
{
  std::vector<std::uint8_t> out(3 * this->pixels());
  for (std::size_t p = 0; p < this->pixels(); ++p)
  {
    const float* v = this->rgba.data() + 4 * p;
    const double t = 1.0 - static_cast<double>(v[3]);
    for (int c = 0; c < 3; ++c)
    {
      out[3 * p + c] = to8(static_cast<double>(v[c]) + t * background[c]);
    }
  }
  return out;
}

ImageDifference compareImages(const VolumeImage& a, const VolumeImage& b)
{
  if (a.width != b.width || a.height != b.height)
  {
    throw Error("compareImages: images of different sizes");
  }
  const auto qa = a.toRGBA8();
  const auto qb = b.toRGBA8();
  ImageDifference d;
  d.pixels = a.pixels();
  double sum = 0.0, coveredSum = 0.0;
  std::size_t coveredAbove = 0;
  int maxDiff = 0;
  std::size_t above = 0;
  for (std::size_t p = 0; p < d.pixels; ++p)
  {
    int pmax = 0;
    double psum = 0.0;
    for (int c = 0; c < 4; ++c)
    {
      const int diff = std::abs(static_cast<int>(qa[4 * p + c]) - static_cast<int>(qb[4 * p + c]));
      psum += static_cast<double>(diff) * diff;
      pmax = std::max(pmax, diff);
    }
    sum += psum;
    maxDiff = std::max(maxDiff, pmax);
    if (pmax > 2)
    {
      ++above;
    }
    if (qa[4 * p + 3] > 0 || qb[4 * p + 3] > 0)
    {
      ++d.coveredPixels;
      coveredSum += psum;
      coveredAbove += pmax > 2 ? 1 : 0;
    }
  }
  if (d.pixels > 0)
  {
    d.rmse = std::sqrt(sum / (4.0 * static_cast<double>(d.pixels))) / 255.0;
    d.fractionAbove2 = static_cast<double>(above) / static_cast<double>(d.pixels);
  }
  if (d.coveredPixels > 0)
  {
    d.rmseCovered = std::sqrt(coveredSum / (4.0 * static_cast<double>(d.coveredPixels))) / 255.0;
    d.fractionAbove2Covered = static_cast<double>(coveredAbove) / static_cast<double>(d.coveredPixels);
  }
  d.maxError = maxDiff / 255.0;
  return d;
}

} // namespace tetviz
