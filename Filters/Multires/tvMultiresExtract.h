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
 * Field data of the output: tvError (the accuracy of the level, fraction),
 * tvErrorPercent, tvNumberOfVertices, tvNumberOfTetrahedra.
 *
 * An empty input (no points, no cells: a rank without data in a distributed
 * pipeline) gives an empty output without an error.
 */
#ifndef tvMultiresExtract_h
#define tvMultiresExtract_h

#include "tvFiltersMultiresModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

#include <memory>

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
  /// tets (and not finer than Error). Default 0: no budget.
  vtkSetMacro(MaximumNumberOfTets, vtkIdType);
  vtkGetMacro(MaximumNumberOfTets, vtkIdType);
  ///@}

  ///@{
  /// Figures of the last execution: the accuracy used (fraction), the output
  /// size, the seconds of the query + copy, and how many times the search
  /// structure was built so far.
  double GetLevelError() const { return this->LevelError; }
  vtkIdType GetNumberOfOutputTetrahedra() const { return this->NumberOfOutputTetrahedra; }
  vtkIdType GetNumberOfOutputVertices() const { return this->NumberOfOutputVertices; }
  double GetExtractSeconds() const { return this->ExtractSeconds; }
  int GetNumberOfSearchStructureBuilds() const { return this->NumberOfSearchStructureBuilds; }
  ///@}

protected:
  tvMultiresExtract();
  ~tvMultiresExtract() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  double Error = 1.0;
  vtkIdType MaximumNumberOfTets = 0;
  double LevelError = 0.0;
  vtkIdType NumberOfOutputTetrahedra = 0;
  vtkIdType NumberOfOutputVertices = 0;
  double ExtractSeconds = 0.0;
  int NumberOfSearchStructureBuilds = 0;

private:
  tvMultiresExtract(const tvMultiresExtract&) = delete;
  void operator=(const tvMultiresExtract&) = delete;
  struct Cache;
  std::unique_ptr<Cache> State;
};

#endif
