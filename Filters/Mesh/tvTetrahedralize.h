/**
 * @class   tvTetrahedralize
 * @brief   turn any vtkDataSet into a tetrahedral complex (VTK_TETRA only)
 *
 * The first step of every TetViz pipeline (thesis section 1.3): the input
 * becomes a vtkUnstructuredGrid whose cells are all VTK_TETRA, on the *same
 * points* as the input, so the point data (the sampled field) pass through
 * unchanged and are interpolated linearly inside each tetrahedron.
 *
 * - vtkImageData, vtkRectilinearGrid, vtkStructuredGrid: every hexahedron is
 *   split into 5 or 6 tetrahedra (SetTetsPerHex) by the kernel's
 *   tetviz::splitStructuredGrid: 6 = Kuhn split around the main diagonal,
 *   5 = central tet + 4 corners with the two mirror templates alternating on
 *   (i+j+k) parity. Both are conforming (neighbouring cells split their shared
 *   face the same way). Blanked cells (HIDDENCELL in the cell ghost array, or
 *   a HIDDENPOINT corner in the point ghost array: the PLOT3D IBlank) are
 *   skipped. When the total signed volume of the result is negative (a
 *   left-handed grid) every tet is flipped so the complex is positive; the
 *   field-data array "tvOrientationFlipped" (1 value, 0 or 1) records it.
 *   Structured grids keep their vtkPoints object (zero copy, same precision);
 *   image and rectilinear data get explicit points (double for image data, the
 *   coordinate arrays' precision for rectilinear grids).
 * - vtkUnstructuredGrid (any vtkPointSet with 3D cells): tetrahedra pass
 *   through untouched (an all-tet grid is passed through without copying);
 *   other 3D cells (hexahedra, voxels, wedges, pyramids, prisms, quadratic
 *   cells) are split by vtkDataSetTriangleFilter's ordered triangulator, whose
 *   choice of face diagonals depends only on the global point ids, so the
 *   split is conforming; the tets of split cells are oriented positive. 2D,
 *   1D and 0D cells are dropped with a warning.
 * - Point clouds (vtkPolyData, or any point set with points and no 3D cell,
 *   e.g. only vertices or only triangles): the Delaunay tetrahedralization of
 *   the points (CGAL, tetviz::delaunay3D). Duplicate points stay unused; their
 *   number is stored in the field-data array "tvDuplicatePoints".
 *
 * Output cell data: the cell data of the source cell copied to each of its
 * tets, plus "tvSourceCell" (vtkIdTypeArray): the input cell id of each tet
 * (-1 for Delaunay tets). Field data: the input's field data, plus
 * "tvTetrahedralizeMethod" (a string: "structured-split", "pass-through",
 * "cell-split" or "delaunay") and "tvOrientationFlipped".
 *
 * Structured input (3D), unless GenerateGridIndex is off: the point array
 * "tvGridIndex" (vtkIntArray, 3 components: i, j, k of each point) and the
 * field-data arrays "tvGridDimensions" (3 ints: the point dimensions) and
 * "tvTetsPerHex" (1 int: 5 or 6). They say which structured split the tets
 * are, so that the lifting of power-diagram sorting (tvPowerLifting,
 * tvPowerDiagramSort) can start from smooth functions of the grid index
 * (tetviz::smoothBasisLiftingHeights), also after downstream filters have
 * renumbered the points.
 *
 * A piece of a larger grid (a sub-extent of the input information's
 * WHOLE_EXTENT, as a piece-aware reader gives each rank of a parallel run):
 * tvGridIndex is the index in the whole grid, tvGridDimensions its
 * dimensions, and the 5-tet templates alternate on the whole grid's (i+j+k)
 * parity, so the union of the pieces' tets is the serial split (the pieces
 * share their boundary point layers; each hexahedron is in one piece).
 * tvSourceCell stays the cell id in the piece.
 *
 * Progress is reported through UpdateProgress; AbortExecute leaves an empty
 * output (no error).
 */
#ifndef tvTetrahedralize_h
#define tvTetrahedralize_h

#include "tvFiltersMeshModule.h" // For export macro

#include "vtkUnstructuredGridAlgorithm.h"

#include <array> // For StructuredExecute

class vtkDataSet;
class vtkPointSet;
class vtkUnstructuredGrid;

class TVFILTERSMESH_EXPORT tvTetrahedralize : public vtkUnstructuredGridAlgorithm
{
public:
  static tvTetrahedralize* New();
  vtkTypeMacro(tvTetrahedralize, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Tetrahedra per hexahedron of a structured input: 5 or 6 (default 6).
   * Other values are rejected with an error and leave the setting unchanged.
   */
  virtual void SetTetsPerHex(int n);
  vtkGetMacro(TetsPerHex, int);
  void SetTetsPerHexToFive() { this->SetTetsPerHex(5); }
  void SetTetsPerHexToSix() { this->SetTetsPerHex(6); }
  ///@}

  ///@{
  /**
   * Structured input: write the grid index of every point ("tvGridIndex")
   * and the grid's dimensions and split as field data (default on).
   */
  vtkSetMacro(GenerateGridIndex, bool);
  vtkGetMacro(GenerateGridIndex, bool);
  vtkBooleanMacro(GenerateGridIndex, bool);
  ///@}

  /// Names of the arrays this filter adds.
  static const char* GridIndexArrayName() { return "tvGridIndex"; }
  static const char* GridDimensionsArrayName() { return "tvGridDimensions"; }
  static const char* TetsPerHexArrayName() { return "tvTetsPerHex"; }
  static const char* SourceCellArrayName() { return "tvSourceCell"; }
  static const char* OrientationFlippedArrayName() { return "tvOrientationFlipped"; }
  static const char* MethodArrayName() { return "tvTetrahedralizeMethod"; }
  static const char* DuplicatePointsArrayName() { return "tvDuplicatePoints"; }

protected:
  tvTetrahedralize();
  ~tvTetrahedralize() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int TetsPerHex = 6;
  bool GenerateGridIndex = true;

private:
  int StructuredExecute(vtkDataSet* input, vtkUnstructuredGrid* output, const std::array<int, 3>& offset,
    const std::array<int, 3>& wholeDims);
  int CellExecute(vtkPointSet* input, vtkUnstructuredGrid* output);
  int DelaunayExecute(vtkPointSet* input, vtkUnstructuredGrid* output);

  tvTetrahedralize(const tvTetrahedralize&) = delete;
  void operator=(const tvTetrahedralize&) = delete;
};

#endif
