// TetViz VTK layer: the bridge between VTK data objects and the kernel's
// zero-copy views (private header of TetViz::FiltersMesh, header-only).
//
// VTK -> kernel (no copy when the memory layout allows it):
//   tvKernelBridge::viewPoints(vtkPoints*, PointsView&, buffer)
//   tvKernelBridge::viewTets(vtkUnstructuredGrid*, TetsView&, buffer, ...)
//   tvKernelBridge::viewScalars(vtkDataArray*, component, ScalarView&, buffer)
//   tvKernelBridge::MeshBridge / makeMeshView(grid, scalars, component, bridge)
// kernel -> VTK:
//   tvKernelBridge::newPoints, newTetCells, setTets, newDoubleArray, newIdArray
//   tvKernelBridge::toUnstructuredGrid(const tetviz::TetMesh&)
// (those two in tvKernelBridgeOutput.h, included at the end) and the glue
// every TetViz filter needs:
//   tvKernelBridge::makeMonitor(vtkAlgorithm*)   progress / abort / log
//   tvKernelBridge::runKernel(vtkAlgorithm*, f)  tetviz::Error -> vtkErrorMacro
//   tvKernelBridge::copyTuples(src, ids, n)       gather tuples (cell data of split cells)
//
// Memory layout facts this relies on (checked at compile time below):
// - vtkIdType is 64-bit (VTK_USE_64BIT_IDS) so that ids survive a round trip;
// - vtkCellArray's 64-bit storage (vtkCellArray::ArrayType64 = vtkTypeInt64Array)
//   holds std::int64_t = tetviz::Id, contiguous. When every cell of a grid is a
//   VTK_TETRA, that connectivity array *is* a TetsView (4 ids per tet).
// - vtkPoints of VTK_FLOAT / VTK_DOUBLE in the standard (AOS) layout are
//   contiguous xyz triples: a PointsView.
// - any AOS vtkDataArray of an arithmetic type is a ScalarView (stride =
//   number of components, component offset), whatever the element type.
// Everything else (32-bit cell storage, SoA or implicit arrays, integer point
// coordinates, magnitudes) is converted into a buffer the caller holds.
#pragma once

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/Core.h"
#include "tetviz/mesh/InputCheck.h"
#include "tetviz/mesh/MeshView.h"

#include "vtkAOSDataArrayTemplate.h"
#include "vtkAlgorithm.h"
#include "vtkArrayDispatch.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkDataSetAttributes.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkPolyData.h"
#include "vtkRectilinearGrid.h"
#include "vtkStructuredGrid.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkSMPTools.h"
#include "vtkSetGet.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace tvKernelBridge
{
using tetviz::Id;

static_assert(sizeof(vtkIdType) == sizeof(Id), "TetViz needs VTK built with VTK_USE_64BIT_IDS");

/// Element type of vtkCellArray's 64-bit storage (vtkTypeInt64: `long long`
/// with this VTK, while tetviz::Id = std::int64_t is `long` on LP64 Linux).
using VtkInt64 = vtkCellArray::ArrayType64::ValueType;
static_assert(sizeof(VtkInt64) == sizeof(Id) && std::is_signed<VtkInt64>::value &&
    std::is_integral<VtkInt64>::value,
  "vtkCellArray 64-bit storage must have the representation of tetviz::Id (std::int64_t)");

/// The kernel's view of VTK's 64-bit ids. When the two types are distinct
/// (long long vs long, same size and representation) the pointer is
/// reinterpreted: the memory is only read through it by the kernel, after
/// VTK wrote it in another translation unit.
inline const Id* asKernelIds(const VtkInt64* p)
{
  return reinterpret_cast<const Id*>(p);
}
inline Id* asKernelIds(VtkInt64* p)
{
  return reinterpret_cast<Id*>(p);
}

// ------------------------------------------------------------------ points

/// Views the coordinates of `points`. Zero-copy (returns true) for float or
/// double points in the standard layout; otherwise converts to double into
/// `buffer` (returns false). An empty/null vtkPoints gives an empty view.
inline bool viewPoints(vtkPoints* points, tetviz::PointsView& view, std::vector<double>& buffer)
{
  view = tetviz::PointsView();
  if (!points || points->GetNumberOfPoints() == 0)
  {
    return true;
  }
  vtkDataArray* data = points->GetData();
  const Id n = points->GetNumberOfPoints();
  if (auto* f = vtkAOSDataArrayTemplate<float>::FastDownCast(data))
  {
    view = tetviz::PointsView(f->GetPointer(0), n);
    return true;
  }
  if (auto* d = vtkAOSDataArrayTemplate<double>::FastDownCast(data))
  {
    view = tetviz::PointsView(d->GetPointer(0), n);
    return true;
  }
  buffer.resize(static_cast<std::size_t>(3 * n));
  double* out = buffer.data();
  vtkSMPTools::For(0, n, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        out[3 * i + c] = data->GetComponent(i, c);
      }
    }
  });
  view = tetviz::PointsView(buffer.data(), n);
  return false;
}

// ------------------------------------------------------------------ checks

/// Throws tetviz::Error unless `cells` is well formed for `numberOfPoints`
/// points (offsets from 0, never decreasing, ending at the connectivity size;
/// ids in range; `what` names the cells). One parallel pass (issue 16).
inline void checkCells(vtkCellArray* cells, Id numberOfPoints, const char* what = "cell")
{
  if (!cells || cells->GetNumberOfCells() == 0)
  {
    return;
  }
  if (cells->IsStorage64Bit())
  {
    tetviz::checkCellArray(asKernelIds(cells->GetOffsetsArray64()->GetPointer(0)), cells->GetNumberOfCells(),
      asKernelIds(cells->GetConnectivityArray64()->GetPointer(0)), cells->GetNumberOfConnectivityIds(),
      numberOfPoints, what);
  }
  else
  {
    tetviz::checkCellArray(cells->GetOffsetsArray32()->GetPointer(0), cells->GetNumberOfCells(),
      cells->GetConnectivityArray32()->GetPointer(0), cells->GetNumberOfConnectivityIds(), numberOfPoints, what);
  }
}

/// Throws tetviz::Error unless the grid's cell structure can be indexed
/// safely: a cell type per cell and a well-formed cell array.
inline void checkGridCells(vtkUnstructuredGrid* grid)
{
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    return;
  }
  vtkUnsignedCharArray* types = grid->GetCellTypesArray();
  if (!types || types->GetNumberOfValues() != grid->GetNumberOfCells())
  {
    throw tetviz::InputError("the grid has " + std::to_string(grid->GetNumberOfCells()) + " cells but " +
      std::to_string(types ? types->GetNumberOfValues() : 0) + " cell types");
  }
  checkCells(grid->GetCells(), grid->GetNumberOfPoints());
}

/// Throws tetviz::Error naming the offending array, cell or point unless
/// `ds` can be indexed safely by VTK's filters and the kernel: point arrays
/// with one tuple per point, cell arrays with one per cell, finite point
/// coordinates (point sets), finite origin/spacing (images), coordinate
/// arrays matching the dimensions (rectilinear and structured grids), and
/// well-formed cell arrays with ids in range (unstructured grids, polydata).
/// One pass over each array; what reaches the kernel from a file, Python or
/// ParaView goes through it (tvDatasetReader, tvTetrahedralize).
inline void checkDataSet(vtkDataSet* ds);

// ------------------------------------------------------------------ tets

/// Views the point coordinates of any dataset: zero-copy through viewPoints
/// for a vtkPointSet, else (image, rectilinear grid) computed into `buffer`.
inline void viewDataSetPoints(vtkDataSet* ds, tetviz::PointsView& view, std::vector<double>& buffer)
{
  auto* pointSet = vtkPointSet::SafeDownCast(ds);
  if (pointSet && pointSet->GetPoints())
  {
    viewPoints(pointSet->GetPoints(), view, buffer);
    return;
  }
  const vtkIdType n = ds->GetNumberOfPoints();
  buffer.resize(static_cast<std::size_t>(3 * n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    ds->GetPoint(i, buffer.data() + 3 * i);
  }
  view = tetviz::PointsView(buffer.data(), n);
}

/// Views the tetrahedra of `grid`.
/// Zero-copy (returns true) when every cell is a VTK_TETRA of 4 points and the
/// cell array uses 64-bit storage: the view is the connectivity array itself.
/// Otherwise the tets are copied into `buffer` (returns false): only the
/// VTK_TETRA cells with 4 points, in cell order. `nonTetCells` (optional)
/// receives the ids of the cells that are not tetrahedra (skipped), and
/// `tetCellIds` (optional) the cell id of each viewed tet when some cells were
/// skipped (left empty when tet t is cell t).
inline bool viewTets(vtkUnstructuredGrid* grid, tetviz::TetsView& view, std::vector<Id>& buffer,
  std::vector<vtkIdType>* nonTetCells = nullptr, std::vector<vtkIdType>* tetCellIds = nullptr)
{
  view = tetviz::TetsView();
  if (nonTetCells)
  {
    nonTetCells->clear();
  }
  if (tetCellIds)
  {
    tetCellIds->clear();
  }
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    return true;
  }
  vtkCellArray* cells = grid->GetCells();
  vtkUnsignedCharArray* types = grid->GetCellTypesArray();
  const vtkIdType nCells = grid->GetNumberOfCells();
  if (!cells || !types)
  {
    return true;
  }
  if (types->GetNumberOfValues() != nCells)
  {
    checkGridCells(grid); // throws, naming the mismatch
  }
  const unsigned char* type = types->GetPointer(0);

  // Fast path: all tets, 64-bit storage, offsets 0,4,8,... (well formed by
  // construction: only the ids remain to be checked)
  const bool allTets = std::all_of(type, type + nCells, [](unsigned char t) { return t == VTK_TETRA; });
  if (allTets && cells->IsStorage64Bit() && cells->GetNumberOfConnectivityIds() == 4 * nCells &&
    cells->GetOffsetsArray64()->GetNumberOfValues() == nCells + 1)
  {
    const VtkInt64* off = cells->GetOffsetsArray64()->GetPointer(0);
    bool regular = true;
    for (vtkIdType c0 = 0; c0 <= nCells && regular; c0 += 4096) // blocks without an early exit: vectorized
    {
      const vtkIdType c1 = std::min<vtkIdType>(nCells + 1, c0 + 4096);
      bool ok = true;
      for (vtkIdType c = c0; c < c1; ++c)
      {
        ok &= off[c] == 4 * c;
      }
      regular = ok;
    }
    if (regular)
    {
      view = tetviz::TetsView(asKernelIds(cells->GetConnectivityArray64()->GetPointer(0)), nCells);
      tetviz::checkTetIds(view, grid->GetNumberOfPoints());
      return true;
    }
  }
  checkGridCells(grid); // offsets and ids are trusted below

  // Copy path.
  buffer.clear();
  buffer.reserve(static_cast<std::size_t>(4 * nCells));
  std::vector<vtkIdType> cellIds;
  bool skipped = false;
  vtkIdType npts = 0;
  const vtkIdType* pts = nullptr;
  for (vtkIdType c = 0; c < nCells; ++c)
  {
    bool isTet = type[c] == VTK_TETRA;
    if (isTet)
    {
      cells->GetCellAtId(c, npts, pts);
      isTet = npts == 4;
    }
    if (!isTet)
    {
      skipped = true;
      if (nonTetCells)
      {
        nonTetCells->push_back(c);
      }
      continue;
    }
    buffer.insert(buffer.end(), pts, pts + 4);
    cellIds.push_back(c);
  }
  if (skipped && tetCellIds)
  {
    *tetCellIds = std::move(cellIds);
  }
  view = tetviz::TetsView(buffer.data(), static_cast<Id>(buffer.size() / 4));
  return false;
}

// ------------------------------------------------------------------ scalars

/// Views one component of `array` (component < 0: the Euclidean magnitude of
/// the tuple). Zero-copy (returns true) for any arithmetic array in the
/// standard layout and a component >= 0; otherwise the values are converted
/// to double into `buffer` (returns false). Throws tetviz::Error when the
/// component is out of range.
inline bool viewScalars(vtkDataArray* array, int component, tetviz::ScalarView& view, std::vector<double>& buffer)
{
  view = tetviz::ScalarView();
  if (!array)
  {
    return true;
  }
  const int nc = array->GetNumberOfComponents();
  const Id n = array->GetNumberOfTuples();
  if (component >= nc)
  {
    throw tetviz::Error(std::string("array '") + (array->GetName() ? array->GetName() : "") + "' has " +
      std::to_string(nc) + " component(s); component " + std::to_string(component) + " requested");
  }
  if (component >= 0 && array->HasStandardMemoryLayout() && n > 0)
  {
    bool done = true;
    void* p = array->GetVoidPointer(0);
    switch (array->GetDataType())
    {
      vtkTemplateMacro(view = tetviz::ScalarView(static_cast<const VTK_TT*>(p), n, nc, component));
      default:
        done = false;
    }
    if (done)
    {
      return true;
    }
  }
  buffer.resize(static_cast<std::size_t>(n));
  double* out = buffer.data();
  vtkSMPTools::For(0, n, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
    {
      if (component >= 0)
      {
        out[i] = array->GetComponent(i, component);
      }
      else
      {
        double s = 0.0;
        for (int c = 0; c < nc; ++c)
        {
          const double v = array->GetComponent(i, c);
          s += v * v;
        }
        out[i] = std::sqrt(s);
      }
    }
  });
  view = tetviz::ScalarView(buffer.data(), n);
  return false;
}

// ------------------------------------------------------------------ whole mesh

/// A tetviz::MeshView of a VTK tetrahedral grid plus whatever buffers it
/// needed. Keep it alive while the view is used; it may be moved (the
/// buffers' storage moves with it) but not copied.
struct MeshBridge
{
  tetviz::MeshView view;
  std::vector<double> pointBuffer;
  std::vector<Id> tetBuffer;
  std::vector<double> scalarBuffer;
  /// Cells of the grid that are not VTK_TETRA (they are not in the view).
  std::vector<vtkIdType> nonTetCells;
  /// Cell id of each viewed tet; empty when tet t is cell t.
  std::vector<vtkIdType> tetCellIds;
  bool zeroCopyPoints = false;
  bool zeroCopyTets = false;
  bool zeroCopyScalars = false;

  MeshBridge() = default;
  MeshBridge(const MeshBridge&) = delete;
  MeshBridge& operator=(const MeshBridge&) = delete;
  MeshBridge(MeshBridge&&) = default;
  MeshBridge& operator=(MeshBridge&&) = default;

  vtkIdType cellOfTet(Id t) const { return this->tetCellIds.empty() ? t : this->tetCellIds[t]; }
  bool allTets() const { return this->nonTetCells.empty(); }
};

/// Fills `bridge` with a view of `grid` (its tets), its points and one
/// component of `scalars` (may be null: no scalars; component < 0: magnitude).
/// Non-tet cells are left out and listed in bridge.nonTetCells: the caller
/// decides whether that is an error. Throws tetviz::Error (naming the cell,
/// point or array) when the cell array is malformed, an id is out of range, a
/// coordinate is not finite, the scalars do not have one tuple per point, a
/// scalar is NaN or infinite or the component is out of range. With
/// forValidation, out-of-range tet ids and non-finite scalars are let through
/// for tetviz::validate() to report (it skips such tets).
inline void makeMeshView(vtkUnstructuredGrid* grid, vtkDataArray* scalars, int component, MeshBridge& bridge,
  bool forValidation = false)
{
  bridge = MeshBridge();
  if (!grid)
  {
    return;
  }
  bridge.zeroCopyPoints = viewPoints(grid->GetPoints(), bridge.view.points, bridge.pointBuffer);
  bridge.zeroCopyTets =
    viewTets(grid, bridge.view.tets, bridge.tetBuffer, &bridge.nonTetCells, &bridge.tetCellIds);
  if (scalars)
  {
    if (scalars->GetNumberOfTuples() != grid->GetNumberOfPoints())
    {
      throw tetviz::InputError(std::string("scalar array '") + (scalars->GetName() ? scalars->GetName() : "") +
        "' has " + std::to_string(scalars->GetNumberOfTuples()) + " tuples for " +
        std::to_string(grid->GetNumberOfPoints()) + " points (point data expected)");
    }
    bridge.zeroCopyScalars = viewScalars(scalars, component, bridge.view.scalars, bridge.scalarBuffer);
  }
  // Everything the kernel will index with: finite points, tet ids in range,
  // one finite scalar per point (issue 16).
  // forValidation: tetviz::validate() reports (and skips) out-of-range ids and
  // NaN scalars itself; the cell array structure and the points still must be sound.
  if (forValidation)
  {
    tetviz::checkFinitePoints(bridge.view.points);
    return;
  }
  tetviz::InputCheckOptions check;
  check.scalarName = scalars && scalars->GetName() ? scalars->GetName() : "";
  check.tetIdsChecked = true; // viewTets checked the cell array (checkGridCells)
  tetviz::checkMeshInput(bridge.view, check);
}

/// A human-readable list of the first non-tet cells, for error messages.
inline std::string describeNonTetCells(vtkUnstructuredGrid* grid, const std::vector<vtkIdType>& cells, std::size_t max = 5)
{
  std::string s = std::to_string(cells.size()) + " cell(s) are not tetrahedra (";
  for (std::size_t i = 0; i < cells.size() && i < max; ++i)
  {
    s += (i ? ", " : "") + std::string("cell ") + std::to_string(cells[i]) + " type " +
      std::to_string(grid ? grid->GetCellType(cells[i]) : -1);
  }
  if (cells.size() > max)
  {
    s += ", ...";
  }
  return s + ")";
}

// ------------------------------------------------------------------ dataset check

inline void checkDataSet(vtkDataSet* ds)
{
  if (!ds)
  {
    return;
  }
  const vtkIdType np = ds->GetNumberOfPoints();
  const vtkIdType nc = ds->GetNumberOfCells();
  auto name = [](vtkAbstractArray* a) { return std::string(a && a->GetName() ? a->GetName() : "(unnamed)"); };
  if (auto* img = vtkImageData::SafeDownCast(ds))
  {
    const double* o = img->GetOrigin();
    const double* sp = img->GetSpacing();
    for (int c = 0; c < 3; ++c)
    {
      if (!std::isfinite(o[c]) || !std::isfinite(sp[c]))
      {
        throw tetviz::InputError("the image origin or spacing is not finite");
      }
    }
  }
  else if (auto* rg = vtkRectilinearGrid::SafeDownCast(ds))
  {
    int d[3];
    rg->GetDimensions(d);
    vtkDataArray* xyz[3] = { rg->GetXCoordinates(), rg->GetYCoordinates(), rg->GetZCoordinates() };
    for (int c = 0; c < 3; ++c)
    {
      if (!xyz[c] || xyz[c]->GetNumberOfTuples() != d[c])
      {
        throw tetviz::InputError(std::string("the ") + "xyz"[c] + " coordinates of the rectilinear grid have " +
          std::to_string(xyz[c] ? xyz[c]->GetNumberOfTuples() : 0) + " values for dimension " + std::to_string(d[c]));
      }
      for (vtkIdType i = 0; i < d[c]; ++i)
      {
        if (!std::isfinite(xyz[c]->GetComponent(i, 0)))
        {
          throw tetviz::InputError(std::string("the ") + "xyz"[c] + " coordinate " + std::to_string(i) +
            " of the rectilinear grid is not finite");
        }
      }
    }
  }
  else if (auto* ps = vtkPointSet::SafeDownCast(ds))
  {
    if (auto* sg = vtkStructuredGrid::SafeDownCast(ds))
    {
      int d[3];
      sg->GetDimensions(d);
      if (static_cast<vtkIdType>(d[0]) * d[1] * d[2] != np)
      {
        throw tetviz::InputError("the structured grid has " + std::to_string(np) + " points for dimensions " +
          std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]));
      }
    }
    if (ps->GetPoints() && ps->GetPoints()->GetData() &&
      ps->GetPoints()->GetData()->GetNumberOfComponents() != 3)
    {
      throw tetviz::InputError("the points have " + std::to_string(ps->GetPoints()->GetData()->GetNumberOfComponents()) +
        " components, not 3");
    }
    tetviz::PointsView pv;
    std::vector<double> buffer;
    viewPoints(ps->GetPoints(), pv, buffer);
    tetviz::checkFinitePoints(pv);
    if (auto* ug = vtkUnstructuredGrid::SafeDownCast(ds))
    {
      checkGridCells(ug);
    }
    else if (auto* pd = vtkPolyData::SafeDownCast(ds))
    {
      checkCells(pd->GetVerts(), np, "vertex cell");
      checkCells(pd->GetLines(), np, "line");
      checkCells(pd->GetPolys(), np, "polygon");
      checkCells(pd->GetStrips(), np, "triangle strip");
    }
  }
  for (int i = 0; i < ds->GetPointData()->GetNumberOfArrays(); ++i)
  {
    vtkAbstractArray* a = ds->GetPointData()->GetAbstractArray(i);
    if (a && a->GetNumberOfTuples() != np)
    {
      throw tetviz::InputError("point array '" + name(a) + "' has " + std::to_string(a->GetNumberOfTuples()) +
        " tuples for " + std::to_string(np) + " points");
    }
  }
  for (int i = 0; i < ds->GetCellData()->GetNumberOfArrays(); ++i)
  {
    vtkAbstractArray* a = ds->GetCellData()->GetAbstractArray(i);
    if (a && a->GetNumberOfTuples() != nc)
    {
      throw tetviz::InputError("cell array '" + name(a) + "' has " + std::to_string(a->GetNumberOfTuples()) +
        " tuples for " + std::to_string(nc) + " cells");
    }
  }
}

// ------------------------------------------------------------------ algorithm glue

/// The kernel's view of an all-tet grid (zero copy where the arrays allow,
/// no scalars) with its face adjacency: what the visibility sorts and their
/// checkers need.
struct MeshWithFaces
{
  MeshBridge bridge;
  tetviz::MeshView view;
  tetviz::FaceAdjacency adj;
  explicit MeshWithFaces(vtkUnstructuredGrid* g)
  {
    makeMeshView(g, nullptr, 0, this->bridge);
    this->view = this->bridge.view;
    this->adj = tetviz::buildFaceAdjacency(this->view.tets, this->view.numberOfPoints());
  }
};

/// A Monitor forwarding progress to alg->UpdateProgress (mapped into
/// [from, to]), abort to alg->GetAbortExecute(), warnings and errors to the
/// algorithm's warning/error output, and info/debug to its debug output.
/// Use from RequestData (the calling thread) only.
inline tetviz::Monitor makeMonitor(vtkAlgorithm* alg, double from = 0.0, double to = 1.0)
{
  tetviz::Monitor m;
  m.progress = [alg, from, to](double f, const char*) { alg->UpdateProgress(from + (to - from) * f); };
  m.abort = [alg]() { return alg->GetAbortExecute() != 0; };
  m.log = [alg](tetviz::LogLevel level, const std::string& text) {
    switch (level)
    {
      case tetviz::LogLevel::Error:
        vtkErrorWithObjectMacro(alg, << text);
        break;
      case tetviz::LogLevel::Warning:
        vtkWarningWithObjectMacro(alg, << text);
        break;
      default:
        vtkDebugWithObjectMacro(alg, << text);
        break;
    }
  };
  return m;
}

/// Outcome of runKernel().
enum class KernelStatus
{
  Ok,
  Aborted, // the user aborted: leave the output empty, return 1 from RequestData
  Failed   // reported through vtkErrorMacro: return 0 from RequestData
};

/// Runs f() and turns the kernel's exceptions into VTK reporting:
/// tetviz::Aborted -> Aborted (no message), tetviz::Error / std::exception ->
/// vtkErrorWithObjectMacro(alg, context: message) and Failed.
template <class F>
KernelStatus runKernel(vtkAlgorithm* alg, const char* context, F&& f)
{
  try
  {
    f();
    return KernelStatus::Ok;
  }
  catch (const tetviz::Aborted&)
  {
    return KernelStatus::Aborted;
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorWithObjectMacro(alg, << context << ": out of memory");
    return KernelStatus::Failed;
  }
  catch (const std::exception& e)
  {
    vtkErrorWithObjectMacro(alg, << context << ": " << e.what());
    return KernelStatus::Failed;
  }
}

/// Outcome of checkScalarInput().
enum class ScalarInput
{
  Ok,
  EmptyPiece, // no points and no cells (a rank without data under MPI): empty output, no error
  Failed      // reported through vtkErrorWithObjectMacro: return 0 from RequestData
};

/// What a filter that bounds the error of a point field (tvTetraRefine,
/// tvTetraDecimate, tvMultiresBuild) checks of its input before the kernel:
/// an empty piece; the point scalars to process present with one tuple per
/// point; `component` one of theirs. `purpose` completes "the input has no
/// point scalars ..." (e.g. "to refine by").
inline ScalarInput checkScalarInput(vtkAlgorithm* alg, const char* context, vtkDataSet* input,
  vtkDataArray* scalars, int component, const char* purpose)
{
  if (input->GetNumberOfPoints() == 0 && input->GetNumberOfCells() == 0)
  {
    return ScalarInput::EmptyPiece;
  }
  if (!scalars)
  {
    vtkErrorWithObjectMacro(alg, << context << ": the input has no point scalars " << purpose
                                 << " (set the active scalars or SetInputArrayToProcess)");
    return ScalarInput::Failed;
  }
  const char* name = scalars->GetName() ? scalars->GetName() : "";
  if (scalars->GetNumberOfTuples() != input->GetNumberOfPoints())
  {
    vtkErrorWithObjectMacro(alg, << context << ": the point scalars '" << name << "' have "
                                 << scalars->GetNumberOfTuples() << " values for " << input->GetNumberOfPoints()
                                 << " points");
    return ScalarInput::Failed;
  }
  if (component < 0 || component >= scalars->GetNumberOfComponents())
  {
    vtkErrorWithObjectMacro(alg, << context << ": component " << component << " out of range (the array '" << name
                                 << "' has " << scalars->GetNumberOfComponents() << " components)");
    return ScalarInput::Failed;
  }
  return ScalarInput::Ok;
}

} // namespace tvKernelBridge

// the kernel -> VTK half
#include "tvKernelBridgeOutput.h"
