// TetViz kernel, private: where the data go after a collapse of the
// edge-collapse decimation (thesis 5.4, 5.2): exact location in the new tets,
// and for the data outside the mesh the projection on the closest face of the
// WHOLE current boundary (as measureAccuracy does), kept exact by a grid of
// the boundary faces and of the outside data (see DecimationMesh.h).
//
// Invariant: every outside datum is in the bucket of the tet holding (one of)
// its closest boundary face(s). A collapse can change that only for
// (a) the data of the dying tets (and v), (b) the outside data of the tets
// whose boundary flags change, (c) outside data that a new boundary face
// comes closer to, or that a new tet now covers; (c) are within the
// largest outside distance of the new faces and tets, found in the grid.
#include "DecimationMesh.h"

#include "tetviz/mesh/MeshView.h"

#include <algorithm>
#include <cmath>

namespace tetviz
{
namespace decimation
{
namespace
{
/// Closed containment of q in the positive tet t, by exact orientation.
inline bool insideTet(const std::vector<Vec3>& P, const Tet& t, const Vec3& q)
{
  const Vec3 &a = P[t[0]], &b = P[t[1]], &c = P[t[2]], &d = P[t[3]];
  return orientationExact(q, b, c, d) >= 0 && orientationExact(a, q, c, d) >= 0 &&
    orientationExact(a, b, q, d) >= 0 && orientationExact(a, b, c, q) >= 0;
}

inline double interpolate(const std::vector<Vec3>& P, const std::vector<double>& F, const Tet& t, const Vec3& q)
{
  double l[4] = { 0.25, 0.25, 0.25, 0.25 };
  barycentricCoordinates(P[t[0]], P[t[1]], P[t[2]], P[t[3]], q, l);
  return l[0] * F[t[0]] + l[1] * F[t[1]] + l[2] * F[t[2]] + l[3] * F[t[3]];
}

void extendBox(std::array<double, 6>& b, const Vec3& p)
{
  for (int c = 0; c < 3; ++c)
  {
    b[c] = std::min(b[c], p[c]);
    b[3 + c] = std::max(b[3 + c], p[c]);
  }
}

inline bool inBox(const std::array<double, 6>& b, const Vec3& q)
{
  return !(q[0] < b[0] || q[1] < b[1] || q[2] < b[2] || q[0] > b[3] || q[1] > b[4] || q[2] > b[5]);
}

const Trial& noTrial()
{
  static const Trial t;
  return t;
}
} // namespace

void Grid::setup(const Vec3& a, const Vec3& b, double cells)
{
  Vec3 e = sub(b, a);
  const double diag = std::max(norm(e), 1e-300);
  double volume = 1.0;
  for (int c = 0; c < 3; ++c)
  {
    volume *= std::max(e[c], 1e-3 * diag);
  }
  this->h = std::cbrt(volume / std::max(1.0, cells));
  this->lo = a;
  std::size_t total = 1;
  for (int c = 0; c < 3; ++c)
  {
    this->n[c] = static_cast<int>(std::min(512.0, std::max(1.0, std::ceil(e[c] / this->h))));
    total *= static_cast<std::size_t>(this->n[c]);
  }
  this->faces.assign(total, {});
  this->data.assign(total, {});
}

void Mesh::setupLocation(const std::vector<std::pair<Id, Id>>& extra)
{
  const size_t np = this->P.size();
  Vec3 lo{ { 1e300, 1e300, 1e300 } }, hi{ { -1e300, -1e300, -1e300 } };
  for (size_t i = 0; i < np; ++i)
  {
    if (this->vertexAlive[i])
    {
      for (int c = 0; c < 3; ++c)
      {
        lo[c] = std::min(lo[c], this->P[i][c]);
        hi[c] = std::max(hi[c], this->P[i][c]);
      }
    }
  }
  for (const auto& x : extra)
  {
    for (int c = 0; c < 3; ++c)
    {
      lo[c] = std::min(lo[c], this->P[x.first][c]);
      hi[c] = std::max(hi[c], this->P[x.first][c]);
    }
  }
  Id faces = 0;
  for (Id t = 0; t < static_cast<Id>(this->tets.size()); ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      faces += this->alive[t] && (this->bflags[t] >> f & 1u) ? 1 : 0;
    }
  }
  this->grid.setup(lo, hi, 0.5 * static_cast<double>(faces));
  for (Id t = 0; t < static_cast<Id>(this->tets.size()); ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      if (this->alive[t] && (this->bflags[t] >> f & 1u))
      {
        this->addGridFace(t, f);
      }
    }
  }
  this->FaceStamp.assign(4 * this->tets.size(), 0);
  this->DatumStamp.assign(np, 0);
  this->datumDist2.assign(np, 0.0);
  this->datumTet.assign(np, -1);
  this->datumInGrid.assign(np, 0);
  // Data that are not vertices (merged coincident points): in a tet of the
  // star of the vertex they coincide with, else anywhere in the mesh, else
  // projected on the boundary.
  for (const auto& x : extra)
  {
    const Id d = x.first, r = x.second;
    const Vec3& q = this->P[d];
    Id where = -1;
    for (Id t : this->star[r])
    {
      if (insideTet(this->P, this->tets[t], q))
      {
        where = t;
        break;
      }
    }
    for (Id t = 0; where < 0 && t < static_cast<Id>(this->tets.size()); ++t)
    {
      if (this->alive[t] && insideTet(this->P, this->tets[t], q))
      {
        where = t;
      }
    }
    if (where >= 0)
    {
      this->datumError[d] = std::fabs(interpolate(this->P, this->F, this->tets[where], q) - this->F[d]) * this->invRange;
    }
    else
    {
      const Nearest nb = this->nearest(q, this->F[d], noTrial());
      where = -nb.ref - 1;
      this->datumError[d] = nb.error;
      this->datumWarping[d] = std::sqrt(nb.dist2) * this->invDiag;
      this->datumDist2[d] = nb.dist2;
      this->datumOutside[d] = 1;
      this->maxOutsideDist = std::max(this->maxOutsideDist, std::sqrt(nb.dist2));
      this->grid.data[this->grid.index(this->grid.cell(q[0], 0), this->grid.cell(q[1], 1), this->grid.cell(q[2], 2))]
        .push_back(d);
      this->datumInGrid[d] = 1;
    }
    this->datumTet[d] = where;
    this->bucket[where].push_back(d);
    this->tetError[where] = std::max(this->tetError[where], this->datumError[d]);
    this->tetWarping[where] = std::max(this->tetWarping[where], this->datumWarping[d]);
    this->errorMax.push(this->tetError[where], where);
    this->warpingMax.push(this->tetWarping[where], where);
  }
}

void Mesh::addGridFace(Id t, int f)
{
  const Tet& q = this->tets[t];
  std::array<double, 6> b{ { 1e300, 1e300, 1e300, -1e300, -1e300, -1e300 } };
  for (int k = 0; k < 3; ++k)
  {
    extendBox(b, this->P[q[kTetFace[f][k]]]);
  }
  const Id e = 4 * t + f;
  this->grid.forBox({ { b[0], b[1], b[2] } }, { { b[3], b[4], b[5] } }, [&](std::size_t c) { this->grid.faces[c].push_back(e); });
}

std::uint8_t Mesh::trialFlags(Id t, const Trial& tr) const
{
  auto it = std::lower_bound(tr.existingFlags.begin(), tr.existingFlags.end(), std::make_pair(t, std::uint8_t(0)),
    [](const std::pair<Id, std::uint8_t>& x, const std::pair<Id, std::uint8_t>& y) { return x.first < y.first; });
  return it != tr.existingFlags.end() && it->first == t ? it->second : this->bflags[t];
}

void Mesh::offerFace(const Vec3& q, double value, const Id* abc, Id ref, Nearest& best) const
{
  double bary[3];
  const Vec3 x = closestPointOnTriangle(q, this->P[abc[0]], this->P[abc[1]], this->P[abc[2]], bary);
  const Vec3 dx = sub(q, x);
  const double d2 = dot(dx, dx);
  if (d2 > best.dist2 && d2 > best.reach2())
  {
    return;
  }
  const double g = bary[0] * this->F[abc[0]] + bary[1] * this->F[abc[1]] + bary[2] * this->F[abc[2]];
  best.offer(d2, std::fabs(g - value) * this->invRange, ref);
}

Nearest Mesh::nearest(const Vec3& q, double value, const Trial& tr)
{
  Nearest best = this->emptyNearest();
  for (const auto& fc : tr.freshFaces)
  {
    this->offerFace(q, value, fc.data(), fc[3], best);
  }
  if (++this->Stamp == 0)
  {
    std::fill(this->FaceStamp.begin(), this->FaceStamp.end(), 0u);
    this->Stamp = 1;
  }
  const Grid& g = this->grid;
  const int c0[3] = { g.cell(q[0], 0), g.cell(q[1], 1), g.cell(q[2], 2) };
  for (int r = 0;; ++r)
  {
    int lo[3], hi[3];
    for (int c = 0; c < 3; ++c)
    {
      lo[c] = std::max(0, c0[c] - r);
      hi[c] = std::min(g.n[c] - 1, c0[c] + r);
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
    {
      const bool kEdge = k == c0[2] - r || k == c0[2] + r;
      for (int j = lo[1]; j <= hi[1]; ++j)
      {
        const bool jEdge = kEdge || j == c0[1] - r || j == c0[1] + r;
        for (int i = lo[0]; i <= hi[0]; ++i)
        {
          if (!jEdge && i != c0[0] - r && i != c0[0] + r)
          {
            i = c0[0] + r - 1; // skip the inside of the shell
            continue;
          }
          for (Id e : g.faces[g.index(i, j, k)])
          {
            if (this->FaceStamp[e] == this->Stamp)
            {
              continue;
            }
            this->FaceStamp[e] = this->Stamp;
            const Id t = e >> 2;
            const int f = static_cast<int>(e & 3);
            if (!this->alive[t] || std::binary_search(tr.dying.begin(), tr.dying.end(), t) ||
              !(this->trialFlags(t, tr) >> f & 1u))
            {
              continue;
            }
            const Tet& qt = this->tets[t];
            const Id abc[3] = { qt[kTetFace[f][0]], qt[kTetFace[f][1]], qt[kTetFace[f][2]] };
            this->offerFace(q, value, abc, -t - 1, best);
          }
        }
      }
    }
    // Every face closer than the searched shells' outer walls has been seen.
    double bound = 1e300;
    bool all = true;
    for (int c = 0; c < 3; ++c)
    {
      if (c0[c] - r > 0)
      {
        all = false;
        bound = std::min(bound, q[c] - (g.lo[c] + (c0[c] - r) * g.h));
      }
      if (c0[c] + r < g.n[c] - 1)
      {
        all = false;
        bound = std::min(bound, g.lo[c] + (c0[c] + r + 1) * g.h - q[c]);
      }
    }
    // (Faces within a tie of the best one too.)
    if (all || (bound > 0.0 && best.reach2() < bound * bound))
    {
      return best;
    }
  }
}

double Mesh::vertexError(Trial& tr) const
{
  const Vec3& q = this->P[tr.v];
  for (size_t k = 0; k < tr.newTets.size(); ++k)
  {
    const Tet& t = tr.newTets[k];
    bool inBox = true;
    for (int c = 0; c < 3 && inBox; ++c)
    {
      const double a = this->P[t[0]][c], b = this->P[t[1]][c], d = this->P[t[2]][c], e = this->P[t[3]][c];
      inBox = !(q[c] < std::min(std::min(a, b), std::min(d, e)) || q[c] > std::max(std::max(a, b), std::max(d, e)));
    }
    if (!inBox)
    {
      continue;
    }
    const Vec3 &a = this->P[t[0]], &b = this->P[t[1]], &c = this->P[t[2]], &d = this->P[t[3]];
    int o[4];
    if ((o[0] = orientationExact(q, b, c, d)) >= 0 && (o[1] = orientationExact(a, q, c, d)) >= 0 &&
      (o[2] = orientationExact(a, b, q, d)) >= 0 && (o[3] = orientationExact(a, b, c, q)) >= 0)
    {
      const double error = std::fabs(interpolate(this->P, this->F, t, q) - this->F[tr.v]) * this->invRange;
      tr.placements.clear();
      tr.placements.push_back({ tr.v, static_cast<Id>(k), error, 0.0, false });
      tr.maxError = error;
      tr.witness = tr.newFrom[k];
      tr.witnessStrict = o[0] > 0 && o[1] > 0 && o[2] > 0 && o[3] > 0;
      return error;
    }
  }
  return -1.0;
}

TrialResult Mesh::relocate(Trial& tr, bool vBoundary)
{
  tr.placements.clear();
  tr.maxError = tr.maxWarping = 0.0;
  tr.dying = tr.oldTets;
  std::sort(tr.dying.begin(), tr.dying.end());
  if (++this->TrialStamp == 0)
  {
    std::fill(this->DatumStamp.begin(), this->DatumStamp.end(), 0u);
    this->TrialStamp = 1;
  }
  // The faces on the boundary after the trial that are not in the grid: the
  // flagged faces of the new tets, the newly flagged faces of existing tets.
  for (size_t k = 0; k < tr.newTets.size(); ++k)
  {
    for (int f = 0; f < 4; ++f)
    {
      if (tr.newFlags[k] >> f & 1u)
      {
        const Tet& q = tr.newTets[k];
        tr.freshFaces.push_back({ { q[kTetFace[f][0]], q[kTetFace[f][1]], q[kTetFace[f][2]], static_cast<Id>(k) } });
      }
    }
  }
  for (const auto& ef : tr.existingFlags)
  {
    const std::uint8_t gained = ef.second & ~this->bflags[ef.first];
    for (int f = 0; f < 4; ++f)
    {
      if (gained >> f & 1u)
      {
        const Tet& q = this->tets[ef.first];
        tr.freshFaces.push_back({ { q[kTetFace[f][0]], q[kTetFace[f][1]], q[kTetFace[f][2]], -ef.first - 1 } });
      }
    }
  }
  std::vector<std::array<double, 6>>& box = this->Boxes;
  box.resize(tr.newTets.size());
  std::array<double, 6> all{ { 1e300, 1e300, 1e300, -1e300, -1e300, -1e300 } };
  for (size_t k = 0; k < tr.newTets.size(); ++k)
  {
    box[k] = { { 1e300, 1e300, 1e300, -1e300, -1e300, -1e300 } };
    for (Id u : tr.newTets[k])
    {
      extendBox(box[k], this->P[u]);
      extendBox(all, this->P[u]);
    }
  }
  // The placements so far, against the limits of the trial.
  bool exceeded = false;
  auto push = [&](const Placement& p) {
    tr.placements.push_back(p);
    tr.maxError = std::max(tr.maxError, p.error);
    tr.maxWarping = std::max(tr.maxWarping, p.warping);
    exceeded = exceeded || p.error > tr.limitError || p.warping > tr.limitWarping;
  };
  auto inNew = [&](Id d) -> bool {
    const Vec3& q = this->P[d];
    for (size_t k = 0; k < tr.newTets.size(); ++k)
    {
      if (inBox(box[k], q) && insideTet(this->P, tr.newTets[k], q))
      {
        const double value = interpolate(this->P, this->F, tr.newTets[k], q);
        push({ d, static_cast<Id>(k), std::fabs(value - this->F[d]) * this->invRange, 0.0, false });
        return true;
      }
    }
    return false;
  };
  auto place = [&](Id d) {
    this->DatumStamp[d] = this->TrialStamp;
    if (inNew(d))
    {
      return;
    }
    const Vec3& q = this->P[d];
    // On the wall between the old star and the surviving star of w.
    for (Id t : this->star[tr.w])
    {
      if (!std::binary_search(tr.dying.begin(), tr.dying.end(), t) && insideTet(this->P, this->tets[t], q))
      {
        const double value = interpolate(this->P, this->F, this->tets[t], q);
        push({ d, -t - 1, std::fabs(value - this->F[d]) * this->invRange, 0.0, false });
        return;
      }
    }
    const Nearest nb = this->nearest(q, this->F[d], tr);
    push({ d, nb.ref, nb.error, std::sqrt(nb.dist2) * this->invDiag, true, nb.dist2 });
  };
  // (a) The data of star(v), and v.
  place(tr.v);
  for (size_t i = 0; i < tr.oldTets.size() && !exceeded; ++i)
  {
    for (Id d : this->bucket[tr.oldTets[i]])
    {
      place(d);
      if (exceeded)
      {
        break;
      }
    }
  }
  // (b) The outside data of the tets whose boundary faces change.
  for (size_t i = 0; i < tr.existingFlags.size() && !exceeded; ++i)
  {
    const auto& ef = tr.existingFlags[i];
    if (ef.second == this->bflags[ef.first])
    {
      continue;
    }
    for (Id d : this->bucket[ef.first])
    {
      if (this->datumOutside[d] && this->DatumStamp[d] != this->TrialStamp)
      {
        place(d);
        if (exceeded)
        {
          break;
        }
      }
    }
  }
  // (c) Outside data that the new tets cover or new faces come closer to.
  if (!exceeded && vBoundary && this->maxOutsideDist > 0.0)
  {
    for (const auto& fc : tr.freshFaces)
    {
      for (int k = 0; k < 3; ++k)
      {
        extendBox(all, this->P[fc[k]]);
      }
    }
    const double r = this->maxOutsideDist * (1.0 + 1e-9) + 1e-12 * this->grid.h + 2.0 * this->emptyNearest().slack;
    const Vec3 a{ { all[0] - r, all[1] - r, all[2] - r } }, b{ { all[3] + r, all[4] + r, all[5] + r } };
    this->grid.forBox(a, b, [&](std::size_t c) {
      for (Id d : this->grid.data[c])
      {
        if (exceeded)
        {
          return;
        }
        if (!this->datumOutside[d] || this->DatumStamp[d] == this->TrialStamp)
        {
          continue;
        }
        this->DatumStamp[d] = this->TrialStamp;
        if (inNew(d))
        {
          continue;
        }
        Nearest nb = this->emptyNearest();
        nb.dist2 = this->datumDist2[d];
        nb.error = this->datumError[d];
        nb.ref = 1 << 30; // sentinel: the current placement
        const Vec3& q = this->P[d];
        for (const auto& fc : tr.freshFaces)
        {
          this->offerFace(q, this->F[d], fc.data(), fc[3], nb);
        }
        if (nb.ref != (1 << 30))
        {
          push({ d, nb.ref, nb.error, std::sqrt(nb.dist2) * this->invDiag, true, nb.dist2 });
        }
      }
    });
  }
  if (exceeded)
  {
    return TrialResult::Exceeded;
  }
  // Existing tets whose data change.
  tr.maxError = tr.maxWarping = 0.0;
  for (const Placement& p : tr.placements)
  {
    if (p.target < 0)
    {
      tr.affected.push_back(-p.target - 1);
    }
    const Id from = this->datumTet[p.datum];
    if (from >= 0 && !std::binary_search(tr.dying.begin(), tr.dying.end(), from))
    {
      tr.affected.push_back(from);
    }
    tr.maxError = std::max(tr.maxError, p.error);
    tr.maxWarping = std::max(tr.maxWarping, p.warping);
  }
  std::sort(tr.affected.begin(), tr.affected.end());
  tr.affected.erase(std::unique(tr.affected.begin(), tr.affected.end()), tr.affected.end());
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
  this->FaceStamp.resize(4 * this->tets.size(), 0);
  for (const Placement& p : tr.placements)
  {
    const Id from = this->datumTet[p.datum];
    if (from >= 0 && !std::binary_search(tr.dying.begin(), tr.dying.end(), from))
    {
      std::vector<Id>& b = this->bucket[from];
      b.erase(std::find(b.begin(), b.end(), p.datum));
    }
  }
  for (const Placement& p : tr.placements)
  {
    const Id t = p.target >= 0 ? base + p.target : -p.target - 1;
    const Id d = p.datum;
    this->bucket[t].push_back(d);
    this->datumTet[d] = t;
    this->datumError[d] = p.error;
    this->datumWarping[d] = p.warping;
    this->datumOutside[d] = p.outside ? 1 : 0;
    this->datumDist2[d] = p.dist2;
    if (p.outside)
    {
      this->maxOutsideDist = std::max(this->maxOutsideDist, std::sqrt(p.dist2));
      if (!this->datumInGrid[d])
      {
        const Vec3& q = this->P[d];
        this->grid.data[this->grid.index(this->grid.cell(q[0], 0), this->grid.cell(q[1], 1), this->grid.cell(q[2], 2))]
          .push_back(d);
        this->datumInGrid[d] = 1;
      }
    }
  }
  for (const auto& ef : tr.existingFlags)
  {
    const std::uint8_t gained = ef.second & ~this->bflags[ef.first];
    if (ef.second != this->bflags[ef.first])
    {
      for (Id u : this->tets[ef.first])
      {
        ++this->starVersion[u];
      }
    }
    this->bflags[ef.first] = ef.second;
    for (int f = 0; f < 4; ++f)
    {
      if (gained >> f & 1u)
      {
        this->addGridFace(ef.first, f);
      }
    }
  }
  for (Id t : created)
  {
    for (int f = 0; f < 4; ++f)
    {
      if (this->bflags[t] >> f & 1u)
      {
        this->addGridFace(t, f);
      }
    }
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
  for (Id t : tr.oldTets)
  {
    for (Id u : this->tets[t])
    {
      ++this->starVersion[u];
    }
  }
  for (Id t : created)
  {
    for (Id u : this->tets[t])
    {
      ++this->starVersion[u];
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
  for (Id t : tr.affected)
  {
    touched.push_back(t);
    refresh(t);
  }
  std::vector<Id>().swap(this->star[tr.v]);
  this->vertexAlive[tr.v] = 0;
  --this->aliveVertices;
  this->aliveTets += static_cast<Id>(created.size()) - static_cast<Id>(tr.oldTets.size());
  // Boundary status changes only around w (new tets, re-flagged faces).
  this->boundaryVertex[tr.v] = 0;
  this->TmpV.clear();
  for (Id t : this->star[tr.w])
  {
    this->TmpV.insert(this->TmpV.end(), this->tets[t].begin(), this->tets[t].end());
  }
  std::sort(this->TmpV.begin(), this->TmpV.end());
  this->TmpV.erase(std::unique(this->TmpV.begin(), this->TmpV.end()), this->TmpV.end());
  for (Id u : this->TmpV)
  {
    this->boundaryVertex[u] = this->computeBoundaryVertex(u) ? 1 : 0;
  }
  if (vBoundary && this->component[tr.v] >= 0)
  {
    --this->componentSize[this->component[tr.v]];
  }
}

} // namespace decimation
} // namespace tetviz
