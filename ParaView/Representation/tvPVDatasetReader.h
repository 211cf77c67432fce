/**
 * @class   tvPVDatasetReader
 * @brief   tvDatasetReader with the piece semantics of a parallel ParaView run
 *
 * The reader proxy TetVizReader. In pvbatch under MPI a structured dataset
 * (PLOT3D curvilinear grid, .vti, .slc, raw volume: vtkStructuredGrid,
 * vtkImageData, vtkRectilinearGrid) is cut into pieces by extent: piece p of
 * N is the sub-extent vtkExtentTranslator gives (block mode, no ghost
 * levels), neighbouring pieces sharing their boundary point layer, so each
 * hexahedron is in exactly one piece, and tvTetrahedralize (which takes the
 * grid index and the 5-tet parity from the whole extent) gives each rank its
 * share of the serial tets. Each rank reads the file and keeps its
 * sub-extent (the datasets are small next to the tets made from them).
 * With DistributeStructured off, and for unstructured data, the whole
 * dataset is piece 0 (the other ranks' outputs are empty): for the filters
 * whose result depends on all of the data (simplification, multiresolution:
 * a global error bound). RedistributeDataSet then gives every rank a piece
 * of the cells when wanted.
 * The file is read as by a single process (VTK's PLOT3D reader would read
 * collectively through the global MPI controller). Serially it is
 * tvDatasetReader. Making one caps the process's TBB threads under MPI
 * (tvPVThreads.h).
 */
#ifndef tvPVDatasetReader_h
#define tvPVDatasetReader_h

#include "tvDatasetReader.h"
#include "tvPVRepresentationModule.h" // For export macro

class TVPVREPRESENTATION_EXPORT tvPVDatasetReader : public tvDatasetReader
{
public:
  static tvPVDatasetReader* New();
  vtkTypeMacro(tvPVDatasetReader, tvDatasetReader);

  ///@{
  /// Structured data: each piece its sub-extent (default on); off: the whole
  /// dataset on piece 0.
  vtkSetMacro(DistributeStructured, bool);
  vtkGetMacro(DistributeStructured, bool);
  vtkBooleanMacro(DistributeStructured, bool);
  ///@}

protected:
  tvPVDatasetReader();
  ~tvPVDatasetReader() override = default;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool DistributeStructured = true;

private:
  tvPVDatasetReader(const tvPVDatasetReader&) = delete;
  void operator=(const tvPVDatasetReader&) = delete;
};

#endif
