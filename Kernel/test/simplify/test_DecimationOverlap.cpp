// Edge-collapse decimation (thesis 5.4.2): a boundary collapse must not make
// the mesh overlap itself. Brute force over every level of a history on
// non-convex shapes with narrow slots (where a moved boundary fan can sweep
// across the slot): no two boundary faces meet other than along their shared
// vertices / edge (CGAL exact predicates, all pairs), no tet is inverted, and
// the accuracy measured by measureAccuracy is the recorded one.
#include "tetviz/simplify/Decimation.h"

#include "tetviz/simplify/Accuracy.h"

#include "../../src/simplify/DecimationMesh.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/GridSplit.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

using namespace tetviz;

namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Tets = std::vector<std::array<Id, 4>>;

/// A grid block whose x columns have the given widths, split in tets; the
/// cells where `keep` says false are left out.
TetMesh makeBlock(const std::vector<double>& widths, Id ny, Id nz, double sy, double sz,
  const std::function<double(double, double, double)>& f, const std::function<bool(Id, Id, Id)>& keep)
{
  std::vector<double> xs{ 0.0 };
  for (double w : widths)
    xs.push_back(xs.back() + w);
  const std::array<Id, 3> n{ { static_cast<Id>(xs.size()), ny, nz } };
  TetMesh m;
  for (Id k = 0; k < n[2]; ++k)
    for (Id j = 0; j < n[1]; ++j)
      for (Id i = 0; i < n[0]; ++i)
      {
        const double x = xs[i], y = sy * j / (ny - 1), z = sz * k / (nz - 1);
        m.addPoint(x, y, z);
        m.scalars.push_back(f(x, y, z));
      }
  std::vector<unsigned char> mask;
  for (Id k = 0; k + 1 < n[2]; ++k)
    for (Id j = 0; j + 1 < n[1]; ++j)
      for (Id i = 0; i + 1 < n[0]; ++i)
        mask.push_back(keep(i, j, k) ? 1 : 0);
  m.tets = splitStructuredGrid(n, HexSplit::Six, mask);
  return m;
}

/// Whether triangles a, b (point ids) meet other than along what they share
/// (written apart from the decimation's own test): no shared vertex, any
/// contact; one shared vertex, an edge of one away from it touching the
/// other; a shared edge, coplanar with the third vertices on the same side.
bool meet(const MeshView& m, const Id* a, const Id* b)
{
  auto P = [&](Id i) {
    const Vec3 p = m.point(i);
    return K::Point_3(p[0], p[1], p[2]);
  };
  std::vector<Id> shared;
  for (int i = 0; i < 3; ++i)
    if (std::find(b, b + 3, a[i]) != b + 3)
      shared.push_back(a[i]);
  const K::Triangle_3 ta(P(a[0]), P(a[1]), P(a[2])), tb(P(b[0]), P(b[1]), P(b[2]));
  if (shared.empty())
    return CGAL::do_intersect(ta, tb);
  auto others = [&](const Id* t, std::vector<Id>& out) {
    out.clear();
    for (int i = 0; i < 3; ++i)
      if (std::find(shared.begin(), shared.end(), t[i]) == shared.end())
        out.push_back(t[i]);
  };
  std::vector<Id> oa, ob;
  others(a, oa), others(b, ob);
  if (shared.size() == 1)
    return CGAL::do_intersect(K::Segment_3(P(oa[0]), P(oa[1])), tb) ||
      CGAL::do_intersect(K::Segment_3(P(ob[0]), P(ob[1])), ta);
  if (shared.size() == 2)
  {
    const K::Point_3 p = P(shared[0]), q = P(shared[1]), r = P(oa[0]), s = P(ob[0]);
    return CGAL::orientation(p, q, r, s) == CGAL::COPLANAR && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
  }
  return true;
}

/// The number of pairs of boundary faces of `tets` that meet improperly (all
/// pairs whose boxes overlap).
Id overlappingFacePairs(const MeshView& points, const Tets& tets)
{
  const TetsView tv(reinterpret_cast<const Id*>(tets.data()), static_cast<Id>(tets.size()));
  const FaceAdjacency adj = buildFaceAdjacency(tv, points.numberOfPoints());
  std::vector<std::array<Id, 3>> faces;
  std::vector<std::array<double, 6>> boxes;
  for (const FaceRef& f : boundaryFaces(adj))
  {
    const auto& t = tets[f.tet];
    faces.push_back({ { t[kTetFace[f.face][0]], t[kTetFace[f.face][1]], t[kTetFace[f.face][2]] } });
    std::array<double, 6> b{ { 1e300, 1e300, 1e300, -1e300, -1e300, -1e300 } };
    for (Id v : faces.back())
      for (int c = 0; c < 3; ++c)
        b[c] = std::min(b[c], points.point(v)[c]), b[3 + c] = std::max(b[3 + c], points.point(v)[c]);
    boxes.push_back(b);
  }
  Id bad = 0;
  for (size_t i = 0; i < faces.size(); ++i)
    for (size_t j = i + 1; j < faces.size(); ++j)
    {
      bool apart = false;
      for (int c = 0; c < 3; ++c)
        apart = apart || boxes[i][3 + c] < boxes[j][c] || boxes[j][3 + c] < boxes[i][c];
      if (!apart && meet(points, faces[i].data(), faces[j].data()))
        ++bad;
    }
  return bad;
}

void expectNeverOverlaps(const TetMesh& g, const SimplifiedMesh& s, bool measure)
{
  const MeshView gv = g.view();
  const Id n = static_cast<Id>(s.history.steps.size());
  ASSERT_GT(n, 100);
  for (Id k = 0; k <= n; ++k)
  {
    const Tets mesh = historyMesh(s.history, k);
    for (const auto& t : mesh)
      ASSERT_GT(orientationExact(gv.point(t[0]), gv.point(t[1]), gv.point(t[2]), gv.point(t[3])), 0) << "step " << k;
    ASSERT_EQ(overlappingFacePairs(gv, mesh), 0) << "step " << k << " of " << n;
    if (k > 0 && measure)
    {
      const AccuracyReport a = measureAccuracy(gv.points, gv.scalars, mesh);
      ASSERT_LE(a.maxError, s.history.steps[k - 1].errorAfter + 1e-12)
        << "step " << k << " of " << n << ", datum " << a.worstErrorDatum;
      ASSERT_LE(a.maxWarping, s.history.steps[k - 1].warpingAfter + 1e-12) << "step " << k << " of " << n;
    }
  }
}

TetMesh comb(double slot)
{
  std::vector<double> widths;
  for (int i = 0; i < 13; ++i) // prongs at both ends: every point is used
    widths.push_back(i % 3 == 2 ? slot : 0.1);
  const auto wavy = [](double x, double y, double z) { return std::sin(9.0 * x) + 0.4 * std::cos(7.0 * y) + z; };
  return makeBlock(widths, 7, 3, 0.6, 0.15, wavy, [](Id i, Id j, Id) { return j < 2 || i % 3 != 2; });
}

SimplifiedMesh farHistory(const TetMesh& g)
{
  SimplifyOptions o;
  o.maxError = o.maxWarping = 0.0;
  o.recordHistory = true;
  o.historyError = 0.5;
  o.historyWarping = 0.2;
  return decimateEdgeCollapse(g.view(), o);
}
} // namespace

// Combs whose prongs are separated by slots much narrower than the prongs,
// decimated far (large history bounds): the boundary fans around the slots'
// vertices would sweep across the slots (without the fold test, both
// histories overlap themselves, at steps 129 and 178).
TEST(DecimationOverlap, BoundaryNeverFoldsOverItselfAcrossNarrowSlots)
{
  for (double slot : { 0.02, 0.005 })
  {
    SCOPED_TRACE(slot);
    const TetMesh g = comb(slot);
    expectNeverOverlaps(g, farHistory(g), slot < 0.01);
  }
}

// The 0.02 comb, every level measured. It used to fail twice: level 263 of
// 283 measured an outside datum midway between two slot walls at 18.0% where
// 16.5% was recorded (its squared distances to the two faces, 0.0014754098360655714
// and ...731, equal but for rounding: the kernel kept the closer one by an ulp,
// the measure the other; now such ties keep the larger error), and level 264
// had a tet positive only by rounding (three vertices collinear up to the
// rounding of 0.44, 0.54, 0.64), whose barycentric coordinates are noise (a
// vertex of it measured at 41.7%; such collapses are now refused).
TEST(DecimationOverlap, RecordedErrorOnTheWiderSlotComb)
{
  const TetMesh g = comb(0.02);
  expectNeverOverlaps(g, farHistory(g), true);
}

// The closest-face ties of the outside data: distances equal but for
// rounding keep the larger error whatever the order (the 0.02 comb's datum
// 273 at level 263 of its former history); a face closer by more than the
// noise replaces them; exact search bounds cover the ties.
TEST(DecimationOverlap, ClosestFaceTiesKeepTheLargerError)
{
  const double a = 0.0014754098360655714, b = 0.0014754098360655731;
  for (bool swap : { false, true })
  {
    decimation::Nearest n;
    n.slack = 1e-14;
    n.offer(swap ? b : a, swap ? 0.180437 : 0.0451375, 1);
    n.offer(swap ? a : b, swap ? 0.0451375 : 0.180437, 2);
    EXPECT_EQ(n.error, 0.180437) << swap;
    EXPECT_EQ(n.ref, swap ? 1 : 2);
    EXPECT_EQ(n.dist2, a);
    EXPECT_GE(n.reach2(), b);
    n.offer(0.0020000000000000035, 0.9, 3); // the next face, farther
    EXPECT_EQ(n.error, 0.180437);
    n.offer(0.99 * a, 0.01, 4); // a face clearly closer
    EXPECT_EQ(n.error, 0.01);
    EXPECT_EQ(n.ref, 4);
  }
}
