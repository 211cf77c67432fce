// Private: what a tvIntervalTree holds.
#ifndef tvIntervalTreeInternal_h
#define tvIntervalTreeInternal_h

#include "tvIntervalTree.h"

#include "tetviz/contour/IntervalTree.h"

#include <vtkGenericCell.h>
#include <vtkNew.h>

#include <vector>

class vtkDataArray;
class vtkDataSet;

struct tvIntervalTree::Internals
{
  tetviz::IntervalTree Tree;
  bool Built = false;
  vtkDataSet* DataSet = nullptr;   // what the tree was built on (not owned)
  vtkDataArray* Scalars = nullptr; // idem
  // serial traversal
  std::vector<tetviz::IntervalTree::CellRun> Runs;
  size_t TraversalRun = 0;
  tetviz::Id TraversalPos = 0;
  vtkNew<vtkGenericCell> Cell;
  // batch API
  std::vector<tetviz::IntervalTree::CellRun> Batches;
};

#endif
