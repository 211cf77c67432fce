// The vector lane type below is passed only between inlined functions, so
// the ABI note on passing it by value does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

#include "tetviz/render/ProjectedTetrahedra.h"

#include "tetviz/split/DiscontinuousTransferFunction.h"
#include "tetviz/render/EmissionAbsorption.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/split/TetSplit.h"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

// The batch loops of the renderer are compiled twice where the compiler can
// (GCC, x86-64): for AVX2 + FMA and for the baseline, picked at load time.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(TETVIZ_NO_SIMD_CLONES)
#define TETVIZ_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define TETVIZ_SIMD_CLONES
#endif

#include <algorithm>
#include <atomic>
#include <cstring>
#include <limits>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

namespace tetviz
{

// ------------------------------------------------------------------ classification

ProjectionClass classifyProjection(const int fs[4], const double px[4], const double py[4], int sil[4], int& count)
{
  int nf = 0, nb = 0, nz = 0;
  for (int f = 0; f < 4; ++f)
  {
    nf += fs[f] > 0;
    nb += fs[f] < 0;
    nz += fs[f] == 0;
  }
  count = 0;
  if (nz == 0 && (nf == 1 || nb == 1) && nf + nb == 4)
  {
    // The face whose sign is unique covers the whole projection; the
    // opposite vertex projects inside it (the "thick" vertex).
    const int unique = nf == 1 ? 1 : -1;
    int F = 0;
    while (fs[F] != unique)
    {
      ++F;
    }
    for (int k = 0; k < 3; ++k)
    {
      sil[k] = kTetFace[F][k];
    }
    count = 3;
    return ProjectionClass::Class1;
  }
  if (nz == 0 && nf == 2 && nb == 2)
  {
    // The two front faces share the edge {back face ids}; the two back faces
    // share the edge {front face ids}. These edges cross: the silhouette
    // alternates between them.
    int fr[2], bk[2], a = 0, b = 0;
    for (int f = 0; f < 4; ++f)
    {
      if (fs[f] > 0)
        fr[a++] = f;
      else
        bk[b++] = f;
    }
    sil[0] = bk[0];
    sil[1] = fr[0];
    sil[2] = bk[1];
    sil[3] = fr[1];
    count = 4;
    return ProjectionClass::Class2;
  }
  if (nz == 1 && nf >= 1 && nb >= 1)
  {
    // Face z is seen edge-on: its three vertices are collinear on screen;
    // the silhouette is the apex z and the two extreme ones.
    int z = 0;
    while (fs[z] != 0)
    {
      ++z;
    }
    const int* v = kTetFace[z];
    double best = -1.0;
    int e0 = v[0], e1 = v[1];
    for (int k = 0; k < 3; ++k)
    {
      const int p = v[k], q = v[(k + 1) % 3];
      const double d = (px[p] - px[q]) * (px[p] - px[q]) + (py[p] - py[q]) * (py[p] - py[q]);
      if (d > best)
      {
        best = d;
        e0 = p;
        e1 = q;
      }
    }
    sil[0] = z;
    sil[1] = e0;
    sil[2] = e1;
    count = 3;
    return ProjectionClass::Class3;
  }
  if (nz == 2 && nf == 1 && nb == 1)
  {
    // The edge shared by the two edge-on faces is seen end-on: its two
    // vertices (the other two) project to one point.
    int z[2], o[2], a = 0, b = 0;
    for (int f = 0; f < 4; ++f)
    {
      if (fs[f] == 0)
        z[a++] = f;
      else
        o[b++] = f;
    }
    sil[0] = z[0];
    sil[1] = o[0];
    sil[2] = z[1];
    count = 3;
    return ProjectionClass::Class4;
  }
  return ProjectionClass::Degenerate;
}

namespace
{
struct Pt2
{
  double x, y;
};

inline double cross2(const Pt2& o, const Pt2& a, const Pt2& b)
{
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/// Convex hull (Andrew's monotone chain), counter-clockwise; out holds 2n.
int convexHull(Pt2* p, int n, Pt2* out)
{
  std::sort(p, p + n, [](const Pt2& a, const Pt2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (n < 3)
  {
    std::copy(p, p + n, out);
    return n;
  }
  int k = 0;
  for (int i = 0; i < n; ++i)
  {
    while (k >= 2 && cross2(out[k - 2], out[k - 1], p[i]) <= 0.0)
      --k;
    out[k++] = p[i];
  }
  for (int i = n - 2, t = k + 1; i >= 0; --i)
  {
    while (k >= t && cross2(out[k - 2], out[k - 1], p[i]) <= 0.0)
      --k;
    out[k++] = p[i];
  }
  return k - 1;
}

/// The edges of a convex polygon, prepared for rowSpan(): the x extent of
/// the polygon on the horizontal line at y (a product per edge and row, the
/// slopes divided once).
struct PolygonEdges
{
  int n = 0;
  double py[16], qy[16], px[16], qx[16], slope[16];
  explicit PolygonEdges(const Pt2* poly, int count)
    : n(count)
  {
    for (int k = 0; k < n; ++k)
    {
      const Pt2& p = poly[k];
      const Pt2& q = poly[k + 1 == n ? 0 : k + 1];
      py[k] = p.y;
      qy[k] = q.y;
      px[k] = p.x;
      qx[k] = q.x;
      slope[k] = p.y == q.y ? 0.0 : (q.x - p.x) / (q.y - p.y);
    }
  }
  bool rowSpan(double y, double& x0, double& x1) const
  {
    x0 = HUGE_VAL;
    x1 = -HUGE_VAL;
    for (int k = 0; k < n; ++k)
    {
      if ((py[k] - y) * (qy[k] - y) > 0.0)
      {
        continue;
      }
      if (py[k] == qy[k])
      {
        if (py[k] == y)
        {
          x0 = std::min(x0, std::min(px[k], qx[k]));
          x1 = std::max(x1, std::max(px[k], qx[k]));
        }
        continue;
      }
      const double x = px[k] + (y - py[k]) * slope[k];
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
    }
    return x0 <= x1;
  }
};

/// min(max(ceil(v), lo), hi) and min(max(floor(v), lo), hi) for integers
/// lo >= -1 (lo for NaN), without a libm call.
inline int clampCeil(double v, int lo, int hi)
{
  if (!(v > lo))
    return lo;
  if (!(v < hi))
    return hi;
  const int c = static_cast<int>(v); // v > -1: truncation is the floor, or 0
  return c < v ? c + 1 : c;
}
inline int clampFloor(double v, int lo, int hi)
{
  if (!(v >= lo + 1))
    return lo;
  if (!(v < hi))
    return hi;
  return static_cast<int>(v); // v >= 0
}

/// The screen footprint of one tetrahedron (eye-space corners E).
struct Footprint
{
  Pt2 poly[16];
  int count = 0;
  bool clipped = false;
  ProjectionClass cls = ProjectionClass::Degenerate;
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1; // covered pixel index ranges (inclusive), clipped to the image
};

constexpr double kSpanEps = 1e-9; // pixels: conservative coverage (extra pixels are rejected exactly)

/// Calls f(i, p, Y) for every pixel centre of the tile [X0, X1] x
/// [Y0, Y1] (width tw, p the pixel's index in the tile) that the
/// footprint's polygon may cover, row by row (i its column); Y is the row's
/// image-plane coordinate. Conservative by kSpanEps: extra pixels are rejected by the
/// exact ray test.
template <class F>
inline void forEachCandidatePixel(
  const Footprint& fp, const PixelRays& rays, int X0, int Y0, int X1, int Y1, int tw, F&& f)
{
  const int W = rays.width();
  const int ya = std::max(fp.y0, Y0), yb = std::min(fp.y1, Y1);
  const int xa = std::max(fp.x0, X0), xb = std::min(fp.x1, X1);
  const PolygonEdges edges(fp.poly, fp.count);
  for (int j = ya; j <= yb; ++j)
  {
    double sx0, sx1;
    if (!edges.rowSpan(j + 0.5, sx0, sx1))
    {
      continue;
    }
    const int i0 = std::max(xa, clampCeil(sx0 - 0.5 - kSpanEps, 0, W));
    const int i1 = std::min(xb, clampFloor(sx1 - 0.5 + kSpanEps, -1, W - 1));
    const double Y = rays.planeY(j + 0.5);
    for (int i = i0; i <= i1; ++i)
    {
      f(i, (j - Y0) * tw + (i - X0), Y);
    }
  }
}


/// Orientation of face f as seen from the eye (+1 facing it, -1 away, 0
/// edge-on within a relative 1e-12), from its outward normal n and a corner a
/// (eye-space, eye at the origin; parallel: the view direction is +z).
inline int faceSign(const Vec3& n, const Vec3& a, bool parallel)
{
  double v, tol2;
  if (parallel)
  {
    v = -n[2];
    tol2 = 1e-24 * dot(n, n);
  }
  else
  {
    v = -dot(n, a); // n . (eye - a)
    tol2 = 1e-24 * dot(n, n) * dot(a, a);
  }
  return v * v <= tol2 ? 0 : (v > 0.0 ? 1 : -1);
}

/// The footprint of a tet with eye-space corners E and face signs fs (used
/// for unclipped tets only): Shirley-Tuchman silhouette for classes 1 and 2,
/// the convex hull of the projected corners otherwise (degenerate classes,
/// or tets crossing the near plane: the hull of the clipped polytope). The
/// pixel box is that of all projected corners (a superset of the polygon's),
/// so that two computations of the same tet always agree on its tiles.
bool computeFootprint(const Vec3 E[4], const int* fs, const PixelRays& rays, double farDepth, Footprint& fp)
{
  double zmin = E[0][2], zmax = E[0][2];
  for (int k = 1; k < 4; ++k)
  {
    zmin = std::min(zmin, E[k][2]);
    zmax = std::max(zmax, E[k][2]);
  }
  const double zn = rays.nearDepth();
  if (!(zmax > zn) || !(zmin < farDepth))
  {
    return false;
  }
  fp.clipped = !rays.parallel() && zmin < zn;
  Pt2 pts[8];
  int n = 0;
  if (!fp.clipped)
  {
    double px[4], py[4];
    for (int k = 0; k < 4; ++k)
    {
      rays.eyeToPixel(E[k], px[k], py[k]);
      pts[k] = Pt2{ px[k], py[k] };
    }
    n = 4;
    int sil[4], count = 0;
    fp.cls = classifyProjection(fs, px, py, sil, count);
    if (fp.cls == ProjectionClass::Class1 || fp.cls == ProjectionClass::Class2)
    {
      fp.count = count;
      for (int k = 0; k < count; ++k)
      {
        fp.poly[k] = Pt2{ px[sil[k]], py[sil[k]] };
      }
    }
    else
    {
      Pt2 tmp[4] = { pts[0], pts[1], pts[2], pts[3] };
      fp.count = convexHull(tmp, 4, fp.poly);
    }
  }
  else
  {
    // Clip by the near plane: the corners in front of it and the crossings
    // of the edges that cross it.
    for (int k = 0; k < 4; ++k)
    {
      if (E[k][2] >= zn)
      {
        rays.eyeToPixel(E[k], pts[n].x, pts[n].y);
        ++n;
      }
    }
    for (const auto& e : kTetEdge)
    {
      const Vec3& a = E[e[0]];
      const Vec3& b = E[e[1]];
      if ((a[2] < zn) != (b[2] < zn))
      {
        const double w = (zn - a[2]) / (b[2] - a[2]);
        const Vec3 p{ a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), zn };
        rays.eyeToPixel(p, pts[n].x, pts[n].y);
        ++n;
      }
    }
    Pt2 tmp[8];
    std::copy(pts, pts + n, tmp);
    fp.count = convexHull(tmp, n, fp.poly);
    fp.cls = ProjectionClass::Degenerate;
  }
  if (fp.count < 1)
  {
    return false;
  }
  double xmin = HUGE_VAL, xmax = -HUGE_VAL, ymin = HUGE_VAL, ymax = -HUGE_VAL;
  for (int k = 0; k < n; ++k)
  {
    xmin = std::min(xmin, pts[k].x);
    xmax = std::max(xmax, pts[k].x);
    ymin = std::min(ymin, pts[k].y);
    ymax = std::max(ymax, pts[k].y);
  }
  if (!std::isfinite(xmin) || !std::isfinite(xmax) || !std::isfinite(ymin) || !std::isfinite(ymax))
  {
    return false;
  }
  // Pixel i is covered when its centre i + 0.5 lies in [xmin, xmax].
  const int W = rays.width(), H = rays.height();
  fp.x0 = clampCeil(xmin - 0.5 - kSpanEps, 0, W);
  fp.x1 = clampFloor(xmax - 0.5 + kSpanEps, -1, W - 1);
  fp.y0 = clampCeil(ymin - 0.5 - kSpanEps, 0, H);
  fp.y1 = clampFloor(ymax - 0.5 + kSpanEps, -1, H - 1);
  return fp.x0 <= fp.x1 && fp.y0 <= fp.y1;
}

/// The outward plane n . x <= h of face f (opposite corner f) of a tet with
/// eye-space corners E and eye-space orientation sign `sign`, computed from
/// the face's corners sorted lexicographically by position, so that the
/// neighbour across the face computes exactly the negated plane. tieInside
/// decides a ray lying exactly in the plane (n . d = 0 and h - n . o = 0):
/// it is taken as perturbed by +e (e = eps x + eps^2 y + eps^3 z), so it is
/// inside iff n . e < 0, which holds for exactly one of the two sides.
struct FacePlane
{
  Vec3 n;
  double h;
  Vec3 a; // the face corner the plane was computed from
  bool tieInside;
};

inline bool lexLess(const Vec3& a, const Vec3& b)
{
  return a[0] < b[0] || (a[0] == b[0] && (a[1] < b[1] || (a[1] == b[1] && a[2] < b[2])));
}

inline FacePlane canonicalPlane(const Vec3 E[4], int f, int sign)
{
  int v[3] = { kTetFace[f][0], kTetFace[f][1], kTetFace[f][2] };
  int parity = 1;
  // Sort three indices by position, tracking the permutation's parity.
  if (lexLess(E[v[1]], E[v[0]]))
  {
    std::swap(v[0], v[1]);
    parity = -parity;
  }
  if (lexLess(E[v[2]], E[v[1]]))
  {
    std::swap(v[1], v[2]);
    parity = -parity;
  }
  if (lexLess(E[v[1]], E[v[0]]))
  {
    std::swap(v[0], v[1]);
    parity = -parity;
  }
  const Vec3& a = E[v[0]];
  Vec3 n = cross(sub(E[v[1]], a), sub(E[v[2]], a));
  double h = dot(n, a);
  if (sign * parity < 0)
  {
    n = scale(n, -1.0);
    h = -h;
  }
  FacePlane p;
  p.n = n;
  p.h = h;
  p.a = a;
  p.tieInside = n[0] < 0.0 || (n[0] == 0.0 && (n[1] < 0.0 || (n[1] == 0.0 && n[2] < 0.0)));
  return p;
}

/// One segment waiting in a pixel's k-buffer.
struct Pending
{
  double t0, t1;
  double rgb[3];
  double T;
};

struct TileCounters
{
  Id fragments = 0, pieces = 0, repairs = 0, violations = 0, violationPixels = 0, terminated = 0;
  Id surfaces = 0, localViolations = 0;
};

/// Per-thread scratch of the on-the-fly split.
struct SplitScratch
{
  SplitResult split;
  std::vector<SplitItem> items;
  std::vector<double> planes; // per piece: 4 faces x (nx, ny, nz, h, tie, 1/H)
  std::vector<int> facetOrder;
  std::vector<double> vals;   // the values the tet is split at (discontinuities, C1 breakpoint)
  std::vector<int> valDisc;   // per value: its discontinuity, -1 for a C1 breakpoint
  std::vector<Rgba> pieceColors; // VertexColors: per piece, its vertices' colours
};

/// Pixels of one tetrahedron in a tile processed together (renderTile): a
/// multiple of the lane count.
constexpr int kBatch = 64;
constexpr int kLanes = 4;

// Four doubles, and their comparison masks (GCC/Clang vector extensions:
// AVX2 registers in the x86-64-v3 clone, pairs of SSE2 registers in the
// baseline one; the same arithmetic on every lane as the scalar code).
typedef double Lane4 __attribute__((vector_size(32)));
typedef long long Mask4 __attribute__((vector_size(32)));

inline Lane4 load4(const double* p)
{
  Lane4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4(double* p, const Lane4& v)
{
  std::memcpy(p, &v, sizeof v);
}

/// The pixels of one tet covered in a tile, and per pixel its segment.
struct PixelBatch
{
  alignas(32) double X[kBatch], Y[kBatch], tFar[kBatch], Tall[kBatch], dirLen[kBatch];
  int p[kBatch];
  alignas(32) double tin[kBatch], tout[kBatch], s0[kBatch], s1[kBatch], len[kBatch];
  alignas(32) double ok[kBatch], term[kBatch]; // masks (0 or all ones)
  alignas(32) double rgb[3][kBatch], T[kBatch];
};

/// A tet's face planes and scalar weights, as the batch needs them.
struct TetPlanes
{
  double nx[4], ny[4], nz[4], h[4], ws[4];
  bool tie[4];
  double smin, smax;
};

inline Lane4 maskToLane(const Mask4& m)
{
  Lane4 v;
  std::memcpy(&v, &m, sizeof v);
  return v;
}

/// The segments of the batch's m pixels (m a multiple of kLanes): per
/// pixel, the ray interval through the tet clipped at the near plane and
/// the pixel's far depth, the scalar at both ends and the length; ok = the
/// ray crosses the tet and the pixel is not terminated. The arithmetic of
/// rayInterval, lane-wise and without branches.
template <bool Parallel>
TETVIZ_SIMD_CLONES void batchSegments(PixelBatch& b, int m, const TetPlanes& tp, double zNear, double termT)
{
  for (int q = 0; q < m; q += kLanes)
  {
    const Lane4 X = load4(b.X + q), Y = load4(b.Y + q);
    Lane4 tin = Lane4{} + zNear, tout = load4(b.tFar + q), A{}, B{};
    Mask4 miss{};
    for (int f = 0; f < 4; ++f)
    {
      // faceTerms(), lane-wise.
      const Lane4 den = Parallel ? Lane4{} + tp.nz[f] : tp.nx[f] * X + (tp.ny[f] * Y + tp.nz[f]);
      const Lane4 num = Parallel ? (-tp.nx[f]) * X + (tp.h[f] - tp.ny[f] * Y) : Lane4{} + tp.h[f];
      const Lane4 r = num / den;
      tout = (den > 0.0) & (r < tout) ? r : tout;
      tin = (den < 0.0) & (r > tin) ? r : tin;
      const Mask4 onPlane = tp.tie[f] ? (num < 0.0) : (num <= 0.0);
      miss |= (den == 0.0) & onPlane;
      A += tp.ws[f] * num;
      B += tp.ws[f] * den;
    }
    const Mask4 term = load4(b.Tall + q) < termT;
    const Mask4 ok = ~term & ~miss & (tout > tin);
    store4(b.term + q, maskToLane(term));
    store4(b.ok + q, maskToLane(ok));
    store4(b.tin + q, tin);
    store4(b.tout + q, tout);
    const Lane4 a0 = A - tin * B, a1 = A - tout * B;
    store4(b.s0 + q, a0 < tp.smin ? Lane4{} + tp.smin : (a0 > tp.smax ? Lane4{} + tp.smax : a0));
    store4(b.s1 + q, a1 < tp.smin ? Lane4{} + tp.smin : (a1 > tp.smax ? Lane4{} + tp.smax : a1));
    store4(b.len + q, (tout - tin) * load4(b.dirLen + q));
  }
}

/// The transfer-function pieces a tet's scalar range spans (at most
/// kMaxBatchPieces, else the segments go through integrateSegment), each
/// as c(s) = c0 + (s - x0) invW cd on [xa, xb).
constexpr int kMaxBatchPieces = 8;
struct PieceLines
{
  int count = 0;
  double c0[kMaxBatchPieces][4], cd[kMaxBatchPieces][4], x0[kMaxBatchPieces], invW[kMaxBatchPieces];
  double xa[kMaxBatchPieces], xb[kMaxBatchPieces];
};

inline bool anyLane(const Mask4& m)
{
  return (m[0] | m[1] | m[2] | m[3]) != 0;
}

/// Colour (premultiplied) and transmittance of the batch's segments, exact
/// for the piecewise-linear transfer function: each segment is cut at the
/// breakpoints it crosses, every piece's weights come from the series
/// (EmissionAbsorption.h: both tiers, pieceWeightsQuadrature() for the
/// lanes deeper than kDeepSeriesDepth), and the pieces are composited front to back along
/// the ray (for a segment whose scalar decreases, the pieces are met in
/// decreasing order: they are composited back to front, the same sum).
/// `pieces` counts the non-empty pieces of the ok lanes.
TETVIZ_SIMD_CLONES void batchPieces(PixelBatch& b, int m, const PieceLines& pl, double invUnit, Id& pieces)
{
  const Lane4 zero{}, one = zero + 1.0;
  for (int q = 0; q < m; q += kLanes)
  {
    const Lane4 s0 = load4(b.s0 + q), s1 = load4(b.s1 + q), len = load4(b.len + q);
    const Mask4 ok = load4(b.ok + q) != 0.0;
    const Mask4 asc = s1 > s0;
    const Lane4 lo = asc ? s0 : s1, hi = asc ? s1 : s0;
    const Mask4 flat = !(hi > lo);
    const Lane4 invRange = flat ? zero : one / (flat ? one : hi - lo);
    Lane4 C[3] = { zero, zero, zero }, T = one;
    Mask4 count{};
    for (int k = 0; k < pl.count; ++k)
    {
      Lane4 sa = lo, sb = hi, frac = one;
      if (pl.count > 1)
      {
        sa = lo > pl.xa[k] ? lo : zero + pl.xa[k];
        sb = hi < pl.xb[k] ? hi : zero + pl.xb[k];
        const Lane4 inside = flat ? ((lo >= pl.xa[k]) & (lo < pl.xb[k]) ? one : zero) : zero;
        frac = flat ? inside : (sb > sa ? (sb - sa) * invRange : zero);
      }
      const Lane4 sf = asc ? sa : sb, sk = asc ? sb : sa; // front and back ends
      const Lane4 uf = (sf - pl.x0[k]) * pl.invW[k], uk = (sk - pl.x0[k]) * pl.invW[k];
      const Lane4 of = pl.c0[k][3] + uf * pl.cd[k][3], ok2 = pl.c0[k][3] + uk * pl.cd[k][3];
      const Lane4 scale = (invUnit * len) * frac;
      const Lane4 z0 = (of > 0.0 ? of : zero) * scale, z1 = (ok2 > 0.0 ? ok2 : zero) * scale;
      Lane4 w0, w1, Tp;
      seriesWeights(z0, z1, w0, w1, Tp);
      const Lane4 depth = 0.5 * (z0 + z1);
      const Mask4 mid = ok & (depth > kSeriesDepth) & (depth <= kDeepSeriesDepth);
      if (anyLane(mid))
      {
        Lane4 v0, v1, vT;
        seriesWeightsDeep(z0, z1, v0, v1, vT);
        w0 = mid ? v0 : w0;
        w1 = mid ? v1 : w1;
        Tp = mid ? vT : Tp;
      }
      const Mask4 deep = ok & !(depth <= kDeepSeriesDepth);
      if (anyLane(deep))
      {
        for (int l = 0; l < kLanes; ++l)
        {
          if (deep[l])
          {
            double a, c, t;
            pieceWeightsQuadrature(z0[l], z1[l], a, c, t);
            w0[l] = a;
            w1[l] = c;
            Tp[l] = t;
          }
        }
      }
      for (int c = 0; c < 3; ++c)
      {
        const Lane4 cp = (pl.c0[k][c] + uf * pl.cd[k][c]) * w0 + (pl.c0[k][c] + uk * pl.cd[k][c]) * w1;
        C[c] = asc ? C[c] + T * cp : cp + Tp * C[c];
      }
      T = T * Tp;
      count -= ok & (frac > 0.0);
    }
    for (int c = 0; c < 3; ++c)
    {
      store4(b.rgb[c] + q, C[c]);
    }
    store4(b.T + q, T);
    pieces += count[0] + count[1] + count[2] + count[3];
  }
}

struct TileState
{
  SplitScratch scratch;
  std::vector<double> rgb, T, Tall, last, dirLen, tFar, X;
  PixelBatch batch;
  std::vector<std::int32_t> count;
  std::vector<std::uint8_t> npend, head, violated;
  std::vector<Pending> pend;
  void reset(int pixels, int k)
  {
    rgb.assign(3 * static_cast<std::size_t>(pixels), 0.0);
    T.assign(pixels, 1.0);
    Tall.assign(pixels, 1.0);
    last.assign(pixels, -HUGE_VAL);
    count.assign(pixels, 0);
    npend.assign(pixels, 0);
    head.assign(pixels, 0);
    violated.assign(pixels, 0);
    pend.resize(static_cast<std::size_t>(pixels) * std::max(k, 1));
  }
};

[[gnu::always_inline]] inline void flushOne(TileState& st, int p, const Pending& e, TileCounters& c)
{
  const double last = st.last[p];
  if (e.t0 < last - 1e-9 * std::fabs(last))
  {
    ++c.violations;
    if (!st.violated[p])
    {
      st.violated[p] = 1;
      ++c.violationPixels;
    }
  }
  const double t = st.T[p];
  st.rgb[3 * p + 0] += t * e.rgb[0];
  st.rgb[3 * p + 1] += t * e.rgb[1];
  st.rgb[3 * p + 2] += t * e.rgb[2];
  st.T[p] = t * e.T;
  st.last[p] = std::max(last, e.t1);
}

/// The pixel's k-buffer is a ring of K entries sorted by entry depth from
/// its head; segments normally arrive in depth order and are appended.
[[gnu::always_inline]] inline void submit(TileState& st, int p, const Pending& e, int K, TileCounters& c)
{
  if (K <= 0)
  {
    flushOne(st, p, e, c);
    return;
  }
  Pending* arr = st.pend.data() + static_cast<std::size_t>(p) * K;
  int h = st.head[p];
  int m = st.npend[p];
  auto at = [&](int q) -> Pending& {
    int k = h + q;
    if (k >= K)
      k -= K;
    return arr[k];
  };
  if (m == K)
  {
    if (e.t0 <= at(0).t0)
    {
      if (e.t0 < at(m - 1).t0)
      {
        ++c.repairs;
      }
      flushOne(st, p, e, c);
      return;
    }
    flushOne(st, p, at(0), c);
    h = h + 1 == K ? 0 : h + 1;
    --m;
  }
  int pos = m;
  while (pos > 0 && at(pos - 1).t0 > e.t0)
  {
    at(pos) = at(pos - 1);
    --pos;
  }
  if (pos < m)
  {
    ++c.repairs;
  }
  at(pos) = e;
  st.head[p] = static_cast<std::uint8_t>(h);
  st.npend[p] = static_cast<std::uint8_t>(m + 1);
}

inline void flushAll(TileState& st, int p, int K, TileCounters& c)
{
  const Pending* arr = st.pend.data() + static_cast<std::size_t>(p) * K;
  int k = st.head[p];
  for (int q = 0; q < st.npend[p]; ++q)
  {
    flushOne(st, p, arr[k], c);
    k = k + 1 == K ? 0 : k + 1;
  }
  st.npend[p] = 0;
}

/// Everything a tile needs (read-only but the image, the violation mask).
struct TileJob
{
  const PixelRays& rays;
  const MeshView& mesh;
  const std::vector<signed char>& orientation;
  const std::vector<Vec3>& eye;
  const TransferFunction& tf;
  const Id* order;
  const std::vector<std::int32_t>& lists;
  const std::vector<std::int64_t>& offsets;
  const float* opaqueDepth;
  std::vector<std::uint8_t>& violations;
  VolumeImage& img;
  int handed;
  int K;
  double termT;
  double invUnit;
  double farDepth;
  int ts;
  int tilesX;
  // Discontinuous transfer function (nullptr: plain rendering).
  const DiscontinuousTransferFunction* dtf = nullptr;
  DtfRendering dtfMode = DtfRendering::Split;
  const SurfaceShading* shading = nullptr;
  const double* gradients = nullptr; // world, 3 per point (shading only)
  double gradToEye[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  const std::vector<std::uint8_t>* jump = nullptr; // per discontinuity: left != right
  // VertexColors with C1 splitting: per order position, the breakpoint the
  // tet is split at (NaN: none); nullptr: no C1 splitting this frame.
  const double* c1Values = nullptr;

  /// Depth where the ray of pixel (i, j) ends: the far plane, or the opaque
  /// geometry drawn before when nearer (image width W).
  double farDepthAt(int i, int j, int W) const
  {
    return this->opaqueDepth
      ? std::min(this->farDepth, static_cast<double>(this->opaqueDepth[static_cast<std::size_t>(j) * W + i]))
      : this->farDepth;
  }
};

/// Per face of a tet with planes (nx, ny, nz, h), at pixel (X, Y) on screen:
/// the ray meets the plane where num - t den = 0 (parallel: den = nz,
/// num = (h - ny Y) - nx X; perspective: den = nx X + (ny Y + nz), num = h:
/// the same expressions as the neighbour's, with every term negated
/// exactly). batchSegments evaluates the same expressions lane-wise.
template <bool Parallel>
inline void faceTerms(
  const double* nx, const double* ny, const double* nz, const double* h, double X, double Y, double num[4], double den[4])
{
  for (int f = 0; f < 4; ++f)
  {
    den[f] = Parallel ? nz[f] : nx[f] * X + (ny[f] * Y + nz[f]);
    num[f] = Parallel ? (-nx[f]) * X + (h[f] - ny[f] * Y) : h[f];
  }
}

/// Ray interval of a tet with face planes (nx, ny, nz, h, tie) at pixel
/// (X, Y) on screen, and the face terms (faceTerms).
template <bool Parallel>
inline bool rayInterval(const double* nx, const double* ny, const double* nz, const double* h, const bool* tie,
  double X, double Y, double& tin, double& tout, double num[4], double den[4])
{
  faceTerms<Parallel>(nx, ny, nz, h, X, Y, num, den);
  bool miss = false;
  for (int f = 0; f < 4; ++f)
  {
    const double q = num[f] / den[f];
    if (den[f] > 0.0)
    {
      tout = q < tout ? q : tout;
    }
    else if (den[f] < 0.0)
    {
      tin = q > tin ? q : tin;
    }
    else if (num[f] < 0.0 || (num[f] == 0.0 && !tie[f]))
    {
      miss = true;
    }
  }
  return !miss && tout > tin;
}

/// The volume of a ray segment through the DTF's blocks, exactly (the
/// segment cut where it crosses a discontinuity, each part integrated with
/// its block's function), no surfaces.
inline void dtfVolume(const DiscontinuousTransferFunction& dtf, double s0, double s1, double len, double invUnit,
  double rgb[3], double& T, Id& pieces)
{
  const std::vector<double>& X = dtf.values();
  const double lo = std::min(s0, s1), hi = std::max(s0, s1);
  const int i0 = static_cast<int>(std::upper_bound(X.begin(), X.end(), lo) - X.begin());
  const int i1 = static_cast<int>(std::upper_bound(X.begin(), X.end(), hi) - X.begin());
  const int n = hi > lo ? i1 - i0 : 0;
  const bool increasing = s1 > s0;
  double uPrev = 0.0, sPrev = s0;
  auto part = [&](double u1, double sb) {
    const double l = (u1 - uPrev) * len;
    if (l > 0.0)
    {
      const SegmentColor c = integrateSegment(dtf.blockFunction(dtf.blockOf(0.5 * (sPrev + sb))), sPrev, sb, l, invUnit);
      for (int k = 0; k < 3; ++k)
      {
        rgb[k] += T * c.rgb[k];
      }
      T *= c.transmittance;
      pieces += c.pieces;
    }
  };
  for (int q = 0; q < n; ++q)
  {
    const double x = X[increasing ? i0 + q : i1 - 1 - q];
    const double u = std::min(std::max((x - s0) / (s1 - s0), uPrev), 1.0);
    part(u, x);
    uPrev = u;
    sPrev = x;
  }
  part(1.0, s1);
}

/// True when a tet with scalar range [lo, hi] adds something under the DTF.
inline bool dtfVisible(const DiscontinuousTransferFunction& dtf, double lo, double hi)
{
  const std::vector<double>& X = dtf.values();
  const int b0 = dtf.blockOf(lo), b1 = dtf.blockOf(hi);
  for (int b = b0; b <= b1; ++b)
  {
    const double a = b == b0 ? lo : X[b - 1];
    const double c = b == b1 ? hi : X[b];
    if (dtf.blockFunction(b).maxOpacityOver(a, c) > 0.0)
    {
      return true;
    }
  }
  const int i0 = static_cast<int>(std::upper_bound(X.begin(), X.end(), lo) - X.begin());
  const int i1 = static_cast<int>(std::upper_bound(X.begin(), X.end(), hi) - X.begin());
  for (int i = i0; hi > lo && i < i1; ++i)
  {
    if (dtf.discontinuities()[i].point.a > 0.0)
    {
      return true;
    }
  }
  return false;
}

/// Colour (premultiplied) and transmittance of the segment [ta, tb] of a ray
/// through a tetrahedron (or piece) whose colour and opacity are interpolated
/// linearly from its four vertices' values vc (Gouraud, thesis 4.3): the
/// barycentric weight of vertex f at depth t is (num_f - t den_f) invH_f;
/// `length` is the segment's length.
inline void vertexInterpolatedSegment(const Rgba vc[4], const double num[4], const double den[4],
  const double invH[4], double ta, double tb, double length, double invUnit, double rgb[3], double& T)
{
  double c0[4] = { 0, 0, 0, 0 }, c1[4] = { 0, 0, 0, 0 };
  for (int f = 0; f < 4; ++f)
  {
    const double l0 = (num[f] - ta * den[f]) * invH[f], l1 = (num[f] - tb * den[f]) * invH[f];
    const double q[4] = { vc[f].r, vc[f].g, vc[f].b, vc[f].a };
    for (int k = 0; k < 4; ++k)
    {
      c0[k] += l0 * q[k];
      c1[k] += l1 * q[k];
    }
  }
  double w0, w1;
  pieceWeights(std::max(c0[3], 0.0) * invUnit * length, std::max(c1[3], 0.0) * invUnit * length, w0, w1, T);
  for (int k = 0; k < 3; ++k)
  {
    rgb[k] = std::max(c0[k], 0.0) * w0 + std::max(c1[k], 0.0) * w1;
  }
}

/// The DTF block of a split piece in local block `lb` (between sc.vals[lb-1]
/// and sc.vals[lb]): i0 plus the discontinuities among the values below it.
inline int pieceBlock(const SplitScratch& sc, int i0, int lb)
{
  int b = i0;
  for (int k = 0; k < lb; ++k)
  {
    b += sc.valDisc[k] >= 0 ? 1 : 0;
  }
  return b;
}

/// Renders one tetrahedron crossed by the DTF's discontinuities i0..i1-1 into
/// the tile (see DtfRendering). Per pixel the tet's whole contribution
/// (pieces and facets in their local order) is accumulated front to back and
/// submitted as one segment [tin, tout], so the pixel's k-buffer sees the
/// same segments as without splitting.
template <bool Parallel>
void renderCrossedTet(const TileJob& J, TileState& st, TileCounters& cnt, SplitScratch& sc, int X0, int Y0, int X1,
  int Y1, int tw, const Footprint& fp, Id t, const Vec3 E[4], int o, const double* nx, const double* ny,
  const double* nz, const double* h, const double* invH, const bool* tie, const double sv[4], const double ws[4],
  double smin, double smax, int i0, int i1, double c1Value)
{
  const PixelRays& rays = J.rays;
  const double zNear = rays.nearDepth();
  const DiscontinuousTransferFunction& dtf = *J.dtf;
  const std::vector<double>& X = dtf.values();
  const bool surfacesOnly = dtf.surfacesOnly();
  const bool gouraud = J.dtfMode == DtfRendering::VertexColors && !surfacesOnly;
  const bool split = (J.dtfMode == DtfRendering::Split || gouraud) && !surfacesOnly;
  const bool shade = J.shading && J.shading->enabled && J.gradients && dtf.hasSurfaces();
  const Id* v = J.mesh.tets[t];
  // Segment ends within rounding of a discontinuity are snapped onto it (as
  // the reference renderer does; DiscontinuousTransferFunction::snap).
  const double snapTol = 1e-11 * (std::fabs(smin) + std::fabs(smax));

  // Vertex gradients in eye space.
  Vec3 gv[4] = {};
  if (shade)
  {
    const double* G = J.gradToEye;
    for (int f = 0; f < 4; ++f)
    {
      const double* g = J.gradients + 3 * v[f];
      gv[f] = { G[0] * g[0] + G[1] * g[1] + G[2] * g[2], G[3] * g[0] + G[4] * g[1] + G[5] * g[2],
        G[6] * g[0] + G[7] * g[1] + G[8] * g[2] };
    }
  }

  // Facet order by the +/- rule (thesis 2.2.3): the field extended to the
  // eye; facets above it ('-') nearest first in increasing value, then those
  // below ('+') in decreasing value: front to back.
  sc.facetOrder.clear();
  {
    double sEye;
    if (Parallel)
    {
      double dz = 0.0; // ds/dz along the view direction
      for (int f = 0; f < 4; ++f)
      {
        dz -= ws[f] * nz[f];
      }
      sEye = dz > 0.0 ? -HUGE_VAL : HUGE_VAL;
    }
    else
    {
      sEye = 0.0;
      for (int f = 0; f < 4; ++f)
      {
        sEye += ws[f] * h[f];
      }
    }
    for (int i = i0; i < i1; ++i)
    {
      if (X[i] > sEye)
      {
        sc.facetOrder.push_back(i);
      }
    }
    for (int i = i1 - 1; i >= i0; --i)
    {
      if (!(X[i] > sEye))
      {
        sc.facetOrder.push_back(i);
      }
    }
  }

  bool jump = false;
  for (int i = i0; i < i1; ++i)
  {
    jump = jump || (*J.jump)[i];
  }
  Rgba vv[4];
  if (!split && !surfacesOnly && jump)
  {
    for (int f = 0; f < 4; ++f)
    {
      vv[f] = dtf.vertexValue(sv[f]);
    }
  }

  // The on-the-fly split: pieces, facets, their local order, piece planes.
  int numPieces = 0;
  if (split)
  {
    // orderSplit takes world positions of a positive tet: eye space is
    // left-handed, so a tet positive in the world is negative here (o < 0);
    // otherwise two local vertices are swapped.
    int perm[4] = { 0, 1, 2, 3 };
    if (o > 0)
    {
      std::swap(perm[0], perm[1]);
    }
    double ps[4];
    Vec3 PE[4], PW[4];
    const Vec3 &O = rays.origin(), &R = rays.right(), &U = rays.up(), &F = rays.forward();
    for (int k = 0; k < 4; ++k)
    {
      ps[k] = sv[perm[k]];
      PE[k] = E[perm[k]];
      PW[k] = add(add(O, scale(R, PE[k][0])), add(scale(U, PE[k][1]), scale(F, PE[k][2])));
    }
    // The values to split at: the discontinuities crossed, and the C1
    // breakpoint (strictly inside one block, so never equal to one of them).
    sc.vals.clear();
    sc.valDisc.clear();
    for (int i = i0; i < i1; ++i)
    {
      if (c1Value == c1Value && c1Value < X[i] && (sc.vals.empty() || sc.vals.back() < c1Value))
      {
        sc.vals.push_back(c1Value);
        sc.valDisc.push_back(-1);
      }
      sc.vals.push_back(X[i]);
      sc.valDisc.push_back(i);
    }
    if (c1Value == c1Value && (sc.vals.empty() || sc.vals.back() < c1Value))
    {
      sc.vals.push_back(c1Value);
      sc.valDisc.push_back(-1);
    }
    splitTetrahedron(ps, sc.vals.data(), static_cast<int>(sc.vals.size()), sc.split);
    const View view = Parallel ? View::orthographic(F) : View::perspective(O);
    orderSplit(sc.split, PW, view, SortDirection::FrontToBack, sc.items);
    numPieces = static_cast<int>(sc.split.pieces.size());
    sc.planes.resize(static_cast<std::size_t>(numPieces) * 24);
    if (gouraud)
    {
      sc.pieceColors.resize(static_cast<std::size_t>(numPieces) * 4);
    }
    for (int k = 0; k < numPieces; ++k)
    {
      const SplitPiece& pc = sc.split.pieces[k];
      Vec3 C[4];
      for (int c = 0; c < 4; ++c)
      {
        C[c] = splitVertexPosition(sc.split.vertices[pc.v[c]], PE);
      }
      double* pl = &sc.planes[static_cast<std::size_t>(k) * 24];
      for (int f = 0; f < 4; ++f)
      {
        const FacePlane fpl = canonicalPlane(C, f, -1);
        pl[f] = fpl.n[0];
        pl[4 + f] = fpl.n[1];
        pl[8 + f] = fpl.n[2];
        pl[12 + f] = fpl.h;
        pl[16 + f] = fpl.tieInside ? 1.0 : 0.0;
        const double Hf = fpl.h - dot(fpl.n, C[f]);
        pl[20 + f] = Hf > 0.0 ? 1.0 / Hf : 0.0;
      }
      if (gouraud)
      {
        // The piece's vertices' colours from its block's function (the
        // one-sided limits on a discontinuity).
        const TransferFunction& bf = dtf.blockFunction(pieceBlock(sc, i0, pc.block));
        for (int c = 0; c < 4; ++c)
        {
          const SplitVertex& sv4 = sc.split.vertices[pc.v[c]];
          const double s = sv4.value >= 0 ? sc.vals[sv4.value] : ps[sv4.a] + sv4.t * (ps[sv4.b] - ps[sv4.a]);
          double rgb4[3], a4;
          bf.eval(s, rgb4, a4);
          sc.pieceColors[static_cast<std::size_t>(k) * 4 + c] = Rgba{ rgb4[0], rgb4[1], rgb4[2], a4 };
        }
      }
    }
  }

  forEachCandidatePixel(fp, rays, X0, Y0, X1, Y1, tw, [&](int i, int p, double Y) {
    if (st.Tall[p] < J.termT)
    {
      ++cnt.terminated;
      return;
    }
    const double tFar = st.tFar[p];
    const double Xp = st.X[i - X0];
    double tin = zNear, tout = tFar, num[4], den[4];
    if (!rayInterval<Parallel>(nx, ny, nz, h, tie, Xp, Y, tin, tout, num, den))
    {
      return;
    }
    double A = 0.0, B = 0.0;
    for (int f = 0; f < 4; ++f)
    {
      A += ws[f] * num[f];
      B += ws[f] * den[f];
    }
    const double s0 = dtf.snap(std::min(std::max(A - tin * B, smin), smax), snapTol);
    const double s1 = dtf.snap(std::min(std::max(A - tout * B, smin), smax), snapTol);
    const double lo = std::min(s0, s1), hi = std::max(s0, s1);
    const double dl = Parallel ? 1.0 : st.dirLen[p];
    const double len = (tout - tin) * dl;
    const Vec3 dir = Parallel ? Vec3{ 0.0, 0.0, 1.0 } : Vec3{ Xp, Y, 1.0 };
    double rgb[3] = { 0.0, 0.0, 0.0 }, T = 1.0;
    Vec3 g0{}, g1{};
    if (shade)
    {
      for (int f = 0; f < 4; ++f)
      {
        const double l0 = (num[f] - tin * den[f]) * invH[f], l1 = (num[f] - tout * den[f]) * invH[f];
        g0 = add(g0, scale(gv[f], l0));
        g1 = add(g1, scale(gv[f], l1));
      }
    }
    // The surface of discontinuity `d` where this ray crosses it.
    auto surface = [&](int d) {
      const double x = X[d];
      if (!(lo < x && x <= hi))
      {
        return;
      }
      const Rgba& pt = dtf.discontinuities()[d].point;
      if (!(pt.a > 0.0))
      {
        return;
      }
      const double c[3] = { pt.r, pt.g, pt.b };
      double out[3] = { pt.r, pt.g, pt.b };
      if (J.shading && J.shading->enabled)
      {
        const double u = (x - s0) / (s1 - s0);
        J.shading->shade(c, add(g0, scale(sub(g1, g0), u)), dir, out);
      }
      for (int k = 0; k < 3; ++k)
      {
        rgb[k] += T * pt.a * out[k];
      }
      T *= 1.0 - pt.a;
      ++cnt.surfaces;
    };
    if (surfacesOnly)
    {
      for (int d : sc.facetOrder)
      {
        surface(d);
      }
    }
    else if (split)
    {
      double prevOut = -HUGE_VAL;
      for (const SplitItem& it : sc.items)
      {
        if (it.kind == 1)
        {
          const int d = sc.valDisc[sc.split.facets[it.index].value];
          if (d >= 0) // no surface at a C1 breakpoint
          {
            surface(d);
          }
          continue;
        }
        const double* pl = &sc.planes[static_cast<std::size_t>(it.index) * 24];
        const bool ptie[4] = { pl[16] != 0.0, pl[17] != 0.0, pl[18] != 0.0, pl[19] != 0.0 };
        double pa = zNear, pb = tFar, pnum[4], pden[4];
        if (!rayInterval<Parallel>(pl, pl + 4, pl + 8, pl + 12, ptie, Xp, Y, pa, pb, pnum, pden))
        {
          continue;
        }
        if (pa < prevOut - 1e-9 * std::fabs(prevOut) - 1e-12)
        {
          ++cnt.localViolations;
        }
        prevOut = std::max(prevOut, pb);
        if (gouraud)
        {
          // Colour and opacity interpolated from the piece's vertices.
          double prgb[3], pT;
          vertexInterpolatedSegment(&sc.pieceColors[static_cast<std::size_t>(it.index) * 4], pnum, pden, pl + 20, pa,
            pb, (pb - pa) * dl, J.invUnit, prgb, pT);
          for (int k = 0; k < 3; ++k)
          {
            rgb[k] += T * prgb[k];
          }
          T *= pT;
          ++cnt.pieces;
          continue;
        }
        const int lb = sc.split.pieces[it.index].block;
        const int nvals = static_cast<int>(sc.vals.size());
        const double bl = lb > 0 ? sc.vals[lb - 1] : -HUGE_VAL;
        const double bh = lb < nvals ? sc.vals[lb] : HUGE_VAL;
        const double sa = std::min(std::max(std::min(std::max(A - pa * B, smin), smax), bl), bh);
        const double sb = std::min(std::max(std::min(std::max(A - pb * B, smin), smax), bl), bh);
        const SegmentColor c =
          integrateSegment(dtf.blockFunction(pieceBlock(sc, i0, lb)), sa, sb, (pb - pa) * dl, J.invUnit);
        for (int k = 0; k < 3; ++k)
        {
          rgb[k] += T * c.rgb[k];
        }
        T *= c.transmittance;
        cnt.pieces += c.pieces;
      }
    }
    else
    {
      // Trivial: the whole tet's volume, the facets behind or in front.
      const bool behind = J.dtfMode == DtfRendering::TrivialFacetBehind;
      if (!behind)
      {
        for (int d : sc.facetOrder)
        {
          surface(d);
        }
      }
      double vr[3] = { 0.0, 0.0, 0.0 }, vT = 1.0;
      if (jump)
      {
        // DTF applied at the vertices only: colour and opacity
        // interpolated linearly from the vertices' values.
        vertexInterpolatedSegment(vv, num, den, invH, tin, tout, len, J.invUnit, vr, vT);
        ++cnt.pieces;
      }
      else
      {
        dtfVolume(dtf, s0, s1, len, J.invUnit, vr, vT, cnt.pieces);
      }
      for (int k = 0; k < 3; ++k)
      {
        rgb[k] += T * vr[k];
      }
      T *= vT;
      if (behind)
      {
        for (int d : sc.facetOrder)
        {
          surface(d);
        }
      }
    }
    Pending pe;
    pe.t0 = tin;
    pe.t1 = tout;
    pe.rgb[0] = rgb[0];
    pe.rgb[1] = rgb[1];
    pe.rgb[2] = rgb[2];
    pe.T = T;
    st.Tall[p] *= pe.T;
    ++st.count[p];
    ++cnt.fragments;
    submit(st, p, pe, J.K, cnt);
  });
}

/// Renders one tile: walks its list front to back; exact segment per
/// covered pixel centre; k-buffer; writes the tile's pixels.
template <bool Parallel>
void renderTile(const TileJob& J, int tile, TileState& st, TileCounters& cnt)
{
  const PixelRays& rays = J.rays;
  const int W = rays.width(), H = rays.height();
  const int tx = tile % J.tilesX, ty = tile / J.tilesX;
  const int X0 = tx * J.ts, Y0 = ty * J.ts;
  const int X1 = std::min(W, X0 + J.ts) - 1, Y1 = std::min(H, Y0 + J.ts) - 1;
  const int tw = X1 - X0 + 1, th = Y1 - Y0 + 1;
  const int K = J.K;
  const double zNear = rays.nearDepth();
  st.reset(tw * th, K);
  // Per pixel of the tile: the ray's length per unit depth and its far end;
  // per column the image-plane X.
  st.dirLen.resize(static_cast<std::size_t>(tw) * th);
  st.tFar.resize(static_cast<std::size_t>(tw) * th);
  st.X.resize(static_cast<std::size_t>(tw));
  for (int i = X0; i <= X1; ++i)
  {
    st.X[i - X0] = rays.planeX(i + 0.5);
  }
  for (int j = Y0; j <= Y1; ++j)
  {
    const double Y = rays.planeY(j + 0.5);
    for (int i = X0; i <= X1; ++i)
    {
      const double X = st.X[i - X0];
      const int p = (j - Y0) * tw + (i - X0);
      st.dirLen[p] = Parallel ? 1.0 : std::sqrt(X * X + Y * Y + 1.0);
      st.tFar[p] = J.farDepthAt(i, j, W);
    }
  }
  for (std::int64_t e = J.offsets[tile]; e < J.offsets[tile + 1]; ++e)
  {
    const Id k = J.lists[e];
    const Id t = J.order[k];
    const int o = J.orientation[t] * J.handed;
    const Id* v = J.mesh.tets[t];
    const Vec3 E[4] = { J.eye[v[0]], J.eye[v[1]], J.eye[v[2]], J.eye[v[3]] };
    // Face planes. Each face's plane is computed from its corners in a
    // canonical order (lexicographic by position), so the two tets sharing
    // a face get exactly opposite planes: a ray leaves one at exactly the
    // depth where it enters the other, and a ray lying in the plane is given
    // to exactly one of them (tie rule, see canonicalPlane).
    TetPlanes tp;
    double invH[4], sv[4];
    int fs[4];
    for (int f = 0; f < 4; ++f)
    {
      const FacePlane fpl = canonicalPlane(E, f, o);
      tp.nx[f] = fpl.n[0];
      tp.ny[f] = fpl.n[1];
      tp.nz[f] = fpl.n[2];
      tp.h[f] = fpl.h;
      const double Hf = fpl.h - dot(fpl.n, E[f]);
      invH[f] = Hf > 0.0 ? 1.0 / Hf : 0.0;
      tp.tie[f] = fpl.tieInside;
      fs[f] = faceSign(fpl.n, fpl.a, Parallel);
    }
    Footprint fp;
    if (!computeFootprint(E, fs, rays, J.farDepth, fp))
    {
      continue;
    }
    for (int f = 0; f < 4; ++f)
    {
      sv[f] = J.mesh.scalars[v[f]];
    }
    const double smin = std::min(std::min(sv[0], sv[1]), std::min(sv[2], sv[3]));
    const double smax = std::max(std::max(sv[0], sv[1]), std::max(sv[2], sv[3]));
    tp.smin = smin;
    tp.smax = smax;
    // Barycentric weights of the scalar: s(t) = A - t B along the ray, with
    // lambda_f(t) = (num_f - t den_f) / H_f.
    for (int f = 0; f < 4; ++f)
    {
      tp.ws[f] = sv[f] * invH[f];
    }
    // With a DTF: a tet crossed by a discontinuity goes the split (or
    // trivial) way; any other lies in one block and is rendered as usual
    // with that block's function.
    const TransferFunction* tfp = &J.tf;
    if (J.dtf)
    {
      const std::vector<double>& DX = J.dtf->values();
      const int c0 = static_cast<int>(std::upper_bound(DX.begin(), DX.end(), smin) - DX.begin());
      const int c1 = static_cast<int>(std::upper_bound(DX.begin(), DX.end(), smax) - DX.begin());
      const double c1v = J.c1Values ? J.c1Values[k] : std::numeric_limits<double>::quiet_NaN();
      if ((smax > smin && c1 > c0) || c1v == c1v)
      {
        renderCrossedTet<Parallel>(J, st, cnt, st.scratch, X0, Y0, X1, Y1, tw, fp, t, E, o, tp.nx, tp.ny, tp.nz,
          tp.h, invH, tp.tie, sv, tp.ws, smin, smax, c0, c1, c1v);
        continue;
      }
      tfp = &J.dtf->blockFunction(J.dtf->blockOf(smin));
    }
    const TransferFunction& tf = *tfp;
    // The transfer-function pieces the tet's scalar range spans.
    const int pieceLo = tf.pieceOf(smin), pieceHi = tf.pieceOf(smax);
    const bool onePiece = pieceLo == pieceHi;
    // VertexColors (thesis 4.3): a tet over several pieces gets its
    // vertices' colours interpolated (the C1 error Q); in one piece that is
    // the exact function anyway.
    const bool gouraud = J.dtf && J.dtfMode == DtfRendering::VertexColors && !onePiece;
    Rgba vc[4];
    if (gouraud)
    {
      for (int f = 0; f < 4; ++f)
      {
        double rgb4[3], a4;
        tf.eval(sv[f], rgb4, a4);
        vc[f] = Rgba{ rgb4[0], rgb4[1], rgb4[2], a4 };
      }
    }
    // Their lines, for the batch (a tet over more pieces, or VertexColors,
    // goes pixel by pixel).
    PieceLines pl;
    const bool batched = !gouraud && pieceHi - pieceLo < kMaxBatchPieces;
    if (batched)
    {
      const std::vector<double>& BX = tf.breakpoints();
      pl.count = pieceHi - pieceLo + 1;
      for (int k = 0; k < pl.count; ++k)
      {
        const int pc = pieceLo + k;
        tf.pieceLine(pc, pl.c0[k], pl.cd[k], pl.x0[k], pl.invW[k]);
        pl.xa[k] = k == 0 ? -HUGE_VAL : BX[pc - 1];
        pl.xb[k] = k == pl.count - 1 ? HUGE_VAL : BX[pc];
      }
    }
    // The covered pixels, in batches: first the segments of all of them
    // (ray interval, scalars, colours and weights: straight-line lane-wise
    // code), then the composite, pixel by pixel.
    PixelBatch& b = st.batch;
    int m = 0;
    auto flushBatch = [&]() {
      const int mPad = (m + kLanes - 1) / kLanes * kLanes;
      for (int q = m; q < mPad; ++q)
      {
        // Padding lanes: a copy of the first pixel, never composited.
        b.X[q] = b.X[0];
        b.Y[q] = b.Y[0];
        b.tFar[q] = b.tFar[0];
        b.Tall[q] = b.Tall[0];
        b.dirLen[q] = b.dirLen[0];
      }
      batchSegments<Parallel>(b, mPad, tp, zNear, J.termT);
      for (int q = m; q < mPad; ++q)
      {
        b.ok[q] = 0.0;
      }
      if (batched)
      {
        batchPieces(b, mPad, pl, J.invUnit, cnt.pieces);
      }
      for (int q = 0; q < m; ++q)
      {
        if (b.ok[q] == 0.0)
        {
          cnt.terminated += b.term[q] != 0.0;
          continue;
        }
        const int p = b.p[q];
        Pending pe;
        pe.t0 = b.tin[q];
        pe.t1 = b.tout[q];
        if (gouraud)
        {
          double num[4], den[4];
          faceTerms<Parallel>(tp.nx, tp.ny, tp.nz, tp.h, b.X[q], b.Y[q], num, den);
          vertexInterpolatedSegment(vc, num, den, invH, pe.t0, pe.t1, b.len[q], J.invUnit, pe.rgb, pe.T);
          ++cnt.pieces;
        }
        else if (batched)
        {
          pe.rgb[0] = b.rgb[0][q];
          pe.rgb[1] = b.rgb[1][q];
          pe.rgb[2] = b.rgb[2][q];
          pe.T = b.T[q];
        }
        else
        {
          const SegmentColor c = integrateSegment(tf, b.s0[q], b.s1[q], b.len[q], J.invUnit);
          pe.rgb[0] = c.rgb[0];
          pe.rgb[1] = c.rgb[1];
          pe.rgb[2] = c.rgb[2];
          pe.T = c.transmittance;
          cnt.pieces += c.pieces;
        }
        st.Tall[p] *= pe.T;
        ++st.count[p];
        ++cnt.fragments;
        submit(st, p, pe, K, cnt);
      }
      m = 0;
    };
    forEachCandidatePixel(fp, rays, X0, Y0, X1, Y1, tw, [&](int i, int p, double Y) {
      b.X[m] = st.X[i - X0];
      b.Y[m] = Y;
      b.tFar[m] = st.tFar[p];
      b.Tall[m] = st.Tall[p];
      b.dirLen[m] = st.dirLen[p];
      b.p[m] = p;
      if (++m == kBatch)
      {
        flushBatch();
      }
    });
    if (m > 0)
    {
      flushBatch();
    }
  }
  // Flush the k-buffers and write the tile.
  for (int j = Y0; j <= Y1; ++j)
  {
    for (int i = X0; i <= X1; ++i)
    {
      const int p = (j - Y0) * tw + (i - X0);
      if (K > 0)
      {
        flushAll(st, p, K, cnt);
      }
      const std::size_t pix = static_cast<std::size_t>(j) * W + i;
      float* out = J.img.rgba.data() + 4 * pix;
      out[0] = static_cast<float>(st.rgb[3 * p + 0]);
      out[1] = static_cast<float>(st.rgb[3 * p + 1]);
      out[2] = static_cast<float>(st.rgb[3 * p + 2]);
      out[3] = static_cast<float>(1.0 - st.T[p]);
      J.img.segments[pix] = st.count[p];
      J.violations[pix] = st.violated[p];
    }
  }
}
} // namespace

// ------------------------------------------------------------------ renderer

void ProjectedTetrahedraRenderer::setMesh(const MeshView& mesh, const Monitor& monitor)
{
  mesh.checkIndices();
  if (!mesh.hasScalars())
  {
    throw Error("volume rendering needs point scalars");
  }
  this->Mesh = mesh;
  const Id n = mesh.numberOfTets();
  this->Orientation.assign(static_cast<std::size_t>(n), 0);
  monitor.report(0.0, "projected tetrahedra: orientation");
  tbb::parallel_for(tbb::blocked_range<Id>(0, n, 4096), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      const auto c = mesh.corners(t);
      this->Orientation[t] = static_cast<signed char>(orientationExact(c[0], c[1], c[2], c[3]));
    }
  });
  this->Degenerate = static_cast<Id>(std::count(this->Orientation.begin(), this->Orientation.end(), 0));
  monitor.report(1.0, "projected tetrahedra: orientation");
}

void ProjectedTetrahedraRenderer::setModelMatrix(const double* m)
{
  if (!m)
  {
    this->HaveModel = false;
    return;
  }
  bool identity = true;
  for (int k = 0; k < 16; ++k)
  {
    this->Model[k] = m[k];
    identity = identity && m[k] == ((k % 5 == 0) ? 1.0 : 0.0);
  }
  if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0)
  {
    throw Error("the model matrix must be affine (last row 0 0 0 1)");
  }
  this->HaveModel = !identity;
}

VolumeImage ProjectedTetrahedraRenderer::render(
  const VolumeRenderSettings& s, const Id* order, Id n, const Monitor& monitor)
{
  Timer timer;
  this->Stats = ProjectedTetrahedraStats();
  const PixelRays rays(s.camera, s.width, s.height);
  TransferFunction tf = s.transferFunction;
  // Discontinuous transfer function (optional): a compiled copy, and which
  // of its discontinuities are jumps.
  DiscontinuousTransferFunction dtfCopy;
  const DiscontinuousTransferFunction* dtf = nullptr;
  std::vector<std::uint8_t> jump;
  if (s.dtf)
  {
    dtfCopy = *s.dtf;
    dtfCopy.compile();
    dtf = &dtfCopy;
    for (const auto& d : dtf->discontinuities())
    {
      jump.push_back(d.left.r != d.right.r || d.left.g != d.right.g || d.left.b != d.right.b || d.left.a != d.right.a);
    }
    if (s.shading.enabled && dtf->hasSurfaces() && !s.gradients)
    {
      throw Error("shaded isosurfaces need the vertex gradients (VolumeRenderSettings::gradients)");
    }
  }
  else
  {
    tf.compile();
  }
  if (!(s.unitDistance > 0.0) || !std::isfinite(s.unitDistance))
  {
    throw Error("the scalar opacity unit distance must be positive");
  }
  const double invUnit = 1.0 / s.unitDistance;
  const Id numTets = this->Mesh.numberOfTets();
  if (n > 0 && !order)
  {
    throw Error("projected tetrahedra: no visibility order given");
  }
  if (n > numTets)
  {
    throw Error("projected tetrahedra: the visibility order has more entries (" + std::to_string(n) +
      ") than the mesh has tetrahedra (" + std::to_string(numTets) + ")");
  }
  if (n > std::numeric_limits<std::int32_t>::max())
  {
    throw Error("projected tetrahedra: too many tetrahedra");
  }
  {
    std::vector<bool> seen(static_cast<std::size_t>(numTets), false);
    for (Id k = 0; k < n; ++k)
    {
      const Id t = order[k];
      if (t < 0 || t >= numTets)
      {
        throw Error("projected tetrahedra: the visibility order lists tet " + std::to_string(t) +
          ", out of range [0, " + std::to_string(numTets) + ")");
      }
      if (seen[t])
      {
        throw Error("projected tetrahedra: the visibility order lists tet " + std::to_string(t) + " twice");
      }
      seen[t] = true;
    }
  }
  const int W = s.width, H = s.height;
  VolumeImage img;
  img.resize(W, H);
  this->Violations.assign(img.pixels(), 0);
  this->Stats.tetsInOrder = n;

  // 1. Eye coordinates of all points.
  const Id np = this->Mesh.numberOfPoints();
  std::vector<Vec3> eye(static_cast<std::size_t>(np));
  monitor.report(0.0, "projected tetrahedra: transform");
  tbb::parallel_for(tbb::blocked_range<Id>(0, np, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      Vec3 p = this->Mesh.points[i];
      if (this->HaveModel)
      {
        const double* M = this->Model;
        p = { M[0] * p[0] + M[1] * p[1] + M[2] * p[2] + M[3], M[4] * p[0] + M[5] * p[1] + M[6] * p[2] + M[7],
          M[8] * p[0] + M[9] * p[1] + M[10] * p[2] + M[11] };
      }
      eye[i] = rays.toEye(p);
    }
  });
  // The orientation in eye space: the model matrix may mirror.
  int mirror = 1;
  if (this->HaveModel)
  {
    const double* M = this->Model;
    const double det = M[0] * (M[5] * M[10] - M[6] * M[9]) - M[1] * (M[4] * M[10] - M[6] * M[8]) +
      M[2] * (M[4] * M[9] - M[5] * M[8]);
    if (det == 0.0)
    {
      throw Error("the model matrix is singular");
    }
    mirror = det > 0.0 ? 1 : -1;
  }
  // Eye space (right, up, forward) is left-handed relative to world space.
  const int handed = -mirror;

  // 2. Footprints (bounding pixel ranges) of every tet in the order.
  monitor.checkAbort();
  monitor.report(0.05, "projected tetrahedra: project");
  const double farDepth = rays.farDepth();
  struct Box
  {
    std::int32_t x0, x1, y0, y1;
  };
  std::vector<Box> boxes(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> info(static_cast<std::size_t>(n)); // 0..4 class, 8 clipped, 16 culled, 32 degenerate, 64 transparent
  struct DtfCounts
  {
    Id crossed = 0, pieces = 0, facets = 0, triangles = 0;
    SplitResult split;
  };
  tbb::combinable<DtfCounts> dtfCounts;
  const bool c1On = dtf && this->Options.c1Threshold >= 0.0;
  std::vector<float> colorErrors(c1On ? static_cast<std::size_t>(n) : 0, 0.0f);
  const bool c1Apply = c1On && this->Options.dtfRendering == DtfRendering::VertexColors && !dtf->surfacesOnly();
  std::vector<double> c1Where(c1Apply ? static_cast<std::size_t>(n) : 0, std::numeric_limits<double>::quiet_NaN());
  tbb::parallel_for(tbb::blocked_range<Id>(0, n, 2048), [&](const tbb::blocked_range<Id>& r) {
    for (Id k = r.begin(); k != r.end(); ++k)
    {
      const Id t = order[k];
      const int o = this->Orientation[t];
      if (o == 0)
      {
        info[k] = 32;
        continue;
      }
      const Id* v = this->Mesh.tets[t];
      {
        double lo = this->Mesh.scalars[v[0]], hi = lo;
        for (int c = 1; c < 4; ++c)
        {
          const double sc = this->Mesh.scalars[v[c]];
          lo = std::min(lo, sc);
          hi = std::max(hi, sc);
        }
        if (dtf ? !dtfVisible(*dtf, lo, hi) : !(tf.maxOpacityOver(lo, hi) > 0.0))
        {
          info[k] = 64;
          continue;
        }
        if (dtf)
        {
          DtfCounts& dc = dtfCounts.local();
          const double sc[4] = { this->Mesh.scalars[v[0]], this->Mesh.scalars[v[1]], this->Mesh.scalars[v[2]],
            this->Mesh.scalars[v[3]] };
          if (c1On)
          {
            colorErrors[k] = static_cast<float>(dtf->colorError(sc, c1Apply ? &c1Where[k] : nullptr));
          }
          const std::vector<double>& DX = dtf->values();
          const int c0 = static_cast<int>(std::upper_bound(DX.begin(), DX.end(), lo) - DX.begin());
          const int c1 = static_cast<int>(std::upper_bound(DX.begin(), DX.end(), hi) - DX.begin());
          if (hi > lo && c1 > c0)
          {
            ++dc.crossed;
            splitTetrahedron(sc, DX.data() + c0, c1 - c0, dc.split);
            dc.pieces += static_cast<Id>(dc.split.pieces.size());
            dc.facets += static_cast<Id>(dc.split.facets.size());
            for (const auto& f : dc.split.facets)
            {
              dc.triangles += f.count - 2;
            }
          }
        }
      }
      const Vec3 E[4] = { eye[v[0]], eye[v[1]], eye[v[2]], eye[v[3]] };
      int fs[4];
      for (int f = 0; f < 4; ++f)
      {
        const FacePlane pl = canonicalPlane(E, f, o * handed);
        fs[f] = faceSign(pl.n, pl.a, rays.parallel());
      }
      Footprint fp;
      if (!computeFootprint(E, fs, rays, farDepth, fp))
      {
        info[k] = 16 | (fp.clipped ? 8 : 0);
        continue;
      }
      boxes[k] = Box{ fp.x0, fp.x1, fp.y0, fp.y1 };
      info[k] = static_cast<std::uint8_t>(fp.clipped ? 8 : static_cast<int>(fp.cls));
    }
  });

  if (dtf)
  {
    dtfCounts.combine_each([&](const DtfCounts& c) {
      this->Stats.tetsCrossed += c.crossed;
      this->Stats.splitPieces += c.pieces;
      this->Stats.isosurfaceFacets += c.facets;
      this->Stats.isosurfaceTriangles += c.triangles;
    });
  }
  if (c1On)
  {
    // C1 breakpoints: the tets whose colour error exceeds the threshold,
    // largest first, within the budget (culled tets do not count).
    std::vector<Id> q;
    for (Id k = 0; k < n; ++k)
    {
      if (!(info[k] & (16 | 32 | 64)))
      {
        this->Stats.c1MaxError = std::max(this->Stats.c1MaxError, static_cast<double>(colorErrors[k]));
        if (colorErrors[k] > this->Options.c1Threshold)
        {
          q.push_back(k);
        }
      }
    }
    this->Stats.c1Candidates = static_cast<Id>(q.size());
    const Id budget = this->Options.c1Budget;
    this->Stats.c1Split = budget < 0 ? this->Stats.c1Candidates : std::min(budget, this->Stats.c1Candidates);
    if (c1Apply)
    {
      // Split the largest errors first (ties: the order position), the rest
      // keep the vertex-interpolated colour.
      std::sort(q.begin(), q.end(), [&](Id a, Id b) {
        return colorErrors[a] != colorErrors[b] ? colorErrors[a] > colorErrors[b] : a < b;
      });
      for (std::size_t r = static_cast<std::size_t>(this->Stats.c1Split); r < q.size(); ++r)
      {
        c1Where[q[r]] = std::numeric_limits<double>::quiet_NaN();
      }
      for (Id k = 0; k < n; ++k)
      {
        if (!(colorErrors[k] > this->Options.c1Threshold) || (info[k] & (16 | 32 | 64)))
        {
          c1Where[k] = std::numeric_limits<double>::quiet_NaN();
        }
      }
    }
  }

  // 3. Binning into tiles, front to back (the order is back to front).
  const int ts = std::max(4, this->Options.tileSize);
  const int tilesX = (W + ts - 1) / ts, tilesY = (H + ts - 1) / ts;
  const int numTiles = tilesX * tilesY;
  std::vector<std::int64_t> offsets(static_cast<std::size_t>(numTiles) + 1, 0);
  for (Id k = 0; k < n; ++k)
  {
    const std::uint8_t f = info[k];
    if (f & 32)
    {
      ++this->Stats.tetsDegenerate;
      continue;
    }
    if (f & 64)
    {
      ++this->Stats.tetsTransparent;
      continue;
    }
    if (f & 8)
    {
      ++this->Stats.tetsNearClipped;
    }
    if (f & 16)
    {
      ++this->Stats.tetsCulled;
      continue;
    }
    if (!(f & 8))
    {
      ++this->Stats.classCounts[f & 7];
    }
    ++this->Stats.tetsDrawn;
    const Box& b = boxes[k];
    for (int ty = b.y0 / ts; ty <= b.y1 / ts; ++ty)
    {
      for (int tx = b.x0 / ts; tx <= b.x1 / ts; ++tx)
      {
        ++offsets[static_cast<std::size_t>(ty) * tilesX + tx + 1];
      }
    }
  }
  for (int k = 0; k < numTiles; ++k)
  {
    offsets[k + 1] += offsets[k];
  }
  std::vector<std::int32_t> lists(static_cast<std::size_t>(offsets[numTiles]));
  {
    std::vector<std::int64_t> fill(offsets.begin(), offsets.end() - 1);
    for (Id k = n - 1; k >= 0; --k)
    {
      if (info[k] & (16 | 32 | 64))
      {
        continue;
      }
      const Box& b = boxes[k];
      for (int ty = b.y0 / ts; ty <= b.y1 / ts; ++ty)
      {
        for (int tx = b.x0 / ts; tx <= b.x1 / ts; ++tx)
        {
          lists[fill[static_cast<std::size_t>(ty) * tilesX + tx]++] = static_cast<std::int32_t>(k);
        }
      }
    }
  }

  // 4. Tiles in parallel.
  TileJob job{ rays, this->Mesh, this->Orientation, eye, tf, order, lists, offsets, s.opaqueDepth,
    this->Violations, img, handed, std::min(std::max(this->Options.orderRepair, 0), 64),
    this->Options.terminationTransmittance, invUnit, farDepth, ts, tilesX };
  job.dtf = dtf;
  job.dtfMode = this->Options.dtfRendering;
  job.shading = &s.shading;
  job.gradients = s.gradients;
  job.jump = &jump;
  job.c1Values = c1Apply ? c1Where.data() : nullptr;
  {
    // World gradients to eye space: [R; U; F] M^-T (M the model matrix's 3x3).
    double Minv[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    if (this->HaveModel)
    {
      const double* M = this->Model;
      const double a = M[0], b = M[1], c = M[2], d = M[4], e = M[5], f = M[6], g = M[8], hh = M[9], i = M[10];
      const double det = a * (e * i - f * hh) - b * (d * i - f * g) + c * (d * hh - e * g);
      const double adj[9] = { e * i - f * hh, c * hh - b * i, b * f - c * e, f * g - d * i, a * i - c * g,
        c * d - a * f, d * hh - e * g, b * g - a * hh, a * e - b * d };
      for (int k = 0; k < 9; ++k)
      {
        Minv[k] = adj[k] / det;
      }
    }
    // M^-T: element (r, c) = Minv(c, r).
    const Vec3 rows[3] = { rays.right(), rays.up(), rays.forward() };
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        double acc = 0.0;
        for (int k = 0; k < 3; ++k)
        {
          acc += rows[r][k] * Minv[c * 3 + k];
        }
        job.gradToEye[r * 3 + c] = acc;
      }
    }
  }
  tbb::combinable<TileState> states;
  tbb::combinable<TileCounters> counters;
  // One parallel loop over the tiles (dynamic: tiles differ in cost by
  // orders of magnitude); progress and the abort check from the thread that
  // called render(), between its tiles.
  std::atomic<int> tilesDone{ 0 };
  std::atomic<bool> stop{ false };
  const auto caller = std::this_thread::get_id();
  monitor.report(0.1, "projected tetrahedra: composite");
  tbb::parallel_for(
    tbb::blocked_range<int>(0, numTiles, 1),
    [&](const tbb::blocked_range<int>& r) {
      TileState& st = states.local();
      TileCounters& cnt = counters.local();
      for (int tile = r.begin(); tile != r.end(); ++tile)
      {
        if (stop.load(std::memory_order_relaxed))
        {
          return;
        }
        if (rays.parallel())
          renderTile<true>(job, tile, st, cnt);
        else
          renderTile<false>(job, tile, st, cnt);
        const int done = tilesDone.fetch_add(1, std::memory_order_relaxed) + 1;
        if (std::this_thread::get_id() == caller)
        {
          if (monitor.abort && monitor.abort())
          {
            stop = true;
            return;
          }
          monitor.report(0.1 + 0.9 * done / numTiles, "projected tetrahedra: composite");
        }
      }
    },
    tbb::simple_partitioner());
  if (stop)
  {
    throw Aborted();
  }
  counters.combine_each([&](const TileCounters& c) {
    this->Stats.fragments += c.fragments;
    this->Stats.pieces += c.pieces;
    this->Stats.orderRepairs += c.repairs;
    this->Stats.orderViolations += c.violations;
    this->Stats.pixelsWithViolations += c.violationPixels;
    this->Stats.terminatedFragments += c.terminated;
    this->Stats.surfaceFragments += c.surfaces;
    this->Stats.localOrderViolations += c.localViolations;
  });
  monitor.report(1.0, "projected tetrahedra: composite");
  this->Stats.seconds = timer.seconds();
  return img;
}

std::vector<Id> centroidDepthOrder(const MeshView& mesh, const Camera& camera)
{
  camera.validate();
  const Vec3 o = camera.position;
  Vec3 f = sub(camera.focalPoint, camera.position);
  f = scale(f, 1.0 / norm(f));
  const Id n = mesh.numberOfTets();
  std::vector<std::pair<double, Id>> keys(static_cast<std::size_t>(n));
  tbb::parallel_for(tbb::blocked_range<Id>(0, n, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id t = r.begin(); t != r.end(); ++t)
    {
      const auto c = mesh.corners(t);
      const Vec3 m{ 0.25 * (c[0][0] + c[1][0] + c[2][0] + c[3][0]), 0.25 * (c[0][1] + c[1][1] + c[2][1] + c[3][1]),
        0.25 * (c[0][2] + c[1][2] + c[2][2] + c[3][2]) };
      // Back to front: largest depth first.
      keys[t] = { -dot(sub(m, o), f), t };
    }
  });
  tbb::parallel_sort(keys.begin(), keys.end());
  std::vector<Id> order(static_cast<std::size_t>(n));
  for (Id k = 0; k < n; ++k)
  {
    order[k] = keys[k].second;
  }
  return order;
}

} // namespace tetviz
