/**
 * @class   tvTetraSplit
 * @brief   Splits the tetrahedra of a mesh along isosurfaces: the explicitly split mesh.
 *
 * Thesis chapter 4 (4.1.1 splitting a tetrahedron, 4.2 multiple isosurfaces):
 * every tetrahedron crossed by one or more of the contour values is cut into
 * its blocks (the parts between consecutive values) and every block into
 * tetrahedra, from the generated tables of tetviz::splitTetrahedron
 * (tetviz/split/TetSplit.h); no vertex is created except the isosurface vertices
 * on the tet edges. This is what the on-the-fly splitting of the volume
 * mapper does per frame, made explicit, for export and for checking the
 * on-the-fly path against it.
 *
 * Output port 0 (vtkUnstructuredGrid): the input points, then one new point
 * per (mesh edge, contour value) crossing, created once for all the tets
 * sharing the edge (global edge ids, tetviz::EdgeTable), at
 * x = x_a + t (x_b - x_a), t = (v - f_a) / (f_b - f_a) with the edge's global
 * endpoint order (the same points as tvIntervalTreeContour's). Every point
 * array is interpolated with the same t (the contoured component is set to
 * the value exactly); points are double precision. Cells: VTK_TETRA pieces,
 * positively oriented where the input tets are (a negative input tet gives
 * negative pieces); an uncrossed tet is copied. Cell data: every input cell
 * array gathered from the source cell, plus "tvSourceCell" (input cell id)
 * and "tvBlock" (block k lies between values[k-1] and values[k] of the sorted
 * contour values; -1 for a tet with a NaN scalar). The split mesh is
 * conforming: the blocks are the tables' blocks, each decomposed by
 * tetviz::splitTetrahedronConforming (the pulling triangulation of the global
 * vertex order: point ids, then (edge id, value)), so two tets sharing a face
 * cut it the same way; the tables' own Delaunay decompositions, made for the
 * on-the-fly path, depend on each tet's local vertex numbering and would not
 * match across faces.
 *
 * Output port 1 (vtkPolyData, when GenerateFacets is on): the isosurface
 * facets (triangles and quadrilaterals, on the same points as port 0, normals
 * by the right-hand rule along increasing field), cell data "tvSourceCell"
 * and "tvContourIndex" (index in the sorted values). A facet lying on a mesh
 * face is produced once (tetviz::faceFacetOwner with the face adjacency).
 *
 * Input: a vtkUnstructuredGrid whose cells are all VTK_TETRA (an error names
 * the first other cells; tetrahedralize with tvTetrahedralize first) and a
 * point scalar array (SetInputArrayToProcess; first component). Contour values
 * as vtkContourFilter's; they are sorted, repeated values count once.
 */
#ifndef tvTetraSplit_h
#define tvTetraSplit_h

#include "tvFiltersSplitModule.h"
#include <vtkContourValues.h>
#include <vtkUnstructuredGridAlgorithm.h>

class vtkPolyData;

class TVFILTERSSPLIT_EXPORT tvTetraSplit : public vtkUnstructuredGridAlgorithm
{
public:
  static tvTetraSplit* New();
  vtkTypeMacro(tvTetraSplit, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Contour values (as vtkContourFilter).
  void SetValue(int i, double value) { this->ContourValues->SetValue(i, value); }
  double GetValue(int i) { return this->ContourValues->GetValue(i); }
  double* GetValues() { return this->ContourValues->GetValues(); }
  void SetNumberOfContours(int number) { this->ContourValues->SetNumberOfContours(number); }
  vtkIdType GetNumberOfContours() { return this->ContourValues->GetNumberOfContours(); }
  void GenerateValues(int numContours, double range[2]) { this->ContourValues->GenerateValues(numContours, range); }
  void GenerateValues(int numContours, double rangeStart, double rangeEnd)
  {
    this->ContourValues->GenerateValues(numContours, rangeStart, rangeEnd);
  }
  ///@}

  ///@{
  /// Produce the isosurface facets on output port 1. Default on.
  vtkSetMacro(GenerateFacets, bool);
  vtkGetMacro(GenerateFacets, bool);
  vtkBooleanMacro(GenerateFacets, bool);
  ///@}

  ///@{
  /// Interpolate every input point array onto the new points. Default on.
  vtkSetMacro(InterpolateAttributes, bool);
  vtkGetMacro(InterpolateAttributes, bool);
  vtkBooleanMacro(InterpolateAttributes, bool);
  ///@}

  /// The split mesh (port 0) and the facets (port 1).
  vtkUnstructuredGrid* GetSplitOutput() { return this->GetOutput(0); }
  vtkPolyData* GetFacetsOutput();

  ///@{
  /// Figures of the last execution: tets crossed by at least one value (split),
  /// output pieces, new points, facets.
  vtkIdType GetNumberOfSplitTets() const { return this->NumberOfSplitTets; }
  vtkIdType GetNumberOfPieces() const { return this->NumberOfPieces; }
  vtkIdType GetNumberOfNewPoints() const { return this->NumberOfNewPoints; }
  vtkIdType GetNumberOfFacets() const { return this->NumberOfFacets; }
  ///@}

  vtkMTimeType GetMTime() override;

protected:
  tvTetraSplit();
  ~tvTetraSplit() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;

  vtkContourValues* ContourValues;
  bool GenerateFacets = true;
  bool InterpolateAttributes = true;
  vtkIdType NumberOfSplitTets = 0;
  vtkIdType NumberOfPieces = 0;
  vtkIdType NumberOfNewPoints = 0;
  vtkIdType NumberOfFacets = 0;

private:
  tvTetraSplit(const tvTetraSplit&) = delete;
  void operator=(const tvTetraSplit&) = delete;
};

#endif
