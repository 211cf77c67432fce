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
 *
 * Compact (on by default): the compact layout (header version 3): the
 * records grouped in chunks, each chunk's parts densely encoded and
 * LZMA-compressed; a prefix is the model up to its last whole chunk. Off:
 * the plain layout (version 2), one raw record per fragment. The reader
 * takes both.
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

  /// The compact layout (default) or the plain one.
  vtkSetMacro(Compact, bool);
  vtkGetMacro(Compact, bool);
  vtkBooleanMacro(Compact, bool);

  /// Compact layout: the largest chunk's uncompressed bytes (default 1 MiB;
  /// chunks grow from 4 KiB to it).
  vtkSetClampMacro(ChunkBytes, vtkIdType, 4096, VTK_INT_MAX);
  vtkGetMacro(ChunkBytes, vtkIdType);

  /// Bytes and fragments of the last write.
  vtkIdType GetBytesWritten() const { return this->BytesWritten; }
  vtkIdType GetNumberOfFragments() const { return this->NumberOfFragments; }
  /// Of the last write: chunk records (plain layout: one per record) and the
  /// created tets the compact layout stored as 4 vertex indices.
  vtkIdType GetNumberOfChunks() const { return this->NumberOfChunks; }
  vtkIdType GetNumberOfExplicitTets() const { return this->NumberOfExplicitTets; }

protected:
  tvMultiresModelWriter() = default;
  ~tvMultiresModelWriter() override = default;
  void WriteData() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  std::string FileName;
  vtkIdType BytesWritten = 0;
  vtkIdType NumberOfFragments = 0;
  vtkIdType NumberOfChunks = 0;
  vtkIdType NumberOfExplicitTets = 0;
  bool Compact = true;
  vtkIdType ChunkBytes = 1 << 20;

private:
  tvMultiresModelWriter(const tvMultiresModelWriter&) = delete;
  void operator=(const tvMultiresModelWriter&) = delete;
};

#endif
