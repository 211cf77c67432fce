/**
 * @class   tvTetraDecimate
 * @brief   Edge-collapse decimation of a tetrahedral mesh with a guaranteed
 *          accuracy (thesis 5.4).
 *
 * Removes vertices by edge collapses while every original datum stays within
 * MaximumError (percent of the scalar range) of the simplified field and the
 * boundary within MaximumWarping (percent of the bounding-box diagonal) of the
 * original one (thesis 5.2). The error is measured, not estimated: the data of
 * every collapsed region are relocated into the new tetrahedra by exact
 * orientation tests (data that fall outside are projected on the new
 * boundary). Works on any tetrahedral mesh, non-convex ones included.
 *
 * Input: a vtkUnstructuredGrid made only of VTK_TETRA cells (other cells give
 * an error: tetrahedralize first, tvTetrahedralize), consistently oriented;
 * the scalar field is the point array chosen by SetInputArrayToProcess
 * (default: active scalars). With MergeCoincidentPoints (default on),
 * exactly coincident points (e.g. the collapsed grid lines of a curvilinear
 * grid such as Blunt Fin) are merged first and the tets that then have a
 * repeated vertex are dropped, with a warning; the merged points are still
 * data, each located and measured. Zero-volume tets with four distinct
 * positions are an error (tvMeshQuality can drop them).
 *
 * Output: the simplified mesh, VTK_TETRA cells (positive) over a subset of the
 * input points; every input point array carried on the kept points, plus
 * "tvSourcePoint" (input point id). Field data: tvMaxError and tvMaxWarping
 * (fractions of the range / diagonal, as measured), tvMaxErrorPercent,
 * tvMaxWarpingPercent, tvNumberOfVertices, tvNumberOfTetrahedra,
 * tvScalarRange, tvDiagonal, tvMergedPoints, tvDroppedTetrahedra.
 *
 * An empty input (no points, no cells: a rank without data in a distributed
 * pipeline) gives an empty output without an error.
 */
#ifndef tvTetraDecimate_h
#define tvTetraDecimate_h

#include "tvFiltersSimplifyModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

class TVFILTERSSIMPLIFY_EXPORT tvTetraDecimate : public vtkUnstructuredGridAlgorithm
{
public:
  static tvTetraDecimate* New();
  vtkTypeMacro(tvTetraDecimate, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// epsilon: largest field error, percent of the scalar range (>= 0). Default 1.
  vtkSetMacro(MaximumError, double);
  vtkGetMacro(MaximumError, double);
  ///@}

  ///@{
  /// delta: largest boundary warping, percent of the bounding-box diagonal
  /// (>= 0). Default 1.
  vtkSetMacro(MaximumWarping, double);
  vtkGetMacro(MaximumWarping, double);
  ///@}

  ///@{
  /// Component of the scalar array (-1: magnitude). Default 0.
  vtkSetMacro(Component, int);
  vtkGetMacro(Component, int);
  ///@}

  ///@{
  /// Merge exactly coincident points first and drop the tets that then have
  /// a repeated vertex (counts in field data, a warning when any). Default on.
  vtkSetMacro(MergeCoincidentPoints, bool);
  vtkGetMacro(MergeCoincidentPoints, bool);
  vtkBooleanMacro(MergeCoincidentPoints, bool);
  ///@}

  ///@{
  /// Figures of the last execution: the measured accuracy (fractions) and
  /// the output size.
  double GetAchievedError() const { return this->AchievedError; }
  double GetAchievedWarping() const { return this->AchievedWarping; }
  vtkIdType GetNumberOfOutputVertices() const { return this->NumberOfOutputVertices; }
  vtkIdType GetNumberOfOutputTetrahedra() const { return this->NumberOfOutputTetrahedra; }
  vtkIdType GetNumberOfMergedPoints() const { return this->NumberOfMergedPoints; }
  vtkIdType GetNumberOfDroppedTetrahedra() const { return this->NumberOfDroppedTetrahedra; }
  ///@}

protected:
  tvTetraDecimate();
  ~tvTetraDecimate() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  double MaximumError = 1.0;
  double MaximumWarping = 1.0;
  int Component = 0;
  bool MergeCoincidentPoints = true;
  vtkIdType NumberOfMergedPoints = 0;
  vtkIdType NumberOfDroppedTetrahedra = 0;
  double AchievedError = 0.0;
  double AchievedWarping = 0.0;
  vtkIdType NumberOfOutputVertices = 0;
  vtkIdType NumberOfOutputTetrahedra = 0;

private:
  tvTetraDecimate(const tvTetraDecimate&) = delete;
  void operator=(const tvTetraDecimate&) = delete;
};

#endif
