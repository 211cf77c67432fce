// Lifting a tetrahedral complex (thesis 3.3.4): Delaunay fast path, local
// repair by relaxation, LP (Clp) by constraint generation when it stalls,
// lazy boundary constraints for non-convex meshes, exact certificate. See
// PowerLifting.h for the method.
//
// Measured (2-core machine shared with other jobs, see the issue note):
// Kuhn 6-tet grids are solved by the start perturbation alone (0 rows to
// repair); Kuhn 5-tet grids in a few sweeps; Blunt Fin split 6 per hex
// (224,874 tets, 442,799 face rows, 189,009 not strictly Delaunay of which
// 170,843 cospherical) by ~91,000 relaxation sweeps, certified exactly.
// The plain LP (min sum of heights, or an L1 correction of the paraboloid
// over all violated rows) was tried with Clp first: it needs ~n simplex
// pivots and, on these badly scaled rows (cells 1e-4 to 1 in size), dual
// simplex claimed false infeasibilities; hence the relaxation first.
// Given the grid it was split from (LiftingOptions::grid), Blunt Fin starts
// from the smooth-basis heights (LiftingBasis.h) instead: 40 rows to repair,
// ~50 sweeps, about 1.5 s in all.
//
// Notation: coordinates are scaled to x' = (x - o) / s in [-1,1]^3;
// heights there are h' = |x'|^2 + d (d: the correction of the
// paraboloid), and the power weights in the mesh's own coordinates are
// w = -s^2 d (the paraboloid of the original coordinates differs from
// s^2 |x'|^2 by an affine function, which changes no plane comparison).
//
// A face row, for internal face f of s with opposite vertex e of t: with
// lambda the barycentric coordinates of e in s,
//     g = h_e - sum_k lambda_k h_k      (height of lifted e above plane of s)
// and the row is g / (dist(e, plane f) * L_f) >= margin, i.e. the jump of the
// lifted gradient across f divided by the face's RMS edge length L_f. The
// row is the same (up to a positive factor) seen from t.
#include "tetviz/sort/PowerLifting.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <ClpSimplex.hpp>
#include <CoinHelperFunctions.hpp>

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_set>

namespace tetviz
{

const char* projectivityName(Projectivity p)
{
  switch (p)
  {
    case Projectivity::Projective:
      return "projective";
    case Projectivity::NotProjective:
      return "not projective";
    default:
      return "unknown";
  }
}

namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using WPoint = K::Weighted_point_3;
using Point3 = K::Point_3;

// ------------------------------------------------------------------ preparation

/// Everything derived from the mesh once: scaling, merged positions,
/// degenerate tets, adjacency of the non-degenerate tets, face rows.
struct Prepared
{
  Vec3 origin{ 0, 0, 0 };
  double scale = 1.0;
  Id nPoints = 0;
  Id nTets = 0;
  std::vector<double> xs;        // scaled coordinates, 3 per point
  std::vector<Id> rep;           // point -> representative point (same position)
  std::vector<int> var;          // point -> variable (per representative), -1 unused
  std::vector<Id> varPoint;      // variable -> representative point
  std::vector<unsigned char> degenerate; // per tet
  std::vector<int> orient;       // per tet: exact orientation sign
  std::vector<Id> nbr;           // 4 per tet: neighbour tet (original ids) in the merged non-degenerate mesh, -1 boundary, -2 ignored
  std::vector<unsigned char> boundaryTet; // per tet: non-degenerate with a face not shared with a non-degenerate tet
  Id nonManifold = 0;
  Id merged = 0;

  struct Row
  {
    int v[5];      // variables: the vertex (e / u) first, then the 4 of the tet
    double c[5];
    double par;    // the row's value for the paraboloid |x'|^2 (computed locally)
  };
  std::vector<Row> faceRows;
  std::vector<std::pair<Id, int>> faceOf; // row -> (tet s, local face f); e is the opposite vertex in nbr tet

  Vec3 x(Id p) const { return { xs[3 * p], xs[3 * p + 1], xs[3 * p + 2] }; }
  int numberOfVariables() const { return static_cast<int>(varPoint.size()); }
};

inline Vec3 pointOf(const MeshView& mesh, Id p) { return mesh.points[p]; }

/// Barycentric coordinates of q in the tet (a,b,c,d) (double); false when degenerate in double.
bool barycentric(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& q, double lambda[4])
{
  const double det = barycentricCoordinates(a, b, c, d, q, lambda);
  return det != 0.0 && std::isfinite(det);
}

/// A constraint row "lifted q above the plane of lifted tet (v0..v3)", divided by `norm`.
bool makeRow(const Prepared& P, const int vars[4], const Id pts[4], int qVar, Id qPt, double norm, Prepared::Row& row)
{
  double lambda[4];
  if (!barycentric(P.x(pts[0]), P.x(pts[1]), P.x(pts[2]), P.x(pts[3]), P.x(qPt), lambda))
  {
    return false;
  }
  row.v[0] = qVar;
  row.c[0] = 1.0 / norm;
  // Paraboloid value: the row annihilates affine functions, so it is
  // evaluated on |x - x_q|^2, small numbers with no cancellation.
  const Vec3 q = P.x(qPt);
  row.par = 0.0;
  for (int k = 0; k < 4; ++k)
  {
    row.v[k + 1] = vars[k];
    row.c[k + 1] = -lambda[k] / norm;
    const Vec3 r = sub(P.x(pts[k]), q);
    row.par += row.c[k + 1] * dot(r, r);
  }
  return std::isfinite(row.par);
}

void checkInput(const MeshView& mesh)
{
  mesh.checkIndices();
  if (mesh.points.count > 0 && mesh.points.type != ValueType::Float32 && mesh.points.type != ValueType::Float64)
  {
    throw Error("lifting: point coordinates must be float or double");
  }
  for (Id i = 0; i < mesh.points.count; ++i)
  {
    const Vec3 p = mesh.points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    {
      throw Error("lifting: point " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
}

void prepare(const MeshView& mesh, Prepared& P, bool buildRows, const Monitor& m)
{
  const Id np = mesh.numberOfPoints();
  const Id nt = mesh.numberOfTets();
  P.nPoints = np;
  P.nTets = nt;

  // Scaling to [-1,1].
  Vec3 lo{ std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
    std::numeric_limits<double>::max() };
  Vec3 hi{ -lo[0], -lo[1], -lo[2] };
  for (Id i = 0; i < np; ++i)
  {
    const Vec3 p = mesh.points[i];
    for (int c = 0; c < 3; ++c)
    {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  }
  double half = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    P.origin[c] = np ? 0.5 * (lo[c] + hi[c]) : 0.0;
    half = std::max(half, np ? 0.5 * (hi[c] - lo[c]) : 0.0);
  }
  P.scale = half > 0 ? half : 1.0;
  P.xs.resize(static_cast<size_t>(3 * np));
  tbb::parallel_for(tbb::blocked_range<Id>(0, np), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      const Vec3 p = mesh.points[i];
      for (int c = 0; c < 3; ++c)
        P.xs[3 * i + c] = (p[c] - P.origin[c]) / P.scale;
    }
  });
  m.checkAbort();

  // Merge identical positions.
  {
    std::vector<Id> order(static_cast<size_t>(np));
    std::iota(order.begin(), order.end(), Id(0));
    std::sort(order.begin(), order.end(), [&](Id a, Id b) {
      const Vec3 pa = mesh.points[a], pb = mesh.points[b];
      if (pa != pb)
        return pa < pb;
      return a < b;
    });
    P.rep.resize(static_cast<size_t>(np));
    P.merged = 0;
    for (size_t k = 0; k < order.size(); ++k)
    {
      if (k > 0 && mesh.points[order[k]] == mesh.points[order[k - 1]])
      {
        P.rep[order[k]] = P.rep[order[k - 1]];
        ++P.merged;
      }
      else
      {
        P.rep[order[k]] = order[k];
      }
    }
  }
  m.checkAbort();

  // Exact orientation of every tet (merged positions are identical anyway).
  P.orient.resize(static_cast<size_t>(nt));
  P.degenerate.assign(static_cast<size_t>(nt), 0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      const Id* v = mesh.tets[t];
      const int o = orientationExact(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]]);
      P.orient[t] = o;
      P.degenerate[t] = o == 0 ? 1 : 0;
    }
  });
  m.checkAbort();

  // Variables: one per representative used by a non-degenerate tet.
  P.var.assign(static_cast<size_t>(np), -1);
  P.varPoint.clear();
  std::vector<Id> good;
  good.reserve(static_cast<size_t>(nt));
  for (Id t = 0; t < nt; ++t)
  {
    if (P.degenerate[t])
      continue;
    good.push_back(t);
    const Id* v = mesh.tets[t];
    for (int k = 0; k < 4; ++k)
    {
      const Id r = P.rep[v[k]];
      if (P.var[r] < 0)
      {
        P.var[r] = static_cast<int>(P.varPoint.size());
        P.varPoint.push_back(r);
      }
    }
  }
  for (Id i = 0; i < np; ++i)
  {
    P.var[i] = P.var[P.rep[i]];
  }

  // Adjacency of the non-degenerate tets on representative ids.
  std::vector<Id> compact(4 * good.size());
  for (size_t g = 0; g < good.size(); ++g)
  {
    const Id* v = mesh.tets[good[g]];
    for (int k = 0; k < 4; ++k)
      compact[4 * g + k] = P.rep[v[k]];
  }
  const FaceAdjacency adj = buildFaceAdjacency(TetsView(compact.data(), static_cast<Id>(good.size())), np, m);
  P.nbr.assign(static_cast<size_t>(4 * nt), -2);
  P.boundaryTet.assign(static_cast<size_t>(nt), 0);
  P.nonManifold = static_cast<Id>(adj.nonManifoldFaces.size());
  for (size_t g = 0; g < good.size(); ++g)
  {
    const Id t = good[g];
    for (int f = 0; f < 4; ++f)
    {
      const Id n = adj.neighbors[4 * g + f];
      if (n >= 0)
      {
        P.nbr[4 * t + f] = good[n];
      }
      else
      {
        P.nbr[4 * t + f] = n == FaceAdjacency::kBoundary ? -1 : -2;
        P.boundaryTet[t] = 1;
      }
    }
  }
  m.checkAbort();

  if (!buildRows)
    return;

  // Face rows, one per internal face (s < t).
  P.faceRows.clear();
  P.faceOf.clear();
  // Count first, then fill in parallel.
  std::vector<Id> start(good.size() + 1, 0);
  for (size_t g = 0; g < good.size(); ++g)
  {
    const Id t = good[g];
    Id c = 0;
    for (int f = 0; f < 4; ++f)
      c += P.nbr[4 * t + f] > t ? 1 : 0;
    start[g + 1] = start[g] + c;
  }
  P.faceRows.resize(static_cast<size_t>(start.back()));
  P.faceOf.resize(static_cast<size_t>(start.back()));
  std::atomic<Id> badRows{ 0 };
  tbb::parallel_for(tbb::blocked_range<size_t>(0, good.size()), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t g = r.begin(); g != r.end(); ++g)
    {
      const Id s = good[g];
      Id slot = start[g];
      const Id* sv = mesh.tets[s];
      Id pts[4];
      int vars[4];
      for (int k = 0; k < 4; ++k)
      {
        pts[k] = P.rep[sv[k]];
        vars[k] = P.var[sv[k]];
      }
      for (int f = 0; f < 4; ++f)
      {
        const Id t = P.nbr[4 * s + f];
        if (t <= s)
          continue;
        // Opposite vertex of t: not among the face's representatives.
        const Id* tv = mesh.tets[t];
        Id e = -1;
        for (int k = 0; k < 4; ++k)
        {
          const Id rk = P.rep[tv[k]];
          bool onFace = false;
          for (int j = 0; j < 3; ++j)
            onFace = onFace || rk == pts[kTetFace[f][j]];
          if (!onFace)
            e = rk;
        }
        const Vec3 a = P.x(pts[kTetFace[f][0]]), b = P.x(pts[kTetFace[f][1]]), c = P.x(pts[kTetFace[f][2]]);
        const Vec3 n = cross(sub(b, a), sub(c, a));
        const double area2 = norm(n);
        const double dist = area2 > 0 ? std::fabs(dot(sub(P.x(e), a), n)) / area2 : 0.0;
        const double L = std::sqrt((dot(sub(b, a), sub(b, a)) + dot(sub(c, b), sub(c, b)) + dot(sub(a, c), sub(a, c))) / 3.0);
        Prepared::Row& row = P.faceRows[slot];
        P.faceOf[slot] = { s, f };
        if (!(dist > 0 && L > 0) || !makeRow(P, vars, pts, P.var[e], e, dist * L, row))
        {
          // Degenerate in double although exactly not: keep an unnormalised row.
          ++badRows;
          if (!makeRow(P, vars, pts, P.var[e], e, 1.0, row))
          {
            row.v[0] = P.var[e];
            row.c[0] = 0;
            row.par = 0;
            for (int k = 0; k < 4; ++k)
            {
              row.v[k + 1] = vars[k];
              row.c[k + 1] = 0;
            }
          }
        }
        ++slot;
      }
    }
  });
  (void)badRows;
}

// ------------------------------------------------------------------ convexity

/// Exact: the boundary of the non-degenerate tets (merged positions) is one
/// connected edge-manifold surface, convex (or flat) at every edge.
bool boundaryIsConvex(const MeshView& mesh, const Prepared& P, Id* boundaryFaceCount = nullptr)
{
  struct BFace
  {
    Id v[3]; // outward orientation (representative ids)
    Id apex; // the tet's fourth vertex
  };
  std::vector<BFace> faces;
  for (Id t = 0; t < P.nTets; ++t)
  {
    if (P.degenerate[t])
      continue;
    for (int f = 0; f < 4; ++f)
    {
      if (P.nbr[4 * t + f] >= 0)
        continue;
      if (P.nbr[4 * t + f] == -2)
      {
        if (boundaryFaceCount)
          *boundaryFaceCount = -1;
        return false;
      }
      const Id* v = mesh.tets[t];
      BFace b;
      for (int k = 0; k < 3; ++k)
        b.v[k] = P.rep[v[kTetFace[f][k]]];
      if (P.orient[t] < 0)
        std::swap(b.v[1], b.v[2]);
      b.apex = P.rep[v[f]];
      faces.push_back(b);
    }
  }
  if (boundaryFaceCount)
    *boundaryFaceCount = static_cast<Id>(faces.size());
  if (faces.empty())
    return false;
  // Directed edges (a,b) of each face; the twin (b,a) must exist exactly once.
  struct HalfEdge
  {
    Id a, b;
    Id face;
    Id other; // third vertex
  };
  std::vector<HalfEdge> he;
  he.reserve(3 * faces.size());
  for (Id i = 0; i < static_cast<Id>(faces.size()); ++i)
    for (int k = 0; k < 3; ++k)
      he.push_back({ faces[i].v[k], faces[i].v[(k + 1) % 3], i, faces[i].v[(k + 2) % 3] });
  std::vector<Id> idx(he.size());
  std::iota(idx.begin(), idx.end(), Id(0));
  auto key = [&](Id i) { return std::make_pair(std::min(he[i].a, he[i].b), std::max(he[i].a, he[i].b)); };
  std::sort(idx.begin(), idx.end(), [&](Id x, Id y) { return key(x) < key(y); });
  std::vector<Id> parent(faces.size());
  std::iota(parent.begin(), parent.end(), Id(0));
  auto find = [&](Id x) {
    while (parent[x] != x)
    {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  for (size_t k = 0; k < idx.size();)
  {
    size_t e = k;
    while (e < idx.size() && key(idx[e]) == key(idx[k]))
      ++e;
    if (e - k != 2)
      return false; // not edge-manifold
    const HalfEdge& h1 = he[idx[k]];
    const HalfEdge& h2 = he[idx[k + 1]];
    if (h1.a != h2.b || h1.b != h2.a)
      return false; // inconsistent orientation
    const BFace& f1 = faces[h1.face];
    const Vec3 a = mesh.points[f1.v[0]], b = mesh.points[f1.v[1]], c = mesh.points[f1.v[2]];
    const int inner = orientationExact(a, b, c, mesh.points[f1.apex]);
    const int o = orientationExact(a, b, c, mesh.points[h2.other]);
    if (o != 0 && o != inner)
      return false; // reflex edge
    parent[find(h1.face)] = find(h2.face);
    k = e;
  }
  const Id root = find(0);
  for (Id i = 1; i < static_cast<Id>(faces.size()); ++i)
    if (find(i) != root)
      return false; // several boundary components (cavities)
  return true;
}

// ------------------------------------------------------------------ rows and heights

/// The row's value for heights |x'|^2 + d (d: correction of the paraboloid per variable).
inline double rowValue(const Prepared::Row& r, const std::vector<double>& d)
{
  return r.par + r.c[0] * d[r.v[0]] + r.c[1] * d[r.v[1]] + r.c[2] * d[r.v[2]] + r.c[3] * d[r.v[3]] +
    r.c[4] * d[r.v[4]];
}

/// Rows (indices, increasing) whose value is below `threshold` and that are
/// not flagged in `inLP`. Parallel over fixed chunks, concatenated in order.
std::vector<Id> violatedRows(const std::vector<Prepared::Row>& rows, const std::vector<double>& d, double threshold,
  const std::vector<unsigned char>* inLP)
{
  const Id n = static_cast<Id>(rows.size());
  const Id chunk = 16384;
  const Id nc = (n + chunk - 1) / chunk;
  std::vector<std::vector<Id>> parts(static_cast<size_t>(nc));
  tbb::parallel_for(Id(0), nc, [&](Id c) {
    std::vector<Id>& out = parts[c];
    const Id e = std::min(n, (c + 1) * chunk);
    for (Id i = c * chunk; i < e; ++i)
    {
      if (inLP && (*inLP)[i])
        continue;
      if (!(rowValue(rows[i], d) >= threshold)) // NaN counts as violated
        out.push_back(i);
    }
  });
  size_t total = 0;
  for (const auto& p : parts)
    total += p.size();
  std::vector<Id> out;
  out.reserve(total);
  for (const auto& p : parts)
    out.insert(out.end(), p.begin(), p.end());
  return out;
}

/// The plane z = a.x + b through the lifted vertices of a tet (scaled coordinates).
bool liftedPlane(const Vec3 p[4], const double h[4], double a[3], double& b)
{
  const Vec3 e1 = sub(p[1], p[0]), e2 = sub(p[2], p[0]), e3 = sub(p[3], p[0]);
  const Vec3 c23 = cross(e2, e3), c31 = cross(e3, e1), c12 = cross(e1, e2);
  const double det = dot(e1, c23);
  if (det == 0.0 || !std::isfinite(det))
    return false;
  const double d1 = h[1] - h[0], d2 = h[2] - h[0], d3 = h[3] - h[0];
  for (int k = 0; k < 3; ++k)
    a[k] = (d1 * c23[k] + d2 * c31[k] + d3 * c12[k]) / det;
  b = h[0] - (a[0] * p[0][0] + a[1] * p[0][1] + a[2] * p[0][2]);
  return true;
}

/// Spheres from scaled heights h' per point (via P.var or per point).
std::vector<double> spheresFromHeights(const MeshView& mesh, const Prepared& P, const std::vector<double>& hPoint)
{
  const Id nt = mesh.numberOfTets();
  std::vector<double> sph(static_cast<size_t>(4 * nt), 0.0);
  std::vector<unsigned char> ok(static_cast<size_t>(nt), 0);
  const double s = P.scale;
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      if (P.degenerate[t])
        continue;
      const Id* v = mesh.tets[t];
      Vec3 p[4];
      double h[4];
      for (int k = 0; k < 4; ++k)
      {
        p[k] = P.x(v[k]);
        h[k] = hPoint[v[k]];
      }
      double a[3], b;
      if (!liftedPlane(p, h, a, b))
        continue;
      // centre a/2, squared radius b + |a|^2/4 (scaled), then to mesh coordinates.
      const double r2 = b + 0.25 * (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      for (int c = 0; c < 3; ++c)
        sph[4 * t + c] = P.origin[c] + s * 0.5 * a[c];
      sph[4 * t + 3] = s * s * r2;
      ok[t] = 1;
    }
  });
  // Degenerate tets (and the rare double-degenerate one): the sphere of a
  // neighbour across the largest face, searched in the original adjacency.
  bool missing = false;
  for (Id t = 0; t < nt && !missing; ++t)
    missing = !ok[t];
  if (missing)
  {
    const FaceAdjacency adj = buildFaceAdjacency(mesh.tets, mesh.numberOfPoints());
    // Several passes so that chains of degenerate tets inherit too.
    for (int pass = 0; pass < 8 && missing; ++pass)
    {
      missing = false;
      for (Id t = 0; t < nt; ++t)
      {
        if (ok[t])
          continue;
        const Id* v = mesh.tets[t];
        double best = -1;
        Id bestN = -1;
        for (int f = 0; f < 4; ++f)
        {
          const Id n = adj.neighbor(t, f);
          if (n < 0 || !ok[n])
            continue;
          const Vec3 a = mesh.points[v[kTetFace[f][0]]], b = mesh.points[v[kTetFace[f][1]]],
                     c = mesh.points[v[kTetFace[f][2]]];
          const double area = norm(cross(sub(b, a), sub(c, a)));
          if (area > best)
          {
            best = area;
            bestN = n;
          }
        }
        if (bestN >= 0)
        {
          for (int c = 0; c < 4; ++c)
            sph[4 * t + c] = sph[4 * bestN + c];
          ok[t] = 2;
        }
        else
        {
          missing = true;
        }
      }
    }
    // Isolated degenerate tets: the circumsphere-free fallback, centre at the centroid.
    for (Id t = 0; t < nt; ++t)
    {
      if (ok[t])
        continue;
      const Id* v = mesh.tets[t];
      for (int c = 0; c < 3; ++c)
      {
        sph[4 * t + c] = 0.25 * (mesh.points[v[0]][c] + mesh.points[v[1]][c] + mesh.points[v[2]][c] + mesh.points[v[3]][c]);
      }
      sph[4 * t + 3] = 0.0;
    }
  }
  return sph;
}

// ------------------------------------------------------------------ exact checks

inline WPoint wpoint(const MeshView& mesh, Id p, double w)
{
  const Vec3 x = mesh.points[p];
  return WPoint(Point3(x[0], x[1], x[2]), w);
}

/// Exact: is lifted q strictly above the plane of lifted tet (p0..p3)?
/// (the tet is reordered positively first). orient = exact orientation of p0..p3.
bool liftedAbove(const MeshView& mesh, const Id p[4], int orient, Id q, const std::vector<double>& wPoint)
{
  WPoint a = wpoint(mesh, p[0], wPoint[p[0]]), b = wpoint(mesh, p[1], wPoint[p[1]]),
         c = wpoint(mesh, p[2], wPoint[p[2]]), d = wpoint(mesh, p[3], wPoint[p[3]]);
  if (orient < 0)
    std::swap(c, d);
  const WPoint e = wpoint(mesh, q, wPoint[q]);
  return CGAL::power_side_of_oriented_power_sphere(a, b, c, d, e) == CGAL::ON_NEGATIVE_SIDE;
}

Id certifyFaceRows(const MeshView& mesh, const Prepared& P, const std::vector<double>& wPoint)
{
  const Id n = static_cast<Id>(P.faceOf.size());
  return tbb::parallel_reduce(
    tbb::blocked_range<Id>(0, n, 2048), Id(0),
    [&](const tbb::blocked_range<Id>& r, Id acc) {
      for (Id i = r.begin(); i != r.end(); ++i)
      {
        const Id s = P.faceOf[i].first;
        const Id t = P.nbr[4 * s + P.faceOf[i].second];
        const Id* sv = mesh.tets[s];
        const Id pts[4] = { P.rep[sv[0]], P.rep[sv[1]], P.rep[sv[2]], P.rep[sv[3]] };
        const Prepared::Row& row = P.faceRows[i];
        const Id e = P.varPoint[row.v[0]];
        (void)t;
        if (!liftedAbove(mesh, pts, P.orient[s], e, wPoint))
          ++acc;
      }
      return acc;
    },
    std::plus<Id>());
}

// ------------------------------------------------------------------ regular triangulation (non-convex)

using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K, Vb0>;
using Cb = CGAL::Regular_triangulation_cell_base_3<K>;
using RTds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using RT = CGAL::Regular_triangulation_3<K, RTds>;

struct BoundaryRow
{
  Id tet;
  int var; // the vertex below the tet's plane
};

/// A row "lifted u above the plane of lifted tet t", normalised by the tet's
/// mean squared edge length.
bool boundaryRow(const MeshView& mesh, const Prepared& P, Id t, int u, Prepared::Row& row)
{
  const Id* v = mesh.tets[t];
  const Id pts[4] = { P.rep[v[0]], P.rep[v[1]], P.rep[v[2]], P.rep[v[3]] };
  const int vars[4] = { P.var[v[0]], P.var[v[1]], P.var[v[2]], P.var[v[3]] };
  double L2 = 0.0;
  for (int e = 0; e < 6; ++e)
  {
    const Vec3 r = sub(P.x(pts[kTetEdge[e][0]]), P.x(pts[kTetEdge[e][1]]));
    L2 += dot(r, r) / 6.0;
  }
  return makeRow(P, vars, pts, u, P.varPoint[u], L2 > 0 ? L2 : 1.0, row);
}

/// Builds the regular triangulation of the weighted points (scaled
/// coordinates, weight -d) and, for every boundary tet that is not one of its
/// cells, finds the lowest vertex relative to the tet's lifted plane by
/// descent on the regular triangulation (a linear function on the vertices
/// of the lower convex hull: a local minimum is the global one).
/// Returns the boundary tets that are not regular cells; appends new rows
/// (tet, vertex) whose value is below `threshold`.
Id boundaryCheck(const MeshView& mesh, const Prepared& P, const std::vector<double>& dVar, double threshold,
  std::vector<BoundaryRow>& newRows, const Monitor& m)
{
  const int nv = P.numberOfVariables();
  std::vector<std::pair<WPoint, int>> wp;
  wp.reserve(static_cast<size_t>(nv));
  for (int j = 0; j < nv; ++j)
  {
    const Vec3 x = P.x(P.varPoint[j]);
    wp.emplace_back(WPoint(Point3(x[0], x[1], x[2]), -dVar[j]), j);
  }
  RT rt;
  rt.insert(wp.begin(), wp.end());
  m.checkAbort();
  std::vector<RT::Vertex_handle> handle(static_cast<size_t>(nv));
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    handle[v->info()] = v;

  Id notRegular = 0;
  std::vector<RT::Vertex_handle> adjv;
  ProgressTicker ticker(m, "lifting: boundary tets", P.nTets);
  for (Id t = 0; t < P.nTets; ++t)
  {
    ticker.tick(t);
    if (!P.boundaryTet[t])
      continue;
    const Id* v = mesh.tets[t];
    int vars[4];
    RT::Vertex_handle vh[4];
    bool allPresent = true;
    for (int k = 0; k < 4; ++k)
    {
      vars[k] = P.var[v[k]];
      vh[k] = handle[vars[k]];
      allPresent = allPresent && vh[k] != RT::Vertex_handle();
    }
    RT::Cell_handle ch;
    int i0, i1, i2, i3;
    if (allPresent && rt.is_cell(vh[0], vh[1], vh[2], vh[3], ch, i0, i1, i2, i3))
      continue;
    ++notRegular;
    // f(u): height of lifted u above the plane of lifted t (row value).
    Prepared::Row row;
    auto f = [&](int j) {
      if (j == vars[0] || j == vars[1] || j == vars[2] || j == vars[3])
        return 0.0;
      return boundaryRow(mesh, P, t, j, row) ? rowValue(row, dVar) : 0.0;
    };
    RT::Vertex_handle cur;
    for (int k = 0; k < 4 && cur == RT::Vertex_handle(); ++k)
      if (vh[k] != RT::Vertex_handle())
        cur = vh[k];
    if (cur == RT::Vertex_handle())
    {
      Vec3 c{ 0, 0, 0 };
      for (int k = 0; k < 4; ++k)
        c = add(c, scale(P.x(v[k]), 0.25));
      RT::Cell_handle loc = rt.locate(WPoint(Point3(c[0], c[1], c[2]), 0.0));
      for (int k = 0; k < 4; ++k)
        if (!rt.is_infinite(loc->vertex(k)))
        {
          cur = loc->vertex(k);
          break;
        }
    }
    if (cur == RT::Vertex_handle())
      continue;
    double fc = f(cur->info());
    for (int guard = 0; guard < 100000; ++guard)
    {
      adjv.clear();
      rt.finite_adjacent_vertices(cur, std::back_inserter(adjv));
      RT::Vertex_handle best = cur;
      double fb = fc;
      for (const auto& u : adjv)
      {
        const double fu = f(u->info());
        if (fu < fb)
        {
          fb = fu;
          best = u;
        }
      }
      if (best == cur)
        break;
      cur = best;
      fc = fb;
    }
    const int u = cur->info();
    if (fc < threshold && u != vars[0] && u != vars[1] && u != vars[2] && u != vars[3])
      newRows.push_back({ t, u });
  }
  ticker.done();
  return notRegular;
}

// ------------------------------------------------------------------ LP

/// min sum (u + v) s.t. rows: sum_k c_k sigma_k (u - v)_k >= rhs, u, v >= 0;
/// the correction of variable j is sigma_j (u_j - v_j). sigma_j = 1 / (the
/// largest coefficient of j in any face row): corrections are measured in
/// the local scale (rows of tiny cells have coefficients ~ 1/L^2), which keeps
/// the LP well scaled when cell sizes vary by orders of magnitude.
struct LP
{
  ClpSimplex model;
  int nv = 0;
  std::vector<double> sigma;
  Id iterations = 0;

  LP(const std::vector<double>& columnScale, int logLevel)
    : nv(static_cast<int>(columnScale.size()))
    , sigma(columnScale)
  {
    model.setLogLevel(logLevel);
    std::vector<double> lo(static_cast<size_t>(2 * nv), 0.0), up(static_cast<size_t>(2 * nv), COIN_DBL_MAX),
      obj(static_cast<size_t>(2 * nv), 1.0);
    std::vector<CoinBigIndex> starts(static_cast<size_t>(2 * nv + 1), 0);
    model.loadProblem(2 * nv, 0, starts.data(), nullptr, nullptr, lo.data(), up.data(), obj.data(), nullptr, nullptr);
    model.setOptimizationDirection(1.0);
  }

  /// Adds rows sum c_k d_k >= rhs (d the correction), each scaled to a largest entry of 1.
  void addRows(const std::vector<Prepared::Row>& rows, const std::vector<double>& rhs)
  {
    std::vector<double> up(rhs.size(), COIN_DBL_MAX);
    addRows(rows, rhs, up);
  }
  /// Adds rows lo <= sum c_k d_k <= up.
  void addRows(const std::vector<Prepared::Row>& rows, const std::vector<double>& rhs, const std::vector<double>& rup)
  {
    const int n = static_cast<int>(rows.size());
    if (n == 0)
      return;
    std::vector<CoinBigIndex> starts(static_cast<size_t>(n + 1));
    std::vector<int> cols;
    std::vector<double> el;
    cols.reserve(static_cast<size_t>(10 * n));
    el.reserve(static_cast<size_t>(10 * n));
    std::vector<double> lo(static_cast<size_t>(n)), up(static_cast<size_t>(n), COIN_DBL_MAX);
    for (int i = 0; i < n; ++i)
    {
      starts[i] = static_cast<CoinBigIndex>(cols.size());
      int vs[5];
      double cs[5];
      int k = 0;
      for (int j = 0; j < 5; ++j)
      {
        int found = -1;
        for (int q = 0; q < k; ++q)
          if (vs[q] == rows[i].v[j])
            found = q;
        if (found >= 0)
          cs[found] += rows[i].c[j];
        else
        {
          vs[k] = rows[i].v[j];
          cs[k] = rows[i].c[j];
          ++k;
        }
      }
      double mx = 0.0;
      for (int q = 0; q < k; ++q)
      {
        cs[q] *= sigma[vs[q]];
        mx = std::max(mx, std::fabs(cs[q]));
      }
      const double f = mx > 0 ? 1.0 / mx : 1.0;
      for (int q = 0; q < k; ++q)
      {
        if (cs[q] == 0.0)
          continue;
        cols.push_back(vs[q]);
        el.push_back(f * cs[q]);
        cols.push_back(vs[q] + nv);
        el.push_back(-f * cs[q]);
      }
      lo[i] = f * rhs[i];
      up[i] = rup[i] >= COIN_DBL_MAX ? COIN_DBL_MAX : f * rup[i];
    }
    starts[n] = static_cast<CoinBigIndex>(cols.size());
    model.addRows(n, lo.data(), up.data(), starts.data(), cols.data(), el.data());
  }

  /// 0 optimal, 1 infeasible, other: Clp's status (stopped).
  int solve(double secondsLeft)
  {
    if (secondsLeft > 0)
      model.setMaximumSeconds(secondsLeft);
    model.initialSolve();
    iterations += model.numberIterations();
    int status = model.status();
    if (status == 0 && model.numberPrimalInfeasibilities() > 0)
    {
      model.primal(1);
      iterations += model.numberIterations();
      status = model.status();
    }
    return status;
  }

  /// The correction (in height units) of every variable.
  void correction(std::vector<double>& d) const
  {
    const double* x = model.getColSolution();
    d.resize(static_cast<size_t>(nv));
    for (int j = 0; j < nv; ++j)
      d[j] = sigma[j] * (x[j] - x[j + nv]);
  }
};

// ------------------------------------------------------------------ relaxation

struct RelaxResult
{
  bool converged = false;
  bool stalled = false;
  Id sweeps = 0;
  Id projections = 0;
  Id remaining = 0;
  double seconds = 0;
  double scanSeconds = 0;
};

/// Local repair by relaxation for linear inequalities (Agmon, Motzkin and
/// Schoenberg; over-relaxed Gauss-Seidel sweeps over the violated rows): each
/// row below `accept` is projected towards value = target (step times
/// omega), then every row is re-checked. For a feasible system it ends after
/// finitely many projections (target > accept leaves room); it is stopped
/// when the number of violated rows stops shrinking (compared at sweeps
/// 2^k * 1000), at maxSweeps or at the deadline.
RelaxResult relaxSweeps(const std::vector<Prepared::Row>& rows, std::vector<double>& d, double target, double accept,
  double omega, double deadline, Id maxSweeps, bool stallDetection, const Timer& clock, const Monitor& m)
{
  RelaxResult R;
  Timer t;
  const Id nr = static_cast<Id>(rows.size());
  std::vector<double> inv(static_cast<size_t>(nr), 0.0);
  tbb::parallel_for(tbb::blocked_range<Id>(0, nr, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      double q = 0;
      for (int k = 0; k < 5; ++k)
        q += rows[i].c[k] * rows[i].c[k];
      inv[i] = q > 0 ? omega / q : 0.0;
    }
  });
  // Stall test at sweeps c = 8000, 16000, ...: the fewest violated rows seen
  // in [c/2, c) must be below 98% of the fewest in [c/4, c/2). (The count
  // often rises first, while corrections spread, then falls.)
  Id checkpoint = 8000;
  Id minPrev = std::numeric_limits<Id>::max(), minCur = std::numeric_limits<Id>::max();
  for (;;)
  {
    Timer tscan;
    std::vector<Id> bad = violatedRows(rows, d, accept, nullptr);
    R.scanSeconds += tscan.seconds();
    R.remaining = static_cast<Id>(bad.size());
    if (bad.empty())
    {
      R.converged = true;
      break;
    }
    if (R.sweeps >= checkpoint / 4 && R.sweeps < checkpoint / 2)
      minPrev = std::min(minPrev, R.remaining);
    else if (R.sweeps >= checkpoint / 2)
      minCur = std::min(minCur, R.remaining);
    if (R.sweeps == checkpoint)
    {
      if (stallDetection && static_cast<double>(minCur) >= 0.98 * static_cast<double>(minPrev))
      {
        R.stalled = true;
        break;
      }
      checkpoint *= 2;
      minPrev = minCur; // approximately the window [c/4, c/2) of the next checkpoint
      minCur = std::numeric_limits<Id>::max();
    }
    if ((maxSweeps > 0 && R.sweeps >= maxSweeps) || (deadline > 0 && clock.seconds() > deadline))
      break;
    if ((R.sweeps & 63) == 0)
    {
      m.checkAbort();
      m.message(LogLevel::Debug, "relaxation sweep " + std::to_string(R.sweeps) + ": " + std::to_string(bad.size()) + " rows violated");
    }
    // Two passes over the violated rows per scan of all rows (the scan is the
    // expensive part; a row fixed in the first pass is skipped in the second).
    for (int pass = 0; pass < 2; ++pass)
      for (const Id i : bad)
      {
        const Prepared::Row& r = rows[i];
        const double v = rowValue(r, d);
        if (v >= accept)
          continue;
        const double step = (target - v) * inv[i];
        for (int k = 0; k < 5; ++k)
          d[r.v[k]] += step * r.c[k];
        ++R.projections;
      }
    ++R.sweeps;
  }
  R.seconds = t.seconds();
  return R;
}

// ------------------------------------------------------------------ constraint generation

struct CGResult
{
  int status = 2;           // 0 solved, 1 infeasible (Farkas ray checked), 2 stopped
  std::vector<double> d;    // base + correction
  Id rows = 0;
  Id iterations = 0;
  int rounds = 0;
  double seconds = 0;
  double farkasResidual = -1; // relative residual of the infeasibility ray (-1: none)
  std::string why;
};

/// Checks Clp's infeasibility ray y of rows lo <= A x (x >= 0 here): a
/// certificate needs y >= 0, y^T A <= 0 and y^T lo > 0. Returns the relative
/// residual max(y^T A)_+ / (|y| |A|) when y^T lo > 0, else -1.
double checkFarkas(ClpSimplex& model)
{
  double* ray = model.infeasibilityRay();
  if (!ray)
    return -1;
  const int nr = model.numberRows(), nc = model.numberColumns();
  const CoinPackedMatrix* A = model.matrix();
  const double* lo = model.rowLower();
  double best = -1;
  for (int sign = -1; sign <= 1; sign += 2)
  {
    std::vector<double> y(static_cast<size_t>(nr));
    double yn = 0, gap = 0, neg = 0;
    for (int i = 0; i < nr; ++i)
    {
      y[i] = sign * ray[i];
      neg = std::max(neg, -y[i]);
      if (y[i] < 0)
        y[i] = 0;
      yn = std::max(yn, y[i]);
      gap += y[i] * lo[i];
    }
    if (!(yn > 0) || !(gap > 0))
      continue;
    double worst = 0, amax = 0;
    for (int j = 0; j < nc; ++j)
    {
      double s = 0;
      for (CoinBigIndex k = A->getVectorStarts()[j]; k < A->getVectorStarts()[j] + A->getVectorLengths()[j]; ++k)
      {
        s += y[A->getIndices()[k]] * A->getElements()[k];
        amax = std::max(amax, std::fabs(A->getElements()[k]));
      }
      worst = std::max(worst, s);
    }
    const double res = std::max(worst, neg) / (yn * std::max(amax, 1e-300));
    // The certificate must also beat the residual: y^T lo relative to |y|.
    if (gap / yn > 10 * res && (best < 0 || res < best))
      best = res;
  }
  delete[] ray;
  return best;
}

/// Finds d = base + correction with every row >= accept, by constraint
/// generation: rows below `accept` enter an L1-minimal-correction LP with the
/// margin; the solution is re-checked against all rows and the violated ones
/// added, until none is. A fresh Clp model each round, solved by
/// initialSolve (presolve + dual simplex), which behaved where dual() from a
/// warm start claimed false infeasibilities on these (badly conditioned)
/// rows. An infeasible restricted LP proves the whole system infeasible; its
/// Farkas ray is checked numerically before it is believed.
CGResult constraintGeneration(const std::vector<Prepared::Row>& allRows, const std::vector<double>& base, double margin,
  double accept, int maxRounds, double deadline, const Timer& clock, int logLevel, const Monitor& m)
{
  const int nv = static_cast<int>(base.size());
  const Id nr = static_cast<Id>(allRows.size());
  CGResult R;
  R.d = base;
  Timer t;
  std::vector<unsigned char> inLP(static_cast<size_t>(nr), 0);
  std::vector<double> colScale(static_cast<size_t>(nv), 0.0);
  for (const auto& r : allRows)
    for (int k = 0; k < 5; ++k)
      colScale[r.v[k]] = std::max(colScale[r.v[k]], std::fabs(r.c[k]));
  for (double& c : colScale)
    c = c > 0 && std::isfinite(c) ? 1.0 / c : 1.0;
  std::vector<Prepared::Row> lpRows;
  std::vector<double> lo;
  std::vector<Id> todo = violatedRows(allRows, base, accept, &inLP);
  std::vector<double> delta;
  for (;;)
  {
    m.checkAbort();
    if (todo.empty())
    {
      R.status = 0;
      break;
    }
    if (R.rounds >= maxRounds)
    {
      R.why = "stopped after " + std::to_string(R.rounds) + " LP rounds";
      break;
    }
    double left = 0;
    if (deadline > 0)
    {
      left = deadline - clock.seconds();
      if (left <= 0)
      {
        R.why = "time limit reached";
        break;
      }
    }
    for (Id i : todo)
    {
      inLP[i] = 1;
      lpRows.push_back(allRows[i]);
      lo.push_back(margin - rowValue(allRows[i], base));
    }
    R.rows = static_cast<Id>(lpRows.size());
    LP lp(colScale, logLevel);
    lp.addRows(lpRows, lo);
    const int status = lp.solve(left);
    R.iterations += lp.iterations;
    ++R.rounds;
    if (logLevel > 0)
      m.info("lifting LP round " + std::to_string(R.rounds) + ": " + std::to_string(R.rows) + " rows, status " +
        std::to_string(status) + ", " + std::to_string(R.iterations) + " iterations, " + std::to_string(clock.seconds()) + " s");
    if (status == 1)
    {
      R.farkasResidual = checkFarkas(lp.model);
      if (R.farkasResidual < 0)
      {
        // Presolve can detect infeasibility without leaving a ray: solve
        // again without it (dual, then primal simplex) to get one.
        for (int pass = 0; pass < 2 && R.farkasResidual < 0; ++pass)
        {
          if (pass == 0)
            lp.model.dual(0);
          else
            lp.model.primal(0);
          R.iterations += lp.model.numberIterations();
          if (lp.model.status() == 1)
            R.farkasResidual = checkFarkas(lp.model);
        }
      }
      if (R.farkasResidual >= 0 && R.farkasResidual < 1e-6)
      {
        R.status = 1;
        R.why = " (Farkas ray residual " + std::to_string(R.farkasResidual) + ")";
      }
      else
      {
        R.why = "LP claims infeasibility but its Farkas ray does not check";
      }
      break;
    }
    if (status != 0)
    {
      R.why = "LP stopped (Clp status " + std::to_string(status) + ")";
      break;
    }
    lp.correction(delta);
    for (int j = 0; j < nv; ++j)
      R.d[j] = base[j] + delta[j];
    todo = violatedRows(allRows, R.d, accept, &inLP);
  }
  R.seconds = t.seconds();
  return R;
}

} // namespace

// ------------------------------------------------------------------ public

std::vector<double> powerSpheres(const MeshView& mesh, const std::vector<double>& weights, const Monitor& m)
{
  checkInput(mesh);
  if (static_cast<Id>(weights.size()) != mesh.numberOfPoints())
  {
    throw Error("power spheres: " + std::to_string(weights.size()) + " weights for " +
      std::to_string(mesh.numberOfPoints()) + " points");
  }
  Prepared P;
  prepare(mesh, P, false, m);
  // Scaled heights h' = |x'|^2 - w / s^2 (w = |x|^2 - h in mesh coordinates,
  // up to the affine difference between the two paraboloids).
  std::vector<double> h(static_cast<size_t>(P.nPoints));
  const double s2 = P.scale * P.scale;
  for (Id i = 0; i < P.nPoints; ++i)
  {
    const Vec3 x = P.x(i);
    h[i] = dot(x, x) - weights[i] / s2;
  }
  return spheresFromHeights(mesh, P, h);
}

Id countLiftingFailures(const MeshView& mesh, const std::vector<double>& weights, Id* faces, const Monitor& m)
{
  checkInput(mesh);
  if (static_cast<Id>(weights.size()) != mesh.numberOfPoints())
  {
    throw Error("lifting check: " + std::to_string(weights.size()) + " weights for " +
      std::to_string(mesh.numberOfPoints()) + " points");
  }
  Prepared P;
  prepare(mesh, P, true, m);
  // Weights of merged points: those of their representative.
  std::vector<double> w(weights);
  for (Id i = 0; i < P.nPoints; ++i)
    w[i] = weights[P.rep[i]];
  if (faces)
    *faces = static_cast<Id>(P.faceRows.size());
  return certifyFaceRows(mesh, P, w);
}

LiftingResult computeLifting(const MeshView& mesh, const LiftingOptions& opt, const Monitor& m)
{
  Timer total;
  checkInput(mesh);
  if (!opt.startHeights.empty())
  {
    if (static_cast<Id>(opt.startHeights.size()) != mesh.numberOfPoints())
    {
      throw Error("lifting: " + std::to_string(opt.startHeights.size()) + " start heights for " +
        std::to_string(mesh.numberOfPoints()) + " points");
    }
    for (const double h : opt.startHeights)
      if (!std::isfinite(h))
        throw Error("lifting: a start height is not finite");
  }
  if (opt.grid.valid())
  {
    const Id nGrid = opt.grid.dims[0] * opt.grid.dims[1] * opt.grid.dims[2];
    if (opt.grid.gridIndex.empty() ? mesh.numberOfPoints() != nGrid
                                   : static_cast<Id>(opt.grid.gridIndex.size()) != 3 * mesh.numberOfPoints())
    {
      throw Error("lifting: the grid origin does not match the mesh (" + std::to_string(mesh.numberOfPoints()) +
        " points, " + std::to_string(opt.grid.gridIndex.size()) + " grid index values, grid of " +
        std::to_string(nGrid) + " points)");
    }
    for (size_t i = 0; i < opt.grid.gridIndex.size(); ++i)
      if (opt.grid.gridIndex[i] < 0 || opt.grid.gridIndex[i] >= opt.grid.dims[i % 3])
        throw Error("lifting: grid index of point " + std::to_string(i / 3) + " out of range");
  }
  LiftingResult R;
  LiftingStats& S = R.stats;
  S.points = mesh.numberOfPoints();
  S.tets = mesh.numberOfTets();
  if (S.tets == 0)
  {
    R.projectivity = Projectivity::Projective;
    R.global = Projectivity::Projective;
    R.certified = true;
    R.delaunay = true;
    R.weights.assign(static_cast<size_t>(S.points), 0.0);
    R.message = "empty mesh";
    return R;
  }

  Prepared P;
  {
    Timer t;
    m.report(0.0, "lifting: setup");
    prepare(mesh, P, true, m);
    S.secondsSetup = t.seconds();
  }
  R.degenerate = P.degenerate;
  S.mergedPoints = P.merged;
  S.degenerateTets = std::count(P.degenerate.begin(), P.degenerate.end(), 1);
  S.internalFaces = static_cast<Id>(P.faceRows.size());
  S.boundaryTets = std::count(P.boundaryTet.begin(), P.boundaryTet.end(), 1);
  S.nonManifoldFaces = P.nonManifold;
  const int nv = P.numberOfVariables();
  S.lpColumns = 2 * nv;
  m.checkAbort();

  // Delaunay test of every internal face (exact), on representative positions.
  std::vector<signed char> side(P.faceRows.size(), 0);
  {
    Timer t;
    m.report(0.05, "lifting: Delaunay test");
    const Id n = static_cast<Id>(P.faceRows.size());
    tbb::parallel_for(tbb::blocked_range<Id>(0, n, 2048), [&](const tbb::blocked_range<Id>& r) {
      for (Id i = r.begin(); i != r.end(); ++i)
      {
        const Id s = P.faceOf[i].first;
        const Id* sv = mesh.tets[s];
        Vec3 a = mesh.points[P.rep[sv[0]]], b = mesh.points[P.rep[sv[1]]], c = mesh.points[P.rep[sv[2]]],
             d = mesh.points[P.rep[sv[3]]];
        if (P.orient[s] < 0)
          std::swap(c, d);
        const Vec3 e = mesh.points[P.varPoint[P.faceRows[i].v[0]]];
        side[i] = static_cast<signed char>(sideOfSphereExact(a, b, c, d, e));
      }
    });
    for (signed char sd : side)
    {
      if (sd >= 0)
        ++S.paraboloidViolations;
      if (sd == 0)
        ++S.delaunayTies;
    }
    S.secondsDelaunayTest = t.seconds();
  }

  // ---- convexity of the domain: every boundary edge convex (or flat) and
  // the boundary one connected surface. Then local convexity is global.
  {
    Timer t;
    S.convex = boundaryIsConvex(mesh, P, &S.boundaryFaces);
    S.secondsSetup += t.seconds();
  }
  const bool convexCheckNeeded = opt.nonConvex && !S.convex;
  const double deadline = opt.timeLimit > 0 ? opt.timeLimit : 0.0;

  std::vector<double> dVar(static_cast<size_t>(nv), 0.0);
  auto finish = [&](const std::vector<double>& d) {
    R.weights.assign(static_cast<size_t>(S.points), 0.0);
    std::vector<double> hPoint(static_cast<size_t>(S.points), 0.0);
    const double s2 = P.scale * P.scale;
    for (Id i = 0; i < S.points; ++i)
    {
      const Vec3 x = P.x(i);
      const int j = P.var[i];
      const double dj = j >= 0 ? d[j] : 0.0;
      R.weights[i] = dj != 0.0 ? -s2 * dj : 0.0;
      hPoint[i] = dot(x, x) + dj;
    }
    S.correctedPoints = 0;
    for (int j = 0; j < nv; ++j)
      S.correctedPoints += d[j] != 0.0 ? 1 : 0;
    R.spheres = spheresFromHeights(mesh, P, hPoint);
  };

  // ---- fast path
  if (opt.delaunayFastPath && S.paraboloidViolations == 0)
  {
    bool ok = true;
    if (convexCheckNeeded)
    {
      Timer t;
      std::vector<BoundaryRow> rows;
      S.boundaryTetsNotRegular = boundaryCheck(mesh, P, dVar, 0.0, rows, m);
      S.boundaryRounds = 1;
      S.secondsBoundary = t.seconds();
      ok = S.boundaryTetsNotRegular == 0;
    }
    if (ok)
    {
      R.delaunay = true;
      R.projectivity = Projectivity::Projective;
      R.global = S.convex || convexCheckNeeded ? Projectivity::Projective : Projectivity::Unknown;
      finish(dVar);
      S.certifiedRows = S.internalFaces;
      R.certified = true; // the exact Delaunay test is the certificate
      S.secondsTotal = total.seconds();
      R.message = "Delaunay: every internal face passes the strict local Delaunay test; paraboloid lifting, no LP";
      if (!S.convex)
        R.message += convexCheckNeeded ? "; non-convex, every boundary tet is a Delaunay cell" : "; non-convex (not checked)";
      m.report(1.0, "lifting");
      return R;
    }
  }

  const double eps = opt.margin > 0 ? opt.margin : 3e-3;
  const double accept = opt.acceptMargin;
  std::vector<Prepared::Row> rows = P.faceRows; // face rows, then boundary rows
  std::vector<Id> rowTet;                         // tet of each boundary row
  const Id nFace = static_cast<Id>(rows.size());

  // ---- start: the paraboloid, or the paraboloid plus a small concave
  // function of the point index, p_v = -(v/n)^2, which breaks cospherical
  // ties the way a pulling triangulation in index order does (the Kuhn split
  // of a structured grid in VTK's point order is one: the mixed second
  // differences of p are negative along increasing index). The factor that
  // leaves the fewest rows below `accept` is kept.
  {
    Timer t;
    auto countBelow = [&](const std::vector<double>& d) {
      return tbb::parallel_reduce(
        tbb::blocked_range<Id>(0, nFace, 4096), Id(0),
        [&](const tbb::blocked_range<Id>& r, Id acc) {
          for (Id i = r.begin(); i != r.end(); ++i)
            acc += rowValue(rows[i], d) < accept ? 1 : 0;
          return acc;
        },
        std::plus<Id>());
    };
    Id best = countBelow(dVar);
    double bestEta = 0.0;
    if (opt.indexPerturbation && best > 0)
    {
      std::vector<double> pIdx(static_cast<size_t>(nv)), d(static_cast<size_t>(nv));
      const double n = static_cast<double>(std::max<Id>(1, S.points));
      for (int j = 0; j < nv; ++j)
      {
        const double v = static_cast<double>(P.varPoint[j]) / n;
        pIdx[j] = -v * v;
      }
      for (double eta = 1e-2; eta > 1e-13; eta *= 0.1)
      {
        for (int j = 0; j < nv; ++j)
          d[j] = eta * pIdx[j];
        const Id c = countBelow(d);
        if (c < best)
        {
          best = c;
          bestEta = eta;
        }
      }
      for (int j = 0; j < nv; ++j)
        dVar[j] = bestEta * pIdx[j];
    }
    S.startPerturbation = bestEta;
    // h = |x'|^2 + beta * hint: beta from the ratio of the typical row
    // values of the paraboloid and of the hint (90th percentiles: on a Kuhn
    // split of a regular grid most paraboloid rows are ties, about 0), over
    // 13 decades around it; and the hint alone (h = beta * hint, the
    // paraboloid subtracted), the limit of large beta. Returns the fewest
    // rows below `accept` and the corrections d in `bestD`.
    auto scanHint = [&](const std::vector<double>& hintPoint, std::vector<double>& bestD, double& bestBeta) {
      std::vector<double> hint(static_cast<size_t>(nv)), d(static_cast<size_t>(nv));
      for (int j = 0; j < nv; ++j)
        hint[j] = hintPoint[static_cast<size_t>(P.varPoint[j])];
      const Id sampleStep = std::max<Id>(1, nFace / 4096);
      std::vector<double> par, hv;
      for (Id i = 0; i < nFace; i += sampleStep)
      {
        const Prepared::Row& r = rows[i];
        double v = 0;
        for (int k = 0; k < 5; ++k)
          v += r.c[k] * (hint[r.v[k]] - hint[r.v[0]]);
        par.push_back(std::fabs(r.par));
        hv.push_back(std::fabs(v));
      }
      double ratio = 1.0;
      if (!par.empty())
      {
        const size_t q = (9 * par.size()) / 10;
        std::nth_element(par.begin(), par.begin() + q, par.end());
        std::nth_element(hv.begin(), hv.begin() + q, hv.end());
        if (hv[q] > 0 && par[q] > 0)
          ratio = par[q] / hv[q];
      }
      Id bestHint = std::numeric_limits<Id>::max();
      bestBeta = 0;
      for (int e = -6; e <= 7; ++e)
      {
        const double beta = ratio * std::pow(10.0, std::min(e, 6));
        for (int j = 0; j < nv; ++j)
        {
          d[j] = beta * hint[j];
          if (e == 7) // the hint alone
          {
            const Vec3 x = P.x(P.varPoint[j]);
            d[j] -= dot(x, x);
          }
        }
        const Id c = countBelow(d);
        if (c < bestHint)
        {
          bestHint = c;
          bestBeta = beta;
          bestD = d;
        }
      }
      return bestHint;
    };
    auto tryHint = [&](const std::vector<double>& hintPoint, int source, Id& violations) {
      double beta = 0;
      std::vector<double> d;
      violations = scanHint(hintPoint, d, beta);
      if (violations < best)
      {
        best = violations;
        S.startPerturbation = 0;
        S.startHeightsFactor = beta;
        S.startSource = source;
        dVar = std::move(d);
      }
    };
    if (!opt.startHeights.empty() && best > 0)
      tryHint(opt.startHeights, 1, S.startHeightsViolations);
    if (opt.grid.valid() && best > 0)
    {
      const std::vector<double> H = structuredLiftingHeights(opt.grid.dims, opt.grid.split);
      std::vector<double> h(static_cast<size_t>(S.points));
      const std::vector<int>& g = opt.grid.gridIndex;
      for (Id p = 0; p < S.points; ++p)
        h[p] = g.empty() ? H[p]
                         : H[static_cast<size_t>(g[3 * p] + opt.grid.dims[0] * (g[3 * p + 1] + opt.grid.dims[1] * g[3 * p + 2]))];
      tryHint(h, 2, S.gridHeightsViolations);
    }
    if (opt.grid.valid() && opt.smoothBasisStart && best > 0)
    {
      Timer tb;
      m.report(0.06, "lifting: smooth-basis start");
      BasisLiftingOptions bo = opt.basis;
      if (deadline > 0)
      {
        const double left = std::max(1e-3, deadline - total.seconds());
        bo.timeLimit = bo.timeLimit > 0 ? std::min(bo.timeLimit, left) : left;
      }
      const std::vector<double> h = smoothBasisLiftingHeights(mesh, opt.grid, bo, &S.basis, m);
      if (!h.empty())
        tryHint(h, 3, S.basisViolations);
      S.secondsBasis = tb.seconds();
      m.message(LogLevel::Info, "smooth-basis start: " + S.basis.message + "; " + std::to_string(S.basisViolations) +
        " rows violated, " + std::to_string(S.secondsBasis) + " s");
    }
    S.startViolations = best;
    S.secondsCheck += t.seconds() - S.secondsBasis;
  }

  Projectivity local = Projectivity::Unknown, global = Projectivity::Unknown;
  std::vector<double> dLocal;
  bool haveLocal = false;
  bool boundaryPhase = false;
  std::string why;
  std::unordered_set<std::uint64_t> boundaryIn;
  for (;;)
  {
    // 1. Local repair: relaxation.
    m.report(0.1, "lifting: relaxation");
    RelaxResult rr =
      relaxSweeps(rows, dVar, eps, accept, opt.relaxOmega, deadline, opt.maxSweeps, opt.stallDetection, total, m);
    S.relaxSweeps += rr.sweeps;
    S.relaxProjections += rr.projections;
    S.secondsRelax += rr.seconds;
    m.message(LogLevel::Info, "relaxation: " + std::to_string(rr.sweeps) + " sweeps, " + std::to_string(rr.seconds) +
      " s of which scanning " + std::to_string(rr.scanSeconds) + " s");
    bool solved = rr.converged;
    if (!solved && rr.remaining > opt.maxLPRows)
    {
      why = std::string(rr.stalled ? "the relaxation stalled" : "the relaxation was stopped") + " after " +
        std::to_string(rr.sweeps) + " sweeps with " + std::to_string(rr.remaining) +
        " rows violated, too many for the LP (maxLPRows " + std::to_string(opt.maxLPRows) + ")";
      break;
    }
    if (!solved)
    {
      // 2. LP (Clp) from where the relaxation stopped.
      m.report(0.6, "lifting: LP");
      CGResult lr = constraintGeneration(rows, dVar, eps, accept, opt.maxRounds, deadline, total, opt.lpLogLevel, m);
      S.rounds += lr.rounds;
      S.lpIterations += lr.iterations;
      S.lpRows = lr.rows;
      S.secondsLP += lr.seconds;
      S.farkasResidual = lr.farkasResidual;
      if (lr.status == 0)
      {
        dVar = lr.d;
        solved = true;
      }
      else if (lr.status == 1)
      {
        if (!boundaryPhase)
        {
          local = global = Projectivity::NotProjective;
          why = "LP infeasible on " + std::to_string(lr.rows) + " of " + std::to_string(S.internalFaces) +
            " face rows: not projective" + lr.why;
        }
        else
        {
          global = Projectivity::NotProjective;
          why = "the boundary constraints are infeasible: locally projective, not a subcomplex of a regular "
                "triangulation" + lr.why;
        }
        break;
      }
      else
      {
        why = (rr.stalled ? "relaxation stalled, " : "relaxation stopped, ") + lr.why;
        break;
      }
    }
    if (!boundaryPhase)
      local = Projectivity::Projective;
    dLocal = dVar;
    haveLocal = true;
    if (!convexCheckNeeded)
    {
      global = S.convex ? Projectivity::Projective : Projectivity::Unknown;
      break;
    }
    // 3. Non-convex: boundary tets must be cells of the regular triangulation.
    boundaryPhase = true;
    if (S.boundaryRounds >= opt.maxBoundaryRounds)
    {
      why = "boundary rounds exhausted";
      break;
    }
    m.report(0.8, "lifting: boundary");
    Timer tb;
    std::vector<BoundaryRow> found;
    S.boundaryTetsNotRegular = boundaryCheck(mesh, P, dVar, accept, found, m);
    ++S.boundaryRounds;
    Id added = 0;
    for (const BoundaryRow& br : found)
    {
      const std::uint64_t key = static_cast<std::uint64_t>(br.tet) * 0x100000000ULL + static_cast<std::uint64_t>(br.var);
      if (!boundaryIn.insert(key).second)
        continue;
      Prepared::Row row;
      if (!boundaryRow(mesh, P, br.tet, br.var, row))
        continue;
      rows.push_back(row);
      rowTet.push_back(br.tet);
      ++added;
    }
    S.lpBoundaryRows = static_cast<Id>(rows.size()) - nFace;
    S.secondsBoundary += tb.seconds();
    if (added == 0)
    {
      if (S.boundaryTetsNotRegular == 0)
        global = Projectivity::Projective;
      else
        why = std::to_string(S.boundaryTetsNotRegular) +
          " boundary tets are not cells of the regular triangulation but no vertex below their plane was found";
      break;
    }
  }
  R.projectivity = local;
  R.global = global;
  if (haveLocal)
    finish(global == Projectivity::Projective ? dVar : dLocal);
  else if (local != Projectivity::NotProjective)
    finish(dVar); // best effort (not a lifting)

  // ---- exact certificate
  if (opt.certify && !R.weights.empty())
  {
    Timer t;
    m.report(0.95, "lifting: certificate");
    S.certificateFailures = certifyFaceRows(mesh, P, R.weights);
    S.certifiedRows = S.internalFaces;
    if (global == Projectivity::Projective && convexCheckNeeded)
    {
      for (size_t i = 0; i < rowTet.size(); ++i)
      {
        const Id* v = mesh.tets[rowTet[i]];
        const Id pts[4] = { P.rep[v[0]], P.rep[v[1]], P.rep[v[2]], P.rep[v[3]] };
        ++S.certifiedRows;
        if (!liftedAbove(mesh, pts, P.orient[rowTet[i]], P.varPoint[rows[nFace + i].v[0]], R.weights))
          ++S.certificateFailures;
      }
    }
    R.certified = S.certificateFailures == 0 && local == Projectivity::Projective;
    S.secondsCertify = t.seconds();
  }
  S.secondsTotal = total.seconds();

  std::ostringstream msg;
  if (local == Projectivity::Projective)
  {
    msg << "lifting found: " << S.startViolations << " of " << S.internalFaces << " face rows repaired"
        << (S.startSource == 1 ? " from the given start heights"
             : S.startSource == 2 ? " from the grid's index heights"
             : S.startSource == 3 ? " from the smooth-basis heights"
                                  : "")
        << " (" << S.relaxSweeps
        << " relaxation sweeps";
    if (S.rounds)
      msg << ", " << S.rounds << " LP rounds on " << S.lpRows << " rows";
    if (S.lpBoundaryRows)
      msg << ", " << S.lpBoundaryRows << " boundary rows";
    msg << ")";
    if (opt.certify)
      msg << (R.certified ? ", certified exactly" : ", exact check failed on " + std::to_string(S.certificateFailures) + " rows");
    if (convexCheckNeeded)
      msg << "; non-convex mesh: " << (global == Projectivity::Projective ? "a subcomplex of a regular triangulation"
                                                                        : std::string("global ") + projectivityName(global));
    if (!why.empty())
      msg << " (" << why << ")";
  }
  else
  {
    msg << why;
  }
  if (!R.delaunay)
  {
    msg << "; start: " << S.startViolations << " of " << S.internalFaces << " rows violated by "
        << (S.startSource == 1 ? std::string("the given start heights")
            : S.startSource == 2 ? std::string("the grid's index heights")
            : S.startSource == 3 ? "the smooth-basis heights (" + std::to_string(S.basis.functions) + " functions, " +
                std::to_string(S.basis.rounds) + " LP rounds, " + std::to_string(S.basis.lpRows) + " LP rows)"
            : S.startPerturbation > 0 ? std::string("the index-perturbed paraboloid")
                                      : std::string("the paraboloid"));
    if (S.startHeightsViolations >= 0 && S.startSource != 1)
      msg << " (start heights: " << S.startHeightsViolations << ")";
    if (S.gridHeightsViolations >= 0 && S.startSource != 2)
      msg << " (grid index heights: " << S.gridHeightsViolations << ")";
    if (S.basisViolations >= 0 && S.startSource != 3)
      msg << " (smooth-basis heights: " << S.basisViolations << ")";
  }
  R.message = msg.str();
  m.report(1.0, "lifting");
  return R;
}

} // namespace tetviz
