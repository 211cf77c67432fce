// Edge-collapse decimation (thesis 5.4): on generated grids (a box, an
// L-shaped block, a block with a hole through it) the result is valid and
// keeps the topology of the boundary, and its accuracy measured by brute force
// (every original datum located by exact orientation over all tets and
// interpolated; data outside projected on the closest boundary face) is within
// the bounds; the history replays to every step; a history run extracted at
// the requested accuracy equals a plain run; a linear field goes down to a
// handful of vertices; bad input throws; the remembered refusals never change
// the collapses.
#include "tetviz/simplify/Decimation.h"

#include "tetviz/simplify/Accuracy.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/mesh/Validation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <vector>

using namespace tetviz;

namespace
{
using Tets = std::vector<std::array<Id, 4>>;
using Field = std::function<double(double, double, double)>;

/// A grid of n[0] x n[1] x n[2] points on [0,1]^3 (scaled by `size`), split
/// in tets; cells where `keep` says false are left out.
TetMesh makeGrid(std::array<Id, 3> n, const Field& f, HexSplit split = HexSplit::Six,
  const std::function<bool(Id, Id, Id)>& keep = nullptr, std::array<double, 3> size = { { 1, 1, 1 } })
{
  TetMesh m;
  for (Id k = 0; k < n[2]; ++k)
    for (Id j = 0; j < n[1]; ++j)
      for (Id i = 0; i < n[0]; ++i)
      {
        const double x = size[0] * i / (n[0] - 1), y = size[1] * j / (n[1] - 1), z = size[2] * k / (n[2] - 1);
        m.addPoint(x, y, z);
        m.scalars.push_back(f(x, y, z));
      }
  std::vector<unsigned char> mask;
  if (keep)
  {
    for (Id k = 0; k + 1 < n[2]; ++k)
      for (Id j = 0; j + 1 < n[1]; ++j)
        for (Id i = 0; i + 1 < n[0]; ++i)
          mask.push_back(keep(i, j, k) ? 1 : 0);
  }
  m.tets = splitStructuredGrid(n, split, mask);
  return m;
}

double smoothField(double x, double y, double z)
{
  return std::sin(3.0 * x) * std::cos(2.0 * y) + 0.5 * z * z + 0.3 * x * y;
}

MeshView viewOf(const TetMesh& m, const Tets& tets)
{
  MeshView v = m.view();
  v.tets = TetsView(reinterpret_cast<const Id*>(tets.data()), static_cast<Id>(tets.size()));
  return v;
}

struct Measured
{
  double error = 0.0;
  double warping = 0.0;
  Id outside = 0;
};

/// Brute force: every point used by the input located in `tets` by exact
/// orientation over all tets; outside, projected on the closest boundary face.
Measured bruteForce(const TetMesh& input, const Tets& tets)
{
  const MeshView in = input.view();
  std::vector<char> used(static_cast<size_t>(in.numberOfPoints()), 0);
  for (Id t = 0; t < in.numberOfTets(); ++t)
    for (int k = 0; k < 4; ++k)
      used[in.tets[t][k]] = 1;
  double fmin = 1e300, fmax = -1e300;
  Vec3 lo{ { 1e300, 1e300, 1e300 } }, hi{ { -1e300, -1e300, -1e300 } };
  for (Id i = 0; i < in.numberOfPoints(); ++i)
  {
    if (!used[i])
      continue;
    fmin = std::min(fmin, input.scalars[i]), fmax = std::max(fmax, input.scalars[i]);
    for (int c = 0; c < 3; ++c)
      lo[c] = std::min(lo[c], in.point(i)[c]), hi[c] = std::max(hi[c], in.point(i)[c]);
  }
  const double range = fmax > fmin ? fmax - fmin : 1.0, diag = norm(sub(hi, lo));
  const MeshView out = viewOf(input, tets);
  const FaceAdjacency adj = buildFaceAdjacency(out.tets, out.numberOfPoints());
  const std::vector<FaceRef> faces = boundaryFaces(adj);
  Measured r;
  for (Id p = 0; p < in.numberOfPoints(); ++p)
  {
    if (!used[p])
      continue;
    const Vec3 q = in.point(p);
    bool found = false;
    for (Id t = 0; t < out.numberOfTets() && !found; ++t)
    {
      const auto c = out.corners(t);
      if (orientationExact(q, c[1], c[2], c[3]) >= 0 && orientationExact(c[0], q, c[2], c[3]) >= 0 &&
        orientationExact(c[0], c[1], q, c[3]) >= 0 && orientationExact(c[0], c[1], c[2], q) >= 0)
      {
        double l[4];
        barycentricCoordinates(c[0], c[1], c[2], c[3], q, l);
        double value = 0.0;
        for (int k = 0; k < 4; ++k)
          value += l[k] * input.scalars[out.tets[t][k]];
        r.error = std::max(r.error, std::fabs(value - input.scalars[p]) / range);
        found = true;
      }
    }
    if (found)
      continue;
    ++r.outside;
    double best = 1e300, bestValue = 0.0;
    for (const FaceRef& f : faces)
    {
      // Closest point by sampling-free minimisation: the plane projection when
      // inside the triangle, otherwise the closest point of the three edges.
      const Id* t = out.tets[f.tet];
      const Id a = t[kTetFace[f.face][0]], b = t[kTetFace[f.face][1]], c = t[kTetFace[f.face][2]];
      const Vec3 A = in.point(a), B = in.point(b), C = in.point(c);
      const Vec3 n = cross(sub(B, A), sub(C, A));
      const double nn = dot(n, n);
      const Vec3 x = sub(q, scale(n, dot(sub(q, A), n) / nn));
      const double wa = dot(cross(sub(B, x), sub(C, x)), n) / nn, wb = dot(cross(sub(C, x), sub(A, x)), n) / nn;
      const double wc = 1.0 - wa - wb;
      auto consider = [&](const Vec3& y, double value) {
        const double d = norm(sub(q, y));
        if (d < best)
          best = d, bestValue = value;
      };
      if (wa >= 0 && wb >= 0 && wc >= 0)
      {
        consider(x, wa * input.scalars[a] + wb * input.scalars[b] + wc * input.scalars[c]);
        continue;
      }
      const Id e[3][2] = { { a, b }, { b, c }, { c, a } };
      for (const auto& s : e)
      {
        const Vec3 P0 = in.point(s[0]), P1 = in.point(s[1]);
        const Vec3 d = sub(P1, P0);
        const double u = std::min(1.0, std::max(0.0, dot(sub(q, P0), d) / dot(d, d)));
        consider(add(P0, scale(d, u)), (1 - u) * input.scalars[s[0]] + u * input.scalars[s[1]]);
      }
    }
    r.warping = std::max(r.warping, best / diag);
    r.error = std::max(r.error, std::fabs(bestValue - input.scalars[p]) / range);
  }
  return r;
}

/// Valid (no bad ids, repeated vertex, zero volume, inversion, non-manifold
/// face), and the boundary is a closed 2-manifold with the same Euler
/// characteristic as the input's (the topology is kept).
int boundaryEuler(const MeshView& mesh)
{
  const FaceAdjacency adj = buildFaceAdjacency(mesh.tets, mesh.numberOfPoints());
  std::map<std::pair<Id, Id>, int> edges;
  std::set<Id> verts;
  Id faces = 0;
  for (const FaceRef& f : boundaryFaces(adj))
  {
    const Id* t = mesh.tets[f.tet];
    Id v[3] = { t[kTetFace[f.face][0]], t[kTetFace[f.face][1]], t[kTetFace[f.face][2]] };
    ++faces;
    for (int k = 0; k < 3; ++k)
    {
      verts.insert(v[k]);
      const Id a = v[k], b = v[(k + 1) % 3];
      ++edges[{ std::min(a, b), std::max(a, b) }];
    }
  }
  for (const auto& e : edges)
    EXPECT_EQ(e.second, 2) << "boundary edge " << e.first.first << "-" << e.first.second;
  return static_cast<int>(verts.size()) - static_cast<int>(edges.size()) + static_cast<int>(faces);
}

void expectValid(const TetMesh& input, const Tets& tets)
{
  const MeshView v = viewOf(input, tets);
  ValidationOptions o;
  o.checkDuplicatePoints = false;
  const ValidationReport r = validate(v, o);
  EXPECT_TRUE(r.badIndexTets.empty());
  EXPECT_TRUE(r.repeatedVertexTets.empty());
  EXPECT_TRUE(r.zeroVolumeTets.empty());
  EXPECT_TRUE(r.invertedTets.empty());
  EXPECT_TRUE(r.nonManifoldFaces.empty());
  EXPECT_EQ(boundaryEuler(v), boundaryEuler(input.view()));
}

Tets sorted(Tets t)
{
  std::sort(t.begin(), t.end());
  return t;
}

SimplifyOptions bounds(double e, double d, bool history = true)
{
  SimplifyOptions o;
  o.maxError = e;
  o.maxWarping = d;
  o.recordHistory = history;
  return o;
}

void expectAccurate(const TetMesh& input, const SimplifiedMesh& s, double e, double d)
{
  expectValid(input, s.tets);
  const Measured m = bruteForce(input, s.tets);
  // 1e-12: the rounding of one interpolation (a datum on a face shared by two
  // tets is interpolated in either).
  EXPECT_LE(m.error, e + 1e-12);
  EXPECT_LE(m.warping, d + 1e-12);
  EXPECT_LE(m.error, s.maxError + 1e-12);
  EXPECT_LE(m.warping, s.maxWarping + 1e-12);
  EXPECT_LE(s.maxError, e);
  EXPECT_LE(s.maxWarping, d);
}

} // namespace

TEST(Decimation, LinearFieldGoesToAFewVertices)
{
  const TetMesh g = makeGrid({ { 7, 6, 5 } }, [](double x, double y, double z) { return 1 + 2 * x - y + 0.5 * z; });
  const SimplifiedMesh s = decimateEdgeCollapse(g.view(), bounds(1e-9, 1e-9));
  expectAccurate(g, s, 1e-9, 1e-9);
  EXPECT_LE(s.vertices.size(), 30u) << s.tets.size() << " tets";
  EXPECT_GE(s.vertices.size(), 8u); // the box's corners stay
  EXPECT_LE(s.maxError, 1e-9);
  // The box is kept: volume 1.
  EXPECT_NEAR(totalVolume(viewOf(g, s.tets)), 1.0, 1e-12);
}

TEST(Decimation, SmoothFieldOnABoxIsWithinTheBounds)
{
  const TetMesh g = makeGrid({ { 9, 8, 7 } }, smoothField, HexSplit::Five);
  for (double eps : { 0.01, 0.05 })
  {
    const SimplifiedMesh s = decimateEdgeCollapse(g.view(), bounds(eps, 0.0));
    expectAccurate(g, s, eps, 0.0);
    EXPECT_LT(s.vertices.size(), 9u * 8u * 7u);
    EXPECT_EQ(bruteForce(g, s.tets).outside, 0); // no warping allowed: the box is kept
  }
}

TEST(Decimation, NonConvexLShapeWithWarping)
{
  const TetMesh g = makeGrid({ { 9, 9, 5 } }, smoothField, HexSplit::Six,
    [](Id i, Id j, Id) { return i < 4 || j < 4; });
  const SimplifiedMesh s = decimateEdgeCollapse(g.view(), bounds(0.03, 0.02));
  expectAccurate(g, s, 0.03, 0.02);
  EXPECT_LT(s.vertices.size(), 200u);
}

TEST(Decimation, BlockWithAHoleKeepsItsGenus)
{
  // A 6x6x3-cell block with a 2x2 hole through it: genus 1 (boundary Euler 0).
  const TetMesh g = makeGrid({ { 7, 7, 4 } }, smoothField, HexSplit::Six,
    [](Id i, Id j, Id) { return !(i >= 2 && i < 4 && j >= 2 && j < 4); }, { { 1.0, 1.0, 0.6 } });
  EXPECT_EQ(boundaryEuler(g.view()), 0);
  const SimplifiedMesh s = decimateEdgeCollapse(g.view(), bounds(0.1, 0.05));
  expectAccurate(g, s, 0.1, 0.05);
}

TEST(Decimation, HistoryReplaysToEveryStep)
{
  const TetMesh g = makeGrid({ { 7, 7, 4 } }, smoothField, HexSplit::Six,
    [](Id i, Id j, Id) { return i < 3 || j < 3; });
  SimplifyOptions o = bounds(0.02, 0.01);
  o.historyError = 0.08;
  o.historyWarping = 0.04;
  const SimplifiedMesh s = decimateEdgeCollapse(g.view(), o);
  const History& h = s.history;
  ASSERT_FALSE(h.steps.empty());
  EXPECT_FALSE(h.refinement);
  EXPECT_EQ(sorted(historyMesh(h, 0)), sorted(Tets(h.tets.begin(), h.tets.begin() + g.numberOfTets())));
  const Id n = static_cast<Id>(h.steps.size());
  std::set<Id> removedVertices;
  for (Id k = 0; k <= n; k += std::max<Id>(1, n / 12))
  {
    const Tets mesh = historyMesh(h, k);
    expectValid(g, mesh);
    // The vertices are the input's minus those removed by the first k steps.
    std::set<Id> verts;
    for (const auto& t : mesh)
      verts.insert(t.begin(), t.end());
    std::set<Id> expected;
    for (Id i = 0; i < g.numberOfPoints(); ++i)
      expected.insert(i);
    for (Id j = 0; j < k; ++j)
      expected.erase(h.steps[j].vertex);
    for (Id i = 0; i < g.numberOfPoints(); ++i) // points of no tet (the cut-out corner)
    {
      bool used = false;
      for (Id t = 0; t < g.numberOfTets() && !used; ++t)
        used = std::find(g.tets.begin() + 4 * t, g.tets.begin() + 4 * t + 4, i) != g.tets.begin() + 4 * t + 4;
      if (!used)
        expected.erase(i);
    }
    EXPECT_EQ(verts, expected) << "step " << k;
    if (k > 0)
    {
      // The recorded accuracy is the measured one.
      const Measured m = bruteForce(g, mesh);
      EXPECT_LE(m.error, h.steps[k - 1].errorAfter + 1e-12) << "step " << k;
      EXPECT_LE(m.warping, h.steps[k - 1].warpingAfter + 1e-12) << "step " << k;
      EXPECT_LE(h.steps[k - 1].errorAfter, o.historyError);
      EXPECT_LE(h.steps[k - 1].warpingAfter, o.historyWarping);
    }
  }
  // Each step: a collapse of its vertex onto another, created tets are the
  // removed ones without the collapsed edge, with v moved.
  for (const HistoryStep& st : h.steps)
  {
    std::multiset<std::array<Id, 4>> moved, created;
    for (Id t : st.removed)
    {
      auto q = h.tets[t];
      if (std::find(q.begin(), q.end(), st.onto) != q.end())
        continue;
      std::replace(q.begin(), q.end(), st.vertex, st.onto);
      std::sort(q.begin(), q.end());
      moved.insert(q);
    }
    for (Id t : st.created)
    {
      auto q = h.tets[t];
      std::sort(q.begin(), q.end());
      created.insert(q);
    }
    EXPECT_EQ(moved, created);
  }
}

TEST(Decimation, HistoryRunExtractedAtTheRequestedAccuracyEqualsAPlainRun)
{
  const TetMesh g = makeGrid({ { 8, 8, 5 } }, smoothField, HexSplit::Six,
    [](Id i, Id j, Id) { return i < 4 || j < 3; });
  for (auto eps : { 0.0, 0.01, 0.03 })
  {
    const SimplifiedMesh plain = decimateEdgeCollapse(g.view(), bounds(eps, eps / 2));
    SimplifyOptions o = bounds(eps, eps / 2);
    o.historyError = 0.1;
    o.historyWarping = 0.05;
    const SimplifiedMesh deep = decimateEdgeCollapse(g.view(), o);
    EXPECT_GT(deep.history.steps.size(), plain.history.steps.size());
    const Id k = historyStepsFor(deep.history, eps, eps / 2);
    EXPECT_EQ(k, static_cast<Id>(plain.history.steps.size())) << eps;
    EXPECT_EQ(sorted(historyMesh(deep.history, k)), sorted(plain.tets)) << eps;
    EXPECT_EQ(sorted(deep.tets), sorted(plain.tets)) << eps;
    EXPECT_EQ(deep.maxError, plain.maxError);
    // The coarsest level of the history run is within the history accuracy.
    const Tets coarse = historyMesh(deep.history, static_cast<Id>(deep.history.steps.size()));
    expectValid(g, coarse);
    const Measured m = bruteForce(g, coarse);
    EXPECT_LE(m.error, 0.1 + 1e-12);
    EXPECT_LE(m.warping, 0.05 + 1e-12);
    EXPECT_LT(coarse.size(), plain.tets.size());
  }
}

TEST(Decimation, LeftHandedInputIsReoriented)
{
  TetMesh g = makeGrid({ { 5, 5, 5 } }, smoothField);
  for (Id t = 0; t < g.numberOfTets(); ++t)
    std::swap(g.tets[4 * t + 1], g.tets[4 * t + 2]);
  const SimplifiedMesh s = decimateEdgeCollapse(g.view(), bounds(0.05, 0.0));
  expectAccurate(g, s, 0.05, 0.0);
}

TEST(Decimation, BadInputThrows)
{
  const TetMesh g = makeGrid({ { 4, 4, 4 } }, smoothField);
  auto expectThrow = [](const MeshView& v, const SimplifyOptions& o, const char* what) {
    try
    {
      decimateEdgeCollapse(v, o);
      ADD_FAILURE() << "no error for " << what;
    }
    catch (const Error& e)
    {
      EXPECT_GT(std::string(e.what()).size(), 10u) << what;
    }
  };
  MeshView v = g.view();
  v.scalars = ScalarView();
  expectThrow(v, bounds(0.01, 0.01), "no scalars");
  expectThrow(g.view(), bounds(-0.01, 0.01), "negative error");
  expectThrow(g.view(), bounds(0.01, std::nan("")), "NaN warping");
  {
    TetMesh b = g;
    b.scalars[5] = std::nan("");
    expectThrow(b.view(), bounds(0.01, 0.01), "NaN scalar");
  }
  {
    TetMesh b = g;
    std::swap(b.tets[0], b.tets[1]);
    expectThrow(b.view(), bounds(0.01, 0.01), "one inverted tet");
  }
  {
    TetMesh b = g;
    b.tets[3] = b.numberOfPoints() + 3;
    expectThrow(b.view(), bounds(0.01, 0.01), "id out of range");
  }
  {
    TetMesh b = g;
    b.tets[3] = b.tets[0];
    expectThrow(b.view(), bounds(0.01, 0.01), "repeated vertex");
  }
  {
    TetMesh b = g; // a flat tet added over three collinear grid points and a fourth
    b.addTet(0, 1, 2, 3);
    expectThrow(b.view(), bounds(0.01, 0.01), "zero volume");
  }
  {
    TetMesh b = g;
    b.tets.clear();
    expectThrow(b.view(), bounds(0.01, 0.01), "no tets");
  }
}

TEST(Decimation, AbortStops)
{
  const TetMesh g = makeGrid({ { 9, 9, 9 } }, smoothField);
  Monitor m;
  int calls = 0;
  m.abort = [&calls] { return ++calls > 2; };
  EXPECT_THROW(decimateEdgeCollapse(g.view(), bounds(0.05, 0.05), m), Aborted);
}

namespace
{
bool readBigEndian(std::ifstream& in, void* out, size_t words)
{
  std::vector<unsigned char> b(4 * words);
  if (!in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size())))
    return false;
  for (size_t i = 0; i < words; ++i)
    std::reverse(b.begin() + 4 * i, b.begin() + 4 * i + 4);
  std::copy(b.begin(), b.end(), static_cast<unsigned char*>(out));
  return true;
}
} // namespace

namespace
{
/// Every `every`-th level of a history measured by measureAccuracy (exact
/// location; outside data at their projection on the closest face of the
/// whole boundary): never above what the history recorded.
void expectHistoryMeasured(const TetMesh& g, const SimplifiedMesh& s, Id every)
{
  const Id n = static_cast<Id>(s.history.steps.size());
  ASSERT_GT(n, 0);
  // The data: the points the input's tets use.
  std::vector<Id> index(static_cast<size_t>(g.numberOfPoints()), -1);
  for (Id v : g.tets)
    index[v] = 0;
  TetMesh data;
  for (Id i = 0; i < g.numberOfPoints(); ++i)
    if (index[i] == 0)
    {
      index[i] = data.numberOfPoints();
      const Vec3 p = g.view().point(i);
      data.addPoint(p[0], p[1], p[2]);
      data.scalars.push_back(g.scalars[i]);
    }
  const MeshView gv = data.view();
  for (Id k = 1; k <= n; k += every)
  {
    Tets mesh = historyMesh(s.history, k);
    for (auto& t : mesh)
      for (Id& v : t)
        v = index[v];
    const AccuracyReport a = measureAccuracy(gv.points, gv.scalars, mesh);
    const HistoryStep& st = s.history.steps[k - 1];
    ASSERT_LE(a.maxError, st.errorAfter + 1e-12) << "step " << k << " of " << n << ", datum " << a.worstErrorDatum;
    ASSERT_LE(a.maxWarping, st.warpingAfter + 1e-12) << "step " << k << " of " << n;
  }
}
} // namespace

// Outside data must be projected on the closest face of the whole current
// boundary, not only on the faces around the collapse: a comb (prongs with
// narrow slots, an oscillating field) decimated far, where the boundary moves
// across the slots.
TEST(Decimation, RecordedErrorIsTheMeasuredOneAtEveryStepOfANonConvexHistory)
{
  const Field wavy = [](double x, double y, double z) { return std::sin(9.0 * x) + 0.4 * std::cos(7.0 * y) + z; };
  const TetMesh comb = makeGrid({ { 13, 7, 3 } }, wavy, HexSplit::Six,
    [](Id i, Id j, Id) { return j < 2 || i % 3 != 2; }, { { 1.0, 0.6, 0.15 } });
  SimplifyOptions o = bounds(0.0, 0.0);
  o.historyError = 0.3;
  o.historyWarping = 0.1;
  const SimplifiedMesh s = decimateEdgeCollapse(comb.view(), o);
  expectHistoryMeasured(comb, s, 1);
  const TetMesh l = makeGrid({ { 9, 9, 4 } }, wavy, HexSplit::Five, [](Id i, Id j, Id) { return i < 3 || j < 3; });
  expectHistoryMeasured(l, decimateEdgeCollapse(l.view(), o), 1);
}

// A half cylinder whose axis is a grid line of coincident points (as Blunt
// Fin's): the merge drops the flattened tets, every datum (merged ones too)
// is measured, and without it the input is refused.
TEST(Decimation, CoincidentPointsAreMergedAndStillMeasured)
{
  const std::array<Id, 3> n{ { 5, 9, 4 } }; // radius, angle, height
  TetMesh g;
  for (Id k = 0; k < n[2]; ++k)
    for (Id j = 0; j < n[1]; ++j)
      for (Id i = 0; i < n[0]; ++i)
      {
        const double r = 0.25 * i, a = 3.14159265358979 * j / (n[1] - 1), z = 0.3 * k;
        const double x = r * std::cos(a), y = r * std::sin(a);
        g.addPoint(x, y, z);
        // The merged points differ from their vertex by up to 0.2% of the range.
        g.scalars.push_back(smoothField(x, y, z) + (i == 0 ? 0.0005 * j : 0.0));
      }
  g.tets = splitStructuredGrid(n, HexSplit::Six);
  SimplifyOptions plain = bounds(0.02, 0.01);
  EXPECT_THROW(decimateEdgeCollapse(g.view(), plain), Error);
  DecimationOptions o;
  static_cast<SimplifyOptions&>(o) = plain;
  o.mergeCoincidentPoints = true;
  o.historyError = 0.1;
  o.historyWarping = 0.05;
  DecimationInputReport rep;
  const SimplifiedMesh s = decimateEdgeCollapse(g.view(), o, &rep);
  EXPECT_EQ(rep.mergedPoints, (n[1] - 1) * n[2]);
  EXPECT_GT(rep.droppedTets, 0);
  const MeshView gv = g.view();
  const AccuracyReport a = measureAccuracy(gv.points, gv.scalars, s.tets);
  EXPECT_LE(a.maxError, 0.02 + 1e-12);
  EXPECT_LE(a.maxError, s.maxError + 1e-12);
  EXPECT_GT(s.maxError, 0.0); // the merged data differ from their vertex
  EXPECT_LE(a.maxWarping, s.maxWarping + 1e-12);
  expectHistoryMeasured(g, s, 1);
  // The level 0 already holds the merged data's error.
  const AccuracyReport a0 = measureAccuracy(gv.points, gv.scalars, historyMesh(s.history, 0));
  EXPECT_GT(a0.maxError, 0.0);
  // A flat tet over four distinct positions stays an error.
  TetMesh b = makeGrid({ { 4, 4, 4 } }, smoothField);
  b.addTet(0, 1, 2, 3);
  EXPECT_THROW(decimateEdgeCollapse(b.view(), o, nullptr), Error);
}

// Blunt Fin (density), 6 tets per hexahedron, coincident points merged (the
// tets they flatten dropped), every Table 5.1 accuracy from one history, each
// level measured by measureAccuracy over every original datum. Run with
//   TETVIZ_DATA=/work/shared/data tetviz_kernel_tests
//     --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_BluntFinTable*'
TEST(Decimation, DISABLED_BluntFinTable)
{
  const char* dir = std::getenv("TETVIZ_DATA");
  const std::string root = dir ? dir : "../shared/data";
  std::ifstream xyz(root + "/bluntfinxyz.bin", std::ios::binary), q(root + "/bluntfinq.bin", std::ios::binary);
  ASSERT_TRUE(xyz && q) << root;
  std::int32_t dims[3], qdims[3];
  float params[4];
  ASSERT_TRUE(readBigEndian(xyz, dims, 3) && readBigEndian(q, qdims, 3) && readBigEndian(q, params, 4));
  const Id n = Id(dims[0]) * dims[1] * dims[2];
  std::vector<float> x(3 * n), density(n);
  ASSERT_TRUE(readBigEndian(xyz, x.data(), 3 * n) && readBigEndian(q, density.data(), n));
  TetMesh raw;
  for (Id i = 0; i < n; ++i)
  {
    raw.addPoint(x[i], x[n + i], x[2 * n + i]);
    raw.scalars.push_back(density[i]);
  }
  raw.tets = splitStructuredGrid({ { dims[0], dims[1], dims[2] } }, HexSplit::Six);
  const TetMesh& g = raw;
  DecimationOptions o;
  static_cast<SimplifyOptions&>(o) = bounds(0.0, 0.0);
  o.mergeCoincidentPoints = true;
  o.historyError = 0.04;
  o.historyWarping = 0.04;
  DecimationInputReport rr;
  Timer t;
  const SimplifiedMesh s = decimateEdgeCollapse(g.view(), o, &rr);
  std::printf("Blunt Fin: %lld points, %lld tets (%lld coincident points merged, %lld tets dropped)\n",
    static_cast<long long>(n), static_cast<long long>(g.numberOfTets()), static_cast<long long>(rr.mergedPoints),
    static_cast<long long>(rr.droppedTets));
  std::printf("one history 0%%..4%%: %.2f s, %zu steps, %zu tets ever, peak %.1f MB\n", t.seconds(),
    s.history.steps.size(), s.history.tets.size(), s.peakBytes / 1048576.0);
  for (double pct : { 4.0, 3.0, 2.0, 1.0, 0.5, 0.2, 0.1, 0.0 })
  {
    const Id k = historyStepsFor(s.history, pct / 100, pct / 100);
    const Tets mesh = historyMesh(s.history, k);
    std::set<Id> verts;
    for (const auto& tt : mesh)
      verts.insert(tt.begin(), tt.end());
    const double e = k > 0 ? s.history.steps[k - 1].errorAfter : 0.0;
    const double w = k > 0 ? s.history.steps[k - 1].warpingAfter : 0.0;
    // Measured independently by the accuracy checker (thesis 5.2).
    const MeshView gv = g.view();
    const AccuracyReport a = measureAccuracy(gv.points, gv.scalars, mesh);
    std::printf("  delta = eps = %.1f%%: %zu vertices, %zu tets (recorded error %.4f%%, warping %.4f%%; "
                "measured %.4f%%, %.4f%%, %lld outside; worst datum %lld)\n",
      pct, verts.size(), mesh.size(), 100 * e, 100 * w, 100 * a.maxError, 100 * a.maxWarping,
      static_cast<long long>(a.outside), static_cast<long long>(a.worstErrorDatum));
    EXPECT_LE(a.maxError, pct / 100 + 1e-9);
    EXPECT_LE(a.maxWarping, pct / 100 + 1e-9);
  }
}

// The remembered refusals (DecimationOptions::reuseRefusals) only skip
// attempts that a full evaluation would refuse too: with and without them
// every history run makes the same collapses in the same order, with the same
// errors, on a box, an L-shaped block and a block with a hole, and the
// remembered refusals answered attempts (the comparison is not vacuous).
TEST(Decimation, RememberedRefusalsNeverChangeTheCollapses)
{
  struct Case
  {
    TetMesh mesh;
    double e, d;
  };
  std::vector<Case> cases;
  cases.push_back({ makeGrid({ { 8, 7, 6 } }, smoothField, HexSplit::Five), 0.0, 0.0 });
  cases.push_back({ makeGrid({ { 9, 9, 5 } }, smoothField, HexSplit::Six, [](Id i, Id j, Id) { return i < 4 || j < 4; }),
    0.005, 0.005 });
  cases.push_back({ makeGrid({ { 7, 7, 4 } }, smoothField, HexSplit::Six,
                      [](Id i, Id j, Id) { return !(i >= 2 && i < 4 && j >= 2 && j < 4); }, { { 1.0, 1.0, 0.6 } }),
    0.0, 0.0 });
  for (const Case& c : cases)
  {
    long long answered[2] = { -1, -1 };
    SimplifiedMesh run[2];
    for (int reuse = 0; reuse < 2; ++reuse)
    {
      DecimationOptions o;
      o.maxError = c.e;
      o.maxWarping = c.d;
      o.historyError = 0.06;
      o.historyWarping = 0.04;
      o.reuseRefusals = reuse == 1;
      Monitor m;
      m.log = [&answered, reuse](LogLevel, const std::string& text) {
        const auto at = text.find(" more answered by the star cache");
        if (at != std::string::npos)
        {
          const auto open = text.rfind('(', at);
          answered[reuse] = std::atoll(text.c_str() + open + 1);
        }
      };
      run[reuse] = decimateEdgeCollapse(c.mesh.view(), o, nullptr, m);
    }
    EXPECT_EQ(answered[0], 0);
    EXPECT_GT(answered[1], 0);
    const auto& a = run[0].history.steps;
    const auto& b = run[1].history.steps;
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 10u);
    for (size_t k = 0; k < a.size(); ++k)
    {
      ASSERT_EQ(a[k].vertex, b[k].vertex) << "step " << k;
      ASSERT_EQ(a[k].onto, b[k].onto) << "step " << k;
      ASSERT_EQ(a[k].errorAfter, b[k].errorAfter) << "step " << k;
      ASSERT_EQ(a[k].warpingAfter, b[k].warpingAfter) << "step " << k;
    }
    EXPECT_EQ(run[0].tets, run[1].tets);
  }
}
