/**
 * @class   tvIntervalTreeContour
 * @brief   Isosurfaces of a tetrahedral complex: interval-tree search + marching tetrahedra.
 *
 * Thesis chapter 2.2. For each contour value, the active tetrahedra come from
 * an interval tree (O(log h + k), tetviz::IntervalTree), and each is cut by
 * marching tetrahedra with the three-value vertex classification
 * (tetviz::MarchingTetrahedra: the 81 cases in the six classes of the
 * thesis's Figure 2.3): no zero-area triangles, a facet lying on a mesh face
 * produced once (the thesis's class-5 rule plus the face-adjacency rule for
 * the boundary and the non-manifold case of Figure 2.4), consistent
 * orientation (normals along the field gradient), isosurface vertices shared
 * through global edge ids.
 *
 * Output (vtkPolyData): triangles; point normals "Normals" when ComputeNormals
 * is on: interpolated from the solid-angle-weighted vertex gradients (thesis
 * 2.2.2, default) or, NormalMode TRIANGLE_AVERAGE, vtkContour3DLinearGrid's
 * average of the incident triangles' unit normals; every input point array interpolated when InterpolateAttributes is
 * on; cell arrays "tvSourceCell" (the tetrahedron each triangle came from,
 * thesis 2.2.3 needs it to draw transparent isosurfaces in depth order) and
 * "tvContourIndex" (which contour value). Output points have the input
 * points' precision; the kernel writes them, the connectivity and the source
 * cells straight into the output arrays (tetviz::IsosurfaceSink, no copy).
 *
 * The first isosurfaces of a mesh and field (LazyBuildIsovalues of them)
 * come from one direct parallel scan that builds nothing (tetviz::extractDirect,
 * the same output); after that the tree, the edge table, the face adjacency
 * and the gradients are built once per mesh and scalar field and kept between
 * executions: changing only the contour values re-runs the extraction alone
 * (GetNumberOfTreeBuilds() counts the cache (re)creations,
 * GetNumberOfSearchBuilds() the actual builds). A new field on the same tets
 * keeps the edge table and the face adjacency.
 *
 * Input: a vtkUnstructuredGrid of tetrahedra. Any other vtkDataSet (image
 * data, structured or mixed-cell grids) is tetrahedralized first with
 * tvTetrahedralize (6 tetrahedra per hexahedron) and a warning says so.
 * Missing scalars are an error; cells with a NaN scalar are skipped with a
 * warning giving their number.
 */
#ifndef tvIntervalTreeContour_h
#define tvIntervalTreeContour_h

#include "tvFiltersContourModule.h"
#include <vtkContourValues.h>
#include <vtkPolyDataAlgorithm.h>

#include <memory>

class TVFILTERSCONTOUR_EXPORT tvIntervalTreeContour : public vtkPolyDataAlgorithm
{
public:
  static tvIntervalTreeContour* New();
  vtkTypeMacro(tvIntervalTreeContour, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Contour values (as vtkContourFilter).
  void SetValue(int i, double value) { this->ContourValues->SetValue(i, value); }
  double GetValue(int i) { return this->ContourValues->GetValue(i); }
  double* GetValues() { return this->ContourValues->GetValues(); }
  void SetNumberOfContours(int number) { this->ContourValues->SetNumberOfContours(number); }
  vtkIdType GetNumberOfContours() { return this->ContourValues->GetNumberOfContours(); }
  void GenerateValues(int numContours, double range[2]) { this->ContourValues->GenerateValues(numContours, range); }
  void GenerateValues(int numContours, double rangeStart, double rangeEnd)
  {
    this->ContourValues->GenerateValues(numContours, rangeStart, rangeEnd);
  }
  ///@}

  ///@{
  /// Point normals "Normals" (how: NormalMode). Default on.
  vtkSetMacro(ComputeNormals, bool);
  vtkGetMacro(ComputeNormals, bool);
  vtkBooleanMacro(ComputeNormals, bool);
  ///@}

  ///@{
  /// How the point normals are computed (with ComputeNormals on):
  /// VERTEX_GRADIENTS (default): the solid-angle-weighted vertex gradients
  /// (thesis 2.2.2) interpolated along the crossed edge: smooth, but needs
  /// the gradients of every point of every crossed edge (the first request
  /// computes them from all the tets around those points; later ones reuse
  /// the gradients of the whole mesh, built with the search structures).
  /// TRIANGLE_AVERAGE: what vtkContour3DLinearGrid (MergePointsOn,
  /// ComputeNormalsOn) computes: the normalized mean of the unit normals of
  /// the triangles sharing the point (unweighted). No gradient:
  /// O(triangles), after the triangles. Facets flat-shade more visibly.
  enum NormalModes
  {
    VERTEX_GRADIENTS = 0,
    TRIANGLE_AVERAGE = 1
  };
  vtkSetClampMacro(NormalMode, int, VERTEX_GRADIENTS, TRIANGLE_AVERAGE);
  vtkGetMacro(NormalMode, int);
  void SetNormalModeToVertexGradients() { this->SetNormalMode(VERTEX_GRADIENTS); }
  void SetNormalModeToTriangleAverage() { this->SetNormalMode(TRIANGLE_AVERAGE); }
  const char* GetNormalModeAsString() const;
  ///@}

  ///@{
  /// Interpolate every input point array onto the isosurface. Default on.
  vtkSetMacro(InterpolateAttributes, bool);
  vtkGetMacro(InterpolateAttributes, bool);
  vtkBooleanMacro(InterpolateAttributes, bool);
  ///@}

  ///@{
  /// Active cells from the interval tree (on, default) or a scan of every
  /// cell (off, for comparison; same output).
  vtkSetMacro(UseIntervalTree, bool);
  vtkGetMacro(UseIntervalTree, bool);
  vtkBooleanMacro(UseIntervalTree, bool);
  ///@}

  ///@{
  /// Decide facets lying on mesh faces with the face adjacency (on, default;
  /// exactly once everywhere) or with the thesis's class-5 rule alone (off;
  /// duplicates or misses facets on the boundary and at Figure 2.4's
  /// non-manifold extremum).
  vtkSetMacro(UseAdjacency, bool);
  vtkGetMacro(UseAdjacency, bool);
  vtkBooleanMacro(UseAdjacency, bool);
  ///@}

  ///@{
  /// Split each quadrilateral cross-section along its shorter diagonal (on;
  /// better-shaped triangles, about 15% slower) or always along the same
  /// diagonal of the case table (off, default; as VTK does).
  vtkSetMacro(ShortestDiagonal, bool);
  vtkGetMacro(ShortestDiagonal, bool);
  vtkBooleanMacro(ShortestDiagonal, bool);
  ///@}

  ///@{
  /// Lazy search structures. Requests on a mesh and field are served by one
  /// direct parallel scan that builds nothing beforehand
  /// (tetviz::extractDirect: the same output) until the search structures
  /// pay off; then the edge table, face adjacency, gradients and interval
  /// tree are built once, and every later request uses them.
  /// -1 (default, automatic): build when the time already spent in direct
  /// scans of this mesh and field reaches the predicted build time
  /// (BuildSecondsPerTet x tets): the ski-rental rule, never more than twice
  /// the total time of the better choice made in hindsight.
  /// N >= 0: the first N isovalues (counted over executions) by the direct
  /// scan, then build; 0: build on the first request.
  /// Only with UseIntervalTree on.
  vtkSetClampMacro(LazyBuildIsovalues, int, -1, VTK_INT_MAX);
  vtkGetMacro(LazyBuildIsovalues, int);
  ///@}

  ///@{
  /// The build-time prediction of the automatic rule, in seconds per tet.
  /// Negative (default): the rate measured by the last build of any
  /// tvIntervalTreeContour in this process (before the first build 0.6 us
  /// per tet, about what this machine kind measures on Blunt Fin and Post).
  vtkSetMacro(BuildSecondsPerTet, double);
  vtkGetMacro(BuildSecondsPerTet, double);
  ///@}
  /// Seconds spent in direct scans of the current mesh and field.
  double GetDirectScanSeconds() const;

  /// Tets per hexahedron when the input must be tetrahedralized (5 or 6; default 6).
  vtkSetClampMacro(TetsPerHex, int, 5, 6);
  vtkGetMacro(TetsPerHex, int);

  ///@{
  /// Figures of the last execution: how many times the search structures
  /// were (re)built, seconds spent in the last build, in the last active-cell
  /// query + extraction, and the number of active cells found.
  int GetNumberOfTreeBuilds() const { return this->NumberOfTreeBuilds; }
  /// How many times the search structures (interval tree and the rest) were
  /// actually built (lazily, see LazyBuildIsovalues); whether the last
  /// execution used the direct scan.
  int GetNumberOfSearchBuilds() const { return this->NumberOfSearchBuilds; }
  bool GetLastExtractionWasDirect() const { return this->LastDirect; }
  double GetLastBuildSeconds() const { return this->LastBuildSeconds; }
  double GetLastExtractSeconds() const { return this->LastExtractSeconds; }
  vtkIdType GetLastNumberOfActiveCells() const { return this->LastActiveCells; }
  vtkIdType GetNumberOfTreeNodes() const { return this->TreeNodes; }
  int GetTreeDepth() const { return this->TreeDepth; }
  size_t GetTreeMemorySize() const { return this->TreeMemory; }
  ///@}

  /// Frees the cached search structures.
  void ReleaseCache();

  vtkMTimeType GetMTime() override;

protected:
  tvIntervalTreeContour();
  ~tvIntervalTreeContour() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  vtkContourValues* ContourValues;
  bool ComputeNormals = true;
  int NormalMode = VERTEX_GRADIENTS;
  bool InterpolateAttributes = true;
  bool UseIntervalTree = true;
  bool UseAdjacency = true;
  int TetsPerHex = 6;
  bool ShortestDiagonal = false;

  int LazyBuildIsovalues = -1;
  double BuildSecondsPerTet = -1.0;
  int NumberOfTreeBuilds = 0;
  int NumberOfSearchBuilds = 0;
  bool LastDirect = false;
  double LastBuildSeconds = 0.0;
  double LastExtractSeconds = 0.0;
  vtkIdType LastActiveCells = 0;
  vtkIdType TreeNodes = 0;
  int TreeDepth = 0;
  size_t TreeMemory = 0;

  struct Cache;
  std::unique_ptr<Cache> Cached;

private:
  tvIntervalTreeContour(const tvIntervalTreeContour&) = delete;
  void operator=(const tvIntervalTreeContour&) = delete;
};

#endif
