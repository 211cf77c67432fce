// Private to Filters/Multires: the model's layout (cells, cell arrays, field
// data) shared by tvMultiresBuild and tvMultiresModelReader, and its reading
// back for tvMultiresExtract and tvMultiresModelWriter.
#ifndef tvMultiresModelInternal_h
#define tvMultiresModelInternal_h

#include "tvKernelBridgeInternal.h"

#include "tetviz/multires/HistoricalModel.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>

#include <cfloat>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace tvMultiresModel
{
inline void addString(vtkFieldData* fd, const char* name, const std::string& v)
{
  vtkNew<vtkStringArray> a;
  a->SetName(name);
  a->InsertNextValue(v);
  fd->AddArray(a);
}

/// The model's tets (those with keep[t], all when keep is empty) and their
/// arrays into `output` (points and point data are the caller's), with the
/// field data every model has. Returns the tets written.
/// compact: no tvBorn/tvDies (tvMultiresExtract has them back from the
/// history arrays, tetviz::intervalsFromHistory) and 32-bit step ids.
inline vtkIdType setModel(vtkUnstructuredGrid* output, const tetviz::HistoricalModel& model,
  const std::vector<char>& keep, const std::string& scalarName, double scalarMin, double scalarMax,
  tetviz::Id numberOfInputPoints, bool compact = false)
{
  const tetviz::Id nt = model.numberOfTets();
  std::vector<tetviz::Id> tets;
  tets.reserve(static_cast<std::size_t>(4 * nt));
  vtkNew<vtkDoubleArray> born, dies;
  compact = compact && model.numberOfSteps < VTK_INT_MAX;
  vtkSmartPointer<vtkDataArray> createdBy, destroyedBy;
  if (compact)
  {
    createdBy = vtkSmartPointer<vtkIntArray>::New();
    destroyedBy = vtkSmartPointer<vtkIntArray>::New();
  }
  else
  {
    createdBy = vtkSmartPointer<vtkIdTypeArray>::New();
    destroyedBy = vtkSmartPointer<vtkIdTypeArray>::New();
  }
  createdBy->Allocate(static_cast<vtkIdType>(nt));
  destroyedBy->Allocate(static_cast<vtkIdType>(nt));
  born->SetName("tvBorn");
  dies->SetName("tvDies");
  createdBy->SetName("tvCreatedBy");
  destroyedBy->SetName("tvDestroyedBy");
  for (tetviz::Id t = 0; t < nt; ++t)
  {
    if (!keep.empty() && !keep[t])
    {
      continue;
    }
    const auto& c = model.tets[t];
    tets.insert(tets.end(), c.begin(), c.end());
    if (!compact)
    {
      born->InsertNextValue(model.born[t]);
      dies->InsertNextValue(std::min(model.dies[t], DBL_MAX));
    }
    createdBy->InsertNextTuple1(static_cast<double>(model.createdBy[t]));
    destroyedBy->InsertNextTuple1(static_cast<double>(model.destroyedBy[t]));
  }
  tvKernelBridge::setTets(output, tets);
  if (!compact)
  {
    output->GetCellData()->AddArray(born);
    output->GetCellData()->AddArray(dies);
  }
  output->GetCellData()->AddArray(createdBy);
  output->GetCellData()->AddArray(destroyedBy);
  vtkFieldData* fd = output->GetFieldData();
  addString(fd, "tvMultiresMethod", model.refinement ? "refine" : "decimate");
  addString(fd, "tvScalarArray", scalarName);
  vtkNew<vtkDoubleArray> sr;
  sr->SetName("tvScalarRange");
  sr->InsertNextValue(scalarMin);
  sr->InsertNextValue(scalarMax);
  fd->AddArray(sr);
  tvKernelBridge::addFieldValue(fd, "tvRange", model.scalarRange);
  tvKernelBridge::addFieldValue(fd, "tvDiagonal", model.diagonal);
  tvKernelBridge::addFieldValue(fd, "tvFinestError", model.finest);
  tvKernelBridge::addFieldValue(fd, "tvCoarsestError", model.coarsest);
  tvKernelBridge::addFieldValue(fd, "tvNumberOfSteps", static_cast<double>(model.numberOfSteps));
  tvKernelBridge::addFieldValue(fd, "tvNumberOfInputPoints", static_cast<double>(numberOfInputPoints));
  fd->AddArray(tvKernelBridge::newDoubleArray("tvStepAccuracy", model.stepAccuracy));
  return static_cast<vtkIdType>(tets.size() / 4);
}

inline std::vector<tetviz::Id> idValues(vtkDataArray* a)
{
  std::vector<tetviz::Id> v(static_cast<std::size_t>(a->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    v[i] = static_cast<tetviz::Id>(a->GetComponent(i, 0));
  }
  return v;
}

/// The history arrays of a model (empty message: found; else what is missing).
struct History
{
  std::vector<tetviz::Id> createdBy, destroyedBy;
  std::vector<double> stepAccuracy;
  bool refinement = true;
};

inline std::string readHistory(vtkUnstructuredGrid* input, History& h)
{
  vtkDataArray* createdBy = input->GetCellData()->GetArray("tvCreatedBy");
  vtkDataArray* destroyedBy = input->GetCellData()->GetArray("tvDestroyedBy");
  vtkDataArray* steps = vtkDataArray::SafeDownCast(input->GetFieldData()->GetAbstractArray("tvStepAccuracy"));
  auto* method = vtkStringArray::SafeDownCast(input->GetFieldData()->GetAbstractArray("tvMultiresMethod"));
  if (!createdBy || !destroyedBy || !steps || !method || method->GetNumberOfValues() < 1 ||
    createdBy->GetNumberOfTuples() != input->GetNumberOfCells() ||
    destroyedBy->GetNumberOfTuples() != input->GetNumberOfCells())
  {
    return "the model's history (tvCreatedBy, tvDestroyedBy cell arrays, tvStepAccuracy and tvMultiresMethod field "
           "data) is missing; rebuild the model with tvMultiresBuild";
  }
  const std::string how = method->GetValue(0);
  if (how != "refine" && how != "decimate")
  {
    return "unknown tvMultiresMethod '" + how + "'";
  }
  h.refinement = how == "refine";
  h.stepAccuracy.resize(static_cast<std::size_t>(steps->GetNumberOfTuples()));
  for (vtkIdType k = 0; k < steps->GetNumberOfTuples(); ++k)
  {
    h.stepAccuracy[k] = steps->GetComponent(k, 0);
  }
  h.createdBy = idValues(createdBy);
  h.destroyedBy = idValues(destroyedBy);
  return std::string();
}

inline double fieldValue(vtkUnstructuredGrid* g, const char* name, double fallback)
{
  vtkDataArray* a = vtkDataArray::SafeDownCast(g->GetFieldData()->GetAbstractArray(name));
  return a && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : fallback;
}

inline std::string stringValue(vtkDataSet* g, const char* name)
{
  auto* a = vtkStringArray::SafeDownCast(g->GetFieldData()->GetAbstractArray(name));
  return a && a->GetNumberOfValues() > 0 ? a->GetValue(0) : std::string();
}

/// The fingerprint of the data a model is built from (tvDataFingerprint):
/// 64-bit FNV-1a over every point's coordinates and then every scalar
/// (component 0), as doubles in point order; 16 hex digits.
inline std::string dataFingerprint(vtkDataSet* data, vtkDataArray* scalars)
{
  std::uint64_t h = 14695981039346656037ull;
  auto mix = [&h](double v) {
    if (v == 0.0)
      v = 0.0; // -0 and +0 alike
    unsigned char b[sizeof(double)];
    std::memcpy(b, &v, sizeof(double));
    for (unsigned char c : b)
    {
      h ^= c;
      h *= 1099511628211ull;
    }
  };
  const vtkIdType n = data->GetNumberOfPoints();
  double x[3];
  for (vtkIdType i = 0; i < n; ++i)
  {
    data->GetPoint(i, x);
    mix(x[0]);
    mix(x[1]);
    mix(x[2]);
  }
  for (vtkIdType i = 0; scalars && i < scalars->GetNumberOfTuples(); ++i)
  {
    mix(scalars->GetComponent(i, 0));
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

/// Whether `data` is the dataset `model` was built from: its point count,
/// the model's scalar array (tvScalarArray) and, when the model has one, its
/// fingerprint (points and scalars). Empty: it is; else why not (one line).
inline std::string checkData(vtkUnstructuredGrid* model, vtkDataSet* data)
{
  std::ostringstream e;
  const double n = fieldValue(model, "tvNumberOfInputPoints", -1.0);
  if (n >= 0 && static_cast<double>(data->GetNumberOfPoints()) != n)
  {
    e << "the model was built from other data than the one it is applied to: the model's data had " << n
      << " points, this one has " << data->GetNumberOfPoints();
    return e.str();
  }
  const std::string name = stringValue(model, "tvScalarArray");
  vtkDataArray* scalars = name.empty() ? data->GetPointData()->GetScalars() : data->GetPointData()->GetArray(name.c_str());
  if (!scalars || scalars->GetNumberOfTuples() != data->GetNumberOfPoints())
  {
    e << "the model was built from other data than the one it is applied to: the data has no point array '" << name
      << "' (the scalars the model was built on)";
    return e.str();
  }
  const std::string stored = stringValue(model, "tvDataFingerprint");
  if (!stored.empty())
  {
    const std::string here = dataFingerprint(data, scalars);
    if (here != stored)
    {
      e << "the model was built from other data than the one it is applied to: same point count (" 
        << data->GetNumberOfPoints() << ") but other points or '" << name << "' values (fingerprint " << here
        << ", the model's " << stored << ")";
      return e.str();
    }
  }
  return std::string();
}
} // namespace tvMultiresModel

#endif
