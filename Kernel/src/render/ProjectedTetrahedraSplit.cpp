// TetViz kernel: the projected-tetrahedra renderer's tetrahedra crossed by
// a discontinuity of a Discontinuous Transfer Function (ProjectedTetrahedra.h,
// DtfRendering): the on-the-fly split into pieces and isosurface facets in
// their local order, the trivial rendering and the vertex colours.
#include "ProjectedTetrahedraInternal.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tetviz
{
namespace projected
{
namespace
{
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
} // namespace

/// True when a tet with scalar range [lo, hi] adds something under the DTF.
bool dtfVisible(const DiscontinuousTransferFunction& dtf, double lo, double hi)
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
    if (st.px[p].Tall < J.termT)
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
    st.px[p].Tall *= pe.T;
    ++st.px[p].count;
    ++cnt.fragments;
    submit(st, p, pe, st.K, cnt);
  });
}

template void renderCrossedTet<false>(const TileJob& J, TileState& st, TileCounters& cnt, SplitScratch& sc,
  int X0, int Y0, int X1, int Y1, int tw, const Footprint& fp, Id t, const Vec3 E[4], int o, const double* nx,
  const double* ny, const double* nz, const double* h, const double* invH, const bool* tie, const double sv[4],
  const double ws[4], double smin, double smax, int i0, int i1, double c1Value);
template void renderCrossedTet<true>(const TileJob& J, TileState& st, TileCounters& cnt, SplitScratch& sc,
  int X0, int Y0, int X1, int Y1, int tw, const Footprint& fp, Id t, const Vec3 E[4], int o, const double* nx,
  const double* ny, const double* nz, const double* h, const double* invH, const bool* tie, const double sv[4],
  const double ws[4], double smin, double smax, int i0, int i1, double c1Value);

} // namespace projected
} // namespace tetviz
