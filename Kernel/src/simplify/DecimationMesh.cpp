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

/// Closed containment of q in the positive tet t, by exact orientation.
inline bool insideTet(const std::vector<Vec3>& P, const Tet& t, const Vec3& q)
{
  const Vec3 &a = P[t[0]], &b = P[t[1]], &c = P[t[2]], &d = P[t[3]];
  return orientationExact(q, b, c, d) >= 0 && orientationExact(a, q, c, d) >= 0 &&
    orientationExact(a, b, q, d) >= 0 && orientationExact(a, b, c, q) >= 0;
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
          out.push_back(q[k]);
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
            out.push_back(q[k]);
          }
        }
      }
    }
  }
  sortUnique(out);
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

TrialResult Mesh::evaluate(Id v, Id w, Trial& tr)
{
  tr.clear();
  tr.v = v;
  tr.w = w;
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
  // Geometric test: every tet that keeps v (moved to w) stays positive.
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
    if (orientationExact(this->P[q[0]], this->P[q[1]], this->P[q[2]], this->P[q[3]]) <= 0)
    {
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
  this->Faces.clear();
  tr.existingFlags.clear();
  if (vBoundary)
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
    std::vector<FaceKey> keys;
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
  // Boundary collapses: the region around w after the collapse (every tet
  // touching a vertex of the new star of w) gives the candidate faces of the
  // projections, and its outside data are projected again (the closest
  // boundary face may be a new one).
  // An interior v whose star has a boundary face (opposite v) also holds
  // outside data: they are projected the same way.
  bool project = vBoundary;
  for (Id t : tr.oldTets)
  {
    project = project || this->bflags[t] != 0;
  }
  tr.region.clear();
  tr.regionFlags.clear();
  if (project)
  {
    this->TmpV.clear();
    for (const Tet& q : tr.newTets)
    {
      this->TmpV.insert(this->TmpV.end(), q.begin(), q.end());
    }
    for (Id t : this->star[w])
    {
      this->TmpV.insert(this->TmpV.end(), this->tets[t].begin(), this->tets[t].end());
    }
    sortUnique(this->TmpV);
    std::vector<Id> dying(tr.oldTets);
    std::sort(dying.begin(), dying.end());
    for (Id u : this->TmpV)
    {
      if (u == v)
      {
        continue;
      }
      for (Id t : this->star[u])
      {
        if (!std::binary_search(dying.begin(), dying.end(), t))
        {
          tr.region.push_back(t);
        }
      }
    }
    sortUnique(tr.region);
    for (Id t : tr.region)
    {
      auto it = std::lower_bound(tr.existingFlags.begin(), tr.existingFlags.end(), std::make_pair(t, std::uint8_t(0)),
        [](const std::pair<Id, std::uint8_t>& x, const std::pair<Id, std::uint8_t>& y) { return x.first < y.first; });
      tr.regionFlags.push_back(
        it != tr.existingFlags.end() && it->first == t ? it->second : this->bflags[t]);
    }
    auto addFlagged = [&](const Tet& q4, std::uint8_t flags, Id ref) {
      for (int f = 0; f < 4; ++f)
      {
        if (flags >> f & 1u)
        {
          this->Faces.push_back({ { q4[kTetFace[f][0]], q4[kTetFace[f][1]], q4[kTetFace[f][2]], ref } });
        }
      }
    };
    for (size_t k = 0; k < tr.newTets.size(); ++k)
    {
      addFlagged(tr.newTets[k], tr.newFlags[k], static_cast<Id>(k));
    }
    for (size_t i = 0; i < tr.region.size(); ++i)
    {
      addFlagged(this->tets[tr.region[i]], tr.regionFlags[i], -tr.region[i] - 1);
    }
  }
  // Relocation: the data of the old star, and v itself.
  std::vector<std::array<double, 6>>& box = this->Boxes;
  box.resize(tr.newTets.size());
  for (size_t k = 0; k < tr.newTets.size(); ++k)
  {
    std::array<double, 6>& b = box[k];
    b = { { 1e300, 1e300, 1e300, -1e300, -1e300, -1e300 } };
    for (Id u : tr.newTets[k])
    {
      for (int c = 0; c < 3; ++c)
      {
        b[c] = std::min(b[c], this->P[u][c]);
        b[3 + c] = std::max(b[3 + c], this->P[u][c]);
      }
    }
  }
  auto relocate = [&](Id d) -> bool {
    const Vec3& q = this->P[d];
    for (size_t k = 0; k < tr.newTets.size(); ++k)
    {
      const std::array<double, 6>& b = box[k];
      if (q[0] < b[0] || q[1] < b[1] || q[2] < b[2] || q[0] > b[3] || q[1] > b[4] || q[2] > b[5])
      {
        continue;
      }
      const Tet& t = tr.newTets[k];
      if (insideTet(this->P, t, q))
      {
        double l[4] = { 0.25, 0.25, 0.25, 0.25 };
        barycentricCoordinates(this->P[t[0]], this->P[t[1]], this->P[t[2]], this->P[t[3]], q, l);
        const double value = l[0] * this->F[t[0]] + l[1] * this->F[t[1]] + l[2] * this->F[t[2]] + l[3] * this->F[t[3]];
        tr.placements.push_back({ d, static_cast<Id>(k), std::fabs(value - this->F[d]) * this->invRange, 0.0, false });
        return true;
      }
    }
    if (!project || this->Faces.empty())
    {
      return false; // no boundary around: the point cannot be outside
    }
    double best = 1e300, bestValue = 0.0;
    Id bestRef = 0;
    for (const auto& fc : this->Faces)
    {
      double bary[3];
      const Vec3 x = closestPointOnTriangle(q, this->P[fc[0]], this->P[fc[1]], this->P[fc[2]], bary);
      const Vec3 dx = sub(q, x);
      const double dist2 = dot(dx, dx);
      if (dist2 < best)
      {
        best = dist2;
        bestRef = fc[3];
        bestValue = bary[0] * this->F[fc[0]] + bary[1] * this->F[fc[1]] + bary[2] * this->F[fc[2]];
      }
    }
    tr.placements.push_back(
      { d, bestRef, std::fabs(bestValue - this->F[d]) * this->invRange, std::sqrt(best) * this->invDiag, true });
    return true;
  };
  if (!relocate(v))
  {
    return TrialResult::Geometry;
  }
  for (Id t : tr.oldTets)
  {
    for (Id d : this->bucket[t])
    {
      if (!relocate(d))
      {
        return TrialResult::Geometry;
      }
    }
  }
  // The outside data of the region, projected again; the region tets' new
  // maxima are those of their inside data plus what they receive.
  tr.affected.clear();
  for (Id t : tr.region)
  {
    bool any = false;
    for (Id d : this->bucket[t])
    {
      if (this->datumOutside[d])
      {
        any = true;
        relocate(d);
      }
    }
    if (any)
    {
      tr.affected.push_back({ t, { { 0.0, 0.0 } } });
    }
  }
  for (const Placement& p : tr.placements)
  {
    if (p.target < 0)
    {
      tr.affected.push_back({ -p.target - 1, { { 0.0, 0.0 } } });
    }
  }
  std::sort(tr.affected.begin(), tr.affected.end(),
    [](const auto& x, const auto& y) { return x.first < y.first; });
  tr.affected.erase(std::unique(tr.affected.begin(), tr.affected.end(),
                      [](const auto& x, const auto& y) { return x.first == y.first; }),
    tr.affected.end());
  for (auto& a : tr.affected)
  {
    for (Id d : this->bucket[a.first])
    {
      if (!this->datumOutside[d])
      {
        a.second[0] = std::max(a.second[0], this->datumError[d]);
      }
    }
  }
  for (const Placement& p : tr.placements)
  {
    tr.maxError = std::max(tr.maxError, p.error);
    tr.maxWarping = std::max(tr.maxWarping, p.warping);
  }
  for (const auto& a : tr.affected)
  {
    tr.maxError = std::max(tr.maxError, a.second[0]);
  }
  return TrialResult::Located;
}

void Mesh::commit(const Trial& tr, std::vector<Id>& created, std::vector<Id>& touched)
{
  created.clear();
  touched.clear();
  const Id base = static_cast<Id>(this->tets.size());
  for (size_t k = 0; k < tr.newTets.size(); ++k)
  {
    this->tets.push_back(tr.newTets[k]);
    this->alive.push_back(1);
    this->bflags.push_back(tr.newFlags[k]);
    this->bucket.emplace_back();
    this->tetError.push_back(0.0);
    this->tetWarping.push_back(0.0);
    created.push_back(base + static_cast<Id>(k));
  }
  // Affected region tets lose their outside data (all projected again).
  for (const auto& a : tr.affected)
  {
    std::vector<Id>& b = this->bucket[a.first];
    b.erase(std::remove_if(b.begin(), b.end(), [this](Id d) { return this->datumOutside[d] != 0; }), b.end());
    touched.push_back(a.first);
  }
  for (const Placement& p : tr.placements)
  {
    const Id t = p.target >= 0 ? base + p.target : -p.target - 1;
    this->bucket[t].push_back(p.datum);
    this->datumError[p.datum] = p.error;
    this->datumWarping[p.datum] = p.warping;
    this->datumOutside[p.datum] = p.outside ? 1 : 0;
  }
  for (size_t i = 0; i < tr.existingFlags.size(); ++i)
  {
    this->bflags[tr.existingFlags[i].first] = tr.existingFlags[i].second;
  }
  const bool vBoundary = this->isBoundaryVertex(tr.v);
  for (Id t : tr.oldTets)
  {
    this->alive[t] = 0;
    for (Id u : this->tets[t])
    {
      if (u == tr.v)
      {
        continue;
      }
      std::vector<Id>& s = this->star[u];
      auto it = std::find(s.begin(), s.end(), t);
      *it = s.back();
      s.pop_back();
    }
    std::vector<Id>().swap(this->bucket[t]);
  }
  for (Id t : created)
  {
    for (Id u : this->tets[t])
    {
      this->star[u].push_back(t);
    }
  }
  auto refresh = [this](Id t) {
    double e = 0.0, w = 0.0;
    for (Id d : this->bucket[t])
    {
      e = std::max(e, this->datumError[d]);
      w = std::max(w, this->datumWarping[d]);
    }
    this->tetError[t] = e;
    this->tetWarping[t] = w;
    this->errorMax.push(e, t);
    this->warpingMax.push(w, t);
  };
  for (Id t : created)
  {
    refresh(t);
  }
  for (Id t : touched)
  {
    refresh(t);
  }
  std::vector<Id>().swap(this->star[tr.v]);
  this->vertexAlive[tr.v] = 0;
  --this->aliveVertices;
  this->aliveTets += static_cast<Id>(created.size()) - static_cast<Id>(tr.oldTets.size());
  // Boundary status changes only around w (new tets, re-flagged faces).
  this->boundaryVertex[tr.v] = 0;
  for (Id t : this->star[tr.w])
  {
    for (Id u : this->tets[t])
    {
      this->boundaryVertex[u] = this->computeBoundaryVertex(u) ? 1 : 0;
    }
  }
  if (vBoundary && this->component[tr.v] >= 0)
  {
    --this->componentSize[this->component[tr.v]];
  }
}

} // namespace decimation
} // namespace tetviz
