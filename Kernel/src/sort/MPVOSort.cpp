// Visibility ordering, MPVO (Williams 1992): the topological sort of the
// face-adjacency graph oriented by the eye, with the non-convex extension
// (roots in decreasing centroid distance) and cycle breaking; the fallback
// of the power sort for meshes that do not lift. See VisibilitySort.h.
#include "VisibilitySortInternal.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace tetviz
{

using visibility::eyeSide;
using visibility::normalized;

// ------------------------------------------------------------------ MPVO

void MPVOSort::setMesh(const MeshView& mesh, const FaceAdjacency* adjacency, const Monitor& m)
{
  mesh.checkIndices();
  FaceAdjacency own;
  if (!adjacency)
  {
    own = buildFaceAdjacency(mesh.tets, mesh.numberOfPoints(), m);
    adjacency = &own;
  }
  const Id nt = mesh.numberOfTets();
  if (adjacency->numberOfTets() != nt)
    throw Error("MPVO: adjacency of " + std::to_string(adjacency->numberOfTets()) + " tets for " +
      std::to_string(nt) + " tets");
  this->NumberOfCells = nt;
  const Id np = mesh.numberOfPoints();
  this->Points.resize(static_cast<size_t>(3 * np));
  tbb::parallel_for(tbb::blocked_range<Id>(0, np, 16384), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      const Vec3 p = mesh.points[i];
      for (int c = 0; c < 3; ++c)
        this->Points[3 * i + c] = p[c];
    }
  });
  // Two passes over fixed chunks of cells, in parallel: each chunk counts
  // its internal faces (those whose neighbour comes later), a prefix sum
  // gives each chunk its first face id, and the second pass fills the faces
  // at their ids: the numbering of a serial pass over the cells (face ids in
  // cell and face order), written straight into storage of the final size.
  // A face's entries of the later cell are written by the earlier cell's
  // chunk only (after the -1 fill, a pass of its own).
  constexpr Id kChunk = 8192;
  const Id nChunks = (nt + kChunk - 1) / kChunk;
  std::vector<Id> firstFace(static_cast<size_t>(nChunks) + 1, 0);
  std::vector<unsigned char> onBoundary(static_cast<size_t>(nt), 0);
  tbb::parallel_for(Id(0), nChunks, [&](Id c) {
    Id count = 0;
    for (Id t = c * kChunk, e = std::min(nt, t + kChunk); t < e; ++t)
    {
      for (int f = 0; f < 4; ++f)
      {
        const Id u = adjacency->neighbor(t, f);
        count += u >= t; // (u == t: a face of a tet with a repeated corner, as the serial pass had it)
        onBoundary[static_cast<size_t>(t)] |= u < 0;
      }
    }
    firstFace[static_cast<size_t>(c) + 1] = count;
  });
  for (Id c = 0; c < nChunks; ++c)
    firstFace[static_cast<size_t>(c) + 1] += firstFace[static_cast<size_t>(c)];
  this->NumberOfFaces = firstFace[static_cast<size_t>(nChunks)];
  this->FacePlane.reserve(static_cast<size_t>(4 * this->NumberOfFaces));
  this->FacePoints.reserve(static_cast<size_t>(4 * this->NumberOfFaces));
  this->CellFace.reserve(static_cast<size_t>(4 * nt));
  this->CellNbr.reserve(static_cast<size_t>(4 * nt));
  tbb::parallel_for(tbb::blocked_range<Id>(0, 4 * nt, 65536), [&](const tbb::blocked_range<Id>& r) {
    std::fill(this->CellFace.data() + r.begin(), this->CellFace.data() + r.end(), Id(-1));
    std::fill(this->CellNbr.data() + r.begin(), this->CellNbr.data() + r.end(), Id(-1));
  });
  tbb::parallel_for(Id(0), nChunks, [&](Id c) {
    Id id = firstFace[static_cast<size_t>(c)];
    for (Id t = c * kChunk, e = std::min(nt, t + kChunk); t < e; ++t)
    {
      const Id* v = mesh.tets[t];
      for (int f = 0; f < 4; ++f)
      {
        const Id u = adjacency->neighbor(t, f);
        if (u < t)
          continue; // boundary (u < 0), or the face is the earlier cell's
        const Vec3 a = mesh.points[v[kTetFace[f][0]]], b = mesh.points[v[kTetFace[f][1]]],
                   cc = mesh.points[v[kTetFace[f][2]]], p = mesh.points[v[f]];
        Vec3 n = cross(sub(b, a), sub(cc, a));
        if (dot(n, sub(p, a)) > 0)
          n = scale(n, -1.0); // point from t into u
        double* plane = this->FacePlane.data() + 4 * id;
        plane[0] = n[0];
        plane[1] = n[1];
        plane[2] = n[2];
        plane[3] = dot(n, a);
        Id* fp = this->FacePoints.data() + 4 * id;
        fp[0] = v[kTetFace[f][0]];
        fp[1] = v[kTetFace[f][1]];
        fp[2] = v[kTetFace[f][2]];
        fp[3] = v[f];
        this->CellFace[4 * t + f] = id;
        this->CellNbr[4 * t + f] = u;
        // The neighbour's face index.
        const Id* w = mesh.tets[u];
        for (int g = 0; g < 4; ++g)
        {
          if (adjacency->neighbor(u, g) != t)
            continue;
          bool same = true;
          for (int k = 0; k < 3 && same; ++k)
          {
            const Id q = w[kTetFace[g][k]];
            same = q == v[kTetFace[f][0]] || q == v[kTetFace[f][1]] || q == v[kTetFace[f][2]];
          }
          if (same)
          {
            this->CellFace[4 * u + g] = id;
            this->CellNbr[4 * u + g] = t;
            break;
          }
        }
        ++id;
      }
    }
  });
  this->BoundaryCells.clear();
  this->Centroids.clear();
  for (Id t = 0; t < nt; ++t)
  {
    if (!onBoundary[static_cast<size_t>(t)])
      continue;
    const Id* v = mesh.tets[t];
    this->BoundaryCells.push_back(t);
    for (int c = 0; c < 3; ++c)
      this->Centroids.push_back(0.25 * (mesh.points[v[0]][c] + mesh.points[v[1]][c] + mesh.points[v[2]][c] + mesh.points[v[3]][c]));
  }
}

void MPVOSort::sort(const View& view, SortDirection direction, Id* order, Stats* stats)
{
  const Id nt = this->NumberOfCells;
  const Id nf = this->NumberOfFaces;
  this->Side.resize(static_cast<size_t>(nf));
  const Vec3 d = normalized(view.direction);
  auto pt = [&](Id i) { return Vec3{ this->Points[3 * i], this->Points[3 * i + 1], this->Points[3 * i + 2] }; };
  // Side of the eye for every internal face (+1: eye on the first cell's side).
  const Id onPlane = tbb::parallel_reduce(
    tbb::blocked_range<Id>(0, nf, 8192), Id(0),
    [&](const tbb::blocked_range<Id>& r, Id acc) {
      for (Id f = r.begin(); f != r.end(); ++f)
      {
        const double* P = this->FacePlane.data() + 4 * f;
        double s, bound;
        if (!view.parallel)
        {
          s = P[0] * view.eye[0] + P[1] * view.eye[1] + P[2] * view.eye[2] - P[3];
          bound = 1e-12 * (std::fabs(P[0] * view.eye[0]) + std::fabs(P[1] * view.eye[1]) + std::fabs(P[2] * view.eye[2]) +
                            std::fabs(P[3]));
        }
        else
        {
          s = -(P[0] * d[0] + P[1] * d[1] + P[2] * d[2]);
          bound = 1e-12 * (std::fabs(P[0]) + std::fabs(P[1]) + std::fabs(P[2]));
        }
        signed char side;
        if (std::fabs(s) > bound)
        {
          side = s < 0 ? 1 : -1;
        }
        else
        {
          const Id* q = this->FacePoints.data() + 4 * f;
          side = static_cast<signed char>(eyeSide(pt(q[0]), pt(q[1]), pt(q[2]), pt(q[3]), view));
        }
        this->Side[f] = side;
        acc += side == 0 ? 1 : 0;
      }
      return acc;
    },
    std::plus<Id>());

  // Per cell, the faces whose neighbour is behind it: the eye on the cell's
  // side of the face (first cell and side > 0, or second cell and side < 0;
  // a face's first cell is the one of smaller id, setMesh).
  this->Behind.resize(static_cast<size_t>(nt));
  tbb::parallel_for(tbb::blocked_range<Id>(0, nt, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id c = r.begin(); c != r.end(); ++c)
    {
      unsigned mask = 0;
      for (int f = 0; f < 4; ++f)
      {
        const Id face = this->CellFace[4 * c + f];
        if (face < 0)
          continue;
        const signed char side = this->Side[face];
        const bool first = this->CellNbr[4 * c + f] > c;
        if (side != 0 && first == (side > 0))
          mask |= 1u << f;
      }
      this->Behind[c] = static_cast<unsigned char>(mask);
    }
  });

  // Roots: boundary cells, farthest centroid first.
  const Id nb = static_cast<Id>(this->BoundaryCells.size());
  this->RootOrder.resize(static_cast<size_t>(nb));
  tbb::parallel_for(tbb::blocked_range<Id>(0, nb, 8192), [&](const tbb::blocked_range<Id>& r) {
    for (Id i = r.begin(); i != r.end(); ++i)
    {
      const double* c = this->Centroids.data() + 3 * i;
      double key;
      if (!view.parallel)
      {
        const double dx = c[0] - view.eye[0], dy = c[1] - view.eye[1], dz = c[2] - view.eye[2];
        key = dx * dx + dy * dy + dz * dz;
      }
      else
      {
        key = c[0] * d[0] + c[1] * d[1] + c[2] * d[2];
      }
      this->RootOrder[i] = { -key, this->BoundaryCells[i] };
    }
  });
  std::sort(this->RootOrder.begin(), this->RootOrder.end());

  this->Color.assign(static_cast<size_t>(nt), 0);
  Id out = 0;
  Id backEdges = 0;
  Id roots = 0;
  auto visit = [&](Id root) {
    if (this->Color[root])
      return;
    ++roots;
    this->Stack.clear();
    this->Stack.emplace_back(root, 0);
    this->Color[root] = 1;
    while (!this->Stack.empty())
    {
      auto& top = this->Stack.back();
      const Id c = top.first;
      const unsigned mask = this->Behind[c];
      bool descended = false;
      while (top.second < 4)
      {
        const int f = top.second++;
        // The neighbour is behind c when the eye is on c's side.
        if (!((mask >> f) & 1u))
          continue;
        const Id behind = this->CellNbr[4 * c + f];
        const unsigned char col = this->Color[behind];
        if (col == 1)
        {
          ++backEdges; // a cycle: break it here
          continue;
        }
        if (col == 2)
          continue;
        this->Color[behind] = 1;
        this->Stack.emplace_back(behind, 0);
        descended = true;
        break;
      }
      if (descended)
        continue;
      this->Color[c] = 2;
      order[out++] = c;
      this->Stack.pop_back();
    }
  };
  for (const auto& r : this->RootOrder)
    visit(r.second);
  for (Id c = 0; c < nt; ++c)
    visit(c);
  if (direction == SortDirection::FrontToBack)
    std::reverse(order, order + nt);
  if (stats)
  {
    stats->cyclesBroken = backEdges;
    stats->facesOnPlane = onPlane;
    stats->roots = roots;
  }
}

} // namespace tetviz
