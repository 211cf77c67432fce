/**
 * @class   tvDatasetReader
 * @brief   one reader for the datasets TetViz works on, chosen by extension
 *
 * Produces a vtkDataSet from
 * - PLOT3D (.bin, .xyz): FileName is the grid (xyz) file; the solution (q)
 *   file is QFileName, or when that is empty the file name with the last
 *   "xyz" of its base name replaced by "q" (bluntfinxyz.bin -> bluntfinq.bin;
 *   when that file does not exist only the grid is read, with a warning).
 *   vtkMultiBlockPLOT3DReader with AutoDetectFormatOn (byte order, IBlank,
 *   precision, multi-grid), scalar function ScalarFunctionNumber (default 100
 *   = density; 153 = velocity magnitude, 110 = pressure, 140 = stagnation
 *   energy; < 0 = none). The output is block 0, a vtkStructuredGrid (a
 *   warning says so when the file has more grids).
 * - legacy VTK (.vtk): the matching vtkDataReader subclass (all attributes).
 * - VTK XML (.vti .vtu .vtp .vts .vtr and their parallel .pvt? forms):
 *   vtkXMLGenericDataObjectReader (composite files are rejected).
 * - SLC (.slc): vtkSLCReader.
 * - raw volumes (.raw): vtkImageReader2 with RawDimensions (default 0,0,0 =
 *   infer: the file holds n^3 values), RawScalarType (default
 *   VTK_UNSIGNED_CHAR), RawNumberOfComponents, RawHeaderSize, RawBigEndian,
 *   RawSpacing, RawOrigin; FileDimensionality 3; the array is named
 *   "scalars". The file size is checked against the dimensions.
 *
 * ScalarArrayName, when set, names the point array made the active scalars.
 *
 * Every failure is an error (vtkErrorMacro, RequestData returns 0, the output
 * is empty): missing file, unknown extension, a file the underlying VTK
 * reader reports errors for (they are caught, not printed, and repeated in
 * this reader's message), a result without points, a truncated raw or legacy
 * binary file, a missing ScalarArrayName.
 *
 * The file is read when the pipeline asks for the output's type (the type of
 * the dataset is only known after reading), and the result is handed to the
 * output in RequestData.
 */
#ifndef tvDatasetReader_h
#define tvDatasetReader_h

#include "tvIOModule.h" // For export macro

#include "vtkDataSetAlgorithm.h"

#include <memory> // For std::unique_ptr
#include <string> // For std::string

class TVIO_EXPORT tvDatasetReader : public vtkDataSetAlgorithm
{
public:
  static tvDatasetReader* New();
  vtkTypeMacro(tvDatasetReader, vtkDataSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// File formats, as chosen from the file name's extension.
  enum Format
  {
    UNKNOWN_FORMAT = 0,
    PLOT3D_FORMAT,
    LEGACY_VTK_FORMAT,
    XML_VTK_FORMAT,
    SLC_FORMAT,
    RAW_FORMAT
  };

  ///@{
  /// The file to read.
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  ///@{
  /// PLOT3D solution file; empty = derived from FileName (see above).
  vtkSetFilePathMacro(QFileName);
  vtkGetFilePathMacro(QFileName);
  ///@}

  ///@{
  /// PLOT3D scalar function (default 100, density); < 0 = none.
  vtkSetMacro(ScalarFunctionNumber, int);
  vtkGetMacro(ScalarFunctionNumber, int);
  ///@}

  ///@{
  /// Point array to make the active scalars (empty = keep the reader's choice).
  vtkSetStringMacro(ScalarArrayName);
  vtkGetStringMacro(ScalarArrayName);
  ///@}

  ///@{
  /// Raw volumes: dimensions (0,0,0 = infer a cube from the file size).
  vtkSetVector3Macro(RawDimensions, int);
  vtkGetVector3Macro(RawDimensions, int);
  /// Raw volumes: VTK scalar type of the values (default VTK_UNSIGNED_CHAR).
  vtkSetMacro(RawScalarType, int);
  vtkGetMacro(RawScalarType, int);
  /// Raw volumes: components per voxel (default 1).
  vtkSetClampMacro(RawNumberOfComponents, int, 1, 4);
  vtkGetMacro(RawNumberOfComponents, int);
  /// Raw volumes: bytes to skip at the start of the file (default 0).
  vtkSetClampMacro(RawHeaderSize, int, 0, VTK_INT_MAX);
  vtkGetMacro(RawHeaderSize, int);
  /// Raw volumes: multi-byte values are big-endian (default off: little).
  vtkSetMacro(RawBigEndian, bool);
  vtkGetMacro(RawBigEndian, bool);
  vtkBooleanMacro(RawBigEndian, bool);
  /// Raw volumes: spacing (default 1,1,1) and origin (default 0,0,0).
  vtkSetVector3Macro(RawSpacing, double);
  vtkGetVector3Macro(RawSpacing, double);
  vtkSetVector3Macro(RawOrigin, double);
  vtkGetVector3Macro(RawOrigin, double);
  ///@}

  /// Format of FileName (by extension).
  int GetFormat() { return GetFormatFromFileName(this->FileName); }
  /// Format a file name's extension stands for (case-insensitive).
  static int GetFormatFromFileName(const char* fileName);
  /// "PLOT3D", "legacy VTK", "VTK XML", "SLC", "raw", "unknown".
  static const char* GetFormatName(int format);
  /// The PLOT3D solution file name derived from a grid file name: the last
  /// "xyz" of the base name replaced by "q"; empty when there is none.
  static std::string DefaultQFileName(const std::string& xyzFileName);

protected:
  tvDatasetReader();
  ~tvDatasetReader() override;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  char* QFileName = nullptr;
  int ScalarFunctionNumber = 100;
  char* ScalarArrayName = nullptr;
  int RawDimensions[3] = { 0, 0, 0 };
  int RawScalarType;
  int RawNumberOfComponents = 1;
  int RawHeaderSize = 0;
  bool RawBigEndian = false;
  double RawSpacing[3] = { 1.0, 1.0, 1.0 };
  double RawOrigin[3] = { 0.0, 0.0, 0.0 };

private:
  struct Internals;
  std::unique_ptr<Internals> Internal;

  /// Reads the file unless the last read is newer than this object's MTime.
  /// Returns false on failure (the message is kept for RequestData).
  bool ReadIfNeeded();

  tvDatasetReader(const tvDatasetReader&) = delete;
  void operator=(const tvDatasetReader&) = delete;
};

#endif
