#include "tvTetrahedralize.h"

#include "tetviz/mesh/MemoryBudget.h"

#include "tvKernelBridgeInternal.h"

#include "tetviz/mesh/Delaunay.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/mesh/GridSplit.h"

#include "vtkCallbackCommand.h"
#include "vtkCell.h"
#include "vtkCellData.h"
#include "vtkCellTypes.h"
#include "vtkCommand.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkFieldData.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMatrix3x3.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkRectilinearGrid.h"
#include "vtkSMPTools.h"
#include "vtkStringArray.h"
#include "vtkStructuredGrid.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <string>
#include <vector>

vtkStandardNewMacro(tvTetrahedralize);

namespace
{
using tetviz::Id;
namespace bridge = tvKernelBridge;

/// Dimension (0..3) of each cell type present in `ds`, indexed by type.
std::array<int, 256> cellTypeDimensions(vtkDataSet* ds)
{
  std::array<int, 256> dims;
  dims.fill(-1);
  vtkNew<vtkCellTypes> types;
  ds->GetCellTypes(types);
  for (vtkIdType i = 0; i < types->GetNumberOfTypes(); ++i)
  {
    const unsigned char t = types->GetCellType(static_cast<int>(i));
    vtkCell* cell = vtkGenericCell::InstantiateCell(t);
    dims[t] = cell ? cell->GetCellDimension() : -1;
    if (cell)
    {
      cell->Delete();
    }
  }
  return dims;
}

/// Total signed volume, summed in fixed blocks so the result is deterministic.
double totalSignedVolume(const tetviz::PointsView& pts, const Id* tets, Id n)
{
  const Id block = 4096;
  const Id nBlocks = (n + block - 1) / block;
  std::vector<double> partial(static_cast<std::size_t>(nBlocks), 0.0);
  vtkSMPTools::For(0, nBlocks, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType blk = b; blk < e; ++blk)
    {
      double s = 0.0;
      const Id end = std::min<Id>(n, (blk + 1) * block);
      for (Id t = blk * block; t < end; ++t)
      {
        const Id* v = &tets[4 * t];
        s += tetviz::signedVolume(pts[v[0]], pts[v[1]], pts[v[2]], pts[v[3]]);
      }
      partial[blk] = s;
    }
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

double totalSignedVolume(const tetviz::PointsView& pts, const std::vector<Id>& tets)
{
  return totalSignedVolume(pts, tets.data(), static_cast<Id>(tets.size() / 4));
}

void flipAll(Id* t, Id n)
{
  vtkSMPTools::For(0, n, [t](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
    {
      std::swap(t[4 * i + 1], t[4 * i + 2]);
    }
  });
}

void flipAll(std::vector<Id>& tets)
{
  flipAll(tets.data(), static_cast<Id>(tets.size() / 4));
}

void setFieldData(vtkDataSet* input, vtkUnstructuredGrid* output, const char* method, int flipped,
  Id duplicates = -1)
{
  vtkNew<vtkFieldData> fd;
  if (input->GetFieldData())
  {
    fd->ShallowCopy(input->GetFieldData());
  }
  vtkNew<vtkStringArray> m;
  m->SetName(tvTetrahedralize::MethodArrayName());
  m->InsertNextValue(method);
  fd->AddArray(m);
  vtkNew<vtkIntArray> f;
  f->SetName(tvTetrahedralize::OrientationFlippedArrayName());
  f->InsertNextValue(flipped);
  fd->AddArray(f);
  if (duplicates >= 0)
  {
    vtkNew<vtkIdTypeArray> d;
    d->SetName(tvTetrahedralize::DuplicatePointsArrayName());
    d->InsertNextValue(duplicates);
    fd->AddArray(d);
  }
  output->SetFieldData(fd);
}

/// Explicit points of an image: origin + direction * (index * spacing).
vtkSmartPointer<vtkPoints> imagePoints(vtkImageData* img)
{
  int ext[6];
  img->GetExtent(ext);
  const vtkIdType ni = ext[1] - ext[0] + 1;
  const vtkIdType nj = ext[3] - ext[2] + 1;
  const vtkIdType n = img->GetNumberOfPoints();
  double o[3], s[3], d[9];
  img->GetOrigin(o);
  img->GetSpacing(s);
  vtkMatrix3x3* dm = img->GetDirectionMatrix();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      d[3 * r + c] = dm ? dm->GetElement(r, c) : (r == c ? 1.0 : 0.0);
    }
  }
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n);
  double* x = vtkDoubleArray::SafeDownCast(pts->GetData())->GetPointer(0);
  vtkSMPTools::For(0, n, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType id = b; id < e; ++id)
    {
      const double idx[3] = { (ext[0] + id % ni) * s[0], (ext[2] + (id / ni) % nj) * s[1],
        (ext[4] + id / (ni * nj)) * s[2] };
      for (int r = 0; r < 3; ++r)
      {
        x[3 * id + r] = o[r] + d[3 * r] * idx[0] + d[3 * r + 1] * idx[1] + d[3 * r + 2] * idx[2];
      }
    }
  });
  return pts;
}

/// Explicit points of a rectilinear grid, in the precision of its coordinates.
vtkSmartPointer<vtkPoints> rectilinearPoints(vtkRectilinearGrid* grid)
{
  int dims[3];
  grid->GetDimensions(dims);
  vtkDataArray* xyz[3] = { grid->GetXCoordinates(), grid->GetYCoordinates(), grid->GetZCoordinates() };
  bool allFloat = true;
  for (auto* a : xyz)
  {
    allFloat = allFloat && a && a->GetDataType() == VTK_FLOAT;
  }
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataType(allFloat ? VTK_FLOAT : VTK_DOUBLE);
  const vtkIdType n = grid->GetNumberOfPoints();
  pts->SetNumberOfPoints(n);
  vtkDataArray* out = pts->GetData();
  const vtkIdType ni = dims[0], nj = dims[1];
  vtkSMPTools::For(0, n, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType id = b; id < e; ++id)
    {
      const vtkIdType ijk[3] = { id % ni, (id / ni) % nj, id / (ni * nj) };
      for (int c = 0; c < 3; ++c)
      {
        out->SetComponent(id, c, xyz[c] ? xyz[c]->GetComponent(ijk[c], 0) : 0.0);
      }
    }
  });
  return pts;
}
} // namespace

//------------------------------------------------------------------------------
tvTetrahedralize::tvTetrahedralize() = default;
tvTetrahedralize::~tvTetrahedralize() = default;

//------------------------------------------------------------------------------
void tvTetrahedralize::SetTetsPerHex(int n)
{
  if (n != 5 && n != 6)
  {
    vtkErrorMacro("TetsPerHex must be 5 or 6, not " << n);
    return;
  }
  if (this->TetsPerHex != n)
  {
    this->TetsPerHex = n;
    this->Modified();
  }
}

//------------------------------------------------------------------------------
int tvTetrahedralize::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

//------------------------------------------------------------------------------
int tvTetrahedralize::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  if (!input || !output)
  {
    vtkErrorMacro("missing input or output");
    return 0;
  }
  output->Initialize();
  if (input->GetNumberOfPoints() == 0)
  {
    return 1;
  }
  // Cell arrays, ids, coordinates and array sizes are trusted below (issue 16).
  if (bridge::runKernel(this, "tetrahedralization", [input] { bridge::checkDataSet(input); }) !=
    bridge::KernelStatus::Ok)
  {
    return 0;
  }

  if (vtkImageData::SafeDownCast(input) || vtkRectilinearGrid::SafeDownCast(input) ||
    vtkStructuredGrid::SafeDownCast(input))
  {
    // A piece of a larger grid (a parallel run: the reader gave this rank a
    // sub-extent of the whole extent): the grid index and the 5-tet parity
    // are those of the whole grid, so the pieces' tets are the serial ones.
    int ext[6] = { 0, -1, 0, -1, 0, -1 };
    if (auto* img = vtkImageData::SafeDownCast(input))
      img->GetExtent(ext);
    else if (auto* rg = vtkRectilinearGrid::SafeDownCast(input))
      rg->GetExtent(ext);
    else
      vtkStructuredGrid::SafeDownCast(input)->GetExtent(ext);
    std::array<int, 3> offset = { 0, 0, 0 };
    std::array<int, 3> wholeDims = { ext[1] - ext[0] + 1, ext[3] - ext[2] + 1, ext[5] - ext[4] + 1 };
    vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
    if (inInfo && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      int whole[6];
      inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
      bool inside = true;
      for (int c = 0; c < 3; ++c)
        inside = inside && whole[2 * c] <= ext[2 * c] && ext[2 * c + 1] <= whole[2 * c + 1];
      if (inside)
      {
        for (int c = 0; c < 3; ++c)
        {
          offset[c] = ext[2 * c] - whole[2 * c];
          wholeDims[c] = whole[2 * c + 1] - whole[2 * c] + 1;
        }
      }
    }
    return this->StructuredExecute(input, output, offset, wholeDims);
  }
  auto* pointSet = vtkPointSet::SafeDownCast(input);
  if (!pointSet)
  {
    vtkErrorMacro("unsupported input type " << input->GetClassName());
    return 0;
  }
  bool has3D = false;
  if (!vtkPolyData::SafeDownCast(input) && input->GetNumberOfCells() > 0)
  {
    const auto dims = cellTypeDimensions(input);
    has3D = std::any_of(dims.begin(), dims.end(), [](int d) { return d == 3; });
  }
  return has3D ? this->CellExecute(pointSet, output) : this->DelaunayExecute(pointSet, output);
}

//------------------------------------------------------------------------------
int tvTetrahedralize::StructuredExecute(
  vtkDataSet* input, vtkUnstructuredGrid* output, const std::array<int, 3>& offset, const std::array<int, 3>& wholeDims)
{
  int d[3] = { 0, 0, 0 };
  vtkSmartPointer<vtkPoints> points;
  auto* image = vtkImageData::SafeDownCast(input);
  auto* rectilinear = vtkRectilinearGrid::SafeDownCast(input);
  if (image)
    image->GetDimensions(d);
  else if (rectilinear)
    rectilinear->GetDimensions(d);
  else if (auto* sg = vtkStructuredGrid::SafeDownCast(input))
    sg->GetDimensions(d);
  // Resource limit (issue 16): the dimensions may come from the header of a
  // small file (an image holds no per-voxel bytes). Per tet: 4 ids, the
  // source cell, the offset and the type; per point of image or rectilinear
  // data: 3 doubles of explicit points.
  {
    const double hexes = std::max(0.0, d[0] - 1.0) * std::max(0.0, d[1] - 1.0) * std::max(0.0, d[2] - 1.0);
    const double bytes = hexes * this->TetsPerHex * (6 * sizeof(Id) + 1) +
      (image || rectilinear ? double(d[0]) * d[1] * d[2] * 24.0 : 0.0);
    const auto budget = bridge::runKernel(this, "tetrahedralization of the structured grid", [&]() {
      tetviz::checkMemoryBudget(bytes,
        "the points and the " + std::to_string(this->TetsPerHex) + " tetrahedra per hexahedron of the " +
          std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]) + " grid");
    });
    if (budget != bridge::KernelStatus::Ok)
    {
      output->Initialize();
      return 0;
    }
  }
  if (image)
  {
    points = imagePoints(image);
  }
  else if (rectilinear)
  {
    points = rectilinearPoints(rectilinear);
  }
  else
  {
    auto* sg = vtkStructuredGrid::SafeDownCast(input);
    sg->GetDimensions(d);
    points = sg->GetPoints(); // same vtkPoints object: zero copy, same precision
  }
  output->SetPoints(points);
  output->GetPointData()->ShallowCopy(input->GetPointData());
  const std::array<Id, 3> dims = { d[0], d[1], d[2] };
  const bool is3D = d[0] >= 2 && d[1] >= 2 && d[2] >= 2;
  if (!is3D)
  {
    vtkWarningMacro("structured input of dimensions " << d[0] << "x" << d[1] << "x" << d[2]
                                                      << " has no hexahedra: no tetrahedra produced");
    bridge::setTets(output, {});
    output->GetCellData()->AddArray(bridge::newIdArray(SourceCellArrayName(), nullptr, 0));
    setFieldData(input, output, "structured-split", 0);
    return 1;
  }

  // Blanking: HIDDENCELL cells and cells with a HIDDENPOINT corner are skipped
  // (the same rule as vtkStructuredGrid::IsCellVisible).
  const Id ci = d[0] - 1, cj = d[1] - 1, ck = d[2] - 1;
  const Id nHex = ci * cj * ck;
  std::vector<unsigned char> mask;
  vtkUnsignedCharArray* cellGhost = input->GetCellGhostArray();
  vtkUnsignedCharArray* pointGhost = input->GetPointGhostArray();
  if (cellGhost || pointGhost)
  {
    mask.assign(static_cast<std::size_t>(nHex), 1);
    const unsigned char* cg = cellGhost ? cellGhost->GetPointer(0) : nullptr;
    const unsigned char* pg = pointGhost ? pointGhost->GetPointer(0) : nullptr;
    const Id ni = d[0], nij = Id(d[0]) * d[1];
    vtkSMPTools::For(0, nHex, [&](vtkIdType b, vtkIdType e) {
      for (vtkIdType c = b; c < e; ++c)
      {
        bool hidden = cg && (cg[c] & vtkDataSetAttributes::HIDDENCELL);
        if (!hidden && pg)
        {
          const Id i = c % ci, j = (c / ci) % cj, k = c / (ci * cj);
          const Id p0 = i + ni * j + nij * k;
          const Id corners[8] = { p0, p0 + 1, p0 + ni, p0 + ni + 1, p0 + nij, p0 + nij + 1, p0 + nij + ni,
            p0 + nij + ni + 1 };
          for (Id p : corners)
          {
            hidden = hidden || (pg[p] & vtkDataSetAttributes::HIDDENPOINT);
          }
        }
        mask[c] = hidden ? 0 : 1;
      }
    });
    if (std::all_of(mask.begin(), mask.end(), [](unsigned char m) { return m != 0; }))
    {
      mask.clear();
    }
  }

  // The kernel writes straight into the output's connectivity and
  // tvSourceCell arrays: nothing is copied afterwards.
  const auto split = this->TetsPerHex == 5 ? tetviz::HexSplit::Five : tetviz::HexSplit::Six;
  const vtkIdType nTets = tetviz::numberOfStructuredTets(dims, split, mask);
  auto conn = vtkSmartPointer<vtkCellArray::ArrayType64>::New();
  conn->SetNumberOfValues(4 * nTets);
  auto sourceArray = vtkSmartPointer<vtkIdTypeArray>::New();
  sourceArray->SetName(SourceCellArrayName());
  sourceArray->SetNumberOfValues(nTets);
  Id* tets = reinterpret_cast<Id*>(conn->GetPointer(0));
  Id* source = reinterpret_cast<Id*>(sourceArray->GetPointer(0));
  const tetviz::Monitor monitor = bridge::makeMonitor(this, 0.0, 0.7);
  auto status = bridge::runKernel(this, "tetrahedralization of the structured grid",
    [&]() {
      tetviz::splitStructuredGridInto(dims, split, mask, tets, source, monitor, (offset[0] + offset[1] + offset[2]) & 1);
    });
  if (status != bridge::KernelStatus::Ok || this->GetAbortExecute())
  {
    output->Initialize();
    return status == bridge::KernelStatus::Failed ? 0 : 1;
  }
  this->UpdateProgress(0.7);

  // A left-handed grid gives negative tets: flip them all.
  tetviz::PointsView pv;
  std::vector<double> pointBuffer;
  bridge::viewPoints(points, pv, pointBuffer);
  int flipped = 0;
  if (totalSignedVolume(pv, tets, nTets) < 0.0)
  {
    flipAll(tets, nTets);
    flipped = 1;
  }
  this->UpdateProgress(0.8);

  auto offsets = vtkSmartPointer<vtkCellArray::ArrayType64>::New();
  offsets->SetNumberOfValues(nTets + 1);
  auto* off = offsets->GetPointer(0);
  vtkSMPTools::For(0, nTets + 1, [off](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
      off[i] = 4 * i;
  });
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, conn);
  output->SetCells(VTK_TETRA, cells);
  bridge::gatherAttributes(input->GetCellData(), output->GetCellData(), source, nTets);
  output->GetCellData()->AddArray(sourceArray);
  setFieldData(input, output, "structured-split", flipped);
  if (this->GenerateGridIndex)
  {
    // Grid index of every point (VTK's structured order) and the split, for
    // the lifting's smooth-basis start (tetviz::smoothBasisLiftingHeights).
    auto index = vtkSmartPointer<vtkIntArray>::New();
    index->SetName(GridIndexArrayName());
    index->SetNumberOfComponents(3);
    index->SetComponentName(0, "i");
    index->SetComponentName(1, "j");
    index->SetComponentName(2, "k");
    const vtkIdType np = Id(d[0]) * d[1] * d[2];
    index->SetNumberOfTuples(np);
    int* ijk = index->GetPointer(0);
    const Id ni = d[0], nj = d[1];
    vtkSMPTools::For(0, np, [&](vtkIdType b, vtkIdType e) {
      for (vtkIdType p = b; p < e; ++p)
      {
        ijk[3 * p] = offset[0] + static_cast<int>(p % ni);
        ijk[3 * p + 1] = offset[1] + static_cast<int>((p / ni) % nj);
        ijk[3 * p + 2] = offset[2] + static_cast<int>(p / (ni * nj));
      }
    });
    output->GetPointData()->AddArray(index);
    vtkNew<vtkIntArray> gd;
    gd->SetName(GridDimensionsArrayName());
    for (int c = 0; c < 3; ++c)
      gd->InsertNextValue(wholeDims[c]);
    output->GetFieldData()->AddArray(gd);
    vtkNew<vtkIntArray> th;
    th->SetName(TetsPerHexArrayName());
    th->InsertNextValue(this->TetsPerHex);
    output->GetFieldData()->AddArray(th);
  }
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
int tvTetrahedralize::CellExecute(vtkPointSet* input, vtkUnstructuredGrid* output)
{
  const vtkIdType nCells = input->GetNumberOfCells();
  const std::array<int, 256> dimOfType = cellTypeDimensions(input);
  auto* ugInput = vtkUnstructuredGrid::SafeDownCast(input);

  std::vector<unsigned char> types(static_cast<std::size_t>(nCells));
  for (vtkIdType c = 0; c < nCells; ++c)
  {
    types[c] = static_cast<unsigned char>(input->GetCellType(c));
  }
  vtkIdType nTet = 0, nOther3D = 0, nLow = 0;
  for (unsigned char t : types)
  {
    if (t == VTK_TETRA)
      ++nTet;
    else if (dimOfType[t] == 3)
      ++nOther3D;
    else
      ++nLow;
  }
  if (nLow > 0)
  {
    vtkWarningMacro("dropped " << nLow << " cell(s) of dimension lower than 3 (only 3D cells are tetrahedralized)");
  }

  // All tets: pass through without copying.
  if (ugInput && nOther3D == 0 && nLow == 0)
  {
    output->ShallowCopy(ugInput);
    std::vector<Id> ids(static_cast<std::size_t>(nCells));
    std::iota(ids.begin(), ids.end(), Id(0));
    output->GetCellData()->AddArray(bridge::newIdArray(SourceCellArrayName(), ids));
    setFieldData(input, output, "pass-through", 0);
    this->UpdateProgress(1.0);
    return 1;
  }

  // Non-tet 3D cells: vtkDataSetTriangleFilter (ordered triangulator), fed a
  // shallow copy of the input whose only attribute is the source-cell id.
  vtkSmartPointer<vtkUnstructuredGrid> split;
  const vtkIdType* splitSource = nullptr;
  vtkIdType nSplit = 0;
  if (nOther3D > 0)
  {
    vtkSmartPointer<vtkPointSet> tmp;
    tmp.TakeReference(input->NewInstance());
    tmp->ShallowCopy(input);
    tmp->GetPointData()->Initialize();
    tmp->GetCellData()->Initialize();
    tmp->SetFieldData(nullptr);
    std::vector<Id> ids(static_cast<std::size_t>(nCells));
    std::iota(ids.begin(), ids.end(), Id(0));
    tmp->GetCellData()->AddArray(bridge::newIdArray(SourceCellArrayName(), ids));

    vtkNew<vtkDataSetTriangleFilter> triangulator;
    triangulator->TetrahedraOnlyOn();
    triangulator->SetInputData(tmp);
    vtkNew<vtkCallbackCommand> progress;
    progress->SetClientData(this);
    progress->SetCallback([](vtkObject* caller, unsigned long, void* self, void* callData) {
      auto* me = static_cast<tvTetrahedralize*>(self);
      me->UpdateProgress(0.8 * *static_cast<double*>(callData));
      if (me->GetAbortExecute())
      {
        static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
      }
    });
    triangulator->AddObserver(vtkCommand::ProgressEvent, progress);
    triangulator->Update();
    if (this->GetAbortExecute())
    {
      output->Initialize();
      return 1;
    }
    split = triangulator->GetOutput();
    if (split->GetPoints() != input->GetPoints())
    {
      vtkErrorMacro("internal error: vtkDataSetTriangleFilter did not keep the input points");
      return 0;
    }
    auto* src = vtkIdTypeArray::SafeDownCast(split->GetCellData()->GetArray(SourceCellArrayName()));
    nSplit = split->GetNumberOfCells();
    if (nSplit > 0 && !src)
    {
      vtkErrorMacro("internal error: vtkDataSetTriangleFilter lost the source cell ids");
      return 0;
    }
    splitSource = src ? src->GetPointer(0) : nullptr;
  }

  // Merge in source-cell order: original tets untouched, split cells' tets.
  std::vector<Id> tets, source;
  std::vector<unsigned char> fromSplit;
  tets.reserve(static_cast<std::size_t>(4 * (nTet + nSplit)));
  source.reserve(static_cast<std::size_t>(nTet + nSplit));
  vtkNew<vtkIdList> ptIds;
  vtkIdType q = 0;
  for (vtkIdType c = 0; c < nCells; ++c)
  {
    if (types[c] == VTK_TETRA)
    {
      input->GetCellPoints(c, ptIds);
      if (ptIds->GetNumberOfIds() == 4)
      {
        tets.insert(tets.end(), ptIds->GetPointer(0), ptIds->GetPointer(0) + 4);
        source.push_back(c);
        fromSplit.push_back(0);
      }
      while (q < nSplit && splitSource[q] == c)
      {
        ++q; // the triangulator's copy of this tet
      }
      continue;
    }
    while (q < nSplit && splitSource[q] == c)
    {
      vtkIdType npts = 0;
      const vtkIdType* pts = nullptr;
      split->GetCellPoints(q, npts, pts);
      if (npts == 4 && split->GetCellType(q) == VTK_TETRA)
      {
        tets.insert(tets.end(), pts, pts + 4);
        source.push_back(c);
        fromSplit.push_back(1);
      }
      ++q;
    }
  }
  if (q != nSplit)
  {
    vtkErrorMacro("internal error: the triangulated cells are not in source order");
    return 0;
  }
  this->UpdateProgress(0.85);

  // Tets of split cells are made positive (exact orientation; flat tets kept).
  tetviz::PointsView pv;
  std::vector<double> pointBuffer;
  bridge::viewPoints(input->GetPoints(), pv, pointBuffer);
  const Id nOut = static_cast<Id>(source.size());
  Id* t = tets.data();
  vtkSMPTools::For(0, nOut, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
    {
      if (fromSplit[i])
      {
        Id* v = t + 4 * i;
        if (tetviz::orientationExact(pv[v[0]], pv[v[1]], pv[v[2]], pv[v[3]]) < 0)
        {
          std::swap(v[1], v[2]);
        }
      }
    }
  });
  this->UpdateProgress(0.9);

  output->SetPoints(input->GetPoints());
  output->GetPointData()->ShallowCopy(input->GetPointData());
  bridge::setTets(output, tets);
  bridge::gatherAttributes(input->GetCellData(), output->GetCellData(), source.data(), nOut);
  output->GetCellData()->AddArray(bridge::newIdArray(SourceCellArrayName(), source));
  setFieldData(input, output, nOther3D > 0 ? "cell-split" : "pass-through", 0);
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
int tvTetrahedralize::DelaunayExecute(vtkPointSet* input, vtkUnstructuredGrid* output)
{
  tetviz::PointsView pv;
  std::vector<double> pointBuffer;
  bridge::viewPoints(input->GetPoints(), pv, pointBuffer);
  tetviz::DelaunayResult result;
  const tetviz::Monitor monitor = bridge::makeMonitor(this, 0.0, 0.9);
  auto status = bridge::runKernel(
    this, "Delaunay tetrahedralization of the points", [&]() { result = tetviz::delaunay3D(pv, monitor); });
  if (status != bridge::KernelStatus::Ok || this->GetAbortExecute())
  {
    output->Initialize();
    return status == bridge::KernelStatus::Failed ? 0 : 1;
  }
  output->SetPoints(input->GetPoints());
  output->GetPointData()->ShallowCopy(input->GetPointData());
  bridge::setTets(output, result.tets);
  const std::vector<Id> source(static_cast<std::size_t>(result.numberOfTets()), Id(-1));
  output->GetCellData()->AddArray(bridge::newIdArray(SourceCellArrayName(), source));
  setFieldData(input, output, "delaunay", 0, static_cast<Id>(result.duplicates.size()));
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void tvTetrahedralize::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TetsPerHex: " << this->TetsPerHex << "\n";
  os << indent << "GenerateGridIndex: " << this->GenerateGridIndex << "\n";
}
