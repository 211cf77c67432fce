/**
 * @class   tvMultiresModelWriter
 * @brief   Writes a multiresolution model as a progressive stream (thesis 6.2).
 *
 * Input: a model of tvMultiresBuild (or of tvMultiresModelReader). Output: a
 * vertex stream ordered coarse to fine (docs/MULTIRES_STREAM.md): the
 * coarsest mesh, then each fragment of the model's DAG with the vertices it
 * brings, the tets it removes and those it creates, and the accuracy after
 * it; any prefix of the file is a coarser model (tvMultiresModelReader reads
 * it). The file is written to a temporary name and renamed, so a failed
 * write leaves no partial file. Point data written: the coordinates, the
 * model's scalar array (tvScalarArray) and the input point id.
 */
#ifndef tvMultiresModelWriter_h
#define tvMultiresModelWriter_h

#include "tvFiltersMultiresModule.h"
#include <vtkWriter.h>

class TVFILTERSMULTIRES_EXPORT tvMultiresModelWriter : public vtkWriter
{
public:
  static tvMultiresModelWriter* New();
  vtkTypeMacro(tvMultiresModelWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);

  /// Bytes and fragments of the last write.
  vtkIdType GetBytesWritten() const { return this->BytesWritten; }
  vtkIdType GetNumberOfFragments() const { return this->NumberOfFragments; }

protected:
  tvMultiresModelWriter() = default;
  ~tvMultiresModelWriter() override = default;
  void WriteData() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  std::string FileName;
  vtkIdType BytesWritten = 0;
  vtkIdType NumberOfFragments = 0;

private:
  tvMultiresModelWriter(const tvMultiresModelWriter&) = delete;
  void operator=(const tvMultiresModelWriter&) = delete;
};

#endif
