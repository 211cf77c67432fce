#include "tvIntervalTreeContour.h"

#include "tvKernelBridgeInternal.h"
#include "tvTetrahedralize.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Gradient.h"
#include "tetviz/mesh/MemoryBudget.h"
#include "tetviz/contour/IntervalTree.h"
#include "tetviz/contour/MarchingTetrahedra.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>

vtkStandardNewMacro(tvIntervalTreeContour);

struct tvIntervalTreeContour::Cache
{
  // key
  vtkDataSet* Input = nullptr;
  vtkMTimeType InputMTime = 0;
  vtkDataArray* InputScalars = nullptr;
  vtkMTimeType ScalarsMTime = 0;
  int TetsPerHex = 0;
  // the tetrahedral complex and its kernel view
  vtkSmartPointer<vtkUnstructuredGrid> Tets;
  vtkDataArray* Scalars = nullptr;
  tvKernelBridge::MeshBridge Bridge;
  // search structures, built on demand
  tetviz::EdgeTable Edges;
  bool HaveEdges = false;
  tetviz::FaceAdjacency Adjacency;
  bool HaveAdjacency = false;
  std::vector<double> Gradients;
  bool HaveGradients = false;
  tetviz::IntervalTree Tree;
  bool HaveTree = false;
  // isovalues extracted by the direct scan so far (lazy build)
  long long DirectIsovalues = 0;
  double DirectSeconds = 0.0;
  // the tets the edge table and the adjacency were built on (kept for a new field)
  vtkDataArray* CellsArray = nullptr;
  vtkMTimeType CellsMTime = 0;
  vtkMTimeType PointsMTime = 0;
  // the extractor keeps its vertex-numbering scratch between executions
  std::unique_ptr<tetviz::MarchingTetrahedra> Extractor;
  bool ExtractorAdjacency = false;
};

tvIntervalTreeContour::tvIntervalTreeContour()
  : ContourValues(vtkContourValues::New())
{
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

tvIntervalTreeContour::~tvIntervalTreeContour()
{
  this->ContourValues->Delete();
}

void tvIntervalTreeContour::ReleaseCache()
{
  this->Cached.reset();
}

vtkMTimeType tvIntervalTreeContour::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->ContourValues->GetMTime());
}

void tvIntervalTreeContour::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  this->ContourValues->PrintSelf(os, indent.GetNextIndent());
  os << indent << "ComputeNormals: " << this->ComputeNormals << "\n";
  os << indent << "NormalMode: " << this->GetNormalModeAsString() << "\n";
  os << indent << "InterpolateAttributes: " << this->InterpolateAttributes << "\n";
  os << indent << "UseIntervalTree: " << this->UseIntervalTree << "\n";
  os << indent << "UseAdjacency: " << this->UseAdjacency << "\n";
  os << indent << "TetsPerHex: " << this->TetsPerHex << "\n";
  os << indent << "ShortestDiagonal: " << this->ShortestDiagonal << "\n";
  os << indent << "LazyBuildIsovalues: " << this->LazyBuildIsovalues << "\n";
  os << indent << "BuildSecondsPerTet: " << this->BuildSecondsPerTet << "\n";
}

int tvIntervalTreeContour::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

namespace
{
bool allTets(vtkUnstructuredGrid* ug)
{
  if (!ug || ug->GetNumberOfCells() == 0)
    return ug != nullptr;
  vtkUnsignedCharArray* types = ug->GetCellTypesArray();
  const vtkIdType n = ug->GetNumberOfCells();
  if (!types || types->GetNumberOfValues() != n)
    return false; // tvTetrahedralize's checks name the problem
  const unsigned char* t = types->GetPointer(0);
  return std::all_of(t, t + n, [](unsigned char x) { return x == VTK_TETRA; });
}

// the automatic lazy-build rule's prediction: the last full build's rate
std::atomic<double> MeasuredBuildSecondsPerTet{ 0.6e-6 };

double seconds(std::chrono::steady_clock::time_point a)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}
} // namespace

double tvIntervalTreeContour::GetDirectScanSeconds() const
{
  return this->Cached ? this->Cached->DirectSeconds : 0.0;
}

int tvIntervalTreeContour::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  if (!input)
  {
    vtkErrorMacro("no input");
    return 0;
  }
  if (input->GetNumberOfCells() == 0)
  {
    // An empty piece (a rank without data in a parallel run; its point data
    // may have no arrays at all): an empty output, no error.
    output->Initialize();
    return 1;
  }
  vtkDataArray* inScalars = this->GetInputArrayToProcess(0, inputVector);
  if (!inScalars)
  {
    vtkInformation* arrayInfo = this->GetInputArrayInformation(0);
    const char* wanted = arrayInfo && arrayInfo->Has(vtkDataObject::FIELD_NAME())
      ? arrayInfo->Get(vtkDataObject::FIELD_NAME())
      : nullptr;
    if (wanted && *wanted)
    {
      vtkErrorMacro("the input has no point scalars to contour: no point array \"" << wanted << "\"");
    }
    else
    {
      vtkErrorMacro("the input has no point scalars to contour (set the active scalars or SetInputArrayToProcess)");
    }
    return 0;
  }
  const int numValues = static_cast<int>(this->ContourValues->GetNumberOfContours());
  if (input->GetNumberOfCells() == 0 || numValues == 0)
  {
    return 1;
  }

  const auto tBuild = std::chrono::steady_clock::now();
  // ---------------------------------------------------------------- cache
  Cache* c = this->Cached.get();
  const bool hit = c && c->Input == input && c->InputMTime == input->GetMTime() && c->InputScalars == inScalars &&
    c->ScalarsMTime == inScalars->GetMTime() && c->TetsPerHex == this->TetsPerHex;
  if (!hit)
  {
    // a new field on the same tets (same connectivity and points, e.g. a new
    // time step): the edge table and the face adjacency stay valid
    std::unique_ptr<Cache> old = std::move(this->Cached);
    this->Cached.reset(new Cache);
    c = this->Cached.get();
    vtkUnstructuredGrid* sameUg = vtkUnstructuredGrid::SafeDownCast(input);
    if (old && old->Tets.GetPointer() == sameUg && sameUg && sameUg->GetCells() && sameUg->GetPoints() &&
      old->CellsArray == sameUg->GetCells()->GetConnectivityArray() &&
      old->CellsMTime == sameUg->GetCells()->GetMTime() && old->PointsMTime == sameUg->GetPoints()->GetMTime())
    {
      c->Edges = std::move(old->Edges);
      c->HaveEdges = old->HaveEdges;
      c->Adjacency = std::move(old->Adjacency);
      c->HaveAdjacency = old->HaveAdjacency;
    }
    old.reset();
    c->Input = input;
    c->InputMTime = input->GetMTime();
    c->InputScalars = inScalars;
    c->ScalarsMTime = inScalars->GetMTime();
    c->TetsPerHex = this->TetsPerHex;
    vtkUnstructuredGrid* ug = vtkUnstructuredGrid::SafeDownCast(input);
    if (ug && allTets(ug))
    {
      c->Tets = ug;
      c->Scalars = inScalars;
    }
    else
    {
      vtkWarningMacro("the input (" << input->GetClassName()
                                    << ") is not a grid of tetrahedra: tetrahedralizing it with tvTetrahedralize ("
                                    << this->TetsPerHex << " per hexahedron)");
      vtkNew<tvTetrahedralize> tet;
      tet->SetInputData(input);
      tet->SetTetsPerHex(this->TetsPerHex);
      tet->Update();
      c->Tets = tet->GetOutput();
      if (!c->Tets || c->Tets->GetNumberOfCells() == 0)
      {
        vtkErrorMacro("tetrahedralization of the input failed");
        this->Cached.reset();
        return 0;
      }
      vtkPointData* pd = c->Tets->GetPointData();
      c->Scalars = inScalars->GetName() ? pd->GetArray(inScalars->GetName()) : pd->GetScalars();
      if (!c->Scalars)
      {
        vtkErrorMacro("the scalars were lost in tetrahedralization");
        this->Cached.reset();
        return 0;
      }
    }
    if (c->Tets->GetCells() && c->Tets->GetPoints())
    {
      c->CellsArray = c->Tets->GetCells()->GetConnectivityArray();
      c->CellsMTime = c->Tets->GetCells()->GetMTime();
      c->PointsMTime = c->Tets->GetPoints()->GetMTime();
    }
    try
    {
      tvKernelBridge::makeMeshView(c->Tets, c->Scalars, 0, c->Bridge);
    }
    catch (const tetviz::Error& e)
    {
      vtkErrorMacro(<< e.what());
      this->Cached.reset();
      return 0;
    }
    ++this->NumberOfTreeBuilds;
  }

  const tetviz::Monitor monitor = tvKernelBridge::makeMonitor(this);
  const tetviz::MeshView& mesh = c->Bridge.view;
  std::vector<double> values(static_cast<size_t>(numValues));
  for (int i = 0; i < numValues; ++i)
    values[i] = this->ContourValues->GetValue(i);

  // The kernel writes straight into the output arrays (one block per
  // isovalue, the arrays growing with each): no intermediate copy.
  const int ptype = c->Tets->GetPoints() ? c->Tets->GetPoints()->GetDataType() : VTK_DOUBLE;
  const bool floatPoints = ptype == VTK_FLOAT;
  vtkNew<vtkPoints> points;
  points->SetDataType(floatPoints ? VTK_FLOAT : VTK_DOUBLE);
  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> conn;
  vtkNew<vtkIdTypeArray> source;
  source->SetName("tvSourceCell");
  vtkNew<vtkIntArray> which;
  which->SetName("tvContourIndex");
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  std::vector<tetviz::IsoVertexSource> sources;
  static_assert(sizeof(vtkIdType) == sizeof(tetviz::Id), "vtkIdType and tetviz::Id must have the same size");

  struct Sink : public tetviz::IsosurfaceSink
  {
    // n tuples, keeping the existing ones (SetNumberOfTuples alone would
    // reallocate without copying when it grows); geometric growth over
    // several contour values
    static void grow(vtkDataArray* a, vtkIdType n)
    {
      const vtkIdType have = a->GetNumberOfTuples();
      if (n > have && have > 0)
      {
        a->Resize(std::max(n, 2 * have));
      }
      a->SetNumberOfTuples(n);
    }

    vtkDataArray* Points;
    bool Float;
    vtkIdTypeArray* Offsets;
    vtkIdTypeArray* Conn;
    vtkIdTypeArray* Source;
    vtkIntArray* Which;
    vtkFloatArray* Normals; // null: none
    std::vector<tetviz::IsoVertexSource>* Sources; // null: none
    vtkIdType NumPoints = 0;
    vtkIdType NumTris = 0;
    // Resource limit (issue 16): a sweep of many isovalues grows the output
    // without bound; each block is checked against the memory budget before
    // it is allocated (the arrays grow geometrically: up to twice the size).
    double BytesPerTriangle = 0;
    double BytesPerVertex = 0;
    std::int32_t NumValues = 0;
    std::uint64_t Budget = 0;

    void checkBudget(std::int32_t j, tetviz::Id nTri, tetviz::Id nV) const
    {
      const double need = 2.0 * (double(this->NumTris + nTri) * this->BytesPerTriangle +
                                  double(this->NumPoints + nV) * this->BytesPerVertex);
      if (need <= double(this->Budget))
        return;
      char buf[256];
      std::snprintf(buf, sizeof buf,
        "the isosurfaces of the first %d of %d isovalues need %.1f GiB (%lld triangles), more than the memory "
        "limit of %.1f GiB (TETVIZ_MEMORY_LIMIT_MB, default the physical memory): ask for fewer isovalues",
        int(j) + 1, int(this->NumValues), need / 1073741824.0, static_cast<long long>(this->NumTris + nTri),
        double(this->Budget) / 1073741824.0);
      throw tetviz::Error(buf);
    }

    tetviz::IsosurfaceBlock allocate(std::int32_t j, tetviz::Id nTri, tetviz::Id nV) override
    {
      this->checkBudget(j, nTri, nV);
      const vtkIdType t0 = this->NumTris, v0 = this->NumPoints;
      this->NumTris += nTri;
      this->NumPoints += nV;
      grow(this->Points, this->NumPoints);
      grow(this->Offsets, this->NumTris + 1);
      grow(this->Conn, 3 * this->NumTris);
      grow(this->Source, this->NumTris);
      grow(this->Which, this->NumTris);
      int* w = this->Which->GetPointer(0);
      std::fill(w + t0, w + this->NumTris, static_cast<int>(j));
      tetviz::IsosurfaceBlock b;
      if (this->Float)
        b.pointsFloat = static_cast<float*>(this->Points->GetVoidPointer(0)) + 3 * v0;
      else
        b.points = static_cast<double*>(this->Points->GetVoidPointer(0)) + 3 * v0;
      b.triangles = reinterpret_cast<tetviz::Id*>(this->Conn->GetPointer(0)) + 3 * t0;
      b.vertexBase = v0;
      b.triangleTet = reinterpret_cast<tetviz::Id*>(this->Source->GetPointer(0)) + t0;
      b.offsets = reinterpret_cast<tetviz::Id*>(this->Offsets->GetPointer(0)) + t0;
      b.offsetBase = 3 * t0;
      if (this->Normals)
      {
        grow(this->Normals, this->NumPoints);
        b.normalsFloat = this->Normals->GetPointer(0) + 3 * v0;
      }
      if (this->Sources)
      {
        this->Sources->resize(static_cast<size_t>(this->NumPoints));
        b.sources = this->Sources->data() + v0;
      }
      return b;
    }
  } sink;
  sink.Points = points->GetData();
  sink.Float = floatPoints;
  sink.Offsets = offsets;
  sink.Conn = conn;
  sink.Source = source;
  sink.Which = which;
  sink.Normals = this->ComputeNormals ? normals.GetPointer() : nullptr;
  sink.Sources = this->InterpolateAttributes ? &sources : nullptr;
  sink.NumValues = static_cast<std::int32_t>(numValues);
  sink.Budget = tetviz::memoryBudget();
  {
    // the output arrays above, then the interpolated point arrays and the
    // copied cell arrays
    double pointComponents = 0, cellComponents = 0;
    if (this->InterpolateAttributes)
    {
      vtkPointData* pd = c->Tets->GetPointData();
      for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
        pointComponents += pd->GetArray(a) ? pd->GetArray(a)->GetNumberOfComponents() : 0;
      vtkCellData* cd = c->Tets->GetCellData();
      for (int a = 0; a < cd->GetNumberOfArrays(); ++a)
        cellComponents += cd->GetArray(a) ? cd->GetArray(a)->GetNumberOfComponents() : 0;
    }
    sink.BytesPerVertex = (floatPoints ? 12.0 : 24.0) + (this->ComputeNormals ? 12.0 : 0.0) +
      (this->InterpolateAttributes ? double(sizeof(tetviz::IsoVertexSource)) : 0.0) + 8.0 * pointComponents;
    sink.BytesPerTriangle = 3 * 8.0 + 8.0 + 8.0 + 4.0 + 8.0 * cellComponents;
  }
  offsets->SetNumberOfValues(1);
  offsets->SetValue(0, 0);

  tetviz::MarchingTetrahedraStats stats;
  // lazy build: the first isovalues of a mesh and field by the direct scan
  bool direct = this->UseIntervalTree && !c->HaveTree;
  if (direct && this->LazyBuildIsovalues >= 0)
  {
    direct = c->DirectIsovalues + numValues <= static_cast<long long>(this->LazyBuildIsovalues);
  }
  else if (direct)
  {
    // ski rental: keep scanning while the scans so far cost less than a build
    const double perTet =
      this->BuildSecondsPerTet >= 0 ? this->BuildSecondsPerTet : MeasuredBuildSecondsPerTet.load();
    direct = c->DirectSeconds < perTet * static_cast<double>(mesh.numberOfTets());
  }
  this->LastDirect = direct;
  const auto status = tvKernelBridge::runKernel(this, "isosurface", [&]() {
    if (direct)
    {
      this->LastBuildSeconds = 0.0;
      const auto tExtract = std::chrono::steady_clock::now();
      tetviz::DirectExtractOptions o;
      o.mt.useAdjacency = this->UseAdjacency;
      o.mt.computeSources = this->InterpolateAttributes;
      o.mt.shortestDiagonal = this->ShortestDiagonal;
      o.mt.normalMode = this->NormalMode == TRIANGLE_AVERAGE ? tetviz::NormalMode::TriangleAverage
                                                             : tetviz::NormalMode::VertexGradients;
      o.normals = this->ComputeNormals;
      o.gradients = c->HaveGradients ? &c->Gradients : nullptr;
      stats = tetviz::extractDirect(mesh, values, sink, o, monitor);
      c->DirectIsovalues += numValues;
      this->LastExtractSeconds = seconds(tExtract);
      c->DirectSeconds += this->LastExtractSeconds;
      return;
    }
    const auto tBuilds = std::chrono::steady_clock::now();
    const bool fullBuild = !c->HaveEdges && (!this->UseAdjacency || !c->HaveAdjacency) && this->UseIntervalTree &&
      !c->HaveTree;
    if (!c->HaveEdges)
    {
      c->Edges = tetviz::buildEdgeTable(mesh.tets, mesh.numberOfPoints(), monitor);
      c->HaveEdges = true;
    }
    if (this->UseAdjacency && !c->HaveAdjacency)
    {
      c->Adjacency = tetviz::buildFaceAdjacency(mesh.tets, mesh.numberOfPoints(), monitor);
      c->HaveAdjacency = true;
    }
    const bool triangleAverage = this->NormalMode == TRIANGLE_AVERAGE;
    if (this->ComputeNormals && !triangleAverage && !c->HaveGradients)
    {
      c->Gradients = tetviz::vertexGradients(mesh, {}, monitor);
      c->HaveGradients = true;
    }
    if (this->UseIntervalTree && !c->HaveTree)
    {
      c->Tree.build(mesh, monitor);
      c->HaveTree = true;
      ++this->NumberOfSearchBuilds;
      if (c->Tree.stats().skippedIntervals > 0)
      {
        vtkWarningMacro(<< c->Tree.stats().skippedIntervals << " cells have a NaN scalar and are skipped");
      }
    }
    this->LastBuildSeconds = seconds(tBuild);
    if (fullBuild && mesh.numberOfTets() > 0)
    {
      MeasuredBuildSecondsPerTet = seconds(tBuilds) / static_cast<double>(mesh.numberOfTets());
    }
    if (c->HaveTree)
    {
      this->TreeNodes = c->Tree.numberOfNodes();
      this->TreeDepth = c->Tree.depth();
      this->TreeMemory = c->Tree.memoryBytes();
    }

    const auto tExtract = std::chrono::steady_clock::now();
    if (!c->Extractor || c->ExtractorAdjacency != this->UseAdjacency)
    {
      c->Extractor.reset(
        new tetviz::MarchingTetrahedra(mesh, c->Edges, this->UseAdjacency ? &c->Adjacency : nullptr));
      c->ExtractorAdjacency = this->UseAdjacency;
    }
    tetviz::MarchingTetrahedra& mt = *c->Extractor;
    mt.setGradients(this->ComputeNormals && !triangleAverage ? &c->Gradients : nullptr);
    tetviz::MarchingTetrahedraOptions o = mt.options();
    o.normalMode = triangleAverage ? tetviz::NormalMode::TriangleAverage : tetviz::NormalMode::VertexGradients;
    o.computeSources = this->InterpolateAttributes;
    o.shortestDiagonal = this->ShortestDiagonal;
    mt.setOptions(o);
    stats = this->UseIntervalTree ? mt.extract(values, c->Tree, sink, monitor) : mt.extract(values, sink, monitor);
    this->LastExtractSeconds = seconds(tExtract);
  });
  if (status == tvKernelBridge::KernelStatus::Failed)
  {
    return 0;
  }
  if (status == tvKernelBridge::KernelStatus::Aborted)
  {
    return 1;
  }
  this->LastActiveCells = stats.cellsProcessed;
  if (stats.skippedNaN > 0 && (!this->UseIntervalTree || direct))
  {
    vtkWarningMacro(<< stats.skippedNaN << " cells have a NaN scalar and are skipped");
  }

  // ---------------------------------------------------------------- output
  const vtkIdType np = sink.NumPoints;
  const vtkIdType nt = sink.NumTris;
  if (numValues > 1) // the arrays grew geometrically: give the spare capacity back
  {
    for (vtkDataArray* a : { points->GetData(), static_cast<vtkDataArray*>(offsets.GetPointer()),
           static_cast<vtkDataArray*>(conn.GetPointer()), static_cast<vtkDataArray*>(source.GetPointer()),
           static_cast<vtkDataArray*>(which.GetPointer()), static_cast<vtkDataArray*>(normals.GetPointer()) })
      a->Squeeze();
  }
  output->SetPoints(points);
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, conn);
  output->SetPolys(polys);
  // source tets -> input cells (the identity for a grid of tets)
  const auto& bridge = c->Bridge;
  if (!bridge.tetCellIds.empty())
  {
    vtkIdType* src = source->GetPointer(0);
    vtkSMPTools::For(0, nt, [&](vtkIdType b, vtkIdType e) {
      for (vtkIdType t = b; t < e; ++t)
        src[t] = bridge.cellOfTet(src[t]);
    });
  }
  output->GetCellData()->AddArray(source);
  output->GetCellData()->AddArray(which);

  if (this->InterpolateAttributes && !sources.empty())
  {
    vtkPointData* inPD = c->Tets->GetPointData();
    vtkPointData* outPD = output->GetPointData();
    for (int a = 0; a < inPD->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* in = inPD->GetArray(a);
      if (!in)
        continue;
      vtkSmartPointer<vtkDataArray> out;
      out.TakeReference(in->NewInstance());
      out->SetName(in->GetName());
      out->SetNumberOfComponents(in->GetNumberOfComponents());
      out->SetNumberOfTuples(np);
      const int nc = in->GetNumberOfComponents();
      vtkSMPTools::For(0, np, [&](vtkIdType b, vtkIdType e) {
        for (vtkIdType v = b; v < e; ++v)
        {
          const tetviz::IsoVertexSource& s = sources[v];
          for (int k = 0; k < nc; ++k)
          {
            const double x = in->GetComponent(s.a, k), y = in->GetComponent(s.b, k);
            out->SetComponent(v, k, x + s.t * (y - x));
          }
        }
      });
      outPD->AddArray(out);
      if (in == inPD->GetScalars())
        outPD->SetActiveScalars(out->GetName());
    }
  }
  if (this->ComputeNormals && np > 0)
  {
    output->GetPointData()->SetNormals(normals);
  }
  return 1;
}

const char* tvIntervalTreeContour::GetNormalModeAsString() const
{
  return this->NormalMode == TRIANGLE_AVERAGE ? "TriangleAverage" : "VertexGradients";
}
