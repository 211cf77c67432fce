// The fragment estimate (tetviz/multires/FragmentEstimate.h) against brute
// force: every pixel centre tested against the projected faces of every tet
// (a centre inside the silhouette is inside one of the front faces), in a
// perspective and a parallel view and a zoomed view where tets cross the
// image's border, on a jittered Delaunay mesh; tets behind
// the eye count nothing, and a view without pixels is an error.
#include "tetviz/multires/FragmentEstimate.h"
#include "tetviz/mesh/Delaunay.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

using namespace tetviz;

namespace
{
struct Mesh
{
  std::vector<double> xyz;
  std::vector<Id> tets;
};

Mesh jitteredMesh(int n, unsigned seed)
{
  Mesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const bool inner = i > 0 && j > 0 && k > 0 && i < n - 1 && j < n - 1 && k < n - 1;
        for (double c : { double(i), double(j), double(k) })
          m.xyz.push_back((c + (inner ? u(rng) : 0.0)) / (n - 1) - 0.5);
      }
  m.tets = delaunay3D(PointsView(m.xyz.data(), static_cast<Id>(m.xyz.size() / 3))).tets;
  return m;
}

// clip = M p for p = (x, y, z, 1); pixels as the estimate maps them.
std::array<double, 3> toPixel(const ViewProjection& v, const double* p)
{
  const double* m = v.matrix;
  double c[4];
  for (int r = 0; r < 4; ++r)
    c[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
  return { 0.5 * v.width * (c[0] / c[3] + 1), 0.5 * v.height * (c[1] / c[3] + 1), c[3] };
}

double bruteForce(const Mesh& mesh, const ViewProjection& v)
{
  static constexpr int kFaces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  double count = 0;
  for (std::size_t t = 0; t < mesh.tets.size() / 4; ++t)
  {
    std::array<std::array<double, 3>, 4> q;
    bool front = true;
    for (int k = 0; k < 4; ++k)
    {
      q[k] = toPixel(v, &mesh.xyz[3 * mesh.tets[4 * t + k]]);
      front = front && q[k][2] > 0;
    }
    if (!front)
      continue;
    for (int py = 0; py < v.height; ++py)
      for (int px = 0; px < v.width; ++px)
      {
        const double x = px + 0.5, y = py + 0.5;
        bool inside = false;
        for (const auto& f : kFaces)
        {
          double s[3];
          for (int e = 0; e < 3; ++e)
          {
            const auto& a = q[f[e]];
            const auto& b = q[f[(e + 1) % 3]];
            s[e] = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
          }
          if ((s[0] >= 0 && s[1] >= 0 && s[2] >= 0) || (s[0] <= 0 && s[1] <= 0 && s[2] <= 0))
          {
            inside = true;
            break;
          }
        }
        count += inside;
      }
  }
  return count;
}

// A perspective camera on the z axis at distance d looking at the origin
// (OpenGL's frustum with the given vertical view angle), or a parallel one.
ViewProjection camera(bool perspective, int w, int h)
{
  ViewProjection v;
  v.width = w;
  v.height = h;
  const double aspect = double(w) / h;
  for (double& e : v.matrix)
    e = 0;
  if (perspective)
  {
    const double d = 2.5, f = 1.0 / std::tan(0.5 * 30.0 * M_PI / 180.0), n = 0.1, far = 10;
    // view: z' = z - d (eye at z = d looking down -z)
    v.matrix[0] = f / aspect;
    v.matrix[5] = f;
    v.matrix[10] = (far + n) / (n - far);
    v.matrix[11] = (far + n) / (n - far) * -d + 2 * far * n / (n - far);
    v.matrix[14] = -1;
    v.matrix[15] = d; // w = -(z - d)
  }
  else
  {
    v.matrix[0] = 1.0 / (0.9 * aspect);
    v.matrix[5] = 1.0 / 0.9;
    v.matrix[10] = -0.2;
    v.matrix[15] = 1;
  }
  return v;
}
} // namespace

TEST(FragmentEstimate, MatchesPixelCentresCoveredInPerspectiveAndParallelViews)
{
  const Mesh mesh = jitteredMesh(7, 11);
  ASSERT_GT(mesh.tets.size() / 4, 500u);
  const PointsView points(mesh.xyz.data(), static_cast<Id>(mesh.xyz.size() / 3));
  const TetsView tets(mesh.tets.data(), static_cast<Id>(mesh.tets.size() / 4));
  for (int c = 0; c < 3; ++c)
  {
    const bool perspective = c != 1;
    SCOPED_TRACE(c == 0 ? "perspective" : c == 1 ? "parallel" : "perspective, zoomed: across the border");
    ViewProjection v = camera(perspective, 160, 120);
    if (c == 2)
      for (int k = 0; k < 8; ++k)
        v.matrix[k] *= 2.5; // x and y rows: the mesh is larger than the image
    const double estimate = estimateFragments(points, tets, v);
    const double exact = bruteForce(mesh, v);
    ASSERT_GT(exact, 20000);
    EXPECT_NEAR(estimate, exact, 0.02 * exact);
  }
}

TEST(FragmentEstimate, TetsBehindTheEyeCountNothingAndAViewNeedsPixels)
{
  const Mesh mesh = jitteredMesh(4, 3);
  std::vector<double> moved = mesh.xyz;
  for (std::size_t i = 2; i < moved.size(); i += 3)
    moved[i] += 5.0; // beyond the eye at z = 2.5
  const TetsView tets(mesh.tets.data(), static_cast<Id>(mesh.tets.size() / 4));
  ViewProjection v = camera(true, 64, 64);
  EXPECT_EQ(estimateFragments(PointsView(moved.data(), static_cast<Id>(moved.size() / 3)), tets, v), 0.0);
  EXPECT_GT(estimateFragments(PointsView(mesh.xyz.data(), static_cast<Id>(mesh.xyz.size() / 3)), tets, v), 0.0);
  v.width = 0;
  EXPECT_THROW(estimateFragments(PointsView(mesh.xyz.data(), static_cast<Id>(mesh.xyz.size() / 3)), tets, v), Error);
}
