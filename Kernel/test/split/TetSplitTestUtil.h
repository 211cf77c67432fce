// Shared helpers of the tetrahedron-splitting tests (test_TetSplit*.cpp): an
// independent slab volume by half-space clipping, random tets and values of a
// configuration, the positions of a table block's indices, the block checks
// (volume, overlap, cover; visibility of its orderings), random views.
#pragma once

#include "tetviz/split/TetSplit.h"

#include "tetviz/contour/MarchingTetrahedra.h"
#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/sort/VisibilitySort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace splittest
{
using namespace tetviz;

// ---------------------------------------------------------------- independent volume: clipping
using Polygon3 = std::vector<Vec3>;
using Polyhedron = std::vector<Polygon3>; // faces, counter-clockwise seen from outside

inline Polyhedron tetPolyhedron(const Vec3 p[4])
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
inline Polyhedron clip(const Polyhedron& P, const Vec3& n, double c)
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

inline double volume(const Polyhedron& P)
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
inline Field fieldOf(const Vec3 p[4], const double s[4])
{
  Field f;
  const std::array<Vec3, 4> P{ p[0], p[1], p[2], p[3] };
  const std::array<double, 4> S{ s[0], s[1], s[2], s[3] };
  tetGradient(P, S, f.g);
  f.f0 = s[0] - dot(f.g, p[0]);
  return f;
}

// Volume of the part of the tet with lo <= f <= hi (NaN bound: unbounded).
inline double slabVolume(const Vec3 p[4], const double s[4], double lo, double hi)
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

inline int localEdgeIndex(int a, int b)
{
  for (int k = 0; k < 6; ++k)
    if ((kTetEdge[k][0] == a && kTetEdge[k][1] == b) || (kTetEdge[k][0] == b && kTetEdge[k][1] == a))
      return k;
  return -1;
}

inline double tetVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
  return signedVolume(a, b, c, d);
}

// Random scalars of a configuration: classes 0..(k-1) of `base` over the ascending bounds.
inline void valuesOf(int config, int base, const double* bounds, Random& R, double s[4])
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
inline void addCorners(TableFrame& T, const Vec3 p[4], const double s[4], double q, int base)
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
inline int checkBlock(const split::Block& b, const TableFrame& T, const Vec3 p[4], const double s[4], double lo, double hi,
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
inline Id blockViolations(const split::Block& b, const TableFrame& T, const View& view, bool reversed = false)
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

inline View randomView(Random& R, bool parallel)
{
  if (parallel)
  {
    Vec3 d = R.point();
    return View::orthographic(scale(d, 1.0 / norm(d)));
  }
  Vec3 e = R.point(6.0);
  return View::perspective(e);
}


// ---------------------------------------------------------------- splitTetrahedron inputs
inline double pieceScalar(const SplitResult& r, int v, const double s[4])
{
  const SplitVertex& x = r.vertices[v];
  return x.a == x.b ? s[x.a] : (1 - x.t) * s[x.a] + x.t * s[x.b];
}

// Random sorted values, some equal to vertex scalars, some repeated.
inline std::vector<double> randomValues(Random& R, const double s[4], bool ties)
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

inline void randomScalars(Random& R, double s[4], bool integers)
{
  for (int i = 0; i < 4; ++i)
    s[i] = integers ? static_cast<double>(R.integer(-1, 1)) : R.uniform(-1, 1);
}

} // namespace splittest
