// TetViz kernel: the projected-tetrahedra renderer's screen footprints
// (ProjectedTetrahedra.h): the Shirley-Tuchman classification of a
// tetrahedron's projection, its silhouette or the convex hull of its
// (near-clipped) projected corners, and its pixel box.
#include "ProjectedTetrahedraInternal.h"

#include <algorithm>
#include <cmath>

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

namespace projected
{
namespace
{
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
} // namespace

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

} // namespace projected
} // namespace tetviz
