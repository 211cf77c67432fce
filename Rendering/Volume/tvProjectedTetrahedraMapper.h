/**
 * @class   tvProjectedTetrahedraMapper
 * @brief   exact software projected-tetrahedra volume mapper for tetrahedral grids
 *
 * A vtkUnstructuredGridVolumeMapper that renders the tetrahedra of its input
 * in the order of a vtkVisibilitySort (thesis 2.3.4): each tetrahedron is
 * projected, classified (Shirley-Tuchman classes, degenerate ones included),
 * clipped by the near plane when the camera is inside the mesh, and
 * scan-converted on the CPU; at every covered pixel centre the entry and exit
 * depths and the scalar at both ends are exact, and the emission-absorption
 * integral of the linear scalar through the piecewise-linear colour and
 * opacity functions of the vtkVolumeProperty is computed in closed form
 * (every node of both functions honoured, double precision). Optical model
 * (OpacityModel): ACCUMULATED (default), the rule vtkVolumeProperty documents
 * for ScalarOpacityUnitDistance (the opacity a is accumulated over one unit
 * distance u: extinction -ln(1 - a)/u, converted to a piecewise-linear
 * extinction within a stated bound, see tetviz/render/TransferFunction.h),
 * as VTK's image ray casters; or ATTENUATION (extinction a/u), as VTK's
 * unstructured-grid integrators. The
 * kernel is tetviz::ProjectedTetrahedraRenderer (see
 * Kernel/include/tetviz/render/ProjectedTetrahedra.h for the method, its error
 * bounds and the order-repair k-buffer).
 *
 * In a render window the image is composited over what was drawn before,
 * as vtkUnstructuredGridVolumeRayCastMapper does, but pixel for pixel
 * (premultiplied blending of vtkOpenGLRenderWindow::SetRGBAPixelData; the
 * ray caster's vtkRayCastImageDisplayHelper draws a linearly filtered
 * textured quad that resamples by up to half a pixel); with IntermixIntersectingGeometry on
 * (default) the depth buffer of the opaque geometry already drawn clips the
 * rays per pixel, so a surface inside the volume is hidden exactly by what is
 * in front of it. RenderToImage() renders without any window into a
 * vtkImageData (for the command line and tests).
 *
 * Multithreaded by tiles (TBB); the image does not depend on the number of
 * threads. Perspective and parallel cameras. Only composite blending.
 *
 * Input: point scalars (ScalarMode / SelectScalarArray as in other volume
 * mappers; component 0 of a multi-component array). Non-tetrahedral cells
 * are tetrahedralized with a warning (TetrahedralizeNonTetCells, default on)
 * or refused with an error. No scalars, cell scalars or an empty mesh are
 * errors.
 *
 * The default visibility sort is tvPowerDiagramSort (Method AUTO, TimeLimit
 * 10 s, BackgroundLifting on: a first frame never waits for a lifting. A
 * mesh with stored spheres is power sorted at once; otherwise the first
 * frames are sorted by MPVO while the lifting runs on a thread of its own,
 * and once it is certified the exact power sort takes over and the spheres
 * are kept on the input as its PowerSphere array for the next run) when
 * TetViz was built with it, else
 * vtkCellCenterDepthSort (approximate; the k-buffer repairs most of its local
 * errors and the statistics report the rest).
 */
#ifndef tvProjectedTetrahedraMapper_h
#define tvProjectedTetrahedraMapper_h

#include "tvRenderingVolumeModule.h" // For export macro

#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory> // For std::unique_ptr

class tvDiscontinuousTransferFunction;
class vtkCamera;
class vtkFloatArray;
class vtkImageData;
class vtkRenderer;
class vtkVisibilitySort;
class vtkVolume;
class vtkWindow;

class TVRENDERINGVOLUME_EXPORT tvProjectedTetrahedraMapper : public vtkUnstructuredGridVolumeMapper
{
public:
  static tvProjectedTetrahedraMapper* New();
  vtkTypeMacro(tvProjectedTetrahedraMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The visibility sort giving the back-to-front order of the cells.
  virtual void SetVisibilitySort(vtkVisibilitySort* sort);
  vtkGetObjectMacro(VisibilitySort, vtkVisibilitySort);
  ///@}

  /// Optical model of the opacity function (see the class comment).
  enum
  {
    ACCUMULATED = 0,
    ATTENUATION = 1
  };
  ///@{
  /// Default ACCUMULATED.
  vtkSetClampMacro(OpacityModel, int, ACCUMULATED, ATTENUATION);
  vtkGetMacro(OpacityModel, int);
  void SetOpacityModelToAccumulated() { this->SetOpacityModel(ACCUMULATED); }
  void SetOpacityModelToAttenuation() { this->SetOpacityModel(ATTENUATION); }
  ///@}

  ///@{
  /// Per-pixel k-buffer depth repairing local order errors (0 = composite in
  /// the sort's order). Default 4.
  vtkSetClampMacro(OrderRepair, int, 0, 64);
  vtkGetMacro(OrderRepair, int);
  ///@}

  ///@{
  /// When the visibility sort proves its order exact (tvPowerDiagramSort::
  /// GetLastOrderIsExact: the power sort of a certified, globally projective
  /// lifting), composite in that order without the k-buffer: there is
  /// nothing to repair, and order violations are still counted. Default on.
  /// GetLastOrderRepair() is the depth the last frame used.
  vtkSetMacro(SkipOrderRepairWhenExact, vtkTypeBool);
  vtkGetMacro(SkipOrderRepairWhenExact, vtkTypeBool);
  vtkBooleanMacro(SkipOrderRepairWhenExact, vtkTypeBool);
  vtkGetMacro(LastOrderRepair, int);
  ///@}

  ///@{
  /// Reuse the last frame's projection pass and tile binning when nothing they
  /// depend on changed (the same eye points and scalars bit for bit, order,
  /// camera, size, transfer-function table and options; no DTF): a redraw of
  /// the same view. The image is the same bytes either way. Default on; off
  /// makes every frame project, as a moving camera does (the render bench's
  /// comparison with vtkProjectedTetrahedraMapper, which projects every frame).
  /// GetLastProjectionReused(): whether the last frame reused them.
  vtkSetMacro(ReuseProjection, vtkTypeBool);
  vtkGetMacro(ReuseProjection, vtkTypeBool);
  vtkBooleanMacro(ReuseProjection, vtkTypeBool);
  vtkGetMacro(LastProjectionReused, vtkTypeBool);
  ///@}

  ///@{
  /// With a k-buffer (OrderRepair > 0, no DTF), draw each image tile first
  /// without it, checking that each pixel's segments arrive in strictly
  /// increasing depth, and draw a tile again with the k-buffer only where one
  /// does not: the same image, bit for bit, at the cost of the direct
  /// composite where the sort's order holds. Default on; off: every tile
  /// through the k-buffer (for comparisons). GetLastNumberOfOrderRepairTiles():
  /// the tiles the last frame drew again.
  vtkSetMacro(OptimisticOrderRepair, vtkTypeBool);
  vtkGetMacro(OptimisticOrderRepair, vtkTypeBool);
  vtkBooleanMacro(OptimisticOrderRepair, vtkTypeBool);
  vtkGetMacro(LastNumberOfOrderRepairTiles, vtkIdType);
  ///@}

  ///@{
  /// Early ray termination below this transmittance (error below it).
  /// Default 1e-6.
  vtkSetClampMacro(TerminationTransmittance, double, 0.0, 1.0);
  vtkGetMacro(TerminationTransmittance, double);
  ///@}

  ///@{
  /// Clip rays at the depth buffer of the geometry drawn before (default on).
  vtkSetMacro(IntermixIntersectingGeometry, vtkTypeBool);
  vtkGetMacro(IntermixIntersectingGeometry, vtkTypeBool);
  vtkBooleanMacro(IntermixIntersectingGeometry, vtkTypeBool);
  ///@}

  ///@{
  /// Tetrahedralize non-tetrahedral cells (with a warning) instead of
  /// refusing them (default on).
  vtkSetMacro(TetrahedralizeNonTetCells, vtkTypeBool);
  vtkGetMacro(TetrahedralizeNonTetCells, vtkTypeBool);
  vtkBooleanMacro(TetrahedralizeNonTetCells, vtkTypeBool);
  ///@}

  ///@{
  /// RenderToImage only: set the clipping range from the volume's bounds
  /// (as vtkRenderer::ResetCameraClippingRange would) instead of using the
  /// camera's (default on). The camera is not modified.
  vtkSetMacro(AutoClippingRange, vtkTypeBool);
  vtkGetMacro(AutoClippingRange, vtkTypeBool);
  vtkBooleanMacro(AutoClippingRange, vtkTypeBool);
  ///@}

  ///@{
  /**
   * A Discontinuous Transfer Function (thesis 4.3; isosurfaces inside the
   * volume are DTFs too): when set it replaces the volume property's colour
   * and opacity functions (which are its base when it has none of its own;
   * the property's opacity unit distance is used). Tetrahedra crossed by a
   * discontinuity are split on the fly (DiscontinuityRendering).
   */
  virtual void SetDiscontinuousTransferFunction(tvDiscontinuousTransferFunction* dtf);
  virtual tvDiscontinuousTransferFunction* GetDiscontinuousTransferFunction();
  ///@}

  /// How discontinuities are rendered: SPLIT (default; thesis chapter 4:
  /// crossed tetrahedra split on the fly along the isosurfaces from the
  /// tables, pieces and facets in their local order), or the trivial
  /// rendering for comparison (no split; the DTF applied at the vertices of
  /// a tetrahedron crossed by a jump; the facets composited behind or in
  /// front of their tetrahedron), or VERTEX_COLORS, the thesis's hardware
  /// model (4.3): split as SPLIT, but colour and opacity evaluated at the
  /// vertices of each tetrahedron or piece and interpolated linearly, so
  /// the function's kinks inside a tetrahedron are lost unless it is split
  /// at them (C1Threshold, C1Budget).
  enum
  {
    SPLIT = 0,
    TRIVIAL_FACET_BEHIND = 1,
    TRIVIAL_FACET_IN_FRONT = 2,
    VERTEX_COLORS = 3
  };
  ///@{
  vtkSetClampMacro(DiscontinuityRendering, int, SPLIT, VERTEX_COLORS);
  vtkGetMacro(DiscontinuityRendering, int);
  void SetDiscontinuityRenderingToSplit() { this->SetDiscontinuityRendering(SPLIT); }
  void SetDiscontinuityRenderingToTrivialFacetBehind() { this->SetDiscontinuityRendering(TRIVIAL_FACET_BEHIND); }
  void SetDiscontinuityRenderingToTrivialFacetInFront() { this->SetDiscontinuityRendering(TRIVIAL_FACET_IN_FRONT); }
  void SetDiscontinuityRenderingToVertexColors() { this->SetDiscontinuityRendering(VERTEX_COLORS); }
  ///@}

  ///@{
  /// C1 breakpoints (thesis 4.3.1): with C1Threshold >= 0 (default -1: off)
  /// the colour error Q of every visible tetrahedron is computed each frame
  /// and the tetrahedra with Q > C1Threshold, at most C1Budget of them
  /// (< 0: no limit; largest Q first), are split at their worst breakpoint
  /// when DiscontinuityRendering is VERTEX_COLORS (the other modes integrate
  /// every breakpoint exactly per pixel, so there they are only counted).
  vtkSetMacro(C1Threshold, double);
  vtkGetMacro(C1Threshold, double);
  vtkSetMacro(C1Budget, vtkIdType);
  vtkGetMacro(C1Budget, vtkIdType);
  ///@}

  ///@{
  /// DTF figures of the last frame: tetrahedra crossed by a discontinuity,
  /// the pieces they were split into, the isosurface triangles inside them,
  /// (pixel, surface) composites, pixel segments of a split tetrahedron met
  /// out of their depth order (a check of the local order, 0 when it is
  /// right), the C1 candidates, how many of them the budget admits, and the
  /// largest colour error.
  vtkGetMacro(LastNumberOfTetrahedraCrossed, vtkIdType);
  vtkGetMacro(LastNumberOfSplitPieces, vtkIdType);
  vtkGetMacro(LastNumberOfIsosurfaceTriangles, vtkIdType);
  vtkGetMacro(LastNumberOfSurfaceFragments, vtkIdType);
  vtkGetMacro(LastNumberOfLocalOrderViolations, vtkIdType);
  vtkGetMacro(LastNumberOfC1Candidates, vtkIdType);
  vtkGetMacro(LastNumberOfC1Split, vtkIdType);
  vtkGetMacro(LastMaximumColorError, double);
  ///@}

  /**
   * WARNING: INTERNAL METHOD - NOT INTENDED FOR GENERAL USE
   * Renders the volume into the renderer's viewport.
   */
  void Render(vtkRenderer* ren, vtkVolume* vol) override;

  /**
   * Renders `volume` (its input is this mapper's input, its property and
   * matrix are used) as seen by `camera` into a width x height image, with no
   * window. `output` gets point arrays "RGBA" (float, premultiplied, the
   * active scalars), "RGBA8" (unsigned char, premultiplied), "SegmentCount"
   * (int: segments composited per pixel) and "OrderViolation" (unsigned
   * char: 1 where the visibility order was wrong beyond repair); row 0 at the
   * bottom. Returns 1 on success, 0 on error (reported with vtkErrorMacro).
   */
  int RenderToImage(vtkCamera* camera, vtkVolume* volume, int width, int height, vtkImageData* output);
  /**
   * The same, with opaque geometry: `opaqueDepth` holds width*height eye
   * depths (distance along the view direction; +inf where there is nothing),
   * row 0 at the bottom, and the rays stop there.
   */
  int RenderToImage(vtkCamera* camera, vtkVolume* volume, int width, int height, vtkImageData* output,
    vtkFloatArray* opaqueDepth);

  ///@{
  /// Figures of the last frame: seconds for sorting and for rendering,
  /// fragments (pixel x tetrahedron segments) composited, those skipped by
  /// early ray termination (TerminationTransmittance), order violations
  /// and the pixels they touched, tetrahedra drawn and clipped by the near plane.
  vtkGetMacro(LastSortTime, double);
  vtkGetMacro(LastRenderTime, double);
  /// LastRenderTime by the renderer's steps (they add up to it but for the
  /// call's own overhead): set-up (transfer function, eye points), the
  /// projection pass and the binning into tiles (both 0 when the last
  /// frame's were reused, ReuseProjection), and the tiles.
  vtkGetMacro(LastSetupTime, double);
  vtkGetMacro(LastProjectionTime, double);
  vtkGetMacro(LastBinningTime, double);
  vtkGetMacro(LastTileTime, double);
  vtkGetMacro(LastNumberOfFragments, vtkIdType);
  vtkGetMacro(LastNumberOfTerminatedFragments, vtkIdType);
  vtkGetMacro(LastNumberOfOrderViolations, vtkIdType);
  vtkGetMacro(LastNumberOfPixelsWithViolations, vtkIdType);
  vtkGetMacro(LastNumberOfTetrahedraDrawn, vtkIdType);
  vtkGetMacro(LastNumberOfTetrahedraClipped, vtkIdType);
  ///@}

  /// Which order the last frame was composited in: POWER_SORT or MPVO_SORT
  /// (tvPowerDiagramSort's method of that traversal), or OTHER_SORT (another
  /// vtkVisibilitySort); GetLastSortMethodName() as text ("power", "MPVO",
  /// or the sort's class name).
  enum
  {
    OTHER_SORT = 0,
    POWER_SORT = 1,
    MPVO_SORT = 2
  };
  vtkGetMacro(LastSortMethod, int);
  const char* GetLastSortMethodName();

  void ReleaseGraphicsResources(vtkWindow* win) override;

protected:
  tvProjectedTetrahedraMapper();
  ~tvProjectedTetrahedraMapper() override;

  void ReportReferences(vtkGarbageCollector* collector) override;

  vtkVisibilitySort* VisibilitySort = nullptr;
  int OpacityModel = ACCUMULATED;
  int OrderRepair = 4;
  vtkTypeBool SkipOrderRepairWhenExact = 1;
  int LastOrderRepair = 0;
  vtkTypeBool ReuseProjection = 1;
  vtkTypeBool OptimisticOrderRepair = 1;
  vtkIdType LastNumberOfOrderRepairTiles = 0;
  vtkIdType LastNumberOfTerminatedFragments = 0;
  vtkTypeBool LastProjectionReused = 0;
  double TerminationTransmittance = 1e-6;
  vtkTypeBool IntermixIntersectingGeometry = 1;
  vtkTypeBool TetrahedralizeNonTetCells = 1;
  vtkTypeBool AutoClippingRange = 1;

  double LastSortTime = 0.0;
  double LastRenderTime = 0.0;
  double LastSetupTime = 0.0;
  double LastProjectionTime = 0.0;
  double LastBinningTime = 0.0;
  double LastTileTime = 0.0;
  vtkIdType LastNumberOfFragments = 0;
  vtkIdType LastNumberOfOrderViolations = 0;
  vtkIdType LastNumberOfPixelsWithViolations = 0;
  vtkIdType LastNumberOfTetrahedraDrawn = 0;
  vtkIdType LastNumberOfTetrahedraClipped = 0;
  int LastSortMethod = OTHER_SORT;

  int DiscontinuityRendering = SPLIT;
  double C1Threshold = -1.0;
  vtkIdType C1Budget = -1;
  vtkIdType LastNumberOfTetrahedraCrossed = 0;
  vtkIdType LastNumberOfSplitPieces = 0;
  vtkIdType LastNumberOfIsosurfaceTriangles = 0;
  vtkIdType LastNumberOfSurfaceFragments = 0;
  vtkIdType LastNumberOfLocalOrderViolations = 0;
  vtkIdType LastNumberOfC1Candidates = 0;
  vtkIdType LastNumberOfC1Split = 0;
  double LastMaximumColorError = 0.0;

private:
  tvProjectedTetrahedraMapper(const tvProjectedTetrahedraMapper&) = delete;
  void operator=(const tvProjectedTetrahedraMapper&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;

  /// Shared by Render and RenderToImage: sorts and renders one frame into
  /// the internal kernel image. Returns false after reporting an error.
  bool RenderFrame(vtkCamera* camera, vtkVolume* volume, int width, int height, const float* depth,
    bool autoClip, vtkRenderer* ren);
};

#endif
