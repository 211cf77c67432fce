/**
 * @class   tvMeshQuality
 * @brief   Validates a tetrahedral complex and, on request, repairs it.
 *
 * The VTK face of tetviz::validate and tetviz::repair (Kernel/Validation.h).
 * Input: a vtkUnstructuredGrid. Output: the same grid (shallow copy) with
 *  - cell array "tvCellFlags" (uint8 bit mask): 1 not a tetrahedron,
 *    2 repeated vertex id, 4 zero volume (exact orientation predicate),
 *    8 inverted, 16 point id out of range;
 *  - cell array "tvVolume" (signed volume, double; 0 for non-tetrahedra);
 *  - point array "tvPointFlags" (uint8): 1 position duplicates an earlier
 *    point, 2 used by no cell, 4 scalar NaN or infinite;
 *  - field data arrays with the count of every finding (tvNumberOf...).
 * The counts are also available from the accessors after Update().
 *
 * With RepairOn(), the output is the repaired complex instead: inverted
 * tetrahedra reoriented, tetrahedra with a repeated vertex dropped, and
 * zero-volume ones dropped when DropZeroVolume is on. Cell data follow their
 * cells; a warning says what changed (never silently). Repair needs an
 * all-tetrahedra input (run tvTetrahedralize first) and reports an error
 * otherwise.
 *
 * Thesis section 1.3: the algorithms assume a simplicial complex; this filter
 * says where an input is not one.
 */
#ifndef tvMeshQuality_h
#define tvMeshQuality_h

#include "tvFiltersMeshModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

#include <string>

class TVFILTERSMESH_EXPORT tvMeshQuality : public vtkUnstructuredGridAlgorithm
{
public:
  static tvMeshQuality* New();
  vtkTypeMacro(tvMeshQuality, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Output the repaired mesh instead of the annotated input. Default off.
  vtkSetMacro(Repair, bool);
  vtkGetMacro(Repair, bool);
  vtkBooleanMacro(Repair, bool);
  ///@}

  ///@{
  /// With Repair: also drop zero-volume tetrahedra. Default off.
  vtkSetMacro(DropZeroVolume, bool);
  vtkGetMacro(DropZeroVolume, bool);
  vtkBooleanMacro(DropZeroVolume, bool);
  ///@}

  ///@{
  /// Findings of the last execution.
  vtkIdType GetNumberOfPoints() const { return this->Counts[0]; }
  vtkIdType GetNumberOfTets() const { return this->Counts[1]; }
  vtkIdType GetNumberOfNonTetCells() const { return this->Counts[2]; }
  vtkIdType GetNumberOfRepeatedVertexTets() const { return this->Counts[3]; }
  vtkIdType GetNumberOfZeroVolumeTets() const { return this->Counts[4]; }
  vtkIdType GetNumberOfInvertedTets() const { return this->Counts[5]; }
  vtkIdType GetNumberOfBadIndexTets() const { return this->Counts[6]; }
  vtkIdType GetNumberOfDuplicatePoints() const { return this->Counts[7]; }
  vtkIdType GetNumberOfNonManifoldFaces() const { return this->Counts[8]; }
  vtkIdType GetNumberOfUnusedPoints() const { return this->Counts[9]; }
  vtkIdType GetNumberOfNonFiniteScalars() const { return this->Counts[10]; }
  vtkIdType GetNumberOfBoundaryFaces() const { return this->Counts[11]; }
  vtkIdType GetNumberOfInternalFaces() const { return this->Counts[12]; }
  double GetTotalVolume() const { return this->TotalVolume; }
  /// True when nothing at all was found.
  bool GetClean() const { return this->Clean; }
  /// Multi-line text summary.
  const char* GetSummary() const { return this->Summary.c_str(); }
  ///@}

protected:
  tvMeshQuality();
  ~tvMeshQuality() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool Repair = false;
  bool DropZeroVolume = false;
  vtkIdType Counts[13] = {};
  double TotalVolume = 0.0;
  bool Clean = false;
  std::string Summary;

private:
  tvMeshQuality(const tvMeshQuality&) = delete;
  void operator=(const tvMeshQuality&) = delete;
};

#endif
