/**
 * @class   tvPowerLifting
 * @brief   Lifts a tetrahedral complex and stores its power spheres as cell data.
 *
 * The VTK face of tetviz::computeLifting (Kernel/PowerLifting.h; thesis
 * section 3.3.4): one height per vertex such that the lifted complex is
 * convex across every internal face, found by the Delaunay fast path, local
 * repair (relaxation) or an LP (Clp). When it exists the mesh is projective
 * (a proof, checked with exact predicates) and sorting its cells by the power
 * of the eye with respect to the per-cell spheres is exact from every
 * viewpoint (tvPowerDiagramSort).
 *
 * Output: the input (shallow copy) with
 *  - cell array "PowerSphere" (double, 4 components cx, cy, cz, r2: centre
 *    and squared radius of the power sphere of each cell; r2 may be
 *    negative), the whole per-frame state of the sort: a saved mesh, or any
 *    subset of it (vtkThreshold, vtkExtractCells keep cell data), sorts
 *    without solving again (thesis Corollary 1);
 *  - point array "PowerWeight" (the power weight w = |p|^2 - h of each point);
 *  - field data "PowerProjectivity" (3 ints: local, global, certified; 0
 *    unknown, 1 projective, 2 not projective) and "PowerLiftingMessage".
 * When no lifting exists (not projective) the sphere array is left out.
 *
 * Meshes split from a curvilinear grid by tvTetrahedralize carry the grid
 * index of every point ("tvGridIndex", field data "tvGridDimensions" and
 * "tvTetsPerHex"); the lifting then starts from the smooth-basis heights
 * (tetviz::smoothBasisLiftingHeights), which makes NASA Blunt Fin (224,874
 * tets) a matter of seconds.
 *
 * The input must consist of tetrahedra only (run tvTetrahedralize first).
 */
#ifndef tvPowerLifting_h
#define tvPowerLifting_h

#include "tvFiltersSortModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

#include <string>

class TVFILTERSSORT_EXPORT tvPowerLifting : public vtkUnstructuredGridAlgorithm
{
public:
  static tvPowerLifting* New();
  vtkTypeMacro(tvPowerLifting, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Non-convex meshes: also make every boundary tet a cell of the regular
  /// triangulation of the weighted points, so that occlusions through
  /// concavities sort exactly too. Default on.
  vtkSetMacro(NonConvex, bool);
  vtkGetMacro(NonConvex, bool);
  vtkBooleanMacro(NonConvex, bool);
  ///@}

  ///@{
  /// Seconds allowed for the lifting (0: no limit). Default 0.
  vtkSetClampMacro(TimeLimit, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(TimeLimit, double);
  ///@}

  ///@{
  /// Results of the last execution: 0 unknown, 1 projective, 2 not projective.
  int GetProjectivity() const { return this->Projectivity; }
  int GetGlobalProjectivity() const { return this->GlobalProjectivity; }
  bool GetCertified() const { return this->Certified; }
  bool GetDelaunay() const { return this->Delaunay; }
  double GetSeconds() const { return this->Seconds; }
  const char* GetMessage() const { return this->Message.c_str(); }
  ///@}

protected:
  tvPowerLifting();
  ~tvPowerLifting() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool NonConvex = true;
  double TimeLimit = 0.0;
  int Projectivity = 0;
  int GlobalProjectivity = 0;
  bool Certified = false;
  bool Delaunay = false;
  double Seconds = 0.0;
  std::string Message;

private:
  tvPowerLifting(const tvPowerLifting&) = delete;
  void operator=(const tvPowerLifting&) = delete;
};

#endif
