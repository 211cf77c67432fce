// TetViz kernel: Marching Tetrahedra with the thesis's three-value vertex
// classification (thesis section 2.2, Figures 2.3 and 2.4).
//
// Each vertex of a tetrahedron is black (f < q), grey (f == q) or white
// (f > q) for the isovalue q: 3^4 = 81 configurations, which fall into six
// classes (thesis Figure 2.3). Numbering used here:
//   class 0  no facet: all four on one side, or the level set only touches
//            the tet in a grey vertex or a grey edge (the other vertices on
//            one side), or all four vertices grey (the field is constant q
//            in the whole tet; its boundary is produced by the neighbours,
//            see class 5);
//   class 1  one vertex separated from the other three, no grey vertex:
//            one triangle on the three edges of that vertex;
//   class 2  two black, two white: a quadrilateral on four edges, split
//            into two triangles along its shorter diagonal;
//   class 3  one grey vertex, the other three split 1/2: one triangle
//            through the grey vertex and two edge points;
//   class 4  two grey vertices (a grey edge), one black and one white: one
//            triangle through the grey edge and the point on the
//            black-white edge;
//   class 5  three grey vertices: the facet is the tet face opposite the
//            non-grey vertex.
// The two-value classification of plain MT folds classes 3-5 into 1 and 2
// and produces null triangles there; here no triangle is ever produced from
// a combinatorially degenerate configuration (touching vertex or edge) and a
// triangle with two equal output vertices (repeated point ids) is dropped.
// Nearly coincident points (numerically tiny triangles) are not removed.
//
// Class 5 (a facet on a tet face, shared by the two tets of that face) is
// produced exactly once:
//  - thesis rule (no adjacency given): emit iff the non-grey vertex is white.
//    This is right for an interior face separating a white and a black
//    vertex, but (as the thesis says) wrong in two cases: on the mesh
//    boundary (a face whose tet lies below q is never produced) and at a
//    local extremum (Figure 2.4: both fourth vertices on the same side: the
//    face is produced twice when both are white, never when both are black);
//  - with FaceAdjacency: across the face lies
//      * no tet (boundary face) or an all-grey tet: emit;
//      * a tet whose fourth vertex is on the other side: thesis rule
//        (exactly one of the two emits);
//      * a tet whose fourth vertex is on the same side (Figure 2.4): only
//        the tet with the smaller id emits;
//      * several tets (non-manifold face): thesis rule (may duplicate).
//    The decision depends only on the data, never on which cells are
//    processed, so extraction restricted to active cells gives the same
//    facets as a full scan.
//
// Orientation: every triangle's normal (right-hand rule) points towards
// increasing field (agrees with the gradient of the linear field inside its
// tet). The 81-case table is built once for a positive tet (VTK_TETRA
// orientation) and reversed for tets of negative exact orientation
// (orientationExact); zero-volume tets are treated as positive. So on a
// consistently oriented mesh, adjacent triangles traverse their shared edge in
// opposite directions, and so do they on a mesh with mixed orientations.
//
// Vertex sharing: an isosurface vertex is either the point on global edge e
// (EdgeTable) or a grey mesh point p, for isovalue index j; each is computed
// once (no coordinate hashing). The edge point is interpolated with the
// edge's global endpoint order (endpoints[2e] < endpoints[2e+1]):
// x = (1-t) x_a + t x_b, t = (q - f_a) / (f_b - f_a); a grey point has
// a = b = p, t = 0. These records are output so any point data can be
// interpolated the same way (vtkPointData::InterpolateEdge takes the same t).
// Normals (MarchingTetrahedraOptions::normalMode):
//  - VertexGradients (default): the vertex gradients (tetviz::vertexGradients,
//    thesis 2.2.2) interpolated with the same t along the edge, normalized
//    (zero when the interpolated gradient is zero). Smooth; needs the
//    gradients of every point of every crossed edge (all the tets around
//    them: a second pass over the mesh when not given);
//  - TriangleAverage: what vtkContour3DLinearGrid (MergePoints,
//    ComputeNormals) computes: the normalized sum of the UNIT normals
//    (unweighted, not area-weighted) of the triangles sharing the vertex,
//    each triangle normal (p2-p1) x (p0-p1) as vtkTriangle::ComputeNormal.
//    Needs no gradient: O(triangles) after the triangles are assembled. A
//    zero-area triangle contributes nothing; a vertex with only such
//    triangles gets a zero normal. Accumulated in triangle order (identical
//    for any thread count). Per isovalue (vertices are not shared between
//    isovalues).
//
// Output order: isovalue by isovalue; inside one isovalue, triangles follow
// the order of the processed cells (tet order in a full scan; the tree's
// order, or ascending tet order when sortActiveCells is on, otherwise).
// Vertices: first the edge points, each created by the edge's owner (the
// smallest non-flat tet id around the edge whose scalars are not NaN; it is
// active whenever the edge is crossed), in the order of the processed cells
// and, inside a cell, of its local edges; then the points that have no owner
// among the processed cells (grey mesh points, edges whose tets are all flat,
// owners missing from a caller's cell list), in the order of their first use
// by a triangle. The output is identical whatever the number of threads and
// the grain size.
//
// Complexity: O(k) for k active cells of one isovalue (classification,
// triangles, vertex numbering and positions, all parallel over fixed chunks
// of the cell list; no hashing, no clearing of O(mesh) buffers: the slot
// table of the numbering is epoch-stamped), memory O(k) plus the persistent
// O(m) tables (packed tet records, slot table), kept between calls with the
// chunk buffers. The tree path orders the k cells ascending by a sort when
// k < m/1024, else through a bitmap (m/64 words read). A full scan adds
// O(m) classification.
// NaN scalars: a tet with a NaN vertex is skipped.
#pragma once

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/Core.h"
#include "tetviz/contour/IntervalTree.h"
#include "tetviz/mesh/MeshView.h"

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace tetviz
{

/// Where an isosurface vertex comes from: x = (1-t) x[a] + t x[b] (a == b and
/// t == 0 for a grey mesh point).
struct IsoVertexSource
{
  Id a;
  Id b;
  double t;
};

/// Counters of one extraction (summed over all isovalues).
struct MarchingTetrahedraStats
{
  Id cellsProcessed = 0;                 // cells classified
  std::array<Id, 6> cellsPerClass = {};  // by class 0..5
  Id skippedNaN = 0;                     // cells with a NaN vertex
  Id droppedDegenerate = 0;              // triangles with repeated vertices (repeated point ids)
  Id droppedZeroArea = 0;                // distinct vertices at one position (duplicated points, flat tets)
  // class-5 decisions
  Id faceThesisRule = 0;       // decided by "non-grey vertex is white" (emitted or not)
  Id faceBoundary = 0;         // emitted: boundary face (no neighbour)
  Id facePlateau = 0;          // emitted: the neighbour is all grey (or has a NaN)
  Id faceExtremumEmitted = 0;  // Figure 2.4: emitted by the smaller tet id
  Id faceExtremumSkipped = 0;  // Figure 2.4: left to the smaller tet id
  Id faceNonManifold = 0;      // non-manifold face: thesis rule
  Id faceEmitted = 0;          // class-5 facets produced
  double seconds = 0.0;
};

/// The extracted isosurfaces (all isovalues in one triangle soup with
/// shared vertices).
struct Isosurface
{
  std::vector<double> points;             // 3 per vertex
  std::vector<Id> triangles;              // 3 vertex ids per triangle
  std::vector<Id> triangleTet;            // source tet of each triangle
  std::vector<std::int32_t> triangleValue; // isovalue index of each triangle
  std::vector<double> normals;            // 3 per vertex, unit (when asked, see NormalMode)
  std::vector<IsoVertexSource> sources;   // 1 per vertex (when computeSources)
  std::vector<std::int32_t> vertexValue;  // isovalue index of each vertex
  /// Triangles of isovalue j: [triangleOffsets[j], triangleOffsets[j+1]).
  std::vector<Id> triangleOffsets;
  /// Vertices of isovalue j: [vertexOffsets[j], vertexOffsets[j+1]).
  std::vector<Id> vertexOffsets;
  MarchingTetrahedraStats stats;

  Id numberOfPoints() const { return static_cast<Id>(this->points.size() / 3); }
  Id numberOfTriangles() const { return static_cast<Id>(this->triangles.size() / 3); }
};

/// Where extract() writes the output of one isovalue, for callers that hold
/// their own arrays (e.g. VTK's: the filter avoids a copy). The pointers are
/// set by IsosurfaceSink::allocate; null optional arrays are not written.
struct IsosurfaceBlock
{
  double* points = nullptr;      // 3 per vertex; or
  float* pointsFloat = nullptr;  // 3 per vertex, single precision (one of the two is required)
  Id* triangles = nullptr;       // 3 vertex ids per triangle (required), vertexBase added
  Id vertexBase = 0;
  Id* triangleTet = nullptr;     // source tet per triangle (optional)
  /// VTK-style cell offsets (optional): offsets[i] = offsetBase + 3 i for
  /// i = 0 .. triangles (one more entry than triangles).
  Id* offsets = nullptr;
  Id offsetBase = 0;
  IsoVertexSource* sources = nullptr; // optional, only written when computeSources
  double* normals = nullptr;          // optional, 3 per vertex (gradients or TriangleAverage); or
  float* normalsFloat = nullptr;
};

class IsosurfaceSink
{
public:
  virtual ~IsosurfaceSink() = default;
  /// Called once per isovalue, in isovalue order, on the calling thread, when
  /// the counts of isovalue `valueIndex` are known (possibly 0 and 0).
  virtual IsosurfaceBlock allocate(std::int32_t valueIndex, Id triangles, Id vertices) = 0;
};

/// How isosurface vertex normals are computed (see the file comment).
enum class NormalMode
{
  VertexGradients, // default: interpolated solid-angle-weighted vertex gradients (thesis 2.2.2)
  TriangleAverage  // VTK's (vtkContour3DLinearGrid): mean of the unit normals of the incident triangles
};

struct MarchingTetrahedraOptions
{
  /// VertexGradients: normals need setGradients (MarchingTetrahedra) or
  /// DirectExtractOptions::normals. TriangleAverage: MarchingTetrahedra's
  /// Isosurface versions always fill Isosurface::normals (no gradients
  /// needed; given ones are ignored for normals), the sink versions whenever
  /// the sink gives normal storage; extractDirect when options.normals.
  NormalMode normalMode = NormalMode::VertexGradients;
  /// Use the FaceAdjacency (when given) for class-5 faces; off: thesis rule only.
  bool useAdjacency = true;
  /// Split class-2 quads along the shorter diagonal (off: always the same diagonal).
  bool shortestDiagonal = true;
  /// Fill Isosurface::sources.
  bool computeSources = true;
  /// Sort each isovalue's active cell list (from the tree or the caller)
  /// ascending first: the same triangle order as a full scan, better locality.
  bool sortActiveCells = true;
  /// Cells per parallel task (clamped to [1, 131072]). The output depends
  /// neither on it nor on the number of threads.
  Id grainSize = 2048;
};

/// The 81-case table, for tests and for callers that need the class.
namespace mt
{
/// Case index 0..80 = sum_i c_i 3^i with c_i = 0 (black, f < q), 1 (grey),
/// 2 (white); -1 when a value is NaN.
int caseIndex(const double f[4], double q);
/// Class 0..5 of a case (see the file comment).
int caseClass(int caseIndex);
/// Triangles the case yields in a positive tet before the class-5 decision
/// (class 5 counts 1).
int caseTriangleCount(int caseIndex);
/// The case's facet polygon for a positive tet, normal towards the white side
/// (before the class-5 decision): corner codes 0..5 = point on local edge
/// kTetEdge[k], 6..9 = grey vertex code-6; for class 5, *faceVertex (when not
/// null) is the non-grey vertex. Returns the corner count (0, 3 or 4). Used by
/// the tetrahedron-splitting table generator (TetSplit.h).
int casePolygon(int caseIndex, int corners[4], int* faceVertex = nullptr);
} // namespace mt

class MarchingTetrahedra
{
public:
  /// `edges` must be buildEdgeTable(mesh.tets, ...) of the same mesh;
  /// `adjacency` (may be null: thesis class-5 rule only) buildFaceAdjacency of
  /// the same mesh. The mesh must have scalars. The referenced objects must
  /// outlive the extractor, and the scalars must not change while it exists
  /// (the edge owners depend on which tets have a NaN; extract() throws when
  /// it detects such a change).
  MarchingTetrahedra(const MeshView& mesh, const EdgeTable& edges, const FaceAdjacency* adjacency = nullptr);

  /// 3 doubles per point (tetviz::vertexGradients); null: no normals.
  void setGradients(const std::vector<double>* gradients) { this->Gradients = gradients; }
  void setOptions(const MarchingTetrahedraOptions& options) { this->Options = options; }
  const MarchingTetrahedraOptions& options() const { return this->Options; }

  /// Full scan: every tet for every isovalue. O(m) per isovalue.
  Isosurface extract(const std::vector<double>& isovalues, const Monitor& m = silentMonitor()) const;

  /// Active cells from the interval tree (built on the same mesh and scalars).
  Isosurface extract(const std::vector<double>& isovalues, const IntervalTree& tree,
    const Monitor& m = silentMonitor()) const;

  /// Caller's cell lists: cells[j] for isovalue j, or one list for all
  /// isovalues when cells.size() == 1. Each cell at most once per list;
  /// cells that are not active are harmless.
  Isosurface extract(const std::vector<double>& isovalues, const std::vector<std::vector<Id>>& cells,
    const Monitor& m = silentMonitor()) const;

  /// The same extractions written through a sink (same vertex and triangle
  /// order as the Isosurface versions); return the counters.
  MarchingTetrahedraStats extract(const std::vector<double>& isovalues, IsosurfaceSink& sink,
    const Monitor& m = silentMonitor()) const;
  MarchingTetrahedraStats extract(const std::vector<double>& isovalues, const IntervalTree& tree,
    IsosurfaceSink& sink, const Monitor& m = silentMonitor()) const;
  MarchingTetrahedraStats extract(const std::vector<double>& isovalues, const std::vector<std::vector<Id>>& cells,
    IsosurfaceSink& sink, const Monitor& m = silentMonitor()) const;

  ~MarchingTetrahedra();

private:
  struct Scratch;
  // The isosurface of isovalues[j] over `cells` (null: all tets) into the
  // sink; `complete`: the list holds every active cell (full scan, tree), so
  // every crossed edge's owner is in it.
  void extractOne(double q, std::int32_t j, std::size_t nValues, const Id* cells, Id count, bool complete,
    IsosurfaceSink& sink, MarchingTetrahedraStats& stats, const Monitor& m) const;
  void checkGradients() const;
  bool wantsNormals() const
  {
    return this->Gradients != nullptr || this->Options.normalMode == NormalMode::TriangleAverage;
  }

  MeshView Mesh;
  const EdgeTable& Edges;
  const FaceAdjacency* Adjacency;
  const std::vector<double>* Gradients = nullptr;
  MarchingTetrahedraOptions Options;
  // exact orientation sign of every tet (+1, 0, -1; 2: bad point id), computed once
  std::vector<std::int8_t> Orientation;
  // per tet: bits 0-5 = the tet owns local edge k (creates its vertex),
  // bits 8-13 = local edge k has an owner
  std::vector<std::uint16_t> EdgeMasks;
  // 32 bytes (two per cache line): vertices and edge ids as a base and
  // 16-bit offsets; `wide` when an offset does not fit (then the extraction
  // reads the mesh arrays for that tet)
  struct alignas(32) TetRecord
  {
    std::uint32_t v0;    // first vertex
    std::uint32_t e0;    // smallest edge id
    std::int16_t dv[3];  // v[k] = v0 + dv[k-1], k = 1..3
    std::uint16_t de[6]; // e[k] = e0 + de[k]
    std::uint16_t masks; // EdgeMasks
    std::int8_t orientation;
    std::uint8_t wide;
  };
  std::vector<TetRecord> Packed;
  // Per-extraction scratch kept between calls (chunk buffers, the
  // epoch-stamped vertex slot table, the active-cell bitmap), guarded by
  // ScratchMutex: concurrent extract() calls on one object are safe and
  // serialize.
  mutable std::unique_ptr<Scratch> Work;
  mutable std::mutex ScratchMutex;
};

/// The first-request path: the isosurfaces of a mesh seen for the first time,
/// with nothing built beforehand (no EdgeTable, FaceAdjacency, IntervalTree,
/// extractor set-up, nor gradients of the whole mesh). One parallel scan of
/// the tets per isovalue; exact orientations of the active tets only; the
/// isosurface vertices shared through a hash of the crossed edges of the
/// active tets (O(k)); class-5 faces (all three vertices exactly on q) decided
/// from a local table of the faces lying on the isovalue (rare), with the same
/// rule as with a FaceAdjacency (boundary, plateau, Figure 2.4, non-manifold);
/// normals (when asked) from the vertex gradients of the needed points only.
///
/// The output is identical to MarchingTetrahedra::extract (full scan or tree,
/// sortActiveCells on) with the adjacency (options.useAdjacency; off: the
/// thesis rule, as without adjacency) and tetviz::vertexGradients: the same
/// triangles in the same order, the same vertex numbering, bitwise the same
/// points, sources and normals, and the same counters. Point ids must fit in
/// 31 bits (else Error: use MarchingTetrahedra).
struct DirectExtractOptions
{
  MarchingTetrahedraOptions mt; // useAdjacency, shortestDiagonal, computeSources, grainSize
  /// Vertex normals (mode: mt.normalMode). VertexGradients: from `gradients`
  /// when given (3 per point), else from the gradients of the points the
  /// isosurface needs (tetviz::vertexGradients's values, computed only
  /// there). TriangleAverage: from the output triangles (no gradient).
  bool normals = false;
  const std::vector<double>* gradients = nullptr;
};
MarchingTetrahedraStats extractDirect(const MeshView& mesh, const std::vector<double>& isovalues,
  IsosurfaceSink& sink, const DirectExtractOptions& options = {}, const Monitor& m = silentMonitor());
Isosurface extractDirect(const MeshView& mesh, const std::vector<double>& isovalues,
  const DirectExtractOptions& options = {}, const Monitor& m = silentMonitor());

} // namespace tetviz
