// tvMultiresExtract: uniform level-of-detail extraction (see the header).
#include "tvMultiresExtract.h"

#include "tvKernelBridgeInternal.h"
#include "tvMultiresLevelCopyInternal.h"
#include "tvMultiresModelInternal.h"

#include "tvDiscontinuousTransferFunction.h"

#include "tetviz/mesh/InputCheck.h"
#include "tetviz/multires/FieldRangeAcceptance.h"
#include "tetviz/multires/HistoricalModel.h"
#include "tetviz/multires/ModelAdjacency.h"
#include "tetviz/multires/SelectiveRefinement.h"
#include "tetviz/render/TransferFunction.h"
#include "tetviz/simplify/Accuracy.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPiecewiseFunction.h>
#include <vtkStructuredGrid.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>

#include <array>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

vtkStandardNewMacro(tvMultiresExtract);

struct tvMultiresExtract::Cache
{
  vtkUnstructuredGrid* input = nullptr;
  vtkMTimeType mtime = 0;
  tvKernelBridge::MeshBridge bridge;
  tetviz::LevelOfDetail lod;
  std::vector<tetviz::Id> newId; // -1, or the output id of a model point (reset after each use)
  std::vector<tetviz::Id> ids, used;
  // variable resolution, built on the first focus request
  std::unique_ptr<tetviz::FragmentDag> dag;
  std::unique_ptr<tetviz::SelectiveRefinement> selective;
  // the model's scalars, for the range acceptance (read on its first request)
  std::vector<double> scalars;
  double scalarRange = 0.0;
  // face rings, built on the first adjacency request
  std::unique_ptr<tetviz::ModelFaces> faces;
  std::vector<tetviz::Id> mark, neighbors;
  // the output arrays, reused between executions when no consumer kept them
  tvMultiresLevel::OutputArrays arrays;
  std::vector<tetviz::Id> dataIds;
};

namespace
{
/// The focus acceptance: fine for a tet inside the sphere, coarse for one
/// outside it (the tet's box misses the sphere), the smaller of the two for
/// the others.
struct FocusThreshold
{
  const tetviz::PointsView* points;
  const tetviz::TetsView* tets;
  double c[3];
  double r2;
  double fine, coarse, crossing;
  double operator()(tetviz::Id t) const
  {
    const tetviz::Id* v = (*tets)[t];
    bool inside = true;
    double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
    for (int k = 0; k < 4; ++k)
    {
      const auto p = (*points)[v[k]];
      double d2 = 0.0;
      for (int j = 0; j < 3; ++j)
      {
        d2 += (p[j] - c[j]) * (p[j] - c[j]);
        lo[j] = std::min(lo[j], p[j]);
        hi[j] = std::max(hi[j], p[j]);
      }
      inside = inside && d2 <= r2;
    }
    if (inside)
    {
      return fine;
    }
    double d2 = 0.0;
    for (int j = 0; j < 3; ++j)
    {
      const double d = std::max(std::max(lo[j] - c[j], c[j] - hi[j]), 0.0);
      d2 += d * d;
    }
    return d2 > r2 ? coarse : crossing;
  }
};

/// The focus and / or the range acceptance: the smaller threshold.
struct CombinedThreshold
{
  const FocusThreshold* focus;
  const tetviz::FieldRangeThreshold* range;
  double operator()(tetviz::Id t) const
  {
    const double a = this->focus ? (*this->focus)(t) : HUGE_VAL;
    return this->range ? std::min(a, (*this->range)(t)) : a;
  }
};

/// The kernel opacity of a vtkPiecewiseFunction; `curved` receives the
/// segments VTK does not interpolate linearly (midpoint / sharpness not 0.5 /
/// 0): their end nodes' abscissae and the larger opacity.
tetviz::TransferFunction kernelOpacity(
  vtkPiecewiseFunction* f, std::vector<std::array<double, 3>>& curved)
{
  tetviz::TransferFunction tf;
  const int n = f->GetSize();
  double prev[4] = { 0, 0, 0.5, 0 };
  for (int i = 0; i < n; ++i)
  {
    double v[4];
    f->GetNodeValue(i, v);
    tf.addOpacity(v[0], std::max(v[1], 0.0));
    if (i > 0 && (prev[2] != 0.5 || prev[3] != 0.0))
    {
      curved.push_back({ prev[0], v[0], std::max(prev[1], v[1]) });
    }
    std::copy(v, v + 4, prev);
  }
  if (n > 0)
  {
    double v[4];
    f->GetNodeValue(0, v);
    tf.addColor(v[0], 1.0, 1.0, 1.0); // a base needs a colour; the acceptance reads only the opacity
  }
  tf.setClamping(f->GetClamping() != 0);
  return tf;
}
} // namespace

tvMultiresExtract::tvMultiresExtract()
  : State(new Cache)
{
  this->SetNumberOfInputPorts(2);
}

tvMultiresExtract::~tvMultiresExtract()
{
  this->SetTransferFunction(nullptr);
  this->SetDiscontinuousTransferFunction(nullptr);
}

template <class T>
void tvMultiresExtract::SetAcceptanceFunction(T*& member, T* f, bool switchOn)
{
  if (member == f)
  {
    return;
  }
  if (member)
  {
    member->UnRegister(this);
  }
  member = f;
  if (f)
  {
    f->Register(this);
    this->TransferFunctionAcceptance = this->TransferFunctionAcceptance || switchOn;
  }
  this->Modified();
}

void tvMultiresExtract::SetTransferFunction(vtkPiecewiseFunction* f)
{
  this->SetAcceptanceFunction(this->TransferFunction, f, true);
}

void tvMultiresExtract::SetDiscontinuousTransferFunction(tvDiscontinuousTransferFunction* f)
{
  this->SetAcceptanceFunction(this->DiscontinuousTransferFunction, f, true);
}

void tvMultiresExtract::SetTransferFunctionObject(vtkPiecewiseFunction* f)
{
  this->SetAcceptanceFunction(this->TransferFunction, f, false);
}

void tvMultiresExtract::SetDiscontinuousTransferFunctionObject(tvDiscontinuousTransferFunction* f)
{
  this->SetAcceptanceFunction(this->DiscontinuousTransferFunction, f, false);
}

vtkMTimeType tvMultiresExtract::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->TransferFunction)
  {
    t = std::max(t, this->TransferFunction->GetMTime());
  }
  if (this->DiscontinuousTransferFunction)
  {
    t = std::max(t, this->DiscontinuousTransferFunction->GetMTime());
  }
  return t;
}

void tvMultiresExtract::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Error: " << this->Error << " %\n";
  os << indent << "MaximumNumberOfTets: " << this->MaximumNumberOfTets << "\n";
  os << indent << "Focus: " << (this->Focus ? "on" : "off") << " center (" << this->FocusCenter[0] << ", "
     << this->FocusCenter[1] << ", " << this->FocusCenter[2] << ") radius " << this->FocusRadius << " error "
     << this->FocusError << " %\n";
  os << indent << "TransferFunctionAcceptance: " << (this->TransferFunctionAcceptance ? "on" : "off") << " error "
     << this->TransferFunctionError << " % opacity threshold " << this->TransferFunctionOpacityThreshold << "\n";
  os << indent << "MeasureAccuracy: " << (this->MeasureAccuracy ? "on" : "off") << "\n";
}

void tvMultiresExtract::SetFocusRadiusValue(double r)
{
  if (this->FocusRadius != r)
  {
    this->FocusRadius = r;
    this->Modified();
  }
}

void tvMultiresExtract::SetFocusRadius(double r)
{
  this->SetFocusRadiusValue(r);
  if (!this->Focus)
  {
    this->Focus = 1;
    this->Modified();
  }
}

int tvMultiresExtract::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

int tvMultiresExtract::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  this->LevelError = this->FocusLevelError = this->TransferFunctionLevelError = this->SelectionSeconds = this->ExtractSeconds = this->AdjacencySeconds = 0.0;
  this->NumberOfAppliedFragments = 0;
  this->NumberOfOutputTetrahedra = this->NumberOfOutputVertices = 0;
  this->MeasuredError = this->MeasuredWarping = -1.0;
  if (!input || !output)
  {
    vtkErrorMacro("tvMultiresExtract: no input");
    return 0;
  }
  vtkDataSet* data =
    inputVector[1]->GetNumberOfInformationObjects() > 0 ? vtkDataSet::GetData(inputVector[1]) : nullptr;
  const bool range =
    this->TransferFunctionAcceptance && (this->TransferFunction || this->DiscontinuousTransferFunction);
  if (range)
  {
    if (!(this->TransferFunctionError >= 0.0 && this->TransferFunctionError <= 100.0))
    {
      vtkErrorMacro("tvMultiresExtract: transfer-function accuracy " << this->TransferFunctionError
                                                                     << " % out of range [0, 100]");
      return 0;
    }
    if (!(this->TransferFunctionOpacityThreshold >= 0.0) || !std::isfinite(this->TransferFunctionOpacityThreshold))
    {
      vtkErrorMacro("tvMultiresExtract: transfer-function opacity threshold "
        << this->TransferFunctionOpacityThreshold << " must be finite and >= 0");
      return 0;
    }
    if (this->TransferFunction && this->TransferFunction->GetSize() == 0)
    {
      vtkErrorMacro("tvMultiresExtract: the transfer function has no node");
      return 0;
    }
  }
  if (this->MeasureAccuracy && !data)
  {
    vtkErrorMacro("tvMultiresExtract: MeasureAccuracy needs the data the model was built from (SetDataConnection)");
    return 0;
  }
  if (!(this->Error >= 0.0 && this->Error <= 100.0))
  {
    vtkErrorMacro("tvMultiresExtract: accuracy " << this->Error << " % out of range [0, 100]");
    return 0;
  }
  if (this->MaximumNumberOfTets < 0)
  {
    vtkErrorMacro("tvMultiresExtract: MaximumNumberOfTets " << this->MaximumNumberOfTets << " < 0");
    return 0;
  }
  if (this->Focus)
  {
    if (!(this->FocusRadius > 0.0) || !std::isfinite(this->FocusRadius))
    {
      vtkErrorMacro("tvMultiresExtract: focus radius " << this->FocusRadius << " must be > 0");
      return 0;
    }
    if (!(this->FocusError >= 0.0 && this->FocusError <= 100.0))
    {
      vtkErrorMacro("tvMultiresExtract: focus accuracy " << this->FocusError << " % out of range [0, 100]");
      return 0;
    }
    if (!std::isfinite(this->FocusCenter[0]) || !std::isfinite(this->FocusCenter[1]) ||
      !std::isfinite(this->FocusCenter[2]))
    {
      vtkErrorMacro("tvMultiresExtract: focus center is not finite");
      return 0;
    }
  }
  if (input->GetNumberOfPoints() == 0 && input->GetNumberOfCells() == 0)
  {
    // An empty piece (a rank without data under MPI): an empty output, no error.
    return 1;
  }
  if (data)
  {
    const std::string mismatch = tvMultiresModel::checkData(input, data);
    if (!mismatch.empty())
    {
      vtkErrorMacro("tvMultiresExtract: " << tetviz::kInputErrorPrefix << mismatch);
      return 0;
    }
  }
  Cache& c = *this->State;
  vtkDataArray* born = input->GetCellData()->GetArray("tvBorn");
  vtkDataArray* dies = input->GetCellData()->GetArray("tvDies");
  const vtkMTimeType mtime = std::max(
    input->GetMTime(), std::max(born ? born->GetMTime() : 0, dies ? dies->GetMTime() : 0));
  if (c.input != input || c.mtime != mtime || c.lod.empty())
  {
    c.input = nullptr;
    c.lod.clear();
    c.selective.reset();
    c.dag.reset();
    c.faces.reset();
    c.scalars.clear();
    const vtkIdType nc = input->GetNumberOfCells();
    std::vector<double> b(static_cast<std::size_t>(nc)), d(static_cast<std::size_t>(nc));
    if (born && dies && born->GetNumberOfTuples() == nc && dies->GetNumberOfTuples() == nc)
    {
      for (vtkIdType i = 0; i < nc; ++i)
      {
        b[i] = born->GetComponent(i, 0);
        d[i] = dies->GetComponent(i, 0);
        if (d[i] >= VTK_DOUBLE_MAX)
          d[i] = std::numeric_limits<double>::infinity();
      }
    }
    else
    {
      // a compact model: the intervals from the history arrays
      tvMultiresModel::History h;
      if (!tvMultiresModel::readHistory(input, h).empty())
      {
        vtkErrorMacro("tvMultiresExtract: the input is not a multiresolution model (no tvBorn/tvDies cell arrays "
                      "nor the history arrays; build one with tvMultiresBuild or `tetviz multires build`)");
        return 0;
      }
      const auto status = tvKernelBridge::runKernel(this, "tvMultiresExtract", [&]() {
        tetviz::intervalsFromHistory(h.createdBy.data(), h.destroyedBy.data(), static_cast<tetviz::Id>(nc),
          h.stepAccuracy, h.refinement, b.data(), d.data());
      });
      if (status != tvKernelBridge::KernelStatus::Ok)
      {
        return 0;
      }
    }
    try
    {
      tvKernelBridge::makeMeshView(input, nullptr, 0, c.bridge);
    }
    catch (const tetviz::Error& e)
    {
      vtkErrorMacro("tvMultiresExtract: " << e.what());
      return 0;
    }
    if (!c.bridge.allTets())
    {
      vtkErrorMacro("tvMultiresExtract: the input is not a multiresolution model (it has cells that are not "
                    "tetrahedra: "
        << tvKernelBridge::describeNonTetCells(input, c.bridge.nonTetCells) << ")");
      return 0;
    }
    const auto status = tvKernelBridge::runKernel(this, "tvMultiresExtract", [&]() {
      c.lod.build(b.data(), d.data(), nc, tvKernelBridge::makeMonitor(this, 0.0, 0.5));
    });
    if (status != tvKernelBridge::KernelStatus::Ok)
    {
      return status == tvKernelBridge::KernelStatus::Aborted ? 1 : 0;
    }
    c.newId.assign(static_cast<std::size_t>(input->GetNumberOfPoints()), -1);
    c.input = input;
    c.mtime = mtime;
    ++this->NumberOfSearchStructureBuilds;
  }

  if ((this->Focus || range) && !c.dag)
  {
    tvMultiresModel::History h;
    const std::string missing = tvMultiresModel::readHistory(input, h);
    if (!missing.empty())
    {
      vtkErrorMacro("tvMultiresExtract: a focus or transfer-function extraction needs the model's history: "
        << missing);
      return 0;
    }
    const auto status = tvKernelBridge::runKernel(this, "tvMultiresExtract", [&]() {
      c.dag.reset(new tetviz::FragmentDag(
        tetviz::buildFragmentDag(h.createdBy.data(), h.destroyedBy.data(), static_cast<tetviz::Id>(h.createdBy.size()),
          h.stepAccuracy, h.refinement)));
      c.selective.reset(new tetviz::SelectiveRefinement(*c.dag));
    });
    if (status != tvKernelBridge::KernelStatus::Ok)
    {
      c.dag.reset();
      return 0;
    }
    ++this->NumberOfSearchStructureBuilds;
  }

  if (this->ComputeFaceAdjacency && !c.faces)
  {
    const auto status = tvKernelBridge::runKernel(this, "tvMultiresExtract", [&]() {
      c.faces.reset(new tetviz::ModelFaces(tetviz::buildModelFaces(c.bridge.view.tets, c.bridge.view.numberOfPoints())));
    });
    if (status != tvKernelBridge::KernelStatus::Ok)
    {
      c.faces.reset();
      return 0;
    }
    c.mark.assign(static_cast<std::size_t>(input->GetNumberOfCells()), -1);
    ++this->NumberOfSearchStructureBuilds;
  }

  tetviz::ScalarRangeSet important;
  if (range)
  {
    if (c.scalars.empty())
    {
      const std::string name = tvMultiresModel::stringValue(input, "tvScalarArray");
      vtkDataArray* a =
        name.empty() ? input->GetPointData()->GetScalars() : input->GetPointData()->GetArray(name.c_str());
      if (!a || a->GetNumberOfTuples() != input->GetNumberOfPoints())
      {
        vtkErrorMacro("tvMultiresExtract: the model has no point array '"
          << name << "' (its scalars) for the transfer-function acceptance");
        return 0;
      }
      c.scalars.resize(static_cast<std::size_t>(a->GetNumberOfTuples()));
      for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
      {
        c.scalars[i] = a->GetComponent(i, 0);
      }
      c.scalarRange = tvMultiresModel::fieldValue(input, "tvRange", 0.0);
      if (!(c.scalarRange > 0.0))
      {
        double r[2];
        a->GetRange(r, 0);
        c.scalarRange = r[1] - r[0];
      }
    }
    try
    {
      std::vector<std::array<double, 3>> curved;
      tetviz::TransferFunction opacity;
      if (this->TransferFunction)
      {
        opacity = kernelOpacity(this->TransferFunction, curved);
      }
      const double thr = this->TransferFunctionOpacityThreshold;
      if (this->DiscontinuousTransferFunction)
      {
        important = tetviz::visibleRanges(this->DiscontinuousTransferFunction->GetKernelFunction(
                                            this->TransferFunction ? &opacity : nullptr, tetviz::OpacityModel::Attenuation),
          thr);
      }
      else
      {
        important = tetviz::visibleRanges(opacity, thr);
      }
      for (const auto& seg : curved)
      {
        if (seg[2] > thr)
        {
          important.add(seg[0], seg[1]); // not linear there: the whole segment
        }
      }
    }
    catch (const tetviz::Error& e)
    {
      vtkErrorMacro("tvMultiresExtract: transfer function: " << e.what());
      return 0;
    }
  }

  const auto start = std::chrono::steady_clock::now();
  double mu = this->Error / 100.0;
  double focusMu = this->FocusError / 100.0;
  double rangeMu = this->TransferFunctionError / 100.0;
  if (this->Focus || range)
  {
    FocusThreshold focus{ &c.bridge.view.points, &c.bridge.view.tets,
      { this->FocusCenter[0], this->FocusCenter[1], this->FocusCenter[2] }, this->FocusRadius * this->FocusRadius,
      focusMu, mu, std::min(focusMu, mu) };
    tetviz::FieldRangeThreshold byRange{ c.dag.get(), &c.bridge.view.tets, c.scalars.data(), c.scalarRange, &important,
      rangeMu, mu };
    const CombinedThreshold thr{ this->Focus ? &focus : nullptr, range ? &byRange : nullptr };
    // every threshold lies in [lowest, highest]: the tets outside need no geometry
    double lowest = mu, highest = mu;
    if (this->Focus)
    {
      lowest = std::min(lowest, focusMu);
      highest = std::max(highest, focusMu);
    }
    if (range)
    {
      lowest = std::min(lowest, std::min(rangeMu, mu));
    }
    double raise = 0.0;
    const auto status = tvKernelBridge::runKernel(this, "tvMultiresExtract", [&]() {
      if (this->MaximumNumberOfTets > 0)
      {
        raise = c.selective->extractWithin(thr, this->MaximumNumberOfTets, c.ids, lowest, highest);
      }
      else
      {
        c.selective->extract(thr, c.ids, lowest, highest);
      }
    });
    if (status != tvKernelBridge::KernelStatus::Ok)
    {
      return 0;
    }
    this->SelectionSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    mu = std::max(mu, raise);
    focusMu = std::max(focusMu, raise);
    rangeMu = std::max(rangeMu, raise);
    this->NumberOfAppliedFragments = c.selective->appliedFragments();
  }
  else
  {
    if (this->MaximumNumberOfTets > 0)
    {
      double budget = 0.0;
      const auto status = tvKernelBridge::runKernel(
        this, "tvMultiresExtract", [&]() { budget = c.lod.finestWithin(this->MaximumNumberOfTets); });
      if (status != tvKernelBridge::KernelStatus::Ok)
      {
        return 0;
      }
      mu = std::max(mu, budget);
    }
    c.ids.clear();
    c.lod.visit(mu, [&c](const tetviz::Id* ids, tetviz::Id k) { c.ids.insert(c.ids.end(), ids, ids + k); });
  }
  const tetviz::TetsView& modelTets = c.bridge.view.tets;
  const std::size_t k = c.ids.size();
  output->Initialize(); // releases the previous level's arrays (reused when no consumer kept them)
  tetviz::Id* conn = nullptr;
  vtkSmartPointer<vtkCellArray> cells = c.arrays.tets(static_cast<vtkIdType>(k), conn);
  c.used.clear();
  for (std::size_t i = 0; i < k; ++i)
  {
    const tetviz::Id* t = modelTets[c.ids[i]];
    for (int j = 0; j < 4; ++j)
    {
      tetviz::Id& id = c.newId[static_cast<std::size_t>(t[j])];
      if (id < 0)
      {
        id = static_cast<tetviz::Id>(c.used.size());
        c.used.push_back(t[j]);
      }
      conn[4 * i + j] = id;
    }
  }
  for (tetviz::Id p : c.used)
  {
    c.newId[static_cast<std::size_t>(p)] = -1;
  }
  const vtkIdType nu = static_cast<vtkIdType>(c.used.size());
  vtkDataArray* modelPoints = input->GetPoints()->GetData();
  vtkAbstractArray* xyz = c.arrays.array("points", modelPoints, nu);
  tvMultiresLevel::gatherTuples(modelPoints, xyz, c.used.data(), nu);
  vtkNew<vtkPoints> points;
  points->SetData(vtkDataArray::SafeDownCast(xyz));
  output->SetPoints(points);
  output->SetCells(VTK_TETRA, cells);
  std::vector<tetviz::Id>& dataIds = c.dataIds;
  dataIds.clear();
  if (data)
  {
    // model point -> data point: tvInputPoint (a streamed model), else the same id
    vtkDataArray* inputPoint = input->GetPointData()->GetArray("tvInputPoint");
    dataIds.resize(c.used.size());
    for (std::size_t i = 0; i < c.used.size(); ++i)
    {
      dataIds[i] = inputPoint ? static_cast<tetviz::Id>(inputPoint->GetComponent(c.used[i], 0)) : c.used[i];
      if (dataIds[i] < 0 || dataIds[i] >= data->GetNumberOfPoints())
      {
        vtkErrorMacro("tvMultiresExtract: the model's tvInputPoint " << dataIds[i] << " is not a point of the data");
        output->Initialize();
        return 0;
      }
    }
    c.arrays.gatherAttributes(data->GetPointData(), output->GetPointData(), dataIds.data(), nu, "data.");
  }
  else
  {
    c.arrays.gatherAttributes(input->GetPointData(), output->GetPointData(), c.used.data(), nu, "model.");
  }
  output->GetPointData()->AddArray(c.arrays.idArray("tvModelPoint", c.used.data(), nu));
  if (this->ComputeFaceAdjacency)
  {
    const auto adjacencyStart = std::chrono::steady_clock::now();
    tetviz::extractedFaceAdjacency(*c.faces, c.ids.data(), static_cast<tetviz::Id>(k), c.neighbors, c.mark);
    vtkNew<vtkIdTypeArray> nb;
    nb->SetName("tvNeighbors");
    nb->SetNumberOfComponents(4);
    nb->SetNumberOfTuples(static_cast<vtkIdType>(k));
    std::copy(c.neighbors.begin(), c.neighbors.end(), nb->GetPointer(0));
    output->GetCellData()->AddArray(nb);
    this->AdjacencySeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - adjacencyStart).count();
  }
  this->ExtractSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  vtkFieldData* fd = output->GetFieldData();
  if (this->MeasureAccuracy)
  {
    // the output's tets over data point ids, every datum located in them
    std::vector<std::array<tetviz::Id, 4>> tets(k);
    for (std::size_t i = 0; i < k; ++i)
    {
      for (int j = 0; j < 4; ++j)
      {
        tets[i][j] = dataIds[static_cast<std::size_t>(conn[4 * i + j])];
      }
    }
    const std::string name = tvMultiresModel::stringValue(input, "tvScalarArray");
    vtkDataArray* a = name.empty() ? data->GetPointData()->GetScalars() : data->GetPointData()->GetArray(name.c_str());
    std::array<tetviz::Id, 3> dims{ { 0, 0, 0 } };
    if (auto* sg = vtkStructuredGrid::SafeDownCast(data))
    {
      int d[3];
      sg->GetDimensions(d);
      dims = { { d[0], d[1], d[2] } };
    }
    tetviz::PointsView dataPoints;
    tetviz::ScalarView dataScalars;
    std::vector<double> pointBuffer, scalarBuffer;
    tetviz::AccuracyReport report;
    const auto status = tvKernelBridge::runKernel(this, "tvMultiresExtract", [&]() {
      tvKernelBridge::viewDataSetPoints(data, dataPoints, pointBuffer);
      tvKernelBridge::viewScalars(a, 0, dataScalars, scalarBuffer);
      report = tetviz::measureAccuracy(dataPoints, dataScalars, tets, dims);
    });
    if (status != tvKernelBridge::KernelStatus::Ok)
    {
      return 0;
    }
    this->MeasuredError = report.maxError;
    this->MeasuredWarping = report.maxWarping;
    tvKernelBridge::addFieldValue(fd, "tvMeasuredError", report.maxError);
    tvKernelBridge::addFieldValue(fd, "tvMeasuredWarping", report.maxWarping);
  }
  tvKernelBridge::addFieldValue(fd, "tvError", mu);
  tvKernelBridge::addFieldValue(fd, "tvErrorPercent", 100.0 * mu);
  if (this->Focus)
  {
    tvKernelBridge::addFieldValue(fd, "tvFocusError", focusMu);
  }
  if (range)
  {
    tvKernelBridge::addFieldValue(fd, "tvTransferFunctionError", rangeMu);
  }
  this->TransferFunctionLevelError = range ? rangeMu : 0.0;
  tvKernelBridge::addFieldValue(fd, "tvNumberOfVertices", static_cast<double>(nu));
  tvKernelBridge::addFieldValue(fd, "tvNumberOfTetrahedra", static_cast<double>(k));
  this->LevelError = mu;
  this->FocusLevelError = this->Focus ? focusMu : 0.0;
  this->NumberOfOutputTetrahedra = static_cast<vtkIdType>(k);
  this->NumberOfOutputVertices = nu;
  this->UpdateProgress(1.0);
  return 1;
}
