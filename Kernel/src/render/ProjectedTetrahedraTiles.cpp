// TetViz kernel: the projected-tetrahedra renderer's tiles
// (ProjectedTetrahedra.h): renderTile walks a tile's list of tets front to
// back (the record of the projection pass, or the tet set up here), draws
// each (drawTet: the covered pixels in batches through the lanes, the
// composite, the k-buffer) and writes the tile's pixels.
#include "ProjectedTetrahedraInternal.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tetviz
{
namespace projected
{
namespace
{
/// Draws one tet into the tile: its covered pixels in batches, first the
/// segments of all of them (ray interval, scalars, colours and weights:
/// straight-line lane-wise code), then the composite, pixel by pixel.
/// gouraud: VertexColors (vc, invH: the vertices' colours and the faces'
/// inverse heights), pixel by pixel.
template <bool Parallel>
void drawTet(const TileJob& J, TileState& st, TileCounters& cnt, int X0, int Y0, int X1, int Y1, int tw,
  const Footprint& fp, const TetPlanes& tp, const PieceLines& pl, bool gouraud, const Rgba* vc, const double* invH)
{
  const PixelRays& rays = J.rays;
  const double zNear = rays.nearDepth();
  const int K = st.K;
  PixelBatch& b = st.batch;
  // The tile's arrays as plain pointers (the batch's stores cannot move
  // them: loaded once, not per pixel).
  PixelState* const __restrict px = st.px.data();
  const double* const __restrict colX = st.X.data() - X0;
  const double* const __restrict tFar = st.tFar.data();
  const double* const __restrict dirLen = st.dirLen.data();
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
    batchSegments<Parallel>(b, mPad, tp, zNear, J.termT, J.isa);
    for (int q = m; q < mPad; ++q)
    {
      b.ok[q] = 0.0;
    }
    if (!gouraud)
    {
      batchPieces(b, mPad, pl, J.invUnit, cnt.pieces, J.isa);
    }
    if (K == 0 && !gouraud)
    {
      // No k-buffer: composite at once (flushOne; Tall = T here).
      Id fragments = 0, terminated = 0, violations = 0, violationPixels = 0;
      bool outOfOrder = false;
      const bool checkOrder = st.optimistic; // a local: not reloaded after each store to the pixels
      for (int q = 0; q < m; ++q)
      {
        if (b.ok[q] == 0.0)
        {
          terminated += b.term[q] != 0.0;
          continue;
        }
        ++fragments;
        PixelState& P = px[b.p[q]];
        const double t0 = b.tin[q], last = P.last;
        if (checkOrder)
        {
          outOfOrder |= enteredOutOfOrder(P, t0);
        }
        if (t0 < last - 1e-9 * std::fabs(last))
        {
          ++violations;
          if (!P.violated)
          {
            P.violated = 1;
            ++violationPixels;
          }
        }
        const double t = P.T, Ts = b.T[q];
        P.rgb[0] += t * b.rgb[0][q];
        P.rgb[1] += t * b.rgb[1][q];
        P.rgb[2] += t * b.rgb[2][q];
        P.T = t * Ts;
        P.Tall *= Ts;
        P.last = std::max(last, b.tout[q]);
        ++P.count;
      }
      cnt.fragments += fragments;
      cnt.terminated += terminated;
      cnt.violations += violations;
      cnt.violationPixels += violationPixels;
      st.outOfOrder |= outOfOrder;
      m = 0;
      return;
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
      else
      {
        pe.rgb[0] = b.rgb[0][q];
        pe.rgb[1] = b.rgb[1][q];
        pe.rgb[2] = b.rgb[2][q];
        pe.T = b.T[q];
      }
      px[p].Tall *= pe.T;
      ++px[p].count;
      ++cnt.fragments;
      submit(st, p, pe, K, cnt);
    }
    m = 0;
  };
  forEachCandidatePixel(fp, rays, X0, Y0, X1, Y1, tw, [&](int i, int p, double Y) {
    b.X[m] = colX[i];
    b.Y[m] = Y;
    b.tFar[m] = tFar[p];
    b.Tall[m] = px[p].Tall;
    b.dirLen[m] = dirLen[p];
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

} // namespace

/// The k-buffer's general case (submit() takes the common one): the
/// segment is put in depth order among the pending ones; a full ring first
/// composites its head, or the segment itself when it lies in front of (or
/// level with) every pending one.
void submitSlow(TileState& st, int p, const Pending& e, int K, TileCounters& c)
{
  Pending* arr = st.pend.data() + static_cast<std::size_t>(p) * K;
  int h = st.px[p].head;
  int m = st.px[p].npend;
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
  st.px[p].head = static_cast<std::uint8_t>(h);
  st.px[p].npend = static_cast<std::uint8_t>(m + 1);
  st.px[p].newest = at(m).t0;
}

/// Draws the tile's list of tets front to back into st (st.K, st.optimistic
/// set by renderTile); the optimistic pass stops at the first tet after a
/// segment out of order.
template <bool Parallel>
void drawList(const TileJob& J, int tile, TileState& st, TileCounters& cnt, int X0, int Y0, int X1, int Y1, int tw)
{
  const PixelRays& rays = J.rays;
  const std::int64_t e0 = J.offsets[tile], e1 = J.offsets[tile + 1];
  for (std::int64_t e = e0; e < e1; ++e)
  {
    if (st.outOfOrder)
    {
      return; // the optimistic pass gives up (renderTile draws the tile again)
    }
    const Id k = J.lists[e];
    if (J.records)
    {
      if (e + 8 < e1)
      {
        // The record eight entries on: its 5 cache lines.
        const char* r = reinterpret_cast<const char*>(J.records + J.lists[e + 8]);
        for (int c = 0; c < static_cast<int>(sizeof(TetRecord)); c += 64)
          __builtin_prefetch(r + c);
      }
      const TetRecord& R = J.records[k];
      if (R.count > 0)
      {
        Footprint fp;
        fp.count = R.count;
        for (int c = 0; c < R.count; ++c)
          fp.poly[c] = R.poly[c];
        fp.x0 = R.x0;
        fp.x1 = R.x1;
        fp.y0 = R.y0;
        fp.y1 = R.y1;
        PieceLines pl;
        pl.table = J.table;
        pl.lo = R.pieceLo;
        pl.hi = R.pieceHi;
        drawTet<Parallel>(J, st, cnt, X0, Y0, X1, Y1, tw, fp, R.tp, pl, false, nullptr, nullptr);
        continue;
      }
    }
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
    const PieceTable* table = J.table;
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
      const int block = J.dtf->blockOf(smin);
      tfp = &J.dtf->blockFunction(block);
      table = &(*J.blockTables)[block];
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
    // Their lines, for the batch (VertexColors goes pixel by pixel).
    PieceLines pl;
    pl.table = table;
    pl.lo = pieceLo;
    pl.hi = pieceHi;
    drawTet<Parallel>(J, st, cnt, X0, Y0, X1, Y1, tw, fp, tp, pl, gouraud, vc, invH);
  }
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
  st.reset(tw * th, K);
  st.fastKBuffer = J.fastKBuffer;
  st.outOfOrder = false;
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
  // Optimistic (ProjectedTetrahedraOptions::optimisticKBuffer): first
  // without the k-buffer. When every pixel's segments arrive in strictly
  // increasing entry depth, the k-buffer would have composited them in that
  // same sequence (it only delays them), so the pixels are the k-buffer's bit
  // for bit; at the first segment that does not, the tile is drawn again with
  // the k-buffer from scratch (its counters too). Not with a DTF: surfaces
  // and split pieces meet at equal depths.
  const bool optimistic = K > 0 && J.optimisticKBuffer && !J.dtf;
  const TileCounters before = cnt;
  st.K = optimistic ? 0 : K;
  st.optimistic = optimistic;
  drawList<Parallel>(J, tile, st, cnt, X0, Y0, X1, Y1, tw);
  st.optimistic = false;
  if (st.outOfOrder) // (only the optimistic pass sets it)
  {
    cnt = before;
    ++cnt.kBufferTiles;
    st.reset(tw * th, K);
    st.outOfOrder = false;
    st.K = K;
    drawList<Parallel>(J, tile, st, cnt, X0, Y0, X1, Y1, tw);
  }
  // Flush the k-buffers and write the tile.
  for (int j = Y0; j <= Y1; ++j)
  {
    for (int i = X0; i <= X1; ++i)
    {
      const int p = (j - Y0) * tw + (i - X0);
      if (st.K > 0)
      {
        flushAll(st, p, st.K, cnt);
      }
      const std::size_t pix = static_cast<std::size_t>(j) * W + i;
      float* out = J.img.rgba.data() + 4 * pix;
      out[0] = static_cast<float>(st.px[p].rgb[0]);
      out[1] = static_cast<float>(st.px[p].rgb[1]);
      out[2] = static_cast<float>(st.px[p].rgb[2]);
      out[3] = static_cast<float>(1.0 - st.px[p].T);
      J.img.segments[pix] = st.px[p].count;
      J.violations[pix] = st.px[p].violated;
    }
  }
}

template void renderTile<false>(const TileJob& J, int tile, TileState& st, TileCounters& cnt);
template void renderTile<true>(const TileJob& J, int tile, TileState& st, TileCounters& cnt);

} // namespace projected
} // namespace tetviz
