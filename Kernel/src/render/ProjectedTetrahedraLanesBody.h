// TetViz kernel, private to ProjectedTetrahedraLanes.cpp: the lane code,
// included once per instruction set with TETVIZ_LANE_TARGET (the function
// attribute), N (the lane count) and TETVIZ_LANE_NS (the namespace of this
// copy) defined. Every function here is compiled with its own target
// attribute, so that the compiler lowers the vector types for that target.
// (No include guard: included several times on purpose.)

namespace TETVIZ_LANE_NS
{
constexpr int N = TETVIZ_LANE_N;

template <class V>
TETVIZ_LANE_TARGET inline V loadLane(const double* p)
{
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
TETVIZ_LANE_TARGET inline void storeLane(double* p, const V& v)
{
  std::memcpy(p, &v, sizeof v);
}
template <class V, class M>
TETVIZ_LANE_TARGET inline V maskToLane(const M& m)
{
  V v;
  std::memcpy(&v, &m, sizeof v);
  return v;
}
// The horizontal operations of a group (any lane set, smallest and largest
// lane, lane sum) in one instruction or a short tree with AVX-512 and AVX2
// (the compiler scalarizes the lane loops: a lane extraction each); the
// same values (the min/max of non-NaN lanes; +-0 compare equal where used).
template <int K, class M>
TETVIZ_LANE_TARGET inline bool anyLane(const M& m)
{
#if TETVIZ_LANE_ISA == 2
  __m512i v;
  std::memcpy(&v, &m, sizeof v);
  return _mm512_test_epi64_mask(v, v) != 0;
#elif TETVIZ_LANE_ISA == 1
  __m256i v;
  std::memcpy(&v, &m, sizeof v);
  return !_mm256_testz_si256(v, v);
#else
  long long r = 0;
  for (int l = 0; l < K; ++l)
    r |= m[l];
  return r != 0;
#endif
}
template <class V>
TETVIZ_LANE_TARGET inline double minLane(const V& x)
{
#if TETVIZ_LANE_ISA == 2
  __m256d a, b; // the two halves (memcpy: GCC 12 warns in the extract intrinsics)
  std::memcpy(&a, &x, sizeof a);
  std::memcpy(&b, reinterpret_cast<const char*>(&x) + sizeof a, sizeof b);
  const __m256d q = _mm256_min_pd(a, b);
  const __m128d h = _mm_min_pd(_mm256_castpd256_pd128(q), _mm256_extractf128_pd(q, 1));
  return _mm_cvtsd_f64(_mm_min_sd(h, _mm_unpackhi_pd(h, h)));
#elif TETVIZ_LANE_ISA == 1
  __m256d v;
  std::memcpy(&v, &x, sizeof v);
  __m128d h = _mm_min_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_min_sd(h, _mm_unpackhi_pd(h, h)));
#else
  double r = x[0];
  for (int l = 1; l < N; ++l)
    r = x[l] < r ? x[l] : r;
  return r;
#endif
}
template <class V>
TETVIZ_LANE_TARGET inline double maxLane(const V& x)
{
#if TETVIZ_LANE_ISA == 2
  __m256d a, b;
  std::memcpy(&a, &x, sizeof a);
  std::memcpy(&b, reinterpret_cast<const char*>(&x) + sizeof a, sizeof b);
  const __m256d q = _mm256_max_pd(a, b);
  const __m128d h = _mm_max_pd(_mm256_castpd256_pd128(q), _mm256_extractf128_pd(q, 1));
  return _mm_cvtsd_f64(_mm_max_sd(h, _mm_unpackhi_pd(h, h)));
#elif TETVIZ_LANE_ISA == 1
  __m256d v;
  std::memcpy(&v, &x, sizeof v);
  __m128d h = _mm_max_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_max_sd(h, _mm_unpackhi_pd(h, h)));
#else
  double r = x[0];
  for (int l = 1; l < N; ++l)
    r = x[l] > r ? x[l] : r;
  return r;
#endif
}
template <class M>
TETVIZ_LANE_TARGET inline long long sumLane(const M& m)
{
#if TETVIZ_LANE_ISA == 2
  __m256i a, b;
  std::memcpy(&a, &m, sizeof a);
  std::memcpy(&b, reinterpret_cast<const char*>(&m) + sizeof a, sizeof b);
  const __m256i q = _mm256_add_epi64(a, b);
  const __m128i h = _mm_add_epi64(_mm256_castsi256_si128(q), _mm256_extracti128_si256(q, 1));
  return _mm_cvtsi128_si64(h) + _mm_extract_epi64(h, 1);
#else
  long long r = 0;
  for (int l = 0; l < N; ++l)
    r += m[l];
  return r;
#endif
}

/// The segments of the batch's m pixels (m a multiple of kLanes): per
/// pixel, the ray interval through the tet clipped at the near plane and
/// the pixel's far depth, the scalar at both ends and the length; ok = the
/// ray crosses the tet and the pixel is not terminated. The arithmetic of
/// rayInterval, lane-wise and without branches.
template <bool Parallel>
TETVIZ_LANE_TARGET void laneSegments(PixelBatch& b, int m, const TetPlanes& tp, double zNear, double termT)
{
  typedef typename LaneTypes<N>::V Lane4;
  typedef typename LaneTypes<N>::M Mask4;
  for (int q = 0; q < m; q += N)
  {
    const Lane4 X = loadLane<Lane4>(b.X + q), Y = loadLane<Lane4>(b.Y + q);
    Lane4 tin = Lane4{} + zNear, tout = loadLane<Lane4>(b.tFar + q), A{}, B{};
    Mask4 miss{};
    for (int f = 0; f < 4; ++f)
    {
      // faceTerms(), lane-wise.
      const Lane4 den = Parallel ? Lane4{} + tp.nz[f] : tp.nx[f] * X + (tp.ny[f] * Y + tp.nz[f]);
      const Lane4 num = Parallel ? (-tp.nx[f]) * X + (tp.h[f] - tp.ny[f] * Y) : Lane4{} + tp.h[f];
      const Lane4 r = num / den;
      tout = ((den > 0.0) & (r < tout)) ? r : tout;
      tin = ((den < 0.0) & (r > tin)) ? r : tin;
      const Mask4 onPlane = tp.tie[f] ? (num < 0.0) : (num <= 0.0);
      miss |= (den == 0.0) & onPlane;
      A += tp.ws[f] * num;
      B += tp.ws[f] * den;
    }
    const Mask4 term = loadLane<Lane4>(b.Tall + q) < termT;
    const Mask4 ok = ~term & ~miss & (tout > tin);
    storeLane<Lane4>(b.term + q, maskToLane<Lane4>(term));
    storeLane<Lane4>(b.ok + q, maskToLane<Lane4>(ok));
    storeLane<Lane4>(b.tin + q, tin);
    storeLane<Lane4>(b.tout + q, tout);
    const Lane4 a0 = A - tin * B, a1 = A - tout * B;
    storeLane<Lane4>(b.s0 + q, a0 < tp.smin ? Lane4{} + tp.smin : (a0 > tp.smax ? Lane4{} + tp.smax : a0));
    storeLane<Lane4>(b.s1 + q, a1 < tp.smin ? Lane4{} + tp.smin : (a1 > tp.smax ? Lane4{} + tp.smax : a1));
    storeLane<Lane4>(b.len + q, (tout - tin) * loadLane<Lane4>(b.dirLen + q));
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
TETVIZ_LANE_TARGET void lanePieces(PixelBatch& b, int m, const PieceLines& pl, double invUnit, Id& pieces)
{
  typedef typename LaneTypes<N>::V Lane4;
  typedef typename LaneTypes<N>::M Mask4;
  constexpr int kLanes = N;
  const Lane4 zero{}, one = zero + 1.0;
  const Lane4 inf = zero + HUGE_VAL;
  const PieceTable& tab = *pl.table;
  for (int q = 0; q < m; q += N)
  {
    const Lane4 s0 = loadLane<Lane4>(b.s0 + q), s1 = loadLane<Lane4>(b.s1 + q), len = loadLane<Lane4>(b.len + q);
    const Mask4 ok = loadLane<Lane4>(b.ok + q) != 0.0;
    if (!anyLane<N>(ok))
    {
      for (int c = 0; c < 3; ++c)
        storeLane<Lane4>(b.rgb[c] + q, zero);
      storeLane<Lane4>(b.T + q, one);
      continue;
    }
    const Mask4 asc = s1 > s0;
    const Lane4 lo = asc ? s0 : s1, hi = asc ? s1 : s0;
    const Mask4 flat = !(hi > lo);
    // The pieces the group's segments meet (ok lanes): pa..pb. A piece no
    // lane meets contributes exactly nothing (frac = 0: zero weights,
    // transmittance 1), so it is not visited.
    int pa = pl.lo, pb = pl.hi;
    if (pa < pb)
    {
      const Lane4 gl = ok ? lo : inf, gh = ok ? hi : -inf;
      const double mn = minLane(gl), mx = maxLane(gh);
      while (pa < pb && !(mn < tab.piece(pa)[11]))
        ++pa; // piece pa ends at or before the smallest scalar
      while (pb > pa && !(mx > tab.piece(pb)[10]))
        --pb; // piece pb begins at or after the largest one
    }
    const bool single = pa == pb;
    const Lane4 invRange = single ? one : (flat ? zero : one / (flat ? one : hi - lo));
    Lane4 C[3] = { zero, zero, zero }, T = one;
    Mask4 count{};
    for (int k = pa; k <= pb; ++k)
    {
      const double* e = tab.piece(k);
      const double* c0 = e;
      const double* cd = e + 4;
      const double x0 = e[8], invW = e[9], xa = e[10], xb = e[11];
      Lane4 sa = lo, sb = hi, frac = one;
      if (!single)
      {
        sa = lo > xa ? lo : zero + xa;
        sb = hi < xb ? hi : zero + xb;
        const Lane4 inside = flat ? (((lo >= xa) & (lo < xb)) ? one : zero) : zero;
        frac = flat ? inside : (sb > sa ? (sb - sa) * invRange : zero);
      }
      const Lane4 sf = asc ? sa : sb, sk = asc ? sb : sa; // front and back ends
      const Lane4 uf = (sf - x0) * invW, uk = (sk - x0) * invW;
      const Lane4 of = c0[3] + uf * cd[3], ok2 = c0[3] + uk * cd[3];
      const Lane4 scale = (invUnit * len) * frac;
      const Lane4 z0 = (of > 0.0 ? of : zero) * scale, z1 = (ok2 > 0.0 ? ok2 : zero) * scale;
      Lane4 w0, w1, Tp;
      seriesWeights(z0, z1, w0, w1, Tp);
      const Lane4 depth = 0.5 * (z0 + z1);
      const Mask4 mid = ok & (depth > kSeriesDepth) & (depth <= kDeepSeriesDepth);
      if (anyLane<N>(mid))
      {
        Lane4 v0, v1, vT;
        seriesWeightsDeep(z0, z1, v0, v1, vT);
        w0 = mid ? v0 : w0;
        w1 = mid ? v1 : w1;
        Tp = mid ? vT : Tp;
      }
      const Mask4 deep = ok & !(depth <= kDeepSeriesDepth);
      if (anyLane<N>(deep))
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
        const Lane4 cp = (c0[c] + uf * cd[c]) * w0 + (c0[c] + uk * cd[c]) * w1;
        C[c] = asc ? C[c] + T * cp : cp + Tp * C[c];
      }
      T = T * Tp;
      count -= ok & (frac > 0.0);
    }
    for (int c = 0; c < 3; ++c)
    {
      storeLane<Lane4>(b.rgb[c] + q, C[c]);
    }
    storeLane<Lane4>(b.T + q, T);
    pieces += sumLane(count);
  }
}

} // namespace TETVIZ_LANE_NS
