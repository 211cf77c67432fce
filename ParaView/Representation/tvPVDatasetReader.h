/**
 * @class   tvPVDatasetReader
 * @brief   tvDatasetReader with the piece semantics of a parallel ParaView run
 *
 * The reader proxy TetVizReader. In pvbatch under MPI the whole dataset is
 * piece 0 (rank 0 reads the file; the other ranks' outputs are empty, and no
 * extent-based streaming is offered, so a structured grid is never cut by
 * the executive); RedistributeDataSet then gives every rank a piece of the
 * cells (each cell to exactly one rank) for the filters downstream.
 * The file is read as by a single process (VTK's PLOT3D reader would read
 * collectively through the global MPI controller). Serially it is
 * tvDatasetReader.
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

protected:
  tvPVDatasetReader() = default;
  ~tvPVDatasetReader() override = default;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  tvPVDatasetReader(const tvPVDatasetReader&) = delete;
  void operator=(const tvPVDatasetReader&) = delete;
};

#endif
