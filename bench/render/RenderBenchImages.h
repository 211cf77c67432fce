// tetviz_bench_render's image comparison: RMSE, max error and the share of
// pixels off by more than 2/255 over the pixels either image covers, also
// against the reference shifted by the best half pixel (VTK's ray caster and
// ZSweep sample pixel corners).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace tvbench
{
struct Errors
{
  double rmse = 0, maxErr = 0, above2 = 0;
  long long covered = 0;
  double rmseAligned = 0; // RMSE against the reference shifted by the best of (0, 1/2) pixel in x and y
  double maxAligned = 0;  // max error at that best shift
};

/// The reference image resampled half a pixel off in x and/or y (bilinear):
/// VTK's ray caster samples its rays half a pixel away from the pixel
/// centres, so its images are also compared after that shift.
inline std::vector<double> shifted(const std::vector<unsigned char>& ref, int w, int h, double dx, double dy)
{
  std::vector<double> out(ref.size());
  auto at = [&](int x, int y, int c) {
    x = std::min(std::max(x, 0), w - 1);
    y = std::min(std::max(y, 0), h - 1);
    return double(ref[3 * (static_cast<std::size_t>(y) * w + x) + c]);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        out[3 * (static_cast<std::size_t>(y) * w + x) + c] = (1 - dx) * (1 - dy) * at(x, y, c) +
          dx * (1 - dy) * at(x + 1, y, c) + (1 - dx) * dy * at(x, y + 1, c) + dx * dy * at(x + 1, y + 1, c);
  return out;
}

inline Errors compare(const std::vector<unsigned char>& a, const std::vector<unsigned char>& ref, int w, int h)
{
  Errors e;
  e.rmseAligned = HUGE_VAL;
  {
    // Shifts of +-1/2 pixel: resample at (x + dx, y + dy).
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy)
      {
        std::vector<double> r;
        if (sx >= 0 && sy >= 0)
          r = shifted(ref, w, h, 0.5 * sx, 0.5 * sy);
        else
        {
          // Negative shifts: flip, shift, flip back.
          std::vector<unsigned char> f(ref.size());
          for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
            {
              const int xs = sx < 0 ? w - 1 - x : x, ys = sy < 0 ? h - 1 - y : y;
              for (int c = 0; c < 3; ++c)
                f[3 * (static_cast<std::size_t>(ys) * w + xs) + c] = ref[3 * (static_cast<std::size_t>(y) * w + x) + c];
            }
          const auto g = shifted(f, w, h, 0.5 * std::abs(sx), 0.5 * std::abs(sy));
          r.resize(g.size());
          for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
            {
              const int xs = sx < 0 ? w - 1 - x : x, ys = sy < 0 ? h - 1 - y : y;
              for (int c = 0; c < 3; ++c)
                r[3 * (static_cast<std::size_t>(y) * w + x) + c] = g[3 * (static_cast<std::size_t>(ys) * w + xs) + c];
            }
        }
        double sum = 0, mxs = 0;
        long long cov = 0;
        for (std::size_t p = 0; 3 * p < a.size(); ++p)
        {
          const bool c0 = a[3 * p] || a[3 * p + 1] || a[3 * p + 2] || r[3 * p] > 0 || r[3 * p + 1] > 0 || r[3 * p + 2] > 0;
          if (!c0)
            continue;
          ++cov;
          for (int c = 0; c < 3; ++c)
          {
            const double d = a[3 * p + c] - r[3 * p + c];
            sum += d * d;
            mxs = std::max(mxs, std::abs(d));
          }
        }
        const double rm = cov ? std::sqrt(sum / (3.0 * cov)) / 255 : 0.0;
        if (rm < e.rmseAligned)
        {
          e.rmseAligned = rm;
          e.maxAligned = std::round(mxs) / 255; // whole levels, as the unshifted max
        }
      }
  }
  double sum = 0;
  long long above = 0;
  int mx = 0;
  for (std::size_t p = 0; 3 * p < a.size(); ++p)
  {
    bool cov = false;
    int pm = 0;
    for (int c = 0; c < 3; ++c)
    {
      cov = cov || a[3 * p + c] || ref[3 * p + c];
      const int d = std::abs(int(a[3 * p + c]) - int(ref[3 * p + c]));
      pm = std::max(pm, d);
      sum += double(d) * d;
    }
    if (cov)
    {
      ++e.covered;
      above += pm > 2;
    }
    mx = std::max(mx, pm);
  }
  e.rmse = e.covered ? std::sqrt(sum / (3.0 * e.covered)) / 255 : 0;
  e.maxErr = mx / 255.0;
  e.above2 = e.covered ? double(above) / e.covered : 0;
  return e;
}

} // namespace tvbench
