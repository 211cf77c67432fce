// TetViz kernel: a software projected-tetrahedra volume renderer, exact per
// pixel centre (thesis 2.3.4, "tetrahedral graphics").
//
// Input: the mesh, a visibility order (a permutation of tetrahedra, back to
// front, as a vtkVisibilitySort gives it; VisibilitySort.h or
// centroidDepthOrder() below) and the settings (camera, image size, transfer
// function, opacity unit distance, optional opaque depth buffer).
//
// Per frame:
// 1. every point is transformed to eye space (optional model matrix first);
// 2. every tetrahedron in the order is projected and classified by the
//    orientation of its faces as seen from the eye (Shirley-Tuchman: class 1
//    = one vertex projects inside the triangle of the other three, class 2 =
//    a quadrilateral, classes 3 and 4 = the degenerate projections where a
//    vertex falls on an edge or an edge is seen end-on, degenerate = zero
//    area); its silhouette gives the pixels it covers. A tetrahedron that
//    crosses the near plane is clipped by it (the silhouette is that of the
//    clipped polytope), so a camera inside the mesh sees everything in front
//    of the near plane; tetrahedra entirely behind it, beyond the far plane
//    or off screen are culled, zero-volume ones skipped, and so are those
//    whose scalar range maps to opacity 0 everywhere (they add nothing);
// 3. the tetrahedra are binned into square tiles, keeping the order;
// 4. tiles are rendered in parallel, each by one thread walking its list
//    front to back: for every covered pixel centre, the ray is intersected
//    with the four face planes (exact entry and exit depth, clipped at the
//    near/far planes and at the opaque depth), the scalar is interpolated
//    at both ends, and the segment's emission-absorption integral is computed
//    in closed form, split at the transfer function's breakpoints
//    (EmissionAbsorption.h: relative error below kPsiRelativeError per
//    piece); contributions are composited front to back in double precision.
//    The image therefore does not depend on the number of threads (each
//    pixel is computed by one thread, in a fixed sequence).
//    The covered pixels of a tet are processed in batches, eight lanes at a
//    time with AVX-512, four with AVX2 + FMA or the baseline (GCC vector
//    extensions, one function per instruction set, picked at run time:
//    ProjectedTetrahedraOptions::instructionSet): ray intervals, scalars,
//    the cut at the breakpoints (per group of lanes only the pieces its
//    segments meet) and the series weights are straight-line lane code;
//    deeper segments take the quadrature lane by lane; then the segments are
//    composited pixel by pixel. The image may differ in the last bits
//    between instruction sets (fused multiply-adds, lane groups).
//    Without a DTF, step 2 computes each drawn tet's set-up once (face
//    planes, scalar weights, footprint, pieces: a record per tet) and the
//    tiles read it; the buffers of a frame are kept for the next one.
//
// Order repair: each pixel keeps the last `orderRepair` segments unmerged and
// sorted by entry depth (a per-pixel k-buffer, Callahan et al. 2005), so a
// visibility order that is wrong by fewer than that many positions along a
// ray still composites in the exact order. A segment that arrives in front of
// one already composited is an order violation: it is composited anyway and
// counted (stats, per-pixel flag), so an imperfect sort is reported, not
// hidden. orderRepair = 0 composites in the given order.
//
// Early ray termination: once a pixel's transmittance falls below
// `terminationTransmittance` (default 1e-6) further segments are skipped; the
// error this causes is below that value on each channel (colours <= 1).
#pragma once

#include "tetviz/mesh/MeshView.h"
#include "tetviz/render/VolumeRendering.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tetviz
{

/// Shirley-Tuchman classes of a tetrahedron's projection.
enum class ProjectionClass : std::uint8_t
{
  Degenerate = 0, // zero area (at least three faces edge-on)
  Class1 = 1,     // triangle: one vertex inside (one face's sign differs from the other three)
  Class2 = 2,     // quadrilateral: two front faces, two back faces
  Class3 = 3,     // triangle: one face edge-on, a vertex on an edge
  Class4 = 4      // triangle: two faces edge-on, an edge seen end-on
};

/// The class from the four face orientations as seen from the eye (+1 facing
/// the eye, -1 facing away, 0 edge-on; face f is opposite vertex f).
/// `silhouette` receives the tetrahedron's vertices (local indices 0..3)
/// bounding the projection, in cyclic order, and `count` their number (3 or
/// 4; 0 for a degenerate projection). For classes 3 and 4 the silhouette is
/// the three vertices other than the one on an edge (or one of the two that
/// coincide), picked with the projected positions px, py.
ProjectionClass classifyProjection(const int faceSign[4], const double px[4], const double py[4],
  int silhouette[4], int& count);

/// How a Discontinuous Transfer Function (VolumeRenderSettings::dtf; plain
/// isosurfaces in the volume are DTFs) is rendered.
enum class DtfRendering : std::uint8_t
{
  /// Thesis chapter 4: every tetrahedron crossed by a discontinuity is split
  /// on the fly (TetSplit.h tables, no storage) into pieces, ordered locally
  /// (orderSplit); the pieces are integrated like tetrahedra with their
  /// block's function (the one-sided limits), the isosurface facets
  /// composited between them with the surface colour. Exact per pixel.
  Split,
  /// The trivial rendering, for comparison: no splitting; a crossed
  /// tetrahedron is integrated whole, with the colour/opacity interpolated
  /// from its vertices' DTF values when a discontinuity it crosses is a jump
  /// (with only continuous isosurfaces, exactly through the base function),
  /// and its isosurface facets are composited behind its volume (the facet
  /// drawn before its tetrahedron, back to front: thesis Table 4.1) ...
  TrivialFacetBehind,
  /// ... or in front of it (drawn after its tetrahedron).
  TrivialFacetInFront,
  /// The hardware model of the thesis (4.3): colour and opacity evaluated
  /// at the vertices only, of every tetrahedron or split piece, and
  /// interpolated linearly inside it (Gouraud). Discontinuities are split
  /// as in Split; inside a block the kinks of the function (C1 breakpoints)
  /// are lost, by the colour error Q of each tetrahedron, unless it is also
  /// split at its worst breakpoint: the tets with Q > c1Threshold, at most
  /// c1Budget of them (4.3.1).
  VertexColors
};

struct ProjectedTetrahedraOptions
{
  int orderRepair = 4;                    // k-buffer depth per pixel (0 = none)
  double terminationTransmittance = 1e-6; // early ray termination
  int tileSize = 32;                      // pixels per tile side
  DtfRendering dtfRendering = DtfRendering::Split;
  /// C1 breakpoints (thesis 4.3.1): when >= 0, the colour error Q(sigma)
  /// (DiscontinuousTransferFunction::colorError) of every visible
  /// tetrahedron is computed each frame, and those with Q > c1Threshold,
  /// at most c1Budget of them (largest Q first, ties by depth order; < 0:
  /// no limit), are split at their worst breakpoint (DtfRendering::
  /// VertexColors; the other modes integrate every breakpoint exactly per
  /// pixel, so there they are only counted).
  double c1Threshold = -1.0;
  Id c1Budget = -1;
  /// The lanes' instruction set: -1 the best the CPU has (AVX-512 F/VL/DQ/BW:
  /// eight lanes; AVX2 + FMA: four; else the baseline, four), or at most
  /// 2 (AVX-512), 1 (AVX2), 0 (baseline). The environment variable
  /// TETVIZ_SIMD=avx2|base caps the automatic choice.
  int instructionSet = -1;
  /// Without a DTF the projection pass hands every drawn tet's set-up (face
  /// planes, footprint, pieces) to the tiles; off: each tile computes it
  /// again (the same numbers; for tests and comparisons).
  bool tetRecords = true;
  /// The records take sizeof(TetRecord) (about 280 bytes) per tet and are
  /// kept between frames; above this many bytes (a very large mesh) the tiles
  /// set the tets up themselves instead (the same image, slower).
  std::size_t maxTetRecordBytes = std::size_t(512) << 20;
  /// The k-buffer's common case, a segment behind every pending one (an
  /// order that is right along the ray), takes a short path: a full buffer
  /// composites its front entry and the segment takes its slot; else it is
  /// appended. The same composites in the same sequence as the general
  /// insertion; off: every segment goes the general way (for tests).
  bool kBufferFastPath = true;
  /// With orderRepair > 0 and no DTF, each tile is first drawn without the
  /// k-buffer (every segment composited at once), checking that each pixel's
  /// segments arrive in strictly increasing entry depth; the k-buffer would
  /// then composite them in the same sequence, so the tile is the same bit for
  /// bit. A tile where a segment does not is drawn again with the k-buffer
  /// (ProjectedTetrahedraStats::kBufferTiles counts them). Off: every tile
  /// goes through the k-buffer (for tests and comparisons).
  bool optimisticKBuffer = true;
  /// Without a DTF, a frame whose projection pass and binning would compute
  /// exactly what the last frame's did (the same eye points and scalars bit
  /// for bit, the same order, camera, image size, transfer-function table and
  /// the options above they depend on) reuses them: the same image; off:
  /// every frame projects again (for tests and comparisons).
  bool reuseProjection = true;
};

/// The lanes' instruction set render() uses with `requested` (as
/// ProjectedTetrahedraOptions::instructionSet): 2, 1 or 0.
int projectedTetrahedraInstructionSet(int requested = -1);

struct ProjectedTetrahedraStats
{
  Id tetsInOrder = 0;
  Id tetsDrawn = 0;       // projected onto at least one pixel centre's tile
  Id tetsCulled = 0;      // behind the near plane, beyond the far plane, off screen
  Id tetsNearClipped = 0; // crossing the near plane (clipped)
  Id tetsDegenerate = 0;  // zero volume, skipped
  Id tetsTransparent = 0; // opacity 0 over the tet's scalar range, skipped
  std::array<Id, 5> classCounts{}; // indexed by ProjectionClass (unclipped tets)
  Id fragments = 0;       // (pixel, tet) segments of positive length composited
  Id pieces = 0;          // transfer-function pieces integrated
  Id orderRepairs = 0;    // segments the k-buffer put back in depth order
  Id kBufferTiles = 0;    // tiles drawn again with the k-buffer (optimisticKBuffer: a segment out of order)
  Id orderViolations = 0; // segments composited out of depth order
  Id pixelsWithViolations = 0;
  Id terminatedFragments = 0; // skipped by early ray termination
  std::size_t tetRecordBytes = 0; // the per-tet set-up records of this frame (0: the tiles set the tets up)
  bool projectionReused = false; // the projection pass and binning of the last frame held (reuseProjection)
  // Discontinuous transfer functions / isosurfaces (settings.dtf):
  Id tetsCrossed = 0;        // drawn tets crossed by a discontinuity (split on the fly in Split mode)
  Id splitPieces = 0;        // pieces of the crossed tets (each counted once per frame)
  Id isosurfaceFacets = 0;   // isosurface polygons inside the crossed tets (onFace ones counted in each tet)
  Id isosurfaceTriangles = 0; // the same in triangles (a quadrilateral is two)
  Id surfaceFragments = 0;   // (pixel, facet) surface composites
  Id localOrderViolations = 0; // pixel segments of a split tet met out of depth order (orderSplit check)
  Id c1Candidates = 0;       // tets with Q > c1Threshold
  Id c1Split = 0;            // of these, within the budget (split at their worst breakpoint in VertexColors mode)
  double c1MaxError = 0.0;   // largest Q(sigma) of the frame
  double seconds = 0.0;
  // Where the frame's time went (wall seconds; they add up to `seconds`):
  double setupSeconds = 0.0;      // transfer function, eye points, scalars (step 1)
  double projectionSeconds = 0.0; // projection pass: classes, footprints, records (step 2; 0 when reused)
  double binningSeconds = 0.0;    // tile lists (step 3; 0 when reused)
  double tileSeconds = 0.0;       // the tiles: scan conversion, segments, pieces, composite (step 4)
};

namespace projected
{
struct FrameScratch; // per-frame buffers kept between frames (ProjectedTetrahedra.cpp)
}

class ProjectedTetrahedraRenderer
{
public:
  /// Takes a view of the mesh (the memory must outlive the renderer's use);
  /// computes the exact orientation of every tetrahedron. Throws
  /// tetviz::Error when the mesh has no scalars or bad indices.
  void setMesh(const MeshView& mesh, const Monitor& monitor = silentMonitor());
  Id numberOfDegenerateTets() const { return this->Degenerate; }
  const MeshView& mesh() const { return this->Mesh; }

  ProjectedTetrahedraOptions& options() { return this->Options; }
  const ProjectedTetrahedraOptions& options() const { return this->Options; }

  /// Optional 4x4 affine model matrix (row-major), applied to the points
  /// before the camera (vtkProp3D::GetMatrix()); nullptr = identity.
  void setModelMatrix(const double* m16);

  /// Renders with the visibility order `order` (n tet ids, back to front;
  /// each tet at most once; tets not listed are not drawn). Throws
  /// tetviz::Error on a bad order or settings.
  VolumeImage render(const VolumeRenderSettings& settings, const Id* order, Id n,
    const Monitor& monitor = silentMonitor());
  /// The same into `image` (resized; its buffers are reused from frame to
  /// frame).
  void render(const VolumeRenderSettings& settings, const Id* order, Id n, VolumeImage& image,
    const Monitor& monitor = silentMonitor());
  /// Per-pixel flag of the last render: 1 where an order violation happened.
  const std::vector<std::uint8_t>& violationMask() const { return this->Violations; }
  const ProjectedTetrahedraStats& lastStats() const { return this->Stats; }

private:
  MeshView Mesh;
  std::vector<signed char> Orientation;
  Id Degenerate = 0;
  ProjectedTetrahedraOptions Options;
  bool HaveModel = false;
  double Model[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  ProjectedTetrahedraStats Stats;
  std::vector<std::uint8_t> Violations;
  /// The buffers of a frame (tet records, eye points, per-thread tile
  /// state), kept so that the next frame reuses them; a copy of the renderer
  /// starts with empty ones.
  struct ScratchPtr
  {
    projected::FrameScratch* p;
    ScratchPtr();
    ScratchPtr(const ScratchPtr&);
    ScratchPtr& operator=(const ScratchPtr&) { return *this; }
    ~ScratchPtr();
    projected::FrameScratch* operator->() const { return this->p; }
  };
  ScratchPtr Scratch;
};

/// A back-to-front order by the depth of the tetrahedra's centroids along
/// the view direction (what vtkCellCenterDepthSort does; approximate).
std::vector<Id> centroidDepthOrder(const MeshView& mesh, const Camera& camera);

} // namespace tetviz
