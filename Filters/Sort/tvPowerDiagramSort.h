/**
 * @class   tvPowerDiagramSort
 * @brief   Exact visibility sort of tetrahedra by power distance (thesis chapter 3), MPVO fallback.
 *
 * A vtkVisibilitySort, so vtkProjectedTetrahedraMapper::SetVisibilitySort
 * takes it in place of the default vtkCellCenterDepthSort (which sorts cell
 * centres along the view direction and misorders 13-35% of the adjacent
 * pairs on the CFD meshes).
 *
 * Power sort (thesis 3.3): once per mesh, a lifting is computed
 * (tetviz::computeLifting: Delaunay fast path, local repair, LP), giving one
 * power sphere per cell; per frame the cells are sorted by the power of the
 * eye with respect to their sphere (keys in parallel, radix sort), back to
 * front or front to back, perspective or parallel projection (eye at
 * infinity: the limit of the power function, see Kernel/VisibilitySort.h).
 * When the mesh is projective the order is exact from every viewpoint: no
 * two face-adjacent cells are misordered, and for a convex mesh (or a
 * non-convex one the lifting made a subcomplex of a regular triangulation)
 * no two cells at all.
 *
 * Stored spheres: when the input has the cell array SphereArrayName
 * ("PowerSphere", 4 components, as written by tvPowerLifting), it is used
 * and nothing is solved; a subset of a lifted mesh (e.g. vtkThreshold output)
 * keeps its parent's spheres and sorts exactly (thesis Corollary 1).
 *
 * MPVO (Williams 1992) is used when Method is MPVO, or with Method AUTO when
 * the mesh is not projective (or its projectivity could not be decided): a
 * depth-first topological sort of the face-adjacency graph oriented by the
 * eye, started from the boundary cells in decreasing centroid distance (the
 * non-convex extension); cycles are broken and counted (GetCyclesBroken).
 *
 * A mesh split from a structured grid by tvTetrahedralize (point array
 * "tvGridIndex" and its field data) is lifted from the smooth-basis start
 * (tetviz::smoothBasisLiftingHeights; see tvPowerLifting).
 *
 * The lifting (or MPVO's face planes) is computed once and cached on the
 * input's modification time. Input: a vtkUnstructuredGrid of tetrahedra.
 *
 * Background lifting (BackgroundLifting on; tvProjectedTetrahedraMapper's
 * default sort has it on): with Method AUTO and no stored spheres, Prepare
 * does not wait for the lifting. It builds MPVO at once (so the first
 * traversal is MPVO's order) and starts the lifting on a thread of its own,
 * on a copy of the mesh. Every InitTraversal checks, without waiting, whether
 * it has finished: when the result is projective (AUTO's rule) the power
 * sort is used from that traversal on, and, with StoreLifting on, the
 * lifting is added to the input as its arrays (PowerSphere, PowerWeight,
 * PowerProjectivity, PowerLiftingMessage) so that a later run, another sort
 * or a saved file uses the spheres without solving. The thread is stopped
 * (Monitor abort) and joined when the input changes, when the sort's
 * settings change, and when the sort is deleted: no thread outlives it.
 * GetLiftingPending() says whether one is running; WaitForLifting() waits.
 *
 * @sa tvPowerLifting vtkCellCenterDepthSort vtkProjectedTetrahedraMapper
 */
#ifndef tvPowerDiagramSort_h
#define tvPowerDiagramSort_h

#include "tvFiltersSortModule.h"
#include <vtkVisibilitySort.h>
#include <vtkWrappingHints.h> // For VTK_SIZEHINT

#include <memory>
#include <string>

class vtkDoubleArray;

class TVFILTERSSORT_EXPORT tvPowerDiagramSort : public vtkVisibilitySort
{
public:
  static tvPowerDiagramSort* New();
  vtkTypeMacro(tvPowerDiagramSort, vtkVisibilitySort);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void InitTraversal() override;
  vtkIdTypeArray* GetNextCells() override;

  enum
  {
    AUTO = 0,  // power sort when the mesh lifts, else MPVO
    POWER = 1, // power sort (circumspheres of the paraboloid when no lifting exists)
    MPVO = 2   // topological sort
  };
  ///@{
  /// Sorting method. Default AUTO.
  vtkSetClampMacro(Method, int, AUTO, MPVO);
  vtkGetMacro(Method, int);
  void SetMethodToAuto() { this->SetMethod(AUTO); }
  void SetMethodToPower() { this->SetMethod(POWER); }
  void SetMethodToMPVO() { this->SetMethod(MPVO); }
  ///@}

  ///@{
  /// Cell array with stored power spheres (4 components); used when present.
  /// Default "PowerSphere".
  vtkSetStringMacro(SphereArrayName);
  vtkGetStringMacro(SphereArrayName);
  ///@}

  ///@{
  /// Lifting options (see tvPowerLifting). Defaults: NonConvex on, TimeLimit
  /// 60 seconds (0: none). When the time limit is hit the projectivity is
  /// unknown and AUTO falls back to MPVO: a large mesh far from Delaunay
  /// (Blunt Fin split 6 per hex needs several minutes) then sorts exactly
  /// wherever MPVO finds no cycle, and the lifting can be computed once
  /// offline with tvPowerLifting (or `tetviz sort --save`) and stored.
  vtkSetMacro(NonConvex, bool);
  vtkGetMacro(NonConvex, bool);
  vtkBooleanMacro(NonConvex, bool);
  vtkSetClampMacro(TimeLimit, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(TimeLimit, double);
  ///@}

  ///@{
  /// Lift in the background (see the class comment). Default off; on in
  /// tvProjectedTetrahedraMapper's default sort.
  vtkSetMacro(BackgroundLifting, bool);
  vtkGetMacro(BackgroundLifting, bool);
  vtkBooleanMacro(BackgroundLifting, bool);
  ///@}

  ///@{
  /// Add a lifting finished in the background to the input's arrays (the
  /// input is modified once, the sort's cache follows it). Default on.
  vtkSetMacro(StoreLifting, bool);
  vtkGetMacro(StoreLifting, bool);
  vtkBooleanMacro(StoreLifting, bool);
  ///@}

  /// Whether a background lifting is running (its result not yet taken).
  bool GetLiftingPending();
  /// Waits for the background lifting (at most `seconds`; < 0: no limit)
  /// and takes its result. Returns true when none is pending any more.
  bool WaitForLifting(double seconds = -1.0);

  /// Prepares the sort for the current input now (lifting or MPVO planes);
  /// InitTraversal does it when needed. Returns false on error.
  bool Prepare();

  ///@{
  /// About the prepared mesh: projectivity of the lifting (0 unknown, 1
  /// projective, 2 not projective), of the non-convex (global) problem, whether
  /// it was certified exactly, taken from the Delaunay fast path, or read from
  /// stored spheres; the lifting's one-line message and time.
  int GetProjectivity() const;
  int GetGlobalProjectivity() const;
  bool GetCertified() const;
  bool GetDelaunay() const;
  bool GetUsedStoredSpheres() const;
  const char* GetLiftingMessage() const;
  double GetLiftingSeconds() const;
  ///@}

  ///@{
  /// About the last traversal: the method used (POWER or MPVO), MPVO's broken
  /// cycles, and the time InitTraversal spent sorting (seconds).
  int GetLastMethod() const;
  vtkIdType GetCyclesBroken() const;
  double GetLastSortSeconds() const;
  ///@}

  /// Whether the last traversal's order is an exact visibility order from
  /// its viewpoint: the power sort (method POWER used) of a lifting that is
  /// projective for the whole mesh (its non-convex boundary included) and
  /// certified by the exact power test. A volume mapper need not repair
  /// such an order (tvProjectedTetrahedraMapper::SkipOrderRepairWhenExact).
  bool GetLastOrderIsExact() const;

  /// The power spheres of the prepared mesh as a cell array named
  /// SphereArrayName (4 components), to store with the mesh; nullptr when
  /// there are none.
  vtkDoubleArray* GetSphereArray();

  /// The full order of the last InitTraversal (cell ids), GetOrderSize() of them.
  const vtkIdType* GetOrder() const VTK_SIZEHINT(GetOrderSize());
  vtkIdType GetOrderSize() const;

protected:
  tvPowerDiagramSort();
  ~tvPowerDiagramSort() override;

  int Method = AUTO;
  char* SphereArrayName = nullptr;
  bool NonConvex = true;
  double TimeLimit = 60.0;
  bool BackgroundLifting = false;
  bool StoreLifting = true;

private:
  tvPowerDiagramSort(const tvPowerDiagramSort&) = delete;
  void operator=(const tvPowerDiagramSort&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
  /// Takes a finished background lifting (no waiting); true when taken.
  bool AdoptBackgroundLifting();
};

#endif
