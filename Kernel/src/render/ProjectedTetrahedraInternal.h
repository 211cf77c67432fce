// TetViz kernel, private to the projected-tetrahedra renderer
// (tetviz/render/ProjectedTetrahedra.h; not installed): what its files share.
//
//   ProjectedTetrahedraFootprint.cpp  classification, silhouette, pixel box
//   ProjectedTetrahedraLanes.cpp      the lanes' segments and pieces, for
//                                     AVX-512 (8 lanes), AVX2 + FMA and the
//                                     baseline (4), picked at run time; the
//                                     code itself in
//                                     ProjectedTetrahedraLanesBody.h
//   ProjectedTetrahedraSplit.cpp      tets crossed by a DTF discontinuity (the
//                                     on-the-fly split, trivial, vertex colours)
//   ProjectedTetrahedraTiles.cpp      a tile: its tets drawn, its pixels
//   ProjectedTetrahedra.cpp           the renderer: transform, projection,
//                                     binning, the tiles in parallel
//
// The helpers called per pixel (scan conversion, face planes, ray interval,
// the k-buffer) are inline here, so that they inline where they are used.
// Every file including this header is compiled with -ffp-contract=fast
// (Kernel/CMakeLists.txt), so the inline functions are the same code in all
// of them. The namespace has hidden visibility: nothing here is exported
// from the library, and the calls between the files are direct.
#pragma once

#include "tetviz/render/ProjectedTetrahedra.h"

#include "tetviz/mesh/Geometry.h"
#include "tetviz/render/EmissionAbsorption.h"
#include "tetviz/split/DiscontinuousTransferFunction.h"
#include "tetviz/split/TetSplit.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#pragma GCC visibility push(hidden)

namespace tetviz
{
namespace projected
{

// ------------------------------------------------------------------ footprint

struct Pt2
{
  double x, y;
};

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
bool computeFootprint(const Vec3 E[4], const int* fs, const PixelRays& rays, double farDepth, Footprint& fp);

// ------------------------------------------------------------------ face planes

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

// ------------------------------------------------------------------ per-tile state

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
  Id kBufferTiles = 0; // optimistic tiles rendered again with the k-buffer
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
constexpr int kLanes = 8;

/// The pixels of one tet covered in a tile, and per pixel its segment.
struct PixelBatch
{
  alignas(64) double X[kBatch], Y[kBatch], tFar[kBatch], Tall[kBatch], dirLen[kBatch];
  int p[kBatch];
  alignas(64) double tin[kBatch], tout[kBatch], s0[kBatch], s1[kBatch], len[kBatch];
  alignas(64) double ok[kBatch], term[kBatch]; // masks (0 or all ones)
  alignas(64) double rgb[3][kBatch], T[kBatch];
};

/// A tet's face planes and scalar weights, as the batch needs them.
struct TetPlanes
{
  double nx[4], ny[4], nz[4], h[4], ws[4];
  bool tie[4];
  double smin, smax;
};

/// What the projection pass (render(), step 2) computed of a drawn tet
/// (unclipped, footprint of at most 4 corners, no DTF) for the tiles: its
/// face planes and scalar weights, its footprint and the pieces of its
/// scalar range, exactly as a tile would compute them. A tile then reads one
/// record per tet instead of the order, the mesh's tets, points and scalars,
/// and does not repeat the set-up for every tile the tet covers.
struct TetRecord
{
  TetPlanes tp;
  Pt2 poly[4];
  std::int32_t x0, x1, y0, y1; // pixel box (Footprint)
  std::int32_t pieceLo, pieceHi;
  std::int32_t count; // polygon corners (3 or 4); 0: no record (the tile sets the tet up itself)
};

/// A transfer function's pieces, laid out for the lanes (built once per
/// frame): piece p (0..m) as c(s) = c0 + (s - x0) invW cd (rgba, the
/// arithmetic of TransferFunction::evalPiece) on [xa, xb) (xa = -inf for
/// piece 0, xb = +inf for piece m).
struct PieceTable
{
  static constexpr int kStride = 12; // c0[4], cd[4], x0, invW, xa, xb
  std::vector<double> v;
  void build(const TransferFunction& tf)
  {
    const int m = tf.numberOfPieces();
    const std::vector<double>& BX = tf.breakpoints();
    v.assign(static_cast<std::size_t>(m) * kStride, 0.0);
    for (int p = 0; p < m; ++p)
    {
      double* e = v.data() + static_cast<std::size_t>(p) * kStride;
      tf.pieceLine(p, e, e + 4, e[8], e[9]);
      e[10] = p == 0 ? -HUGE_VAL : BX[p - 1];
      e[11] = p == m - 1 ? HUGE_VAL : BX[p];
    }
  }
  const double* piece(int p) const { return v.data() + static_cast<std::size_t>(p) * kStride; }
};

/// The transfer-function pieces a tet's scalar range spans: pieces lo..hi
/// of the table.
struct PieceLines
{
  const PieceTable* table = nullptr;
  int lo = 0, hi = 0;
};

// The lane code (ProjectedTetrahedraLanes.cpp): each calls its clone for
// the CPU (AVX2 + FMA or the baseline, picked at load time).

/// The segments of the batch's m pixels (m a multiple of kLanes): per
/// pixel, the ray interval through the tet clipped at the near plane and
/// the pixel's far depth, the scalar at both ends and the length; ok = the
/// ray crosses the tet and the pixel is not terminated. The arithmetic of
/// rayInterval, lane-wise and without branches.
template <bool Parallel>
void batchSegments(PixelBatch& b, int m, const TetPlanes& tp, double zNear, double termT, int isa);

/// Colour (premultiplied) and transmittance of the batch's segments, exact
/// for the piecewise-linear transfer function: each segment is cut at the
/// breakpoints it crosses (per group of kLanes pixels only the pieces one of
/// its segments meets are visited; one piece: no cut at all), every piece's weights come from the series
/// (EmissionAbsorption.h: both tiers, pieceWeightsQuadrature() for the
/// lanes deeper than kDeepSeriesDepth), and the pieces are composited front to back along
/// the ray (for a segment whose scalar decreases, the pieces are met in
/// decreasing order: they are composited back to front, the same sum).
/// `pieces` counts the non-empty pieces of the ok lanes.
void batchPieces(PixelBatch& b, int m, const PieceLines& pl, double invUnit, Id& pieces, int isa);

// ------------------------------------------------------------------ compositing: the k-buffer

/// A pixel of the tile being rendered: its colour and transmittance so far
/// (rgb, T: what is composited), the transmittance of every segment met
/// (Tall: with those still in the k-buffer, for early termination), the
/// exit depth of the deepest composited segment (last: order violations),
/// the entry depth of the k-buffer's last entry (newest; -inf when empty),
/// its segment count, the k-buffer ring's head and size, the violation flag.
/// One cache line: a segment touches only its pixel's line and its ring.
struct alignas(64) PixelState
{
  double rgb[3];
  double T, Tall, last, newest;
  std::int32_t count;
  std::uint8_t head, npend, violated;
};

struct TileState
{
  SplitScratch scratch;
  std::vector<double> dirLen, tFar, X;
  PixelBatch batch;
  std::vector<PixelState> px;
  std::vector<Pending> pend;
  bool fastKBuffer = true; // submit()'s common case (ProjectedTetrahedraOptions::kBufferFastPath)
  /// The k-buffer depth of this pass over the tile: the job's K, or 0 in the
  /// optimistic pass (ProjectedTetrahedraOptions::optimisticKBuffer), which
  /// composites at once and sets `outOfOrder` when a pixel's segment does not
  /// enter strictly behind the one before it (PixelState::newest: the entry
  /// depth of the pixel's last segment), the case where the k-buffer could
  /// composite in another sequence.
  int K = 0;
  bool optimistic = false;
  bool outOfOrder = false;
  void reset(int pixels, int k)
  {
    PixelState z;
    z.rgb[0] = z.rgb[1] = z.rgb[2] = 0.0;
    z.T = z.Tall = 1.0;
    z.last = z.newest = -HUGE_VAL;
    z.count = 0;
    z.head = z.npend = z.violated = 0;
    px.assign(pixels, z);
    pend.resize(static_cast<std::size_t>(pixels) * std::max(k, 1));
  }
};

[[gnu::always_inline]] inline void flushOne(TileState& st, int p, const Pending& e, TileCounters& c)
{
  const double last = st.px[p].last;
  if (e.t0 < last - 1e-9 * std::fabs(last))
  {
    ++c.violations;
    if (!st.px[p].violated)
    {
      st.px[p].violated = 1;
      ++c.violationPixels;
    }
  }
  const double t = st.px[p].T;
  st.px[p].rgb[0] += t * e.rgb[0];
  st.px[p].rgb[1] += t * e.rgb[1];
  st.px[p].rgb[2] += t * e.rgb[2];
  st.px[p].T = t * e.T;
  st.px[p].last = std::max(last, e.t1);
}

/// The optimistic pass's order check (TileState::optimistic): records a
/// segment entering the pixel at t0 and says whether it does not enter
/// strictly behind the pixel's last one (PixelState::newest).
[[gnu::always_inline]] inline bool enteredOutOfOrder(PixelState& px, double t0)
{
  const bool out = !(t0 > px.newest);
  px.newest = t0;
  return out;
}

/// The pixel's k-buffer is a ring of K entries sorted by entry depth from
/// its head; segments normally arrive in depth order and are appended.
/// `newest[p]` is the entry depth of the ring's last entry (the largest; -inf
/// when empty). The general case (a segment in front of a pending one: the
/// repair; or level with the head of a full ring) is submitSlow().
void submitSlow(TileState& st, int p, const Pending& e, int K, TileCounters& c);

/// The common case of submit(), a segment behind every pending one: a full
/// ring composites its head and the segment takes the head's slot (the slot
/// after the last one in the ring); else it is appended. The same
/// composites in the same sequence as the general case.
[[gnu::always_inline]] inline void submit(TileState& st, int p, const Pending& e, int K, TileCounters& c)
{
  if (K <= 0)
  {
    if (st.optimistic)
    {
      st.outOfOrder |= enteredOutOfOrder(st.px[p], e.t0);
    }
    flushOne(st, p, e, c);
    return;
  }
  if (st.fastKBuffer && e.t0 >= st.px[p].newest)
  {
    Pending* arr = st.pend.data() + static_cast<std::size_t>(p) * K;
    const int h = st.px[p].head, m = st.px[p].npend;
    if (m == K)
    {
      Pending& slot = arr[h];
      if (e.t0 > slot.t0)
      {
        flushOne(st, p, slot, c);
        slot = e;
        st.px[p].head = static_cast<std::uint8_t>(h + 1 == K ? 0 : h + 1);
        st.px[p].newest = e.t0;
        return;
      }
    }
    else
    {
      const int k = h + m;
      arr[k >= K ? k - K : k] = e;
      st.px[p].npend = static_cast<std::uint8_t>(m + 1);
      st.px[p].newest = e.t0;
      return;
    }
  }
  submitSlow(st, p, e, K, c);
}

inline void flushAll(TileState& st, int p, int K, TileCounters& c)
{
  st.px[p].newest = -HUGE_VAL;
  const Pending* arr = st.pend.data() + static_cast<std::size_t>(p) * K;
  int k = st.px[p].head;
  for (int q = 0; q < st.px[p].npend; ++q)
  {
    flushOne(st, p, arr[k], c);
    k = k + 1 == K ? 0 : k + 1;
  }
  st.px[p].npend = 0;
}

// ------------------------------------------------------------------ per tile and per pixel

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
  // The pieces of tf, and per DTF block those of its function (the lanes'
  // layout, PieceTable).
  const PieceTable* table = nullptr;
  const std::vector<PieceTable>* blockTables = nullptr;
  // Per order position, the projection pass's record (nullptr: none).
  const TetRecord* records = nullptr;
  int isa = 0; // the lanes' instruction set (projectedTetrahedraInstructionSet)
  bool fastKBuffer = true; // ProjectedTetrahedraOptions::kBufferFastPath
  bool optimisticKBuffer = true; // ProjectedTetrahedraOptions::optimisticKBuffer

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

// ------------------------------------------------------------------ tiles (ProjectedTetrahedraTiles.cpp)

/// Renders one tile: walks its list front to back; exact segment per
/// covered pixel centre; k-buffer; writes the tile's pixels.
template <bool Parallel>
void renderTile(const TileJob& J, int tile, TileState& st, TileCounters& cnt);

// ------------------------------------------------------------------ DTF (ProjectedTetrahedraSplit.cpp)

/// True when a tet with scalar range [lo, hi] adds something under the DTF.
bool dtfVisible(const DiscontinuousTransferFunction& dtf, double lo, double hi);

/// Renders one tetrahedron crossed by the DTF's discontinuities i0..i1-1 into
/// the tile (see DtfRendering). Per pixel the tet's whole contribution
/// (pieces and facets in their local order) is accumulated front to back and
/// submitted as one segment [tin, tout], so the pixel's k-buffer sees the
/// same segments as without splitting.
template <bool Parallel>
void renderCrossedTet(const TileJob& J, TileState& st, TileCounters& cnt, SplitScratch& sc, int X0, int Y0, int X1,
  int Y1, int tw, const Footprint& fp, Id t, const Vec3 E[4], int o, const double* nx, const double* ny,
  const double* nz, const double* h, const double* invH, const bool* tie, const double sv[4], const double ws[4],
  double smin, double smax, int i0, int i1, double c1Value);

} // namespace projected
} // namespace tetviz

#pragma GCC visibility pop
