// TetViz kernel, private: the embedding test of a boundary collapse of the
// edge-collapse decimation (thesis 5.4.2). The orientation test of evaluate()
// keeps every new tet positive; for an interior v that is enough (the new tets
// are the cones from w over the part of the link sphere of v away from w, their
// boundary is the old star's boundary, so with all tets positive they cover the
// old star exactly once). For a boundary v the boundary faces through v move
// to w and may sweep over another part of the mesh: the mesh then overlaps
// itself. Refused here: a moved boundary face (a boundary face of a new tet
// through w) that meets another boundary face of the mesh after the collapse
// other than along their shared vertices / edge (CGAL exact predicates, only
// the faces of the grid cells its box overlaps), and a boundary face through v
// whose normal flips when v moves to w. Called only for a collapse within
// the bound that passed the link condition.
#include "DecimationMesh.h"

#include "tetviz/mesh/MeshView.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>

namespace tetviz
{
namespace decimation
{
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

inline Point pt(const Vec3& p) { return Point(p[0], p[1], p[2]); }

/// Whether triangles a and b (vertex ids) meet other than along the vertices
/// and edge they share (same approach as CGAL's Polygon Mesh Processing
/// self-intersection test).
bool improperIntersection(const std::vector<Vec3>& P, const Id* a, const Id* b)
{
  int shared = 0, ia = -1, ib = -1, ja = -1, jb = -1;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      if (a[i] == b[j])
      {
        ++shared;
        if (ia < 0)
        {
          ia = i, ib = j;
        }
        else
        {
          ja = i, jb = j;
        }
      }
    }
  }
  const Point A[3] = { pt(P[a[0]]), pt(P[a[1]]), pt(P[a[2]]) };
  const Point B[3] = { pt(P[b[0]]), pt(P[b[1]]), pt(P[b[2]]) };
  if (shared == 0)
  {
    return CGAL::do_intersect(K::Triangle_3(A[0], A[1], A[2]), K::Triangle_3(B[0], B[1], B[2]));
  }
  if (shared == 1)
  {
    // They meet only at the shared vertex unless the opposite edge of one
    // meets the other triangle.
    const K::Segment_3 sa(A[(ia + 1) % 3], A[(ia + 2) % 3]), sb(B[(ib + 1) % 3], B[(ib + 2) % 3]);
    return CGAL::do_intersect(sa, K::Triangle_3(B[0], B[1], B[2])) ||
      CGAL::do_intersect(sb, K::Triangle_3(A[0], A[1], A[2]));
  }
  if (shared == 2)
  {
    // Folded over their shared edge: coplanar, third vertices on the same side.
    const Point& p = A[ia];
    const Point& q = A[ja];
    const Point& r = A[3 - ia - ja];
    const Point& s = B[3 - ib - jb];
    return CGAL::orientation(p, q, r, s) == CGAL::COPLANAR && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
  }
  return true; // the same triangle twice on the boundary
}

inline Vec3 faceNormal(const std::vector<Vec3>& P, Id a, Id b, Id c)
{
  return cross(sub(P[b], P[a]), sub(P[c], P[a]));
}
} // namespace

bool Mesh::foldsBoundary(const Trial& tr)
{
  const Id v = tr.v, w = tr.w;
  this->foldWitness = -1;
  // (1) No boundary face through v flips.
  for (size_t k = 0; k < tr.newTets.size(); ++k)
  {
    const Tet& old = this->tets[tr.newFrom[k]];
    const Tet& q = tr.newTets[k];
    const std::uint8_t flags = this->bflags[tr.newFrom[k]];
    for (int f = 0; f < 4; ++f)
    {
      if (!(flags >> f & 1u) || old[f] == v)
      {
        continue; // not on the boundary, or the face opposite v (it does not move)
      }
      const int* fi = kTetFace[f];
      const Vec3 n0 = faceNormal(this->P, old[fi[0]], old[fi[1]], old[fi[2]]);
      const Vec3 n1 = faceNormal(this->P, q[fi[0]], q[fi[1]], q[fi[2]]);
      if (!(dot(n0, n1) > 0.0))
      {
        return true;
      }
    }
  }
  // (2) No moved boundary face meets another boundary face improperly.
  const Grid& g = this->grid;
  for (size_t k = 0; k < tr.newTets.size(); ++k)
  {
    const Tet& q = tr.newTets[k];
    for (int f = 0; f < 4; ++f)
    {
      if (!(tr.newFlags[k] >> f & 1u) || q[f] == w)
      {
        continue; // only the boundary faces through w
      }
      const Id abc[3] = { q[kTetFace[f][0]], q[kTetFace[f][1]], q[kTetFace[f][2]] };
      Vec3 lo = this->P[abc[0]], hi = lo;
      for (int i = 1; i < 3; ++i)
      {
        for (int c = 0; c < 3; ++c)
        {
          lo[c] = std::min(lo[c], this->P[abc[i]][c]);
          hi[c] = std::max(hi[c], this->P[abc[i]][c]);
        }
      }
      auto boxesMeet = [&](const Id* xyz) {
        for (int c = 0; c < 3; ++c)
        {
          const double a = this->P[xyz[0]][c], b = this->P[xyz[1]][c], d = this->P[xyz[2]][c];
          if (std::max(a, std::max(b, d)) < lo[c] || std::min(a, std::min(b, d)) > hi[c])
          {
            return false;
          }
        }
        return true;
      };
      // The other boundary faces of the new tets and the newly flagged faces.
      for (const auto& fc : tr.freshFaces)
      {
        if (fc[3] == static_cast<Id>(k) && std::is_permutation(fc.begin(), fc.begin() + 3, abc))
        {
          continue;
        }
        if (boxesMeet(fc.data()) && improperIntersection(this->P, abc, fc.data()))
        {
          return true;
        }
      }
      // The boundary faces of the existing tets that stay.
      if (++this->Stamp == 0)
      {
        std::fill(this->FaceStamp.begin(), this->FaceStamp.end(), 0u);
        this->Stamp = 1;
      }
      bool hit = false;
      g.forBox(lo, hi, [&](std::size_t c) {
        for (Id e : g.faces[c])
        {
          if (hit || this->FaceStamp[e] == this->Stamp)
          {
            continue;
          }
          this->FaceStamp[e] = this->Stamp;
          const Id t = e >> 2;
          const int ff = static_cast<int>(e & 3);
          if (!this->alive[t] || !(this->bflags[t] >> ff & 1u) ||
            std::binary_search(tr.dying.begin(), tr.dying.end(), t) || !(this->trialFlags(t, tr) >> ff & 1u))
          {
            continue;
          }
          const Tet& qt = this->tets[t];
          const Id xyz[3] = { qt[kTetFace[ff][0]], qt[kTetFace[ff][1]], qt[kTetFace[ff][2]] };
          if (boxesMeet(xyz) && improperIntersection(this->P, abc, xyz))
          {
            hit = true;
            this->foldWitness = e;
          }
        }
      });
      if (hit)
      {
        return true;
      }
    }
  }
  return false;
}

} // namespace decimation
} // namespace tetviz
