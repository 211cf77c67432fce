// Table-driven tetrahedron splitting (thesis 4.1, 4.2): the generated tables
// (every block's tets positive and exactly filling the block, checked against
// an independent half-space clipping; no overlap by sampled points; every
// ordering free of visibility violations), splitTetrahedron on random tets and
// values (volume, intervals, degenerate values), and orderSplit's visibility
// order of pieces and facets from random viewpoints.
#include "tetviz/split/TetSplit.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/contour/MarchingTetrahedra.h"
#include "tetviz/sort/VisibilitySort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

using namespace tetviz;

namespace
{

// ---------------------------------------------------------------- independent volume: clipping
using Polygon3 = std::vector<Vec3>;
using Polyhedron = std::vector<Polygon3>; // faces, counter-clockwise seen from outside

Polyhedron tetPolyhedron(const Vec3 p[4])
{
  const bool positive = signedVolume(p[0], p[1], p[2], p[3]) > 0;
  Polyhedron P;
  for (int f = 0; f < 4; ++f)
  {
    Polygon3 face{ p[kTetFace[f][0]], p[kTetFace[f][1]], p[kTetFace[f][2]] };
    if (!positive)
      std::swap(face[1], face[2]);
    P.push_back(face);
  }
  return P;
}

// Keeps the part with dot(n, x) <= c.
Polyhedron clip(const Polyhedron& P, const Vec3& n, double c)
{
  Polyhedron out;
  std::vector<Vec3> cut;
  bool above = false, below = false;
  for (const Polygon3& face : P)
    for (const Vec3& a : face)
    {
      above = above || dot(n, a) - c > 0;
      below = below || dot(n, a) - c < 0;
    }
  if (!above)
    return P; // nothing clipped (a face on the plane stays a face, no cap)
  if (!below)
    return {};
  for (const Polygon3& face : P)
  {
    Polygon3 q;
    for (std::size_t i = 0; i < face.size(); ++i)
    {
      const Vec3& a = face[i];
      const Vec3& b = face[(i + 1) % face.size()];
      const double da = dot(n, a) - c, db = dot(n, b) - c;
      if (da <= 0)
        q.push_back(a);
      if ((da < 0 && db > 0) || (da > 0 && db < 0))
      {
        const double t = da / (da - db);
        const Vec3 x = add(a, scale(sub(b, a), t));
        q.push_back(x);
        cut.push_back(x);
      }
      if (da == 0)
        cut.push_back(a);
    }
    if (q.size() >= 3)
      out.push_back(q);
  }
  if (cut.size() >= 3)
  {
    Vec3 o{ 0, 0, 0 };
    for (const Vec3& x : cut)
      o = add(o, x);
    o = scale(o, 1.0 / static_cast<double>(cut.size()));
    // a frame in the plane
    Vec3 u = sub(cut[0], o);
    for (const Vec3& x : cut)
      if (norm(sub(x, o)) > norm(u))
        u = sub(x, o);
    if (norm(u) > 0)
    {
      u = scale(u, 1.0 / norm(u));
      const Vec3 w = cross(n, u);
      std::sort(cut.begin(), cut.end(), [&](const Vec3& a, const Vec3& b) {
        return std::atan2(dot(sub(a, o), w), dot(sub(a, o), u)) < std::atan2(dot(sub(b, o), w), dot(sub(b, o), u));
      });
      out.push_back(cut); // counter-clockwise about n: outward for the kept side
    }
  }
  return out;
}

double volume(const Polyhedron& P)
{
  double v = 0;
  for (const Polygon3& f : P)
    for (std::size_t i = 1; i + 1 < f.size(); ++i)
      v += dot(f[0], cross(f[i], f[i + 1])) / 6.0;
  return v;
}

// The linear field of a tet: f(x) = dot(g, x) + f0.
struct Field
{
  Vec3 g;
  double f0;
};
Field fieldOf(const Vec3 p[4], const double s[4])
{
  Field f;
  const std::array<Vec3, 4> P{ p[0], p[1], p[2], p[3] };
  const std::array<double, 4> S{ s[0], s[1], s[2], s[3] };
  tetGradient(P, S, f.g);
  f.f0 = s[0] - dot(f.g, p[0]);
  return f;
}

// Volume of the part of the tet with lo <= f <= hi (NaN bound: unbounded).
double slabVolume(const Vec3 p[4], const double s[4], double lo, double hi)
{
  const Field F = fieldOf(p, s);
  Polyhedron P = tetPolyhedron(p);
  if (!std::isnan(hi))
    P = clip(P, F.g, hi - F.f0);
  if (!std::isnan(lo))
    P = clip(P, scale(F.g, -1.0), F.f0 - lo);
  return volume(P);
}

// ---------------------------------------------------------------- random input
struct Random
{
  std::mt19937_64 gen;
  explicit Random(std::uint64_t seed)
    : gen(seed)
  {
  }
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(this->gen); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(this->gen); }
  Vec3 point(double r = 1.0) { return { uniform(-r, r), uniform(-r, r), uniform(-r, r) }; }
  // a tet of reasonable shape, positive (or negative when asked)
  void tet(Vec3 p[4], bool positive = true)
  {
    for (;;)
    {
      for (int i = 0; i < 4; ++i)
        p[i] = this->point();
      const double v = signedVolume(p[0], p[1], p[2], p[3]);
      if (std::fabs(v) < 0.02)
        continue;
      if ((v > 0) != positive)
        std::swap(p[2], p[3]);
      return;
    }
  }
};

int localEdgeIndex(int a, int b)
{
  for (int k = 0; k < 6; ++k)
    if ((kTetEdge[k][0] == a && kTetEdge[k][1] == b) || (kTetEdge[k][0] == b && kTetEdge[k][1] == a))
      return k;
  return -1;
}

double tetVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
  return signedVolume(a, b, c, d);
}

// Random scalars of a configuration: classes 0..(k-1) of `base` over the ascending bounds.
void valuesOf(int config, int base, const double* bounds, Random& R, double s[4])
{
  for (int i = 0; i < 4; ++i)
  {
    const int c = config % base;
    config /= base;
    // class c: even = open interval between bounds, odd = on a bound
    if (c % 2 == 1)
    {
      s[i] = bounds[c / 2];
      continue;
    }
    const int k = c / 2; // interval below bounds[k]
    const double lo = k == 0 ? bounds[0] - 3.0 : bounds[k - 1];
    const double hi = k == base / 2 ? bounds[base / 2 - 1] + 3.0 : bounds[k];
    s[i] = R.uniform(lo + 1e-3 * (hi - lo), hi - 1e-3 * (hi - lo));
  }
}

// Positions of a table block's indices: 0..3 tet vertices, 4+k / 8+k the corners of value q1's / q2's polygon.
struct TableFrame
{
  Vec3 pos[12];
  bool defined[12] = {};
};
void addCorners(TableFrame& T, const Vec3 p[4], const double s[4], double q, int base)
{
  int corners[4];
  const int n = split::casePolygon(mt::caseIndex(s, q), corners);
  for (int k = 0; k < n; ++k)
  {
    if (corners[k] >= 6)
      continue;
    const int a = kTetEdge[corners[k]][0], b = kTetEdge[corners[k]][1];
    const double t = (q - s[a]) / (s[b] - s[a]);
    T.pos[base + k] = add(p[a], scale(sub(p[b], p[a]), t));
    T.defined[base + k] = true;
  }
}

// Checks one table block against the slab lo <= f <= hi of a random tet: positive tets, volume equal to the
// clipped volume, no overlap and full cover by sampled points. Returns the number of failures.
int checkBlock(const split::Block& b, const TableFrame& T, const Vec3 p[4], const double s[4], double lo, double hi,
  Random& R, const char* what, int id)
{
  int failures = 0;
  double sum = 0;
  for (int i = 0; i < b.tetCount; ++i)
  {
    for (int k = 0; k < 4; ++k)
    {
      if (!T.defined[b.tets[i][k]])
      {
        ADD_FAILURE() << what << " " << id << ": tet " << i << " uses an undefined index " << int(b.tets[i][k]);
        return 1;
      }
    }
    const double v = tetVolume(T.pos[b.tets[i][0]], T.pos[b.tets[i][1]], T.pos[b.tets[i][2]], T.pos[b.tets[i][3]]);
    if (!(v > 0))
    {
      ADD_FAILURE() << what << " " << id << ": tet " << i << " has volume " << v;
      ++failures;
    }
    sum += v;
  }
  const double expected = slabVolume(p, s, lo, hi);
  const double whole = tetVolume(p[0], p[1], p[2], p[3]);
  if (std::fabs(sum - expected) > 1e-9 * whole)
  {
    ADD_FAILURE() << what << " " << id << ": volume " << sum << ", clipped " << expected;
    ++failures;
  }
  // sampled points of the slab: inside exactly one tet of the block
  const Field F = fieldOf(p, s);
  for (int k = 0; k < 200; ++k)
  {
    double w[4], total = 0;
    for (int i = 0; i < 4; ++i)
      total += (w[i] = R.uniform(0, 1));
    Vec3 x{ 0, 0, 0 };
    for (int i = 0; i < 4; ++i)
      x = add(x, scale(p[i], w[i] / total));
    const double fx = dot(F.g, x) + F.f0;
    const double margin = 1e-7 * (std::fabs(fx) + 1);
    if ((!std::isnan(lo) && fx < lo + margin) || (!std::isnan(hi) && fx > hi - margin))
      continue; // outside the slab (or on its boundary)
    int inside = 0, boundary = 0;
    for (int i = 0; i < b.tetCount; ++i)
    {
      const Vec3* q[4] = { &T.pos[b.tets[i][0]], &T.pos[b.tets[i][1]], &T.pos[b.tets[i][2]], &T.pos[b.tets[i][3]] };
      const double V = tetVolume(*q[0], *q[1], *q[2], *q[3]);
      double minb = 1;
      for (int f = 0; f < 4; ++f)
      {
        const Vec3* r[4] = { q[0], q[1], q[2], q[3] };
        const Vec3 xx = x;
        r[f] = &xx;
        minb = std::min(minb, tetVolume(*r[0], *r[1], *r[2], *r[3]) / V);
      }
      if (minb > 1e-9)
        ++inside;
      else if (minb > -1e-9)
        ++boundary;
    }
    if (boundary == 0 && inside != 1)
    {
      ADD_FAILURE() << what << " " << id << ": a sampled point lies in " << inside << " tets of the block";
      ++failures;
    }
  }
  return failures;
}

// Visibility of a table block from a view: the table's order for the pattern, checked by countFaceViolations
// on the block's tets as a small mesh. Returns the violations.
Id blockViolations(const split::Block& b, const TableFrame& T, const View& view, bool reversed = false)
{
  TetMesh m;
  for (int i = 0; i < 12; ++i)
    m.addPoint(T.pos[i][0], T.pos[i][1], T.pos[i][2]);
  for (int i = 0; i < b.tetCount; ++i)
    m.addTet(b.tets[i][0], b.tets[i][1], b.tets[i][2], b.tets[i][3]);
  int pattern = 0;
  for (int i = 0; i < b.facetCount; ++i)
  {
    const Vec3& a = T.pos[b.facets[i][0]];
    const Vec3 n = cross(sub(T.pos[b.facets[i][1]], a), sub(T.pos[b.facets[i][2]], a));
    const double side = view.parallel ? -dot(n, view.direction) : dot(n, sub(view.eye, a));
    if (side > 0)
      pattern |= 1 << i;
  }
  std::vector<Id> order(b.order(pattern), b.order(pattern) + b.tetCount);
  if (reversed)
    std::reverse(order.begin(), order.end());
  const MeshView v = m.view();
  const FaceAdjacency adj = buildFaceAdjacency(v.tets, v.numberOfPoints());
  return countFaceViolations(v, adj, view, order.data(), static_cast<Id>(order.size())).violations;
}

View randomView(Random& R, bool parallel)
{
  if (parallel)
  {
    Vec3 d = R.point();
    return View::orthographic(scale(d, 1.0 / norm(d)));
  }
  Vec3 e = R.point(6.0);
  return View::perspective(e);
}

} // namespace

// ---------------------------------------------------------------- tables
TEST(TetSplitTables, Counts)
{
  const split::Stats s = split::tableStats();
  // counted again here from the tables
  int two = 0, maxSingle = 0;
  for (int c = 0; c < 81; ++c)
  {
    const split::Block b0 = split::singleBlock(c, 0), b1 = split::singleBlock(c, 1);
    two += (b0.tetCount > 0 && b1.tetCount > 0) ? 1 : 0;
    maxSingle = std::max({ maxSingle, b0.tetCount, b1.tetCount });
  }
  int inner = 0, strict = 0, maxInner = 0;
  for (int c = 0; c < 625; ++c)
  {
    const split::Block b = split::innerBlock(c);
    int has0 = 0, has4 = 0;
    for (int i = 0, x = c; i < 4; ++i, x /= 5)
    {
      has0 += x % 5 == 0;
      has4 += x % 5 == 4;
    }
    if (has0 && has4)
    {
      EXPECT_GT(b.tetCount, 0) << "configuration " << c << " crosses both values but has no inner block";
      ++strict;
    }
    inner += b.tetCount > 0;
    maxInner = std::max(maxInner, b.tetCount);
  }
  EXPECT_EQ(two, s.singleCasesWithTwoBlocks);
  EXPECT_EQ(strict, s.innerConfigurations);
  EXPECT_EQ(strict, 194); // 5^4 - 2*4^4 + 3^4: a vertex below both values and one above both
  EXPECT_EQ(inner, s.innerWithFaceFacets);
  EXPECT_EQ(s.innerThesisRule, 198); // the thesis's count (4.2, footnote 3)
  EXPECT_EQ(maxSingle, s.maxSingleTets);
  EXPECT_EQ(maxSingle, 3);
  EXPECT_EQ(maxInner, s.maxInnerTets);
  EXPECT_LE(maxInner, split::kMaxBlockTets);
  // the isosurface polygons are Marching Tetrahedra's
  for (int c = 0; c < 81; ++c)
  {
    int a[4], b[4];
    const int na = split::casePolygon(c, a), nb = mt::casePolygon(c, b);
    ASSERT_EQ(na, nb) << "case " << c;
    for (int k = 0; k < na; ++k)
      EXPECT_EQ(a[k], b[k]) << "case " << c;
  }
}

TEST(TetSplitTables, SingleBlocksFillTheirHalfSpaces)
{
  Random R(11);
  int failures = 0;
  for (int c = 0; c < 81; ++c)
  {
    for (int trial = 0; trial < 8; ++trial)
    {
      Vec3 p[4];
      R.tet(p);
      const double q = R.uniform(-1, 1);
      double s[4];
      valuesOf(c, 3, &q, R, s);
      TableFrame T;
      for (int i = 0; i < 4; ++i)
      {
        T.pos[i] = p[i];
        T.defined[i] = true;
      }
      addCorners(T, p, s, q, 4);
      const bool constant = s[0] == s[1] && s[1] == s[2] && s[2] == s[3];
      const split::Block below = split::singleBlock(c, 0), above = split::singleBlock(c, 1);
      if (constant)
      {
        EXPECT_EQ(below.tetCount, 0);
        EXPECT_EQ(above.tetCount, 1);
        continue;
      }
      failures += checkBlock(below, T, p, s, std::nan(""), q, R, "case (below)", c);
      failures += checkBlock(above, T, p, s, q, std::nan(""), R, "case (above)", c);
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(TetSplitTables, InnerBlocksFillTheirSlabs)
{
  Random R(12);
  int failures = 0, checked = 0;
  for (int c = 0; c < 625; ++c)
  {
    const split::Block b = split::innerBlock(c);
    if (b.tetCount == 0)
      continue;
    for (int trial = 0; trial < 6; ++trial)
    {
      Vec3 p[4];
      R.tet(p);
      const double q[2] = { R.uniform(-1, 0), R.uniform(0.1, 1) };
      double s[4];
      valuesOf(c, 5, q, R, s);
      TableFrame T;
      for (int i = 0; i < 4; ++i)
      {
        T.pos[i] = p[i];
        T.defined[i] = true;
      }
      addCorners(T, p, s, q[0], 4);
      addCorners(T, p, s, q[1], 8);
      failures += checkBlock(b, T, p, s, q[0], q[1], R, "configuration", c);
      ++checked;
    }
  }
  EXPECT_GT(checked, 194 * 6 - 1);
  EXPECT_EQ(failures, 0);
}

TEST(TetSplitTables, OrderingsHaveNoViolations)
{
  Random R(13);
  Id violations = 0, views = 0, reversedViolations = 0;
  auto run = [&](const split::Block& b, const TableFrame& T) {
    if (b.tetCount < 2)
      return;
    for (int k = 0; k < 40; ++k)
    {
      const View view = randomView(R, k % 4 == 3);
      violations += blockViolations(b, T, view);
      reversedViolations += blockViolations(b, T, view, true); // the checker is not blind
      ++views;
    }
  };
  for (int trial = 0; trial < 4; ++trial)
  {
    for (int c = 0; c < 81; ++c)
    {
      Vec3 p[4];
      R.tet(p);
      const double q = R.uniform(-1, 1);
      double s[4];
      valuesOf(c, 3, &q, R, s);
      TableFrame T;
      for (int i = 0; i < 4; ++i)
        T.pos[i] = p[i], T.defined[i] = true;
      addCorners(T, p, s, q, 4);
      run(split::singleBlock(c, 0), T);
      run(split::singleBlock(c, 1), T);
    }
    for (int c = 0; c < 625; ++c)
    {
      const split::Block b = split::innerBlock(c);
      if (b.tetCount == 0)
        continue;
      Vec3 p[4];
      R.tet(p);
      const double q[2] = { R.uniform(-1, 0), R.uniform(0.1, 1) };
      double s[4];
      valuesOf(c, 5, q, R, s);
      TableFrame T;
      for (int i = 0; i < 4; ++i)
        T.pos[i] = p[i], T.defined[i] = true;
      addCorners(T, p, s, q[0], 4);
      addCorners(T, p, s, q[1], 8);
      run(b, T);
    }
  }
  EXPECT_GT(views, 10000);
  EXPECT_GT(reversedViolations, views / 2);
  EXPECT_EQ(violations, 0);
}

// ---------------------------------------------------------------- splitTetrahedron
namespace
{
double pieceScalar(const SplitResult& r, int v, const double s[4])
{
  const SplitVertex& x = r.vertices[v];
  return x.a == x.b ? s[x.a] : (1 - x.t) * s[x.a] + x.t * s[x.b];
}

// Random sorted values, some equal to vertex scalars, some repeated.
std::vector<double> randomValues(Random& R, const double s[4], bool ties)
{
  std::vector<double> v;
  const int n = R.integer(0, 6);
  for (int i = 0; i < n; ++i)
  {
    if (ties && R.integer(0, 2) == 0)
      v.push_back(s[R.integer(0, 3)]);
    else
      v.push_back(R.uniform(-1.5, 1.5));
  }
  if (ties && n > 1 && R.integer(0, 4) == 0)
    v.push_back(v[0]);
  std::sort(v.begin(), v.end());
  return v;
}

void randomScalars(Random& R, double s[4], bool integers)
{
  for (int i = 0; i < 4; ++i)
    s[i] = integers ? static_cast<double>(R.integer(-1, 1)) : R.uniform(-1, 1);
}
} // namespace

TEST(TetSplit, VolumeAndIntervalsOnRandomTets)
{
  Random R(21);
  SplitResult r;
  int failures = 0, crossed = 0, faceFacets = 0;
  for (int trial = 0; trial < 20000; ++trial)
  {
    Vec3 p[4];
    const bool positive = trial % 5 != 4;
    R.tet(p, positive);
    double s[4];
    randomScalars(R, s, trial % 3 == 0);
    const std::vector<double> values = randomValues(R, s, trial % 2 == 0);
    const int n = static_cast<int>(values.size());
    splitTetrahedron(s, values.data(), n, r);
    const double whole = tetVolume(p[0], p[1], p[2], p[3]);
    double sum = 0;
    crossed += r.pieces.size() > 1;
    for (const SplitPiece& piece : r.pieces)
    {
      Vec3 q[4];
      double lo = 1e300, hi = -1e300;
      for (int k = 0; k < 4; ++k)
      {
        q[k] = splitVertexPosition(r.vertices[piece.v[k]], p);
        const double f = pieceScalar(r, piece.v[k], s);
        lo = std::min(lo, f);
        hi = std::max(hi, f);
      }
      const double v = tetVolume(q[0], q[1], q[2], q[3]);
      if (!(positive ? v > 0 : v < 0))
      {
        ADD_FAILURE() << "trial " << trial << ": a piece of volume " << v << " in a tet of volume " << whole;
        ++failures;
      }
      sum += v;
      const double eps = 1e-12;
      const int b = piece.block;
      if (b < 0 || b > n || (b > 0 && lo < values[b - 1] - eps) || (b < n && hi > values[b] + eps))
      {
        ADD_FAILURE() << "trial " << trial << ": piece range [" << lo << ", " << hi << "] not in block " << b;
        ++failures;
      }
      if (hi - lo > eps)
      {
        // a piece spanning a range lies in one open interval: no value strictly inside it
        for (double x : values)
          if (x > lo + eps && x < hi - eps)
          {
            ADD_FAILURE() << "trial " << trial << ": value " << x << " inside piece range [" << lo << ", " << hi << "]";
            ++failures;
          }
      }
    }
    if (std::fabs(sum - whole) > 1e-9 * std::fabs(whole))
    {
      ADD_FAILURE() << "trial " << trial << ": pieces sum to " << sum << ", the tet is " << whole;
      ++failures;
    }
    // the pieces of each block sum to the clipped slab
    for (const SplitBlockRef& ref : r.blocks)
    {
      double bs = 0;
      for (int i = 0; i < ref.count; ++i)
      {
        const SplitPiece& piece = r.pieces[ref.firstPiece + i];
        bs += tetVolume(splitVertexPosition(r.vertices[piece.v[0]], p), splitVertexPosition(r.vertices[piece.v[1]], p),
          splitVertexPosition(r.vertices[piece.v[2]], p), splitVertexPosition(r.vertices[piece.v[3]], p));
      }
      const double lo = ref.block > 0 ? values[ref.block - 1] : std::nan("");
      const double hi = ref.block < n ? values[ref.block] : std::nan("");
      const double clipped = slabVolume(p, s, lo, hi);
      if (std::fabs(std::fabs(bs) - std::fabs(clipped)) > 1e-9)
      {
        ADD_FAILURE() << "trial " << trial << ": block " << ref.block << " volume " << bs << ", clipped " << clipped;
        ++failures;
      }
    }
    // facets: on their value, positive area, normal along increasing field, convex
    const Field F = fieldOf(p, s);
    for (const SplitFacet& f : r.facets)
    {
      EXPECT_TRUE(f.count == 3 || f.count == 4);
      Vec3 area{ 0, 0, 0 };
      const Vec3 o = splitVertexPosition(r.vertices[f.v[0]], p);
      for (int k = 0; k < f.count; ++k)
      {
        const double fx = pieceScalar(r, f.v[k], s);
        if (std::fabs(fx - values[f.value]) > 1e-12)
        {
          ADD_FAILURE() << "trial " << trial << ": facet vertex off its value";
          ++failures;
        }
        if (k >= 1 && k + 1 < f.count)
          area = add(area, cross(sub(splitVertexPosition(r.vertices[f.v[k]], p), o),
                             sub(splitVertexPosition(r.vertices[f.v[k + 1]], p), o)));
      }
      const double along = dot(area, F.g) * (positive ? 1 : -1);
      if (!(along > 0))
      {
        ADD_FAILURE() << "trial " << trial << ": facet of value " << values[f.value] << " not along the gradient";
        ++failures;
      }
      if (f.onFace)
      {
        ++faceFacets;
        int onValue = 0;
        for (int i = 0; i < 4; ++i)
          onValue += s[i] == values[f.value];
        EXPECT_EQ(onValue, 3);
        EXPECT_NE(s[f.face], values[f.value]);
        for (int k = 0; k < 3; ++k)
          EXPECT_NE(f.v[k], f.face);
      }
    }
  }
  EXPECT_GT(crossed, 5000);
  EXPECT_GT(faceFacets, 10);
  EXPECT_EQ(failures, 0);
}

TEST(TetSplit, DegenerateCases)
{
  Vec3 p[4] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  SplitResult r;
  // no values / no crossing: one piece
  {
    const double s[4] = { 0, 1, 2, 3 };
    splitTetrahedron(s, nullptr, 0, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, 0);
    EXPECT_TRUE(r.facets.empty());
    const double v[2] = { 5, 6 };
    splitTetrahedron(s, v, 2, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, 0);
    const double w[2] = { -2, -1 };
    splitTetrahedron(s, w, 2, r);
    EXPECT_EQ(r.pieces[0].block, 2);
  }
  // a value through a vertex only (touching): nothing
  {
    const double s[4] = { 0, 1, 2, 3 };
    const double v[1] = { 0 };
    splitTetrahedron(s, v, 1, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, 1);
    EXPECT_TRUE(r.facets.empty());
    EXPECT_EQ(r.vertices[0].value, 0);
  }
  // a face on the value (class 5): one piece, a facet on the face
  {
    const double s[4] = { 2, 1, 1, 1 };
    const double v[1] = { 1 };
    splitTetrahedron(s, v, 1, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, 1);
    ASSERT_EQ(r.facets.size(), 1u);
    EXPECT_TRUE(r.facets[0].onFace);
    EXPECT_EQ(r.facets[0].face, 0);
    EXPECT_TRUE(faceFacetOwner(s, v, r.facets[0], -2, 0, 1));   // thesis rule: the white side draws it
    EXPECT_TRUE(faceFacetOwner(s, v, r.facets[0], -1, 0, 1));   // boundary
    EXPECT_FALSE(faceFacetOwner(s, v, r.facets[0], 2, 5, 1));   // extremum: the smaller id
    EXPECT_TRUE(faceFacetOwner(s, v, r.facets[0], 2, 1, 5));
    const double t[4] = { 0, 1, 1, 1 };
    splitTetrahedron(t, v, 1, r);
    ASSERT_EQ(r.facets.size(), 1u);
    EXPECT_FALSE(faceFacetOwner(t, v, r.facets[0], -2, 0, 1));
    EXPECT_FALSE(faceFacetOwner(t, v, r.facets[0], 2, 0, 1)); // the other tet is above: it draws it
    EXPECT_TRUE(faceFacetOwner(t, v, r.facets[0], 0, 0, 1));  // extremum (both below): the smaller id
  }
  // constant tet: one piece, no facet
  {
    const double s[4] = { 1, 1, 1, 1 };
    const double v[3] = { 0, 1, 2 };
    splitTetrahedron(s, v, 3, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, 2);
    EXPECT_TRUE(r.facets.empty());
  }
  // a grey edge (class 4) and a grey vertex (class 3): one triangle each, two tets
  {
    const double s[4] = { 0, 1, 1, 2 };
    const double v[1] = { 1 };
    splitTetrahedron(s, v, 1, r);
    EXPECT_EQ(r.pieces.size(), 2u);
    ASSERT_EQ(r.facets.size(), 1u);
    EXPECT_EQ(r.facets[0].count, 3);
    EXPECT_EQ(r.vertices.size(), 5u);
    const double t[4] = { 0, 1, 2, 2 };
    splitTetrahedron(t, v, 1, r);
    EXPECT_EQ(r.pieces.size(), 3u); // a tet and a pyramid (two tets)
  }
  // NaN scalar: one piece, block -1
  {
    const double s[4] = { 0, std::nan(""), 1, 2 };
    const double v[1] = { 0.5 };
    splitTetrahedron(s, v, 1, r);
    ASSERT_EQ(r.pieces.size(), 1u);
    EXPECT_EQ(r.pieces[0].block, -1);
  }
  // repeated values: one facet, the block above after the run
  {
    const double s[4] = { 0, 1, 2, 3 };
    const double v[3] = { 1.5, 1.5, 1.5 };
    splitTetrahedron(s, v, 3, r);
    EXPECT_EQ(r.facets.size(), 1u);
    for (const SplitPiece& piece : r.pieces)
      EXPECT_TRUE(piece.block == 0 || piece.block == 3);
  }
  // many isosurfaces in one tet
  {
    const double s[4] = { 0, 1, 2, 3 };
    std::vector<double> v;
    for (int i = 1; i < 30; ++i)
      v.push_back(0.1 * i);
    splitTetrahedron(s, v.data(), static_cast<int>(v.size()), r);
    EXPECT_EQ(r.facets.size(), v.size());
    EXPECT_EQ(r.blocks.size(), v.size() + 1);
    double sum = 0;
    for (const SplitPiece& piece : r.pieces)
      sum += tetVolume(splitVertexPosition(r.vertices[piece.v[0]], p), splitVertexPosition(r.vertices[piece.v[1]], p),
        splitVertexPosition(r.vertices[piece.v[2]], p), splitVertexPosition(r.vertices[piece.v[3]], p));
    EXPECT_NEAR(sum, 1.0 / 6.0, 1e-12);
  }
}

TEST(TetSplit, ReusedResultDoesNotAllocate)
{
  SplitResult r;
  const double s[4] = { 0, 1, 2, 3 };
  const double v[3] = { 0.5, 1.5, 2.5 };
  splitTetrahedron(s, v, 3, r);
  const auto* pv = r.vertices.data();
  const auto* pp = r.pieces.data();
  const auto* pf = r.facets.data();
  for (int i = 0; i < 100; ++i)
  {
    const double w[3] = { 0.25 + 0.001 * i, 1.25, 2.75 };
    splitTetrahedron(s, w, 3, r);
  }
  EXPECT_EQ(pv, r.vertices.data());
  EXPECT_EQ(pp, r.pieces.data());
  EXPECT_EQ(pf, r.facets.data());
}

// ---------------------------------------------------------------- orderSplit
TEST(TetSplit, OrderHasNoViolations)
{
  Random R(31);
  SplitResult r;
  std::vector<SplitItem> order;
  Id faceViolations = 0, facetViolations = 0, rayViolations = 0, checks = 0, facetChecks = 0;
  Id reversedFace = 0, reversedFacet = 0;
  for (int trial = 0; trial < 3000; ++trial)
  {
    Vec3 p[4];
    R.tet(p, trial % 4 != 3);
    double s[4];
    randomScalars(R, s, trial % 3 == 0);
    const std::vector<double> values = randomValues(R, s, trial % 2 == 0);
    splitTetrahedron(s, values.data(), static_cast<int>(values.size()), r);
    // the pieces as a small mesh
    TetMesh m;
    for (const SplitVertex& v : r.vertices)
    {
      const Vec3 x = splitVertexPosition(v, p);
      m.addPoint(x[0], x[1], x[2]);
    }
    for (const SplitPiece& piece : r.pieces)
      m.addTet(piece.v[0], piece.v[1], piece.v[2], piece.v[3]);
    const MeshView mv = m.view();
    const FaceAdjacency adj = buildFaceAdjacency(mv.tets, mv.numberOfPoints());
    for (int k = 0; k < 10; ++k)
    {
      const View view = randomView(R, k % 3 == 2);
      const SortDirection dir = k % 2 ? SortDirection::FrontToBack : SortDirection::BackToFront;
      orderSplit(r, p, view, dir, order);
      ASSERT_EQ(order.size(), r.pieces.size() + r.facets.size());
      if (dir == SortDirection::FrontToBack)
        std::reverse(order.begin(), order.end());
      std::vector<Id> pieces;
      std::vector<int> rank(r.pieces.size() + r.facets.size(), -1);
      for (std::size_t i = 0; i < order.size(); ++i)
      {
        const SplitItem& it = order[i];
        if (it.kind == 0)
          pieces.push_back(it.index);
        const int key = it.kind == 0 ? it.index : static_cast<int>(r.pieces.size()) + it.index;
        ASSERT_EQ(rank[key], -1) << "an item twice";
        rank[key] = static_cast<int>(i);
      }
      faceViolations += countFaceViolations(mv, adj, view, pieces.data(), static_cast<Id>(pieces.size())).violations;
      {
        std::vector<Id> rev(pieces.rbegin(), pieces.rend()); // the checker is not blind
        reversedFace += countFaceViolations(mv, adj, view, rev.data(), static_cast<Id>(rev.size())).violations;
      }
      rayViolations += countRayViolations(mv, adj, view, pieces.data(), static_cast<Id>(pieces.size()), 8,
        static_cast<std::uint64_t>(trial * 16 + k)).violations;
      ++checks;
      // every facet against every piece with a face on it: the piece on the eye's side comes later
      for (std::size_t fi = 0; fi < r.facets.size(); ++fi)
      {
        const SplitFacet& f = r.facets[fi];
        const Vec3 a = splitVertexPosition(r.vertices[f.v[0]], p);
        const Vec3 b = splitVertexPosition(r.vertices[f.v[1]], p);
        const Vec3 c = splitVertexPosition(r.vertices[f.v[2]], p);
        for (std::size_t pi = 0; pi < r.pieces.size(); ++pi)
        {
          const SplitPiece& piece = r.pieces[pi];
          int on = 0, off = -1;
          for (int k2 = 0; k2 < 4; ++k2)
          {
            const SplitVertex& v = r.vertices[piece.v[k2]];
            const bool onValue = v.a == v.b ? s[v.a] == values[f.value] : v.value == f.value;
            if (onValue)
              ++on;
            else
              off = piece.v[k2];
          }
          if (on != 3)
            continue;
          const Vec3 x = splitVertexPosition(r.vertices[off], p);
          const int pieceSide = orientationExact(a, b, c, x);
          int eyeSide;
          if (view.parallel)
          {
            const Vec3 n = cross(sub(b, a), sub(c, a));
            const double d = -dot(n, view.direction);
            eyeSide = d > 0 ? 1 : (d < 0 ? -1 : 0);
          }
          else
            eyeSide = orientationExact(a, b, c, view.eye);
          if (eyeSide == 0 || pieceSide == 0)
            continue;
          ++facetChecks;
          const int rp = rank[pi], rf = rank[r.pieces.size() + fi];
          const bool pieceNearer = eyeSide == pieceSide;
          if (pieceNearer ? rp < rf : rp > rf)
            ++facetViolations;
          if (pieceNearer ? rp > rf : rp < rf)
            ++reversedFacet; // the opposite placement of the facet would be wrong
        }
      }
    }
  }
  EXPECT_GT(checks, 20000);
  EXPECT_GT(facetChecks, 10000);
  EXPECT_GT(reversedFace, checks / 4);
  EXPECT_EQ(reversedFacet, facetChecks - facetViolations);
  EXPECT_EQ(faceViolations, 0);
  EXPECT_EQ(rayViolations, 0);
  EXPECT_EQ(facetViolations, 0);
}

// ---------------------------------------------------------------- conforming variant
TEST(TetSplit, ConformingVariantOnRandomTets)
{
  Random R(41);
  SplitResult r;
  int failures = 0;
  for (int trial = 0; trial < 10000; ++trial)
  {
    Vec3 p[4];
    const bool positive = trial % 5 != 4;
    R.tet(p, positive);
    double s[4];
    randomScalars(R, s, trial % 3 == 0);
    const std::vector<double> values = randomValues(R, s, trial % 2 == 0);
    Id pid[4], eid[6];
    for (int i = 0; i < 4; ++i)
      pid[i] = R.integer(0, 1000000);
    for (int k = 0; k < 6; ++k)
      eid[k] = R.integer(0, 1000000);
    splitTetrahedronConforming(s, values.data(), static_cast<int>(values.size()), pid, eid, r);
    double sum = 0;
    for (const SplitPiece& piece : r.pieces)
    {
      const double v = tetVolume(splitVertexPosition(r.vertices[piece.v[0]], p),
        splitVertexPosition(r.vertices[piece.v[1]], p), splitVertexPosition(r.vertices[piece.v[2]], p),
        splitVertexPosition(r.vertices[piece.v[3]], p));
      failures += (positive ? v > 0 : v < 0) ? 0 : 1;
      sum += v;
      double lo = 1e300, hi = -1e300;
      for (int k = 0; k < 4; ++k)
      {
        lo = std::min(lo, pieceScalar(r, piece.v[k], s));
        hi = std::max(hi, pieceScalar(r, piece.v[k], s));
      }
      const int b = piece.block, n = static_cast<int>(values.size());
      failures += (b < 0 || b > n || (b > 0 && lo < values[b - 1] - 1e-12) || (b < n && hi > values[b] + 1e-12)) ? 1 : 0;
    }
    const double whole = tetVolume(p[0], p[1], p[2], p[3]);
    failures += std::fabs(sum - whole) > 1e-9 * std::fabs(whole) ? 1 : 0;
  }
  EXPECT_EQ(failures, 0);
}

TEST(TetSplit, ConformingVariantGivesAConformingMesh)
{
  // a Kuhn grid of 4^3 cubes with integer scalars (many values exactly on vertices) and with random ones
  for (int variant = 0; variant < 2; ++variant)
  {
    Random R(51 + variant);
    const Id n = 5;
    TetMesh mesh;
    const std::array<Id, 3> dims = { n, n, n };
    mesh.tets = splitStructuredGrid(dims, HexSplit::Six);
    for (Id k = 0; k < n; ++k)
      for (Id j = 0; j < n; ++j)
        for (Id i = 0; i < n; ++i)
        {
          mesh.addPoint(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
          mesh.scalars.push_back(variant == 0 ? static_cast<double>(R.integer(0, 3)) : R.uniform(0, 3));
        }
    const MeshView mv = mesh.view();
    const EdgeTable edges = buildEdgeTable(mv.tets, mv.numberOfPoints());
    const std::vector<double> values = { 0.5, 1.0, 2.0, 2.25 };
    // the split mesh: input points, then one point per (edge, value)
    TetMesh out;
    out.points = mesh.points;
    std::map<std::pair<Id, int>, Id> edgePoint;
    SplitResult r;
    double volume = 0;
    int bad = 0;
    for (Id t = 0; t < mesh.numberOfTets(); ++t)
    {
      const Id* v = mv.tets[t];
      const double s[4] = { mesh.scalars[v[0]], mesh.scalars[v[1]], mesh.scalars[v[2]], mesh.scalars[v[3]] };
      Id eid[6];
      for (int k = 0; k < 6; ++k)
        eid[k] = edges.edgeId(t, k);
      splitTetrahedronConforming(s, values.data(), static_cast<int>(values.size()), v, eid, r);
      std::vector<Id> ids(r.vertices.size());
      for (std::size_t i = 0; i < r.vertices.size(); ++i)
      {
        const SplitVertex& x = r.vertices[i];
        if (x.a == x.b)
        {
          ids[i] = v[x.a];
          continue;
        }
        const Id e = eid[localEdgeIndex(x.a, x.b)];
        auto it = edgePoint.find({ e, x.value });
        if (it == edgePoint.end())
        {
          const Id a = edges.endpoints[2 * e], b = edges.endpoints[2 * e + 1];
          const double tt = (values[x.value] - mesh.scalars[a]) / (mesh.scalars[b] - mesh.scalars[a]);
          const Vec3 pa = mv.points[a], pb = mv.points[b];
          const Vec3 xx = add(pa, scale(sub(pb, pa), tt));
          it = edgePoint.emplace(std::make_pair(e, x.value), out.addPoint(xx[0], xx[1], xx[2])).first;
        }
        ids[i] = it->second;
      }
      for (const SplitPiece& piece : r.pieces)
      {
        out.addTet(ids[piece.v[0]], ids[piece.v[1]], ids[piece.v[2]], ids[piece.v[3]]);
        const MeshView ov = out.view();
        const auto c = ov.corners(ov.numberOfTets() - 1);
        const double vol = signedVolume(c[0], c[1], c[2], c[3]);
        bad += vol > 0 ? 0 : 1;
        volume += vol;
      }
    }
    EXPECT_EQ(bad, 0);
    EXPECT_NEAR(volume, 64.0, 1e-9);
    EXPECT_GT(out.numberOfTets(), 2 * mesh.numberOfTets());
    // conforming: every face is shared by two tets or lies on the box's boundary
    const MeshView ov = out.view();
    const FaceAdjacency adj = buildFaceAdjacency(ov.tets, ov.numberOfPoints());
    EXPECT_TRUE(adj.nonManifoldFaces.empty());
    double boundaryArea = 0;
    int interiorBoundary = 0;
    for (const FaceRef& f : boundaryFaces(adj))
    {
      const Id* tv = ov.tets[f.tet];
      const Vec3 a = ov.points[tv[kTetFace[f.face][0]]], b = ov.points[tv[kTetFace[f.face][1]]],
                 c = ov.points[tv[kTetFace[f.face][2]]];
      boundaryArea += 0.5 * norm(cross(sub(b, a), sub(c, a)));
      bool onBox = false;
      for (int d = 0; d < 3; ++d)
        onBox = onBox || (a[d] == b[d] && b[d] == c[d] && (a[d] == 0.0 || a[d] == 4.0));
      interiorBoundary += onBox ? 0 : 1;
    }
    EXPECT_EQ(interiorBoundary, 0) << "variant " << variant;
    EXPECT_NEAR(boundaryArea, 6 * 16.0, 1e-9);
  }
}
