/**
 * @class   tvMultiresModelReader
 * @brief   Reads a progressive multiresolution model stream (thesis 6.2).
 *
 * Reads a file of tvMultiresModelWriter (docs/MULTIRES_STREAM.md) and outputs
 * the model in tvMultiresBuild's layout (VTK_TETRA cells with tvBorn, tvDies,
 * tvCreatedBy, tvDestroyedBy; field data tvMultiresMethod, tvStepAccuracy,
 * ...), so tvMultiresExtract extracts uniform and focus levels from it.
 * Points: the streamed vertices, with the scalar array and tvInputPoint (the
 * point id in the dataset the model was built from).
 *
 * A file cut short (a download in progress, a truncated copy) loads its
 * valid prefix: the coarsest mesh and the fragments that are whole, a
 * coarser model (GetComplete() false; field data tvStreamComplete 0). A file
 * whose header or coarsest mesh is missing or damaged, or with a whole record
 * that is damaged (checksum, ids out of range), is an error naming the byte
 * offset, and the output is empty. Both layouts are read (GetVersion: 1, 2
 * plain, 3 compact); a compact file cut inside a chunk loads the model up to
 * its last whole chunk; a chunk that does not decode (a part that does not
 * decompress, a wrong count) is an error like a damaged record.
 */
#ifndef tvMultiresModelReader_h
#define tvMultiresModelReader_h

#include "tvFiltersMultiresModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

#include <string>

class TVFILTERSMULTIRES_EXPORT tvMultiresModelReader : public vtkUnstructuredGridAlgorithm
{
public:
  static tvMultiresModelReader* New();
  vtkTypeMacro(tvMultiresModelReader, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);

  ///@{
  /// Of the last read: whether the end marker was read, the fragments read
  /// and announced, the bytes of the valid prefix.
  bool GetComplete() const { return this->Complete; }
  vtkIdType GetNumberOfFragmentsRead() const { return this->NumberOfFragmentsRead; }
  vtkIdType GetNumberOfFragmentsInFile() const { return this->NumberOfFragmentsInFile; }
  vtkIdType GetBytesRead() const { return this->BytesRead; }
  /// The layout version of the header (0 before a successful read).
  int GetVersion() const { return this->Version; }
  ///@}

protected:
  tvMultiresModelReader();
  ~tvMultiresModelReader() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FileName;
  bool Complete = false;
  vtkIdType NumberOfFragmentsRead = 0;
  vtkIdType NumberOfFragmentsInFile = 0;
  vtkIdType BytesRead = 0;
  int Version = 0;

private:
  tvMultiresModelReader(const tvMultiresModelReader&) = delete;
  void operator=(const tvMultiresModelReader&) = delete;
};

#endif
