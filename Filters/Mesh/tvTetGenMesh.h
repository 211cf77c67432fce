/**
 * @class   tvTetGenMesh
 * @brief   quality tetrahedral mesh of the volume enclosed by a closed surface (TetGen)
 *
 * Input 0 is a closed surface (vtkPolyData). Its polygons and triangle
 * strips are triangulated (vtkTriangleFilter) and coincident points merged
 * (vtkCleanPolyData, exact by default, see MergeTolerance); vertices and
 * lines are ignored. The triangulated surface is then meshed by TetGen
 * (tetviz::tetgenMesh, switches "p179.999999zJQ" + q<RadiusEdgeRatio> +
 * a<MaxVolume>: adjacent triangles coplanar up to rounding may be
 * re-triangulated, other input edges are kept):
 * the output is a vtkUnstructuredGrid of positive VTK_TETRA cells whose first
 * points are the cleaned surface's points, in order, followed by TetGen's
 * Steiner points.
 *
 * The surface must be closed and manifold (every edge shared by exactly two
 * triangles) and must not intersect itself; otherwise the filter reports an
 * error (vtkErrorMacro: "surface is not closed: N boundary edges", "the
 * surface self-intersects: ...") and leaves the output empty.
 *
 * Input 1 (optional) is any vtkDataSet: its point data (and cell data) are
 * sampled at the output points with vtkProbeFilter, i.e. interpolated with
 * the source cells' interpolation functions. Output points that fall outside
 * the source get 0 and are marked 0 in the point-data array
 * "vtkValidPointMask" (1 elsewhere); a warning gives their number.
 *
 * Field data of the output: "tvTetGenSwitches" (the TetGen switches used) and
 * "tvSurfacePoints" (the number of leading output points that are surface
 * points).
 */
#ifndef tvTetGenMesh_h
#define tvTetGenMesh_h

#include "tvFiltersMeshModule.h" // For export macro

#include "vtkUnstructuredGridAlgorithm.h"

class vtkDataObject;
class vtkDataSet;

class TVFILTERSMESH_EXPORT tvTetGenMesh : public vtkUnstructuredGridAlgorithm
{
public:
  static tvTetGenMesh* New();
  vtkTypeMacro(tvTetGenMesh, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Radius-edge ratio bound of every tetrahedron (TetGen -q). Default 2.0;
   * values <= 0 disable quality refinement (constrained Delaunay only);
   * values in (0, 1) are rejected at execution (TetGen need not terminate).
   */
  vtkSetMacro(RadiusEdgeRatio, double);
  vtkGetMacro(RadiusEdgeRatio, double);
  ///@}

  ///@{
  /**
   * Maximum volume of a tetrahedron (TetGen -a). Default 0: unbounded.
   */
  vtkSetMacro(MaxVolume, double);
  vtkGetMacro(MaxVolume, double);
  ///@}

  ///@{
  /**
   * Absolute distance under which surface points are merged before meshing
   * (vtkCleanPolyData). Default 0: only exactly coincident points.
   */
  vtkSetClampMacro(MergeTolerance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MergeTolerance, double);
  ///@}

  /**
   * The optional dataset whose point data are interpolated onto the output
   * points (input port 1).
   */
  void SetSourceData(vtkDataObject* source);
  void SetSourceConnection(vtkAlgorithmOutput* algOutput);

  static const char* SwitchesArrayName() { return "tvTetGenSwitches"; }
  static const char* SurfacePointsArrayName() { return "tvSurfacePoints"; }

protected:
  tvTetGenMesh();
  ~tvTetGenMesh() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double RadiusEdgeRatio = 2.0;
  double MaxVolume = 0.0;
  double MergeTolerance = 0.0;

private:
  tvTetGenMesh(const tvTetGenMesh&) = delete;
  void operator=(const tvTetGenMesh&) = delete;
};

#endif
