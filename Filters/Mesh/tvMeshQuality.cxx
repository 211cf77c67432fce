#include "tvMeshQuality.h"

#include "tvKernelBridgeInternal.h"

#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/Validation.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <sstream>

vtkStandardNewMacro(tvMeshQuality);

tvMeshQuality::tvMeshQuality() = default;
tvMeshQuality::~tvMeshQuality() = default;

void tvMeshQuality::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Repair: " << this->Repair << "\n";
  os << indent << "DropZeroVolume: " << this->DropZeroVolume << "\n";
}

namespace
{
void addCount(vtkFieldData* fd, const char* name, vtkIdType n)
{
  vtkNew<vtkIdTypeArray> a;
  a->SetName(name);
  a->InsertNextValue(n);
  fd->AddArray(a);
}
}

int tvMeshQuality::RequestData(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  std::fill(std::begin(this->Counts), std::end(this->Counts), 0);
  this->Summary.clear();
  this->Clean = false;
  if (!input)
  {
    vtkErrorMacro("no input");
    return 0;
  }
  try
  {
    tvKernelBridge::MeshBridge view;
    // bad ids and NaN scalars are findings of the validation, not errors
    tvKernelBridge::makeMeshView(input, input->GetPointData()->GetScalars(), 0, view, true);
    const tetviz::Monitor monitor = tvKernelBridge::makeMonitor(this);
    tetviz::ValidationReport r = tetviz::validate(view.view, {}, monitor);
    for (vtkIdType c : view.nonTetCells)
    {
      r.nonTetCells.push_back(c);
    }
    const vtkIdType ncells = input->GetNumberOfCells();
    const vtkIdType npts = input->GetNumberOfPoints();
    this->Counts[0] = npts;
    this->Counts[1] = r.numberOfTets;
    this->Counts[2] = static_cast<vtkIdType>(r.nonTetCells.size());
    this->Counts[3] = static_cast<vtkIdType>(r.repeatedVertexTets.size());
    this->Counts[4] = static_cast<vtkIdType>(r.zeroVolumeTets.size());
    this->Counts[5] = static_cast<vtkIdType>(r.invertedTets.size());
    this->Counts[6] = static_cast<vtkIdType>(r.badIndexTets.size());
    this->Counts[7] = static_cast<vtkIdType>(r.duplicatePoints.size());
    this->Counts[8] = static_cast<vtkIdType>(r.nonManifoldFaces.size());
    this->Counts[9] = static_cast<vtkIdType>(r.unusedPoints.size());
    this->Counts[10] = static_cast<vtkIdType>(r.nonFiniteScalars.size());
    this->Counts[11] = r.boundaryFaces;
    this->Counts[12] = r.internalFaces;
    this->TotalVolume = r.totalVolume;
    // The kernel sees only the tets; unused points are those no cell of any
    // type uses, so recount with the non-tet cells included.
    if (!r.nonTetCells.empty())
    {
      std::vector<unsigned char> used(static_cast<size_t>(npts), 0);
      vtkNew<vtkIdList> ids;
      for (vtkIdType c = 0; c < ncells; ++c)
      {
        input->GetCellPoints(c, ids);
        for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
          used[ids->GetId(k)] = 1;
      }
      std::vector<tetviz::Id> unused;
      for (vtkIdType p = 0; p < npts; ++p)
        if (!used[p])
          unused.push_back(p);
      r.unusedPoints = unused;
      this->Counts[9] = static_cast<vtkIdType>(unused.size());
    }
    this->Clean = r.clean();
    this->Summary = r.summary();

    if (!this->Repair)
    {
      output->ShallowCopy(input);
      vtkNew<vtkUnsignedCharArray> cellFlags;
      cellFlags->SetName("tvCellFlags");
      cellFlags->SetNumberOfValues(ncells);
      cellFlags->FillValue(0);
      vtkNew<vtkDoubleArray> volume;
      volume->SetName("tvVolume");
      volume->SetNumberOfValues(ncells);
      volume->FillValue(0.0);
      for (vtkIdType c : r.nonTetCells)
        cellFlags->SetValue(c, cellFlags->GetValue(c) | 1);
      auto flag = [&](const std::vector<tetviz::Id>& tets, unsigned char bit) {
        for (tetviz::Id t : tets)
        {
          const vtkIdType c = view.cellOfTet(t);
          cellFlags->SetValue(c, static_cast<unsigned char>(cellFlags->GetValue(c) | bit));
        }
      };
      flag(r.repeatedVertexTets, 2);
      flag(r.zeroVolumeTets, 4);
      flag(r.invertedTets, 8);
      flag(r.badIndexTets, 16);
      const tetviz::MeshView& m = view.view;
      for (tetviz::Id t = 0; t < m.numberOfTets(); ++t)
      {
        if (cellFlags->GetValue(view.cellOfTet(t)) & 16)
          continue;
        const auto p = m.corners(t);
        const double v = tetviz::signedVolume(p[0], p[1], p[2], p[3]);
        volume->SetValue(view.cellOfTet(t), v);
      }
      output->GetCellData()->AddArray(cellFlags);
      output->GetCellData()->AddArray(volume);

      vtkNew<vtkUnsignedCharArray> pointFlags;
      pointFlags->SetName("tvPointFlags");
      pointFlags->SetNumberOfValues(npts);
      pointFlags->FillValue(0);
      for (const auto& d : r.duplicatePoints)
        pointFlags->SetValue(d.first, pointFlags->GetValue(d.first) | 1);
      for (tetviz::Id p : r.unusedPoints)
        pointFlags->SetValue(p, pointFlags->GetValue(p) | 2);
      for (tetviz::Id p : r.nonFiniteScalars)
        pointFlags->SetValue(p, pointFlags->GetValue(p) | 4);
      output->GetPointData()->AddArray(pointFlags);
    }
    else
    {
      if (!r.nonTetCells.empty())
      {
        vtkErrorMacro("cannot repair: the input has " << r.nonTetCells.size()
                                                      << " cells that are not tetrahedra; run tvTetrahedralize first");
        return 0;
      }
      if (!r.badIndexTets.empty())
      {
        vtkErrorMacro("cannot repair: " << r.badIndexTets.size() << " cells reference points out of range");
        return 0;
      }
      tetviz::RepairOptions ro;
      ro.dropZeroVolume = this->DropZeroVolume;
      tetviz::RepairReport rep;
      const tetviz::TetMesh fixed = tetviz::repair(view.view, ro, rep, monitor);
      output->SetPoints(input->GetPoints());
      output->GetPointData()->ShallowCopy(input->GetPointData());
      vtkNew<vtkCellArray> cells;
      vtkNew<vtkIdTypeArray> conn;
      conn->SetNumberOfValues(static_cast<vtkIdType>(fixed.tets.size()));
      std::copy(fixed.tets.begin(), fixed.tets.end(), conn->GetPointer(0));
      cells->SetData(4, conn);
      output->SetCells(VTK_TETRA, cells);
      vtkIdType kept = static_cast<vtkIdType>(rep.sourceTet.size());
      output->GetCellData()->CopyAllocate(input->GetCellData(), kept);
      for (vtkIdType c = 0; c < kept; ++c)
        output->GetCellData()->CopyData(input->GetCellData(), rep.sourceTet[c], c);
      if (rep.reoriented || rep.droppedZeroVolume || rep.droppedRepeatedVertex)
      {
        vtkWarningMacro("repaired the mesh: " << rep.summary());
      }
    }
    vtkFieldData* fd = output->GetFieldData();
    addCount(fd, "tvNumberOfNonTetCells", this->Counts[2]);
    addCount(fd, "tvNumberOfRepeatedVertexTets", this->Counts[3]);
    addCount(fd, "tvNumberOfZeroVolumeTets", this->Counts[4]);
    addCount(fd, "tvNumberOfInvertedTets", this->Counts[5]);
    addCount(fd, "tvNumberOfBadIndexTets", this->Counts[6]);
    addCount(fd, "tvNumberOfDuplicatePoints", this->Counts[7]);
    addCount(fd, "tvNumberOfNonManifoldFaces", this->Counts[8]);
    addCount(fd, "tvNumberOfUnusedPoints", this->Counts[9]);
    addCount(fd, "tvNumberOfNonFiniteScalars", this->Counts[10]);
    addCount(fd, "tvNumberOfBoundaryFaces", this->Counts[11]);
  }
  catch (const tetviz::Aborted&)
  {
    return 1;
  }
  catch (const tetviz::Error& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}
