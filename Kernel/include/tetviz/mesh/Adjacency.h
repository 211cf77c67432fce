// TetViz kernel: topology of a tetrahedral complex.
// Face adjacency from a hash of sorted face triples (linear expected time),
// boundary faces, vertex stars (tetrahedra around each vertex, CSR), and the
// edge table giving every tetrahedron edge a global id (6 per tet, shared
// edges share the id).
#pragma once

#include "tetviz/mesh/MeshView.h"

#include <array>
#include <vector>

namespace tetviz
{

/// neighbor(t, f): the tetrahedron across face f of t (face f is opposite
/// vertex f, see kTetFace), or kBoundary, or kNonManifold when the face is
/// shared by more than two tetrahedra.
struct FaceAdjacency
{
  static constexpr Id kBoundary = -1;
  static constexpr Id kNonManifold = -2;

  std::vector<Id> neighbors; // 4 per tet
  /// Faces shared by more than two tets, as sorted point-id triples.
  std::vector<std::array<Id, 3>> nonManifoldFaces;
  Id numberOfBoundaryFaces = 0;
  Id numberOfInternalFaces = 0;

  Id neighbor(Id t, int f) const { return this->neighbors[4 * t + f]; }
  Id numberOfTets() const { return static_cast<Id>(this->neighbors.size() / 4); }
};

FaceAdjacency buildFaceAdjacency(const TetsView& tets, Id numberOfPoints, const Monitor& m = silentMonitor());

/// A boundary face: tet and local face index.
struct FaceRef
{
  Id tet;
  int face;
};
std::vector<FaceRef> boundaryFaces(const FaceAdjacency& adj);

/// Tetrahedra incident to each vertex: star(v) = tets[offsets[v] .. offsets[v+1]).
struct VertexStars
{
  std::vector<Id> offsets; // numberOfPoints + 1
  std::vector<Id> tets;
  Id size(Id v) const { return this->offsets[v + 1] - this->offsets[v]; }
  const Id* begin(Id v) const { return this->tets.data() + this->offsets[v]; }
  const Id* end(Id v) const { return this->tets.data() + this->offsets[v + 1]; }
};
VertexStars buildVertexStars(const TetsView& tets, Id numberOfPoints, const Monitor& m = silentMonitor());

/// Global edges. edge e joins points endpoints[2e] < endpoints[2e+1];
/// tetEdges[6t+k] is the id of local edge kTetEdge[k] of tet t. Ids are
/// grouped by the smaller endpoint (ascending), in first-use order within a
/// group; built in linear time.
struct EdgeTable
{
  std::vector<Id> endpoints;
  std::vector<Id> tetEdges;
  Id numberOfEdges() const { return static_cast<Id>(this->endpoints.size() / 2); }
  Id edgeId(Id t, int k) const { return this->tetEdges[6 * t + k]; }
};
EdgeTable buildEdgeTable(const TetsView& tets, Id numberOfPoints, const Monitor& m = silentMonitor());

} // namespace tetviz
