// TetViz kernel: face adjacency of any mesh extracted from a historical model,
// from the model itself (thesis 6.4, the Hyper Simplicial Complex).
//
// The HySC sees the model's tets as one complex in which a face is shared by
// every tet that ever had it: on each side of the face, the tets holding it
// form a ring ordered by accuracy (its Up/Down links), and Other(t, f) leads
// to the ring on the other side. ModelFaces stores exactly these rings, once
// per model: every distinct face with, per side, the tets that hold it. The
// adjacency of an extracted mesh (uniform, focus, any conforming selection of
// model tets) is then read off the rings: across face f of an output tet, the
// neighbour is the output tet in the other side's ring, or none (boundary):
// no hashing of the output's faces, a cost linear in the output and in the
// rings' lengths.
//
// Side of a face: a tet is positively oriented, and kTetFace lists its face
// so the normal points out; the parity of the permutation that sorts that
// triple tells the side (the two tets of a shared face see it with opposite
// orientations).
#pragma once
#include "tetviz/Core.h"
#include "tetviz/mesh/MeshView.h"

#include <cstdint>
#include <vector>

namespace tetviz
{

struct ModelFaces
{
  /// Per tet face (4 t + f): ring id = 2 * (distinct face id) + side.
  std::vector<Id> ringOf;
  /// Ring r holds the tet faces members[start[r] .. start[r + 1]) (4 t + f).
  std::vector<Id> start;
  std::vector<Id> members;
  Id numberOfFaces() const { return static_cast<Id>(this->start.empty() ? 0 : (this->start.size() - 1) / 2); }
  std::size_t memoryBytes() const
  {
    return sizeof(Id) * (this->ringOf.capacity() + this->start.capacity() + this->members.capacity());
  }
};

/// The face rings of every tet of a model (over point ids < numberOfPoints,
/// positively oriented). Throws tetviz::Error on an id out of range.
ModelFaces buildModelFaces(const TetsView& tets, Id numberOfPoints, const Monitor& m = silentMonitor());

/// Face adjacency of the mesh made of the model tets ids[0 .. n): neighbors
/// [4 i + f] = the index i' (into ids) of the tet across face f of ids[i],
/// -1 on the boundary, -2 when the other side holds more than one of them
/// (not a conforming selection). `mark` is scratch of the model's tet count,
/// all -1 (left so on return).
void extractedFaceAdjacency(
  const ModelFaces& faces, const Id* ids, Id n, std::vector<Id>& neighbors, std::vector<Id>& mark);

} // namespace tetviz
