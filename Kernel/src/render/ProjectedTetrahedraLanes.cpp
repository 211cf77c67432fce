// TetViz kernel: the projected-tetrahedra renderer's lane code
// (ProjectedTetrahedra.h): the segments of a batch of pixels and their
// emission-absorption integrals over the transfer function's pieces, four
// pixels at a time, compiled for AVX2 + FMA and for the baseline (picked at
// load time).

// The vector lane type below is passed only between inlined functions, so
// the ABI note on passing it by value does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

#include "ProjectedTetrahedraInternal.h"

#include <cstring>

// The batch loops of the renderer are compiled twice where the compiler can
// (GCC, x86-64): for AVX2 + FMA and for the baseline, picked at load time.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(TETVIZ_NO_SIMD_CLONES)
#define TETVIZ_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define TETVIZ_SIMD_CLONES
#endif

namespace tetviz
{
namespace projected
{
namespace
{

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

inline Lane4 maskToLane(const Mask4& m)
{
  Lane4 v;
  std::memcpy(&v, &m, sizeof v);
  return v;
}

inline bool anyLane(const Mask4& m)
{
  return (m[0] | m[1] | m[2] | m[3]) != 0;
}

/// The segments of the batch's m pixels (m a multiple of kLanes): per
/// pixel, the ray interval through the tet clipped at the near plane and
/// the pixel's far depth, the scalar at both ends and the length; ok = the
/// ray crosses the tet and the pixel is not terminated. The arithmetic of
/// rayInterval, lane-wise and without branches.
template <bool Parallel>
TETVIZ_SIMD_CLONES void laneSegments(PixelBatch& b, int m, const TetPlanes& tp, double zNear, double termT)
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

/// Colour (premultiplied) and transmittance of the batch's segments, exact
/// for the piecewise-linear transfer function: each segment is cut at the
/// breakpoints it crosses, every piece's weights come from the series
/// (EmissionAbsorption.h: both tiers, pieceWeightsQuadrature() for the
/// lanes deeper than kDeepSeriesDepth), and the pieces are composited front to back along
/// the ray (for a segment whose scalar decreases, the pieces are met in
/// decreasing order: they are composited back to front, the same sum).
/// `pieces` counts the non-empty pieces of the ok lanes.
TETVIZ_SIMD_CLONES void lanePieces(PixelBatch& b, int m, const PieceLines& pl, double invUnit, Id& pieces)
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

} // namespace

// Called from the other files: the calls to the clones go through the
// load-time dispatcher (an ifunc, local to this file like the clones; with
// target_clones on a declaration seen by a caller elsewhere, GCC would emit
// a dispatcher there, referring to clones it cannot see).
template <bool Parallel>
void batchSegments(PixelBatch& b, int m, const TetPlanes& tp, double zNear, double termT)
{
  laneSegments<Parallel>(b, m, tp, zNear, termT);
}
template void batchSegments<false>(PixelBatch& b, int m, const TetPlanes& tp, double zNear, double termT);
template void batchSegments<true>(PixelBatch& b, int m, const TetPlanes& tp, double zNear, double termT);

void batchPieces(PixelBatch& b, int m, const PieceLines& pl, double invUnit, Id& pieces)
{
  lanePieces(b, m, pl, invUnit, pieces);
}

} // namespace projected
} // namespace tetviz
