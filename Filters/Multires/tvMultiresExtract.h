/**
 * @class   tvMultiresExtract
 * @brief   A level of detail of a historical multiresolution model (thesis 6.2).
 *
 * Input: a model made by tvMultiresBuild (or read from its .vtu): VTK_TETRA
 * cells with the cell arrays tvBorn and tvDies. Output: the tets alive at
 * accuracy mu (tvBorn <= mu < tvDies), over the points they use only, with
 * every point array of the model gathered on them; a conforming tetrahedral
 * mesh whose field error and warping are within mu (the simplification run
 * to mu, exactly).
 *
 * The search structure (the kernel's interval tree over the life intervals,
 * tetviz::LevelOfDetail) is kept between executions and rebuilt only when the
 * input changes, so a new SetError costs only the O(log h + k) query and the
 * copy of the k output tets.
 *
 * The output's point array tvModelPoint is the model point (= input point of
 * the build) of each output point.
 *
 * Variable resolution (thesis 6.3): with a focus sphere (SetFocusCenter,
 * SetFocusRadius, SetFocusError) the output is the selective refinement of
 * the model's fragment DAG (tetviz::SelectiveRefinement): from the coarsest
 * mesh, every tet whose error bound exceeds its threshold has the fragment
 * that refines it applied, with the fragments that one depends on, so the
 * mesh is always conforming. Threshold of a tet: FocusError inside the
 * sphere, Error outside it, the smaller one for a tet crossing the sphere's
 * surface; so every datum inside the sphere is within FocusError and every
 * other within Error (a tet's error bound: the smallest measured accuracy
 * of the history's meshes that contain it, from the model's tvStepAccuracy).
 * The DAG is built on the first focus request and kept, as the interval
 * tree is. A focus extraction needs the model's tvCreatedBy, tvDestroyedBy
 * and tvStepAccuracy arrays (tvMultiresBuild writes them).
 *
 * Range-based acceptance (thesis 6.5): with a transfer function
 * (SetTransferFunction: a vtkPiecewiseFunction, the volume property's scalar
 * opacity; and/or SetDiscontinuousTransferFunction) the accuracy is
 * TransferFunctionError where the function shows the field, Error elsewhere:
 * the important scalars are those of opacity above
 * TransferFunctionOpacityThreshold (default 0: any non-zero opacity) and the
 * C0 discontinuities of a DTF (its jumps and surfaces); a tet gets the fine
 * accuracy when the values of the data it holds (its vertex scalars widened
 * by its error bound) meet them (tetviz::FieldRangeThreshold). So every
 * datum of a visible value is within TransferFunctionError, every other
 * within Error, and the mesh is conforming (the same selective refinement as
 * the focus). The function is over the model's scalars (tvScalarArray). With
 * a focus too, each tet has the smaller of the two thresholds. A DTF without
 * a base of its own uses the piecewise function as its base (then both are
 * needed).
 *
 * The data (optional second input, SetDataConnection / SetDataInputData):
 * the dataset the model is applied to. It must be the one the model was
 * built from (same point count, the model's scalar array, and the same points
 * and scalars as the model's tvDataFingerprint, when it has one), else the
 * execution fails with one error saying what differs. With it, the output's
 * point arrays are the data's (gathered through tvModelPoint, or
 * tvInputPoint for a streamed model), and MeasureAccuracy measures the
 * output against every datum (tetviz::measureAccuracy; field data
 * tvMeasuredError, tvMeasuredWarping).
 *
 * Face adjacency (thesis 6.4): with ComputeFaceAdjacency on, the output has
 * the cell array tvNeighbors (4 components, vtkIdType): across face f of
 * cell c (the face opposite its point f), the output cell sharing it, or -1
 * on the boundary. It is read off the model's face rings
 * (tetviz::ModelFaces, the HySC's Up/Down/Other links: built once per model
 * and kept), not rebuilt from the output's faces.
 *
 * Field data of the output: tvError (the accuracy of the level, fraction;
 * outside the focus for a focus extraction), tvErrorPercent, tvFocusError
 * (focus extractions), tvTransferFunctionError (range acceptance), tvNumberOfVertices, tvNumberOfTetrahedra.
 *
 * An empty input (no points, no cells: a rank without data in a distributed
 * pipeline) gives an empty output without an error.
 */
#ifndef tvMultiresExtract_h
#define tvMultiresExtract_h

#include "tvFiltersMultiresModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

#include <memory>

class tvDiscontinuousTransferFunction;
class vtkPiecewiseFunction;

class TVFILTERSMULTIRES_EXPORT tvMultiresExtract : public vtkUnstructuredGridAlgorithm
{
public:
  static tvMultiresExtract* New();
  vtkTypeMacro(tvMultiresExtract, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Accuracy of the uniform level of detail, percent (of the scalar range
  /// for the field error, of the bounding-box diagonal for the warping), in
  /// [0, 100]. Default 1.
  vtkSetMacro(Error, double);
  vtkGetMacro(Error, double);
  ///@}

  ///@{
  /// Tet budget: when > 0, the level is the finest one within that many
  /// tets (and not finer than Error). With a focus: both accuracies are
  /// raised to at least m, the smallest of the model's step accuracies for
  /// which the selective refinement fits (a binary search; the next smaller
  /// one does not fit). Default 0: no budget.
  vtkSetMacro(MaximumNumberOfTets, vtkIdType);
  vtkGetMacro(MaximumNumberOfTets, vtkIdType);
  ///@}

  ///@{
  /// Focus sphere (variable resolution): center, radius (> 0, model
  /// coordinates) and the accuracy inside it (percent, [0, 100], default
  /// 0.1). Setting the radius turns the focus on (FocusOff: uniform levels
  /// again).
  vtkSetVector3Macro(FocusCenter, double);
  vtkGetVector3Macro(FocusCenter, double);
  virtual void SetFocusRadius(double r);
  vtkGetMacro(FocusRadius, double);
  vtkSetMacro(FocusError, double);
  vtkGetMacro(FocusError, double);
  vtkSetMacro(Focus, vtkTypeBool);
  vtkGetMacro(Focus, vtkTypeBool);
  vtkBooleanMacro(Focus, vtkTypeBool);
  ///@}

  ///@{
  /// The radius and the functions without turning their acceptance on (for
  /// user interfaces with their own On/Off: ParaView's properties).
  void SetFocusRadiusValue(double r);
  void SetTransferFunctionObject(vtkPiecewiseFunction* f);
  void SetDiscontinuousTransferFunctionObject(tvDiscontinuousTransferFunction* f);
  ///@}

  ///@{
  /// Range-based acceptance: the transfer function (opacity) and/or a DTF,
  /// the accuracy where they show the field (percent, [0, 100], default 0.1)
  /// and the opacity above which a scalar counts as shown (default 0).
  /// Setting a function turns the acceptance on (TransferFunctionAcceptanceOff:
  /// off again; with both functions null it is off).
  virtual void SetTransferFunction(vtkPiecewiseFunction* f);
  vtkGetObjectMacro(TransferFunction, vtkPiecewiseFunction);
  virtual void SetDiscontinuousTransferFunction(tvDiscontinuousTransferFunction* f);
  vtkGetObjectMacro(DiscontinuousTransferFunction, tvDiscontinuousTransferFunction);
  vtkSetMacro(TransferFunctionError, double);
  vtkGetMacro(TransferFunctionError, double);
  vtkSetMacro(TransferFunctionOpacityThreshold, double);
  vtkGetMacro(TransferFunctionOpacityThreshold, double);
  vtkSetMacro(TransferFunctionAcceptance, vtkTypeBool);
  vtkGetMacro(TransferFunctionAcceptance, vtkTypeBool);
  vtkBooleanMacro(TransferFunctionAcceptance, vtkTypeBool);
  ///@}

  ///@{
  /// The data the model is applied to (optional input port 1).
  void SetDataConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetDataInputData(vtkDataObject* data) { this->SetInputData(1, data); }
  /// Measure the output's error and warping at every datum (needs the data).
  /// Default off.
  vtkSetMacro(MeasureAccuracy, vtkTypeBool);
  vtkGetMacro(MeasureAccuracy, vtkTypeBool);
  vtkBooleanMacro(MeasureAccuracy, vtkTypeBool);
  /// The measured accuracy of the last execution (fractions; -1: not measured).
  double GetMeasuredError() const { return this->MeasuredError; }
  double GetMeasuredWarping() const { return this->MeasuredWarping; }
  ///@}

  vtkMTimeType GetMTime() override;

  ///@{
  /// Output the face adjacency (tvNeighbors). Default off.
  vtkSetMacro(ComputeFaceAdjacency, vtkTypeBool);
  vtkGetMacro(ComputeFaceAdjacency, vtkTypeBool);
  vtkBooleanMacro(ComputeFaceAdjacency, vtkTypeBool);
  ///@}

  ///@{
  /// Figures of the last execution: the accuracy used (fraction), the output
  /// size, the seconds of the query + copy, and how many times the search
  /// structure was built so far.
  double GetLevelError() const { return this->LevelError; }
  double GetFocusLevelError() const { return this->FocusLevelError; }
  double GetTransferFunctionLevelError() const { return this->TransferFunctionLevelError; }
  vtkIdType GetNumberOfAppliedFragments() const { return this->NumberOfAppliedFragments; }
  vtkIdType GetNumberOfOutputTetrahedra() const { return this->NumberOfOutputTetrahedra; }
  vtkIdType GetNumberOfOutputVertices() const { return this->NumberOfOutputVertices; }
  double GetExtractSeconds() const { return this->ExtractSeconds; }
  /// Seconds of the selective refinement (part of ExtractSeconds; 0 for a
  /// uniform level).
  double GetSelectionSeconds() const { return this->SelectionSeconds; }
  /// Seconds of the face adjacency (part of ExtractSeconds).
  double GetAdjacencySeconds() const { return this->AdjacencySeconds; }
  int GetNumberOfSearchStructureBuilds() const { return this->NumberOfSearchStructureBuilds; }
  ///@}

protected:
  tvMultiresExtract();
  ~tvMultiresExtract() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  double Error = 1.0;
  vtkIdType MaximumNumberOfTets = 0;
  double FocusCenter[3] = { 0.0, 0.0, 0.0 };
  double FocusRadius = 0.0;
  double FocusError = 0.1;
  vtkTypeBool Focus = 0;
  double LevelError = 0.0;
  double FocusLevelError = 0.0;
  double TransferFunctionLevelError = 0.0;
  vtkIdType NumberOfAppliedFragments = 0;
  vtkIdType NumberOfOutputTetrahedra = 0;
  vtkIdType NumberOfOutputVertices = 0;
  double ExtractSeconds = 0.0;
  double AdjacencySeconds = 0.0;
  double SelectionSeconds = 0.0;
  vtkTypeBool ComputeFaceAdjacency = 0;
  int NumberOfSearchStructureBuilds = 0;
  vtkPiecewiseFunction* TransferFunction = nullptr;
  tvDiscontinuousTransferFunction* DiscontinuousTransferFunction = nullptr;
  double TransferFunctionError = 0.1;
  double TransferFunctionOpacityThreshold = 0.0;
  vtkTypeBool TransferFunctionAcceptance = 0;
  vtkTypeBool MeasureAccuracy = 0;
  double MeasuredError = -1.0;
  double MeasuredWarping = -1.0;

private:
  tvMultiresExtract(const tvMultiresExtract&) = delete;
  void operator=(const tvMultiresExtract&) = delete;
  struct Cache;
  std::unique_ptr<Cache> State;
  /// member := f (registered); switchOn: turn the range acceptance on when f is set.
  template <class T>
  void SetAcceptanceFunction(T*& member, T* f, bool switchOn);
};

#endif
