// Private to TetViz::IO (not wrapped, not installed): the pieces shared by
// tvDatasetReader and its per-format readers.
//
// tvDatasetReader.cxx  the class itself: format from the extension, the read
//                      dispatch, the pipeline passes, and the helpers below
// tvReadPLOT3D.cxx     PLOT3D grid + solution (vtkMultiBlockPLOT3DReader)
// tvReadVTK.cxx        legacy VTK (vtkDataReader subclasses) and VTK XML
// tvReadSLC.cxx        SLC (vtkSLCReader)
// tvReadRaw.cxx        raw volumes (vtkImageReader2)
//
// Each reader reads self->FileName (checked to be a regular file by Read)
// with self's options and either returns the dataset or throws ReadFailure,
// whose message becomes the reader's error; warnings are forwarded to self.
#ifndef tvDatasetReaderInternal_h
#define tvDatasetReaderInternal_h

#include "tvDatasetReader.h"

#include "vtkCommand.h"
#include "vtkDataSet.h"
#include "vtkSmartPointer.h"
#include "vtkTimeStamp.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

class vtkAlgorithm;

namespace tvDatasetReaderDetail
{
/// A read failure; the message becomes the reader's error.
struct ReadFailure : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// ASCII lower case.
std::string lower(std::string s);
/// Lower-case extension of a file name with its dot ("" for none or null).
std::string extensionOf(const char* fileName);
/// Whether f names a regular file (no exception).
bool isRegularFile(const std::string& f);
/// Size of f in bytes (0 when it cannot be read).
std::uintmax_t fileSize(const std::string& f);

/// Resource limits (tvReadLimits.cxx, issue 16). checkMemory throws
/// ReadFailure ("<file> is too large: <what> need ...") when `bytes` exceed
/// tetviz::memoryBudget(). The other two check the sizes a legacy / XML
/// header declares against the file's length (uncompressed data) and their
/// memory against the budget, before VTK allocates for them.
void checkMemory(const std::string& file, double bytes, const std::string& what);
void checkLegacyDeclaredSizes(const std::string& file, const std::string& bytes, bool binary);
void checkXMLDeclaredSizes(const std::string& file, const std::string& bytes);
/// XML cell sections (tvReadXMLCells.cxx): offsets one per cell, never
/// decreasing, the last within the connectivity, before VTK sizes from it.
void checkXMLCellArrays(const std::string& file, const std::string& bytes);

/// Collects the error and warning events of a VTK object (and of its
/// executive), which stops VTK from printing them.
class MessageCatcher : public vtkCommand
{
public:
  static MessageCatcher* New() { return new MessageCatcher; }
  void Execute(vtkObject* caller, unsigned long event, void* callData) override;
  void Watch(vtkAlgorithm* alg);
  /// Throws ReadFailure with every error message when there was any.
  void ThrowIfErrors(const std::string& what) const;
  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
  bool Failed = false; // the executive reported a failed request
};
} // namespace tvDatasetReaderDetail

//------------------------------------------------------------------------------
struct tvDatasetReader::Internals
{
  using MessageCatcher = tvDatasetReaderDetail::MessageCatcher;

  vtkSmartPointer<vtkDataSet> Data; // result of the last read (null: failed)
  std::string Error;                // message of the last failed read
  bool Valid = false;               // a read was attempted since the last RequestData
  vtkTimeStamp ReadTime;

  /// Checks FileName, dispatches on the format, checks the result and
  /// applies ScalarArrayName (tvDatasetReader.cxx).
  vtkSmartPointer<vtkDataSet> Read(tvDatasetReader* self);
  vtkSmartPointer<vtkDataSet> ReadPLOT3D(tvDatasetReader* self); // tvReadPLOT3D.cxx
  vtkSmartPointer<vtkDataSet> ReadLegacy(tvDatasetReader* self); // tvReadVTK.cxx
  vtkSmartPointer<vtkDataSet> ReadXML(tvDatasetReader* self);    // tvReadVTK.cxx
  vtkSmartPointer<vtkDataSet> ReadSLC(tvDatasetReader* self);    // tvReadSLC.cxx
  vtkSmartPointer<vtkDataSet> ReadRaw(tvDatasetReader* self);    // tvReadRaw.cxx
  /// Repeats the caught warnings as warnings of self.
  static void ForwardWarnings(tvDatasetReader* self, const MessageCatcher& catcher);
};

#endif
