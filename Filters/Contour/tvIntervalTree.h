/**
 * @class   tvIntervalTree
 * @brief   Edelsbrunner's interval tree over cell scalar ranges, as a vtkScalarTree.
 *
 * The VTK face of tetviz::IntervalTree (Kernel/IntervalTree.h; thesis section
 * 2.2.2, "Selecting Cells by Using Interval Trees"): every cell gets the
 * interval [min, max] of its point scalars, the intervals are organized in a
 * balanced tree on their h distinct extremes with per-node AL/DR lists, and a
 * query reports the k active cells of an isovalue in O(log h + k), independent
 * of the number of cells.
 *
 * It plugs into VTK wherever a vtkScalarTree does:
 *  - vtkContour3DLinearGrid::SetScalarTree (batch API: GetNumberOfCellBatches
 *    and GetCellBatch; each batch is a contiguous run of one node's AL or DR
 *    list, split into pieces of at most BatchSize cells for load balance);
 *  - vtkContourFilter / vtkContourGrid with UseScalarTreeOn (serial traversal:
 *    InitTraversal and GetNextCell).
 * The tree is built on first use and rebuilt only when the dataset or the
 * scalars change (their MTime); changing the isovalue never rebuilds.
 *
 * Works on any vtkDataSet; for a vtkUnstructuredGrid of tetrahedra the cell
 * ranges are computed without copying the mesh. Cells with a NaN scalar get no
 * interval (never active).
 */
#ifndef tvIntervalTree_h
#define tvIntervalTree_h

#include "tvFiltersContourModule.h"
#include <vtkScalarTree.h>

#include <memory>

class vtkGenericCell;
class vtkIdList;

class TVFILTERSCONTOUR_EXPORT tvIntervalTree : public vtkScalarTree
{
public:
  static tvIntervalTree* New();
  vtkTypeMacro(tvIntervalTree, vtkScalarTree);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Largest number of cells in one batch of the batch API. Default 1024.
  vtkSetClampMacro(BatchSize, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(BatchSize, vtkIdType);
  ///@}

  /// Builds the tree now if the dataset or scalars changed since the last build.
  void BuildTree() override;
  /// Frees the tree.
  void Initialize() override;
  void ShallowCopy(vtkScalarTree* other) override;

  ///@{
  /// Serial traversal (vtkContourGrid, vtkContourFilter).
  void InitTraversal(double scalarValue) override;
  vtkCell* GetNextCell(vtkIdType& cellId, vtkIdList*& ptIds, vtkDataArray* cellScalars) override;
  ///@}

  ///@{
  /// Batch API (vtkContour3DLinearGrid). GetNumberOfCellBatches builds the
  /// tree if needed and prepares the batches of this isovalue.
  vtkIdType GetNumberOfCellBatches(double scalarValue) override;
  const vtkIdType* GetCellBatch(vtkIdType batchNum, vtkIdType& numCells) override;
  ///@}

  /// Active cells of an isovalue into `ids` (cleared first).
  void GetActiveCells(double scalarValue, vtkIdList* ids);
  /// Number of active cells of an isovalue, without listing them.
  vtkIdType GetNumberOfActiveCells(double scalarValue);

  ///@{
  /// Tree figures (after a build): h = number of nodes (distinct extremes),
  /// m = intervals, depth of the balanced tree, bytes held, build seconds.
  vtkIdType GetNumberOfNodes();
  vtkIdType GetNumberOfIntervals();
  int GetDepth();
  size_t GetMemorySize();
  double GetBuildTime();
  /// How many times the tree was built (for tests of the caching).
  int GetNumberOfBuilds() { return this->NumberOfBuilds; }
  ///@}

  struct Internals;
#ifndef __VTK_WRAP__
  /// The kernel tree (built), for TetViz filters that share it.
  const Internals& GetInternals();
#endif

protected:
  tvIntervalTree();
  ~tvIntervalTree() override;

  bool NeedsBuild();

  vtkIdType BatchSize = 1024;
  int NumberOfBuilds = 0;
  std::unique_ptr<Internals> Impl;

private:
  tvIntervalTree(const tvIntervalTree&) = delete;
  void operator=(const tvIntervalTree&) = delete;
};

#endif
