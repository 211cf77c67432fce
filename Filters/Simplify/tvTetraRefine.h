/**
 * @class   tvTetraRefine
 * @brief   The smallest Delaunay tetrahedral mesh within a field error and a warping bound.
 *
 * Thesis 5.3 and 5.3.1 through tetviz::refineDelaunay / refineDelaunayInBlocks
 * (tetviz/simplify/Refinement.h): starting from the corners of the domain, the
 * datum of largest error (or warping, whichever is further from its bound) is
 * inserted into CGAL's on-line Delaunay triangulation until every input point
 * is within MaximumError of the linear interpolant and, for curvilinear
 * grids, within MaximumWarping of its warped image.
 *
 * Input (port 0):
 * - vtkImageData: a regular grid (refined in (i,j,k) space; no warping);
 * - vtkStructuredGrid or vtkRectilinearGrid: a curvilinear grid, refined in
 *   (i,j,k) space and lifted to physical space (warping measured);
 * - any other vtkPointSet (vtkPolyData, vtkUnstructuredGrid...): scattered
 *   points, refined in physical space inside their convex hull.
 * The scalar is the first component of the point array chosen by
 * SetInputArrayToProcess (default: the active point scalars).
 *
 * Output: a vtkUnstructuredGrid of VTK_TETRA cells, positively oriented, on
 * the input points that became vertices (double precision), every input point
 * array carried (gathered), plus "tvInputPointId" (the input point id). Field
 * data: tvMaxError and tvMaxWarping (achieved, as fractions of the scalar
 * range and of the bounding-box diagonal), tvMaxErrorPercent and
 * tvMaxWarpingPercent, tvNumberOfVertices, tvNumberOfTetrahedra,
 * tvNumberOfInputPoints, tvSeconds.
 *
 * Bad input (no scalars, NaN or infinite values, negative bounds, blocks of
 * scattered points, fewer than 4 independent points) gives one vtkErrorMacro
 * and an empty output.
 *
 * An empty input (no points, no cells: a rank without data in a distributed
 * pipeline) gives an empty output without an error.
 */
#ifndef tvTetraRefine_h
#define tvTetraRefine_h

#include "tvFiltersSimplifyModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

class TVFILTERSSIMPLIFY_EXPORT tvTetraRefine : public vtkUnstructuredGridAlgorithm
{
public:
  static tvTetraRefine* New();
  vtkTypeMacro(tvTetraRefine, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// epsilon: largest field error, percent of the scalar range. Default 1.
  vtkSetMacro(MaximumError, double);
  vtkGetMacro(MaximumError, double);
  ///@}

  ///@{
  /// delta: largest warping (curvilinear grids), percent of the bounding-box
  /// diagonal. Default 1.
  vtkSetMacro(MaximumWarping, double);
  vtkGetMacro(MaximumWarping, double);
  ///@}

  ///@{
  /// Blocks per axis (thesis 5.3.1), refined in parallel and joined
  /// conformingly; grids only. Default 1 1 1 (the whole grid at once).
  vtkSetVector3Macro(Blocks, int);
  vtkGetVector3Macro(Blocks, int);
  ///@}

  ///@{
  /// Worker threads of the block decomposition (0: TBB's default).
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// Figures of the last execution (fractions).
  /**
   * Leave out the tetrahedra of zero volume in physical space (default on),
   * which a grid with coincident points gives (its own tets there are flat
   * too). The count is GetNumberOfFlatTetrahedraRemoved() and field data
   * tvNumberOfFlatTetrahedraRemoved.
   */
  vtkSetMacro(RemoveFlatTetrahedra, bool);
  vtkGetMacro(RemoveFlatTetrahedra, bool);
  vtkBooleanMacro(RemoveFlatTetrahedra, bool);
  vtkIdType GetNumberOfFlatTetrahedraRemoved() const { return this->NumberOfFlatTetrahedraRemoved; }

  double GetAchievedError() const { return this->AchievedError; }
  double GetAchievedWarping() const { return this->AchievedWarping; }
  vtkIdType GetNumberOfVertices() const { return this->NumberOfVertices; }
  vtkIdType GetNumberOfTetrahedra() const { return this->NumberOfTetrahedra; }
  double GetSeconds() const { return this->Seconds; }
  ///@}

protected:
  tvTetraRefine();
  ~tvTetraRefine() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  double MaximumError = 1.0;
  double MaximumWarping = 1.0;
  int Blocks[3] = { 1, 1, 1 };
  int NumberOfThreads = 0;
  double AchievedError = 0.0;
  double AchievedWarping = 0.0;
  vtkIdType NumberOfVertices = 0;
  vtkIdType NumberOfFlatTetrahedraRemoved = 0;
  bool RemoveFlatTetrahedra = true;
  vtkIdType NumberOfTetrahedra = 0;
  double Seconds = 0.0;

private:
  tvTetraRefine(const tvTetraRefine&) = delete;
  void operator=(const tvTetraRefine&) = delete;
};

#endif
