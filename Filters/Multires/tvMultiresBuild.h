/**
 * @class   tvMultiresBuild
 * @brief   The historical multiresolution model of a dataset (thesis 6.2).
 *
 * Simplifies the input with a recorded history, by Delaunay refinement
 * (coarse to fine, any dataset: image data, structured grids, point sets; as
 * tvTetraRefine) or by edge-collapse decimation (fine to coarse, an all-tet
 * vtkUnstructuredGrid; as tvTetraDecimate), and outputs every tetrahedron
 * that ever existed with its life interval of accuracy: the tet belongs to
 * the level of detail at accuracy mu iff tvBorn <= mu < tvDies. The accuracy
 * mu bounds both the field error (fraction of the scalar range) and the
 * domain warping (fraction of the bounding-box diagonal). tvMultiresExtract
 * extracts levels of detail from it; written as .vtu, any VTK tool reads it.
 *
 * Output (vtkUnstructuredGrid):
 * - points: every input point, with every input point array;
 * - cells: VTK_TETRA, every tet of the history (positively oriented);
 * - cell data: tvBorn, tvDies (double, fractions; tvDies = VTK_DOUBLE_MAX:
 *   never destroyed), tvCreatedBy, tvDestroyedBy (vtkIdType: the step that
 *   created / destroyed the tet, -1: initial mesh / never);
 * - field data: tvMultiresMethod ("refine" or "decimate"), tvScalarArray (the
 *   scalar array's name), tvScalarRange (min, max of the scalars), tvRange
 *   (their difference, what the fractions refer to), tvDiagonal,
 *   tvFinestError, tvCoarsestError (fractions), tvNumberOfSteps,
 *   tvNumberOfInputPoints, tvSeconds, tvStepAccuracy (numberOfSteps + 1
 *   values: the measured accuracy before the first step, 0 for a decimation,
 *   then after each step; what the variable-resolution extraction of
 *   tvMultiresExtract bounds each tet's error by).
 * Refinement of a grid with coincident points (Blunt Fin) gives tets of zero
 * physical volume; they are left out of the model (with a warning), as
 * tvTetraRefine does.
 *
 * An empty input (no points, no cells: a rank without data in a distributed
 * pipeline) gives an empty output without an error.
 */
#ifndef tvMultiresBuild_h
#define tvMultiresBuild_h

#include "tvFiltersMultiresModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

class TVFILTERSMULTIRES_EXPORT tvMultiresBuild : public vtkUnstructuredGridAlgorithm
{
public:
  static tvMultiresBuild* New();
  vtkTypeMacro(tvMultiresBuild, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Methods
  {
    REFINE = 0,
    DECIMATE = 1
  };

  ///@{
  /// REFINE (default) or DECIMATE.
  vtkSetClampMacro(Method, int, REFINE, DECIMATE);
  vtkGetMacro(Method, int);
  void SetMethodToRefine() { this->SetMethod(REFINE); }
  void SetMethodToDecimate() { this->SetMethod(DECIMATE); }
  ///@}

  ///@{
  /// Where the history stops, percent: refinement, the finest accuracy it
  /// goes down to; decimation, the coarsest it goes up to. Negative (the
  /// default): 0 for refinement (the full resolution), 4 for decimation.
  vtkSetMacro(LimitError, double);
  vtkGetMacro(LimitError, double);
  ///@}

  ///@{
  /// Compact model: the life intervals (tvBorn, tvDies) left out, tvCreatedBy
  /// and tvDestroyedBy as 32-bit ints; tvMultiresExtract recomputes the
  /// intervals from them and tvStepAccuracy (the same values, exactly).
  /// Default off.
  vtkSetMacro(CompactModel, vtkTypeBool);
  vtkGetMacro(CompactModel, vtkTypeBool);
  vtkBooleanMacro(CompactModel, vtkTypeBool);
  ///@}

  ///@{
  /// Figures of the last execution.
  vtkIdType GetNumberOfModelTetrahedra() const { return this->NumberOfModelTetrahedra; }
  vtkIdType GetNumberOfSteps() const { return this->NumberOfSteps; }
  double GetSeconds() const { return this->Seconds; }
  ///@}

protected:
  tvMultiresBuild();
  ~tvMultiresBuild() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  int Method = REFINE;
  double LimitError = -1.0;
  vtkTypeBool CompactModel = 0;
  vtkIdType NumberOfModelTetrahedra = 0;
  vtkIdType NumberOfSteps = 0;
  double Seconds = 0.0;

private:
  tvMultiresBuild(const tvMultiresBuild&) = delete;
  void operator=(const tvMultiresBuild&) = delete;
};

#endif
