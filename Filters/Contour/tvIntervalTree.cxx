#include "tvIntervalTree.h"

#include "tvIntervalTreeInternal.h"
#include "tvKernelBridgeInternal.h"

#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkSMPThreadLocalObject.h>
#include <vtkSMPTools.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <limits>

vtkStandardNewMacro(tvIntervalTree);

static_assert(sizeof(vtkIdType) == sizeof(tetviz::Id), "vtkIdType must be 64-bit");

tvIntervalTree::tvIntervalTree()
  : Impl(new Internals)
{
}

tvIntervalTree::~tvIntervalTree() = default;

void tvIntervalTree::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BatchSize: " << this->BatchSize << "\n";
  os << indent << "Nodes: " << this->Impl->Tree.numberOfNodes() << "\n";
  os << indent << "Intervals: " << this->Impl->Tree.numberOfIntervals() << "\n";
  os << indent << "Depth: " << this->Impl->Tree.depth() << "\n";
}

void tvIntervalTree::ShallowCopy(vtkScalarTree* other)
{
  this->Superclass::ShallowCopy(other);
  if (auto* t = tvIntervalTree::SafeDownCast(other))
  {
    this->BatchSize = t->BatchSize;
  }
}

void tvIntervalTree::Initialize()
{
  this->Impl.reset(new Internals);
  this->BuildTime = vtkTimeStamp();
}

bool tvIntervalTree::NeedsBuild()
{
  vtkDataArray* scalars = this->Scalars;
  if (!scalars && this->DataSet)
  {
    scalars = this->DataSet->GetPointData()->GetScalars();
  }
  return !this->Impl->Built || this->Impl->DataSet != this->DataSet || this->Impl->Scalars != scalars ||
    (this->DataSet && this->DataSet->GetMTime() > this->BuildTime) ||
    (scalars && scalars->GetMTime() > this->BuildTime) || this->GetMTime() > this->BuildTime;
}

void tvIntervalTree::BuildTree()
{
  if (!this->NeedsBuild())
  {
    return;
  }
  this->Impl.reset(new Internals);
  vtkDataSet* ds = this->DataSet;
  if (!ds)
  {
    vtkErrorMacro("no dataset to build the interval tree on");
    return;
  }
  vtkDataArray* scalars = this->Scalars ? this->Scalars : ds->GetPointData()->GetScalars();
  if (!scalars)
  {
    vtkErrorMacro("no point scalars to build the interval tree on");
    return;
  }
  if (scalars->GetNumberOfTuples() != ds->GetNumberOfPoints())
  {
    vtkErrorMacro("the scalars have " << scalars->GetNumberOfTuples() << " tuples for "
                                      << ds->GetNumberOfPoints() << " points");
    return;
  }
  Internals& in = *this->Impl;
  try
  {
    vtkUnstructuredGrid* ug = vtkUnstructuredGrid::SafeDownCast(ds);
    tvKernelBridge::MeshBridge bridge;
    if (ug)
    {
      tvKernelBridge::makeMeshView(ug, scalars, 0, bridge);
    }
    if (ug && bridge.allTets() && bridge.tetCellIds.empty() && bridge.view.numberOfTets() == ug->GetNumberOfCells())
    {
      in.Tree.build(bridge.view);
    }
    else
    {
      // Any dataset: cell ranges through the generic cell API.
      const vtkIdType nc = ds->GetNumberOfCells();
      std::vector<double> mins(static_cast<size_t>(nc)), maxs(static_cast<size_t>(nc));
      if (nc > 0)
      {
        vtkNew<vtkGenericCell> warm;
        ds->GetCell(0, warm); // makes GetCellPoints thread safe afterwards
      }
      vtkSMPThreadLocalObject<vtkIdList> localIds;
      vtkSMPTools::For(0, nc, [&](vtkIdType b, vtkIdType e) {
        vtkIdList* ids = localIds.Local();
        for (vtkIdType c = b; c < e; ++c)
        {
          ds->GetCellPoints(c, ids);
          double lo = std::numeric_limits<double>::infinity(), hi = -lo;
          bool nan = ids->GetNumberOfIds() == 0;
          for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
          {
            const double v = scalars->GetComponent(ids->GetId(k), 0);
            nan = nan || std::isnan(v);
            lo = std::min(lo, v);
            hi = std::max(hi, v);
          }
          if (nan)
          {
            lo = hi = std::numeric_limits<double>::quiet_NaN();
          }
          mins[c] = lo;
          maxs[c] = hi;
        }
      });
      in.Tree.build(mins.data(), maxs.data(), nc);
    }
  }
  catch (const tetviz::Error& e)
  {
    vtkErrorMacro(<< e.what());
    this->Impl.reset(new Internals);
    return;
  }
  in.Built = true;
  in.DataSet = ds;
  in.Scalars = scalars;
  ++this->NumberOfBuilds;
  this->BuildTime.Modified();
}

void tvIntervalTree::InitTraversal(double scalarValue)
{
  this->BuildTree();
  this->ScalarValue = scalarValue;
  Internals& in = *this->Impl;
  in.Tree.activeRuns(scalarValue, in.Runs, 0);
  in.TraversalRun = 0;
  in.TraversalPos = 0;
}

vtkCell* tvIntervalTree::GetNextCell(vtkIdType& cellId, vtkIdList*& ptIds, vtkDataArray* cellScalars)
{
  Internals& in = *this->Impl;
  while (in.TraversalRun < in.Runs.size() && in.TraversalPos >= in.Runs[in.TraversalRun].count)
  {
    ++in.TraversalRun;
    in.TraversalPos = 0;
  }
  if (in.TraversalRun >= in.Runs.size() || !this->DataSet || !in.Scalars)
  {
    return nullptr;
  }
  cellId = in.Runs[in.TraversalRun].cells[in.TraversalPos++];
  this->DataSet->GetCell(cellId, in.Cell);
  ptIds = in.Cell->GetPointIds();
  if (cellScalars)
  {
    cellScalars->SetNumberOfComponents(in.Scalars->GetNumberOfComponents());
    cellScalars->SetNumberOfTuples(ptIds->GetNumberOfIds());
    in.Scalars->GetTuples(ptIds, cellScalars);
  }
  return in.Cell;
}

vtkIdType tvIntervalTree::GetNumberOfCellBatches(double scalarValue)
{
  this->BuildTree();
  this->ScalarValue = scalarValue;
  Internals& in = *this->Impl;
  in.Tree.activeRuns(scalarValue, in.Batches, this->BatchSize);
  return static_cast<vtkIdType>(in.Batches.size());
}

const vtkIdType* tvIntervalTree::GetCellBatch(vtkIdType batchNum, vtkIdType& numCells)
{
  const Internals& in = *this->Impl;
  if (batchNum < 0 || batchNum >= static_cast<vtkIdType>(in.Batches.size()))
  {
    numCells = 0;
    return nullptr;
  }
  numCells = in.Batches[batchNum].count;
  return reinterpret_cast<const vtkIdType*>(in.Batches[batchNum].cells);
}

void tvIntervalTree::GetActiveCells(double scalarValue, vtkIdList* ids)
{
  this->BuildTree();
  std::vector<tetviz::Id> out;
  this->Impl->Tree.query(scalarValue, out);
  ids->SetNumberOfIds(static_cast<vtkIdType>(out.size()));
  std::copy(out.begin(), out.end(), ids->GetPointer(0));
}

vtkIdType tvIntervalTree::GetNumberOfActiveCells(double scalarValue)
{
  this->BuildTree();
  return this->Impl->Tree.count(scalarValue);
}

vtkIdType tvIntervalTree::GetNumberOfNodes()
{
  this->BuildTree();
  return this->Impl->Tree.numberOfNodes();
}

vtkIdType tvIntervalTree::GetNumberOfIntervals()
{
  this->BuildTree();
  return this->Impl->Tree.numberOfIntervals();
}

int tvIntervalTree::GetDepth()
{
  this->BuildTree();
  return this->Impl->Tree.depth();
}

size_t tvIntervalTree::GetMemorySize()
{
  this->BuildTree();
  return this->Impl->Tree.memoryBytes();
}

double tvIntervalTree::GetBuildTime()
{
  this->BuildTree();
  return this->Impl->Tree.stats().buildSeconds;
}

const tvIntervalTree::Internals& tvIntervalTree::GetInternals()
{
  this->BuildTree();
  return *this->Impl;
}
