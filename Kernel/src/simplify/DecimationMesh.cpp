// TetViz kernel, private: the mutable mesh of the edge-collapse decimation
// (see DecimationMesh.h).
#include "DecimationMesh.h"

#include "tetviz/mesh/Adjacency.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tetviz
{
namespace decimation
{
namespace
{
inline int localIndex(const Tet& t, Id v)
{
  for (int k = 0; k < 4; ++k)
  {
    if (t[k] == v)
    {
      return k;
    }
  }
  return -1;
}

inline bool contains(const Tet& t, Id v) { return localIndex(t, v) >= 0; }

template <class T>
void sortUnique(std::vector<T>& a)
{
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
}

inline std::array<Id, 2> edge(Id a, Id b) { return a < b ? std::array<Id, 2>{ { a, b } } : std::array<Id, 2>{ { b, a } }; }

inline std::array<Id, 3> triangle(Id a, Id b, Id c)
{
  std::array<Id, 3> t{ { a, b, c } };
  std::sort(t.begin(), t.end());
  return t;
}

Id findRoot(std::vector<Id>& parent, Id x)
{
  while (parent[x] != x)
  {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

/// Smallest det[b-a, c-a, d-a] of a new tet relative to its longest edge
/// cubed: below it the tet is flat in floating point (e.g. three vertices
/// collinear but for the rounding of their coordinates), positive only by
/// the exact sign, and the barycentric coordinates in it are noise.
constexpr double kFlatTet = 1e-8;

/// Whether the positive tet (a, b, c, d) is numerically flat (see kFlatTet).
bool numericallyFlat(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
  const Vec3 e[6] = { sub(b, a), sub(c, a), sub(d, a), sub(c, b), sub(d, b), sub(d, c) };
  double l2 = 0.0;
  for (const Vec3& x : e)
  {
    l2 = std::max(l2, dot(x, x));
  }
  const double det = dot(e[0], cross(e[1], e[2]));
  return !(det > kFlatTet * l2 * std::sqrt(l2));
}

} // namespace

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double bary[3])
{
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    bary[0] = 1.0, bary[1] = 0.0, bary[2] = 0.0;
    return a;
  }
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    bary[0] = 0.0, bary[1] = 1.0, bary[2] = 0.0;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    const double t = d1 / (d1 - d3);
    bary[0] = 1.0 - t, bary[1] = t, bary[2] = 0.0;
    return add(a, scale(ab, t));
  }
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    bary[0] = 0.0, bary[1] = 0.0, bary[2] = 1.0;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    const double t = d2 / (d2 - d6);
    bary[0] = 1.0 - t, bary[1] = 0.0, bary[2] = t;
    return add(a, scale(ac, t));
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
  {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    bary[0] = 0.0, bary[1] = 1.0 - t, bary[2] = t;
    return add(b, scale(sub(c, b), t));
  }
  const double den = 1.0 / (va + vb + vc);
  const double s = vb * den, t = vc * den;
  bary[0] = 1.0 - s - t, bary[1] = s, bary[2] = t;
  return add(a, add(scale(ab, s), scale(ac, t)));
}

void Mesh::build(const Monitor& monitor)
{
  const Id np = static_cast<Id>(this->P.size());
  const Id nt = static_cast<Id>(this->tets.size());
  const TetsView view(reinterpret_cast<const Id*>(this->tets.data()), nt);
  const FaceAdjacency adj = buildFaceAdjacency(view, np, monitor);
  this->alive.assign(static_cast<size_t>(nt), 1);
  this->bflags.assign(static_cast<size_t>(nt), 0);
  this->bucket.assign(static_cast<size_t>(nt), {});
  this->tetError.assign(static_cast<size_t>(nt), 0.0);
  this->tetWarping.assign(static_cast<size_t>(nt), 0.0);
  this->star.assign(static_cast<size_t>(np), {});
  this->vertexAlive.assign(static_cast<size_t>(np), 0);
  std::vector<Id> parent(static_cast<size_t>(np));
  std::iota(parent.begin(), parent.end(), Id(0));
  std::vector<std::uint8_t> onBoundary(static_cast<size_t>(np), 0);
  for (Id t = 0; t < nt; ++t)
  {
    const Tet& q = this->tets[t];
    for (int k = 0; k < 4; ++k)
    {
      this->star[q[k]].push_back(t);
      this->vertexAlive[q[k]] = 1;
      if (adj.neighbor(t, k) == FaceAdjacency::kBoundary)
      {
        this->bflags[t] |= std::uint8_t(1u << k);
        const Id a = q[kTetFace[k][0]], b = q[kTetFace[k][1]], c = q[kTetFace[k][2]];
        onBoundary[a] = onBoundary[b] = onBoundary[c] = 1;
        const Id ra = findRoot(parent, a);
        parent[findRoot(parent, b)] = ra;
        parent[findRoot(parent, c)] = ra;
      }
    }
  }
  this->component.assign(static_cast<size_t>(np), -1);
  this->componentSize.clear();
  std::vector<Id> rootComponent(static_cast<size_t>(np), -1);
  for (Id v = 0; v < np; ++v)
  {
    if (!onBoundary[v])
    {
      continue;
    }
    const Id r = findRoot(parent, v);
    if (rootComponent[r] < 0)
    {
      rootComponent[r] = static_cast<Id>(this->componentSize.size());
      this->componentSize.push_back(0);
    }
    this->component[v] = rootComponent[r];
    ++this->componentSize[rootComponent[r]];
  }
  this->datumError.assign(static_cast<size_t>(np), 0.0);
  this->datumWarping.assign(static_cast<size_t>(np), 0.0);
  this->datumOutside.assign(static_cast<size_t>(np), 0);
  this->boundaryVertex.assign(static_cast<size_t>(np), 0);
  this->starVersion.assign(static_cast<size_t>(np), 0);
  for (Id v = 0; v < np; ++v)
  {
    this->boundaryVertex[v] = this->computeBoundaryVertex(v) ? 1 : 0;
  }
  this->aliveTets = nt;
  this->aliveVertices = std::count(this->vertexAlive.begin(), this->vertexAlive.end(), std::uint8_t(1));
}

bool Mesh::computeBoundaryVertex(Id v) const
{
  for (Id t : this->star[v])
  {
    const int iv = localIndex(this->tets[t], v);
    if (this->bflags[t] & ~(1u << iv) & 0xFu)
    {
      return true;
    }
  }
  return false;
}

void Mesh::neighbours(Id v, bool boundaryOnly, std::vector<Id>& out) const
{
  out.clear();
  if (this->NbrStamp.size() != this->P.size())
  {
    this->NbrStamp.assign(this->P.size(), 0);
  }
  if (++this->NbrTick == 0)
  {
    std::fill(this->NbrStamp.begin(), this->NbrStamp.end(), 0u);
    this->NbrTick = 1;
  }
  auto add = [&](Id u) {
    if (this->NbrStamp[u] != this->NbrTick)
    {
      this->NbrStamp[u] = this->NbrTick;
      out.push_back(u);
    }
  };
  for (Id t : this->star[v])
  {
    const Tet& q = this->tets[t];
    const int iv = localIndex(q, v);
    if (!boundaryOnly)
    {
      for (int k = 0; k < 4; ++k)
      {
        if (k != iv)
        {
          add(q[k]);
        }
      }
      continue;
    }
    for (int f = 0; f < 4; ++f)
    {
      if (f != iv && (this->bflags[t] >> f & 1u))
      {
        for (int k = 0; k < 4; ++k)
        {
          if (k != iv && k != f)
          {
            add(q[k]);
          }
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
}

double Mesh::boundaryPlaneDistance(Id v) const
{
  Vec3 normal{ { 0, 0, 0 } }, centroid{ { 0, 0, 0 } };
  double area = 0.0;
  for (Id t : this->star[v])
  {
    const Tet& q = this->tets[t];
    const int iv = localIndex(q, v);
    for (int f = 0; f < 4; ++f)
    {
      if (f == iv || !(this->bflags[t] >> f & 1u))
      {
        continue;
      }
      const Vec3 &a = this->P[q[kTetFace[f][0]]], &b = this->P[q[kTetFace[f][1]]], &c = this->P[q[kTetFace[f][2]]];
      const Vec3 n = cross(sub(b, a), sub(c, a));
      const double ar = norm(n);
      normal = add(normal, n);
      centroid = add(centroid, scale(add(a, add(b, c)), ar / 3.0));
      area += ar;
    }
  }
  if (area <= 0.0)
  {
    return 0.0;
  }
  centroid = scale(centroid, 1.0 / area);
  const double nn = norm(normal);
  const Vec3 d = sub(this->P[v], centroid);
  if (nn <= 1e-3 * area) // a folded boundary: no plane fits; use the distance to the centroid
  {
    return norm(d) * this->invDiag;
  }
  return std::fabs(dot(d, normal)) / nn * this->invDiag;
}

bool Mesh::linkCondition(Id v, Id w)
{
  // Lk(v) n Lk(w) == Lk(vw) on the complex coned at a virtual vertex INF over
  // its boundary (Dey et al.); this also enforces the thesis's boundary rules:
  // two boundary ends need a boundary edge, and a boundary vertex adjacent to
  // both by boundary edges must form a boundary face with them.
  const Id INF = static_cast<Id>(this->P.size());
  auto linkOf = [&](Id x, std::vector<Id>& V, std::vector<std::array<Id, 2>>& E, std::vector<std::array<Id, 3>>& T) {
    V.clear(), E.clear(), T.clear();
    for (Id t : this->star[x])
    {
      const Tet& q = this->tets[t];
      const int ix = localIndex(q, x);
      Id o[3];
      for (int k = 0, n = 0; k < 4; ++k)
      {
        if (k != ix)
        {
          o[n++] = q[k];
        }
      }
      T.push_back(triangle(o[0], o[1], o[2]));
      E.push_back(edge(o[0], o[1])), E.push_back(edge(o[0], o[2])), E.push_back(edge(o[1], o[2]));
      V.push_back(o[0]), V.push_back(o[1]), V.push_back(o[2]);
      for (int f = 0; f < 4; ++f)
      {
        if (f != ix && (this->bflags[t] >> f & 1u))
        {
          Id y[2];
          for (int k = 0, n = 0; k < 4; ++k)
          {
            if (k != ix && k != f)
            {
              y[n++] = q[k];
            }
          }
          T.push_back(triangle(y[0], y[1], INF));
          E.push_back(edge(y[0], INF)), E.push_back(edge(y[1], INF));
          V.push_back(INF);
        }
      }
    }
    sortUnique(V), sortUnique(E), sortUnique(T);
  };
  linkOf(v, this->Lv, this->LvE, this->LvT);
  linkOf(w, this->Lw, this->LwE, this->LwT);
  // Lk(vw).
  this->Le.clear(), this->LeE.clear();
  for (Id t : this->star[v])
  {
    const Tet& q = this->tets[t];
    const int iv = localIndex(q, v), iw = localIndex(q, w);
    if (iw < 0)
    {
      continue;
    }
    Id o[2];
    for (int k = 0, n = 0; k < 4; ++k)
    {
      if (k != iv && k != iw)
      {
        o[n++] = q[k];
      }
    }
    this->LeE.push_back(edge(o[0], o[1]));
    this->Le.push_back(o[0]), this->Le.push_back(o[1]);
    for (int f = 0; f < 4; ++f)
    {
      if (f != iv && f != iw && (this->bflags[t] >> f & 1u))
      {
        const Id x = q[6 - iv - iw - f];
        this->Le.push_back(x), this->Le.push_back(INF);
        this->LeE.push_back(edge(x, INF));
      }
    }
  }
  sortUnique(this->Le), sortUnique(this->LeE);
  this->TmpV.clear();
  std::set_intersection(this->Lv.begin(), this->Lv.end(), this->Lw.begin(), this->Lw.end(), std::back_inserter(this->TmpV));
  if (this->TmpV != this->Le)
  {
    return false;
  }
  this->Tmp2.clear();
  std::set_intersection(
    this->LvE.begin(), this->LvE.end(), this->LwE.begin(), this->LwE.end(), std::back_inserter(this->Tmp2));
  if (this->Tmp2 != this->LeE)
  {
    return false;
  }
  this->Tmp3.clear();
  std::set_intersection(
    this->LvT.begin(), this->LvT.end(), this->LwT.begin(), this->LwT.end(), std::back_inserter(this->Tmp3));
  return this->Tmp3.empty();
}

TrialResult Mesh::evaluate(Id v, Id w, Trial& tr, double limitError, double limitWarping)
{
  tr.clear();
  tr.v = v;
  tr.w = w;
  tr.limitError = limitError;
  tr.limitWarping = limitWarping;
  const bool vBoundary = this->isBoundaryVertex(v);
  if (vBoundary)
  {
    // A boundary vertex moves along the boundary only, and its boundary
    // component keeps at least 5 vertices.
    if (!this->isBoundaryVertex(w) || this->component[v] < 0 || this->componentSize[this->component[v]] <= 5)
    {
      return TrialResult::Topology;
    }
  }
  // Geometric test: every tet that keeps v (moved to w) stays positive, and
  // not flat in floating point.
  for (Id t : this->star[v])
  {
    tr.oldTets.push_back(t);
    Tet q = this->tets[t];
    if (contains(q, w))
    {
      continue;
    }
    const int iv = localIndex(q, v);
    q[iv] = w;
    const Vec3 &a = this->P[q[0]], &b = this->P[q[1]], &c = this->P[q[2]], &d = this->P[q[3]];
    if (orientationExact(a, b, c, d) <= 0 || numericallyFlat(a, b, c, d))
    {
      tr.witness = t;
      return TrialResult::Geometry;
    }
    tr.newTets.push_back(q);
    tr.newFrom.push_back(t);
    // The face opposite w is the old face opposite v: same neighbour.
    tr.newFlags.push_back(std::uint8_t(this->bflags[t] & (1u << iv)));
  }
  if (tr.newTets.empty())
  {
    return TrialResult::Topology;
  }
  // Cheap rejection: the error at v itself, when v lies in a new tet (the
  // first one, as relocate() finds it), before the boundary flags.
  if (this->vertexError(tr) > tr.limitError)
  {
    return TrialResult::Exceeded;
  }
  tr.existingFlags.clear();
  // The faces through w are re-flagged whenever the star of v touches the
  // boundary: also for an interior v, a face (w, a, b) opposite v on the
  // boundary passes to the new tet that had (v, a, b) (it was interior).
  bool touchesBoundary = vBoundary;
  for (Id t : tr.oldTets)
  {
    touchesBoundary = touchesBoundary || this->bflags[t] != 0;
  }
  if (touchesBoundary)
  {
    // Boundary flags of the faces through w after the collapse: a face through
    // w is on the boundary when one tet of the new star of w has it.
    struct FaceKey
    {
      std::array<Id, 2> key;
      Id ref; // >= 0 existing tet, < 0 new tet -(k+1)
      int face;
      bool operator<(const FaceKey& o) const { return this->key < o.key; }
    };
    static thread_local std::vector<FaceKey> keys; // scratch
    keys.clear();
    auto addFaces = [&](const Tet& q, Id ref) {
      const int iw = localIndex(q, w);
      for (int f = 0; f < 4; ++f)
      {
        if (f == iw)
        {
          continue;
        }
        Id o[2];
        for (int k = 0, n = 0; k < 4; ++k)
        {
          if (k != iw && k != f)
          {
            o[n++] = q[k];
          }
        }
        keys.push_back({ edge(o[0], o[1]), ref, f });
      }
    };
    for (Id t : this->star[w])
    {
      if (!contains(this->tets[t], v))
      {
        addFaces(this->tets[t], t);
      }
    }
    for (size_t k = 0; k < tr.newTets.size(); ++k)
    {
      addFaces(tr.newTets[k], -static_cast<Id>(k) - 1);
    }
    std::sort(keys.begin(), keys.end());
    for (Id t : this->star[w])
    {
      if (!contains(this->tets[t], v))
      {
        const int iw = localIndex(this->tets[t], w);
        tr.existingFlags.push_back({ t, std::uint8_t(this->bflags[t] & (1u << iw)) });
      }
    }
    std::sort(tr.existingFlags.begin(), tr.existingFlags.end());
    for (size_t i = 0; i < keys.size();)
    {
      size_t j = i + 1;
      while (j < keys.size() && keys[j].key == keys[i].key)
      {
        ++j;
      }
      if (j - i == 1)
      {
        const FaceKey& k = keys[i];
        if (k.ref < 0)
        {
          tr.newFlags[-k.ref - 1] |= std::uint8_t(1u << k.face);
        }
        else
        {
          auto it = std::lower_bound(tr.existingFlags.begin(), tr.existingFlags.end(), std::make_pair(k.ref, std::uint8_t(0)),
            [](const std::pair<Id, std::uint8_t>& a, const std::pair<Id, std::uint8_t>& b) { return a.first < b.first; });
          it->second |= std::uint8_t(1u << k.face);
        }
      }
      i = j;
    }
  }
  return this->relocate(tr, vBoundary);
}

} // namespace decimation
} // namespace tetviz
