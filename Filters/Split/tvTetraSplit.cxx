// tvTetraSplit: the explicitly split mesh of thesis chapter 4 (see the header).
#include "tvTetraSplit.h"

#include "tvKernelBridgeInternal.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/Geometry.h"
#include "tetviz/split/TetSplit.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPThreadLocal.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <vector>

vtkStandardNewMacro(tvTetraSplit);

tvTetraSplit::tvTetraSplit()
  : ContourValues(vtkContourValues::New())
{
  this->SetNumberOfOutputPorts(2);
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

tvTetraSplit::~tvTetraSplit()
{
  this->ContourValues->Delete();
}

vtkMTimeType tvTetraSplit::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->ContourValues->GetMTime());
}

vtkPolyData* tvTetraSplit::GetFacetsOutput()
{
  return vtkPolyData::SafeDownCast(this->GetOutputDataObject(1));
}

void tvTetraSplit::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  this->ContourValues->PrintSelf(os, indent.GetNextIndent());
  os << indent << "GenerateFacets: " << this->GenerateFacets << "\n";
  os << indent << "InterpolateAttributes: " << this->InterpolateAttributes << "\n";
}

int tvTetraSplit::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

int tvTetraSplit::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkUnstructuredGrid" : "vtkPolyData");
  return 1;
}

namespace
{
using tetviz::Id;

int localEdge(int a, int b)
{
  static const int k[4][4] = { { -1, 0, 1, 2 }, { 0, -1, 3, 4 }, { 1, 3, -1, 5 }, { 2, 4, 5, -1 } };
  return k[a][b];
}

bool isNaN(double x)
{
  return x != x;
}

vtkSmartPointer<vtkCellArray> newCells(std::vector<vtkIdType>& offsets, std::vector<vtkIdType>& conn)
{
  vtkNew<vtkIdTypeArray> off;
  off->SetNumberOfValues(static_cast<vtkIdType>(offsets.size()));
  std::copy(offsets.begin(), offsets.end(), off->GetPointer(0));
  vtkNew<vtkIdTypeArray> cn;
  cn->SetNumberOfValues(static_cast<vtkIdType>(conn.size()));
  std::copy(conn.begin(), conn.end(), cn->GetPointer(0));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(off, cn);
  return cells;
}
} // namespace

int tvTetraSplit::RequestData(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  vtkPolyData* facetsOut = vtkPolyData::GetData(outputVector, 1);
  this->NumberOfSplitTets = this->NumberOfPieces = this->NumberOfNewPoints = this->NumberOfFacets = 0;
  if (!input || !output)
  {
    vtkErrorMacro("tvTetraSplit: no input");
    return 0;
  }
  if (input->GetNumberOfCells() == 0)
  {
    // An empty piece (a rank without data in a parallel run, whose point
    // data may lack the array): passed through, no error.
    output->ShallowCopy(input);
    return 1;
  }
  vtkDataArray* scalars = this->GetInputArrayToProcess(0, inputVector);
  if (!scalars)
  {
    vtkInformation* arrayInfo = this->GetInputArrayInformation(0);
    const char* wanted = arrayInfo && arrayInfo->Has(vtkDataObject::FIELD_NAME())
      ? arrayInfo->Get(vtkDataObject::FIELD_NAME())
      : nullptr;
    if (wanted && *wanted)
    {
      vtkErrorMacro("tvTetraSplit: the input has no point scalars to split by: no point array \"" << wanted << "\"");
    }
    else
    {
      vtkErrorMacro("tvTetraSplit: the input has no point scalars to split by (set the active scalars or "
                    "SetInputArrayToProcess)");
    }
    return 0;
  }
  if (input->GetNumberOfCells() == 0)
  {
    output->ShallowCopy(input);
    return 1;
  }
  tvKernelBridge::MeshBridge bridge;
  try
  {
    tvKernelBridge::makeMeshView(input, scalars, 0, bridge);
  }
  catch (const tetviz::Error& e)
  {
    vtkErrorMacro("tvTetraSplit: " << e.what());
    return 0;
  }
  if (!bridge.allTets())
  {
    vtkErrorMacro("tvTetraSplit: the input must be made of tetrahedra only: "
      << tvKernelBridge::describeNonTetCells(input, bridge.nonTetCells)
      << "; tetrahedralize it first (tvTetrahedralize)");
    return 0;
  }
  const tetviz::MeshView& mesh = bridge.view;
  const Id nt = mesh.numberOfTets();
  const Id np = mesh.numberOfPoints();

  // the sorted distinct values
  std::vector<double> values;
  for (vtkIdType i = 0; i < this->ContourValues->GetNumberOfContours(); ++i)
  {
    const double v = this->ContourValues->GetValue(static_cast<int>(i));
    if (!isNaN(v))
    {
      values.push_back(v);
    }
  }
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  const int nv = static_cast<int>(values.size());

  tetviz::EdgeTable edges;
  tetviz::FaceAdjacency adjacency;
  std::vector<double> f(static_cast<std::size_t>(np));
  const tetviz::Monitor monitor = tvKernelBridge::makeMonitor(this, 0.0, 0.3);
  const auto status = tvKernelBridge::runKernel(this, "tvTetraSplit", [&]() {
    edges = tetviz::buildEdgeTable(mesh.tets, np, monitor);
    if (this->GenerateFacets)
    {
      adjacency = tetviz::buildFaceAdjacency(mesh.tets, np, monitor);
    }
  });
  if (status != tvKernelBridge::KernelStatus::Ok)
  {
    return status == tvKernelBridge::KernelStatus::Aborted ? 1 : 0;
  }
  vtkSMPTools::For(0, np, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
      f[i] = mesh.scalars[i];
  });

  // ---- new points: one per (edge, value strictly between its endpoint values)
  const Id ne = edges.numberOfEdges();
  std::vector<Id> edgeOffset(static_cast<std::size_t>(ne + 1), 0);
  std::vector<int> edgeFirst(static_cast<std::size_t>(ne), 0);
  vtkSMPTools::For(0, ne, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType k = b; k < e; ++k)
    {
      const double fa = f[edges.endpoints[2 * k]], fb = f[edges.endpoints[2 * k + 1]];
      if (isNaN(fa) || isNaN(fb) || fa == fb)
      {
        continue;
      }
      const double lo = std::min(fa, fb), hi = std::max(fa, fb);
      const int j0 = static_cast<int>(std::upper_bound(values.begin(), values.end(), lo) - values.begin());
      const int j1 = static_cast<int>(std::lower_bound(values.begin(), values.end(), hi) - values.begin());
      edgeFirst[k] = j0;
      edgeOffset[k + 1] = std::max(0, j1 - j0);
    }
  });
  for (Id k = 0; k < ne; ++k)
  {
    edgeOffset[k + 1] += edgeOffset[k];
  }
  const Id nNew = edgeOffset[ne];
  auto edgePointId = [&](Id e, int j) -> vtkIdType { return np + edgeOffset[e] + (j - edgeFirst[e]); };
  this->UpdateProgress(0.4);

  // ---- pass 1: pieces and facets per tet
  vtkSMPThreadLocal<tetviz::SplitResult> results;
  std::vector<Id> pieceOffset(static_cast<std::size_t>(nt + 1), 0), facetOffset(static_cast<std::size_t>(nt + 1), 0);
  std::vector<Id> facetCorners(static_cast<std::size_t>(nt + 1), 0);
  const Id* conn = mesh.tets.data;
  // the class (0 below, 1 on, 2 above) of the vertex across face `face` of tet t, or -1 (boundary) / -2 (unknown)
  auto fourthClass = [&](Id t, int face, double q) -> int {
    const Id n = adjacency.neighbor(t, face);
    if (n == tetviz::FaceAdjacency::kBoundary)
      return -1;
    if (n < 0)
      return -2;
    const Id* v = conn + 4 * t;
    const Id* w = conn + 4 * n;
    for (int k = 0; k < 4; ++k)
    {
      if (w[k] != v[(face + 1) & 3] && w[k] != v[(face + 2) & 3] && w[k] != v[(face + 3) & 3])
      {
        const double fw = f[w[k]];
        return isNaN(fw) ? 1 : (fw < q ? 0 : (fw > q ? 2 : 1));
      }
    }
    return -2;
  };
  auto split = [&](Id t, tetviz::SplitResult& r) {
    const Id* v = conn + 4 * t;
    const double s[4] = { f[v[0]], f[v[1]], f[v[2]], f[v[3]] };
    Id eid[6];
    for (int k = 0; k < 6; ++k)
      eid[k] = edges.tetEdges[6 * t + k];
    tetviz::splitTetrahedronConforming(s, values.data(), nv, v, eid, r);
  };
  auto emitsFacet = [&](Id t, const tetviz::SplitResult& r, const tetviz::SplitFacet& fc) {
    if (!fc.onFace)
      return true;
    const Id* v = conn + 4 * t;
    const double s[4] = { f[v[0]], f[v[1]], f[v[2]], f[v[3]] };
    const int fourth = fourthClass(t, fc.face, values[fc.value]);
    const Id n = adjacency.neighbor(t, fc.face);
    (void)r;
    return tetviz::faceFacetOwner(s, values.data(), fc, fourth, t, n);
  };
  vtkSMPTools::For(0, nt, [&](vtkIdType b, vtkIdType e) {
    tetviz::SplitResult& r = results.Local();
    for (vtkIdType t = b; t < e; ++t)
    {
      split(t, r);
      pieceOffset[t + 1] = static_cast<Id>(r.pieces.size());
      if (this->GenerateFacets)
      {
        Id nf = 0, nc = 0;
        for (const tetviz::SplitFacet& fc : r.facets)
        {
          if (emitsFacet(t, r, fc))
          {
            ++nf;
            nc += fc.count;
          }
        }
        facetOffset[t + 1] = nf;
        facetCorners[t + 1] = nc;
      }
    }
  });
  for (Id t = 0; t < nt; ++t)
  {
    this->NumberOfSplitTets += pieceOffset[t + 1] > 1 ? 1 : 0;
    pieceOffset[t + 1] += pieceOffset[t];
    facetOffset[t + 1] += facetOffset[t];
    facetCorners[t + 1] += facetCorners[t];
  }
  const Id nPieces = pieceOffset[nt];
  const Id nFacets = facetOffset[nt];
  this->UpdateProgress(0.6);

  // ---- pass 2: connectivity and cell data
  std::vector<vtkIdType> tetConn(static_cast<std::size_t>(4 * nPieces));
  std::vector<vtkIdType> tetOffsets(static_cast<std::size_t>(nPieces + 1));
  std::vector<Id> source(static_cast<std::size_t>(nPieces));
  vtkNew<vtkIntArray> blockArray;
  blockArray->SetName("tvBlock");
  blockArray->SetNumberOfValues(nPieces);
  int* blockOut = blockArray->GetPointer(0);
  std::vector<vtkIdType> facetConn(static_cast<std::size_t>(facetCorners[nt]));
  std::vector<vtkIdType> facetOffsets(static_cast<std::size_t>(nFacets + 1), 0);
  vtkNew<vtkIdTypeArray> facetSource;
  facetSource->SetName("tvSourceCell");
  facetSource->SetNumberOfValues(nFacets);
  vtkNew<vtkIntArray> facetValue;
  facetValue->SetName("tvContourIndex");
  facetValue->SetNumberOfValues(nFacets);
  vtkSMPTools::For(0, nt, [&](vtkIdType b, vtkIdType e) {
    tetviz::SplitResult& r = results.Local();
    std::vector<vtkIdType> ids;
    for (vtkIdType t = b; t < e; ++t)
    {
      split(t, r);
      const Id* v = conn + 4 * t;
      ids.resize(r.vertices.size());
      for (std::size_t i = 0; i < r.vertices.size(); ++i)
      {
        const tetviz::SplitVertex& x = r.vertices[i];
        ids[i] = x.a == x.b ? v[x.a] : edgePointId(edges.tetEdges[6 * t + localEdge(x.a, x.b)], x.value);
      }
      Id p = pieceOffset[t];
      for (const tetviz::SplitPiece& piece : r.pieces)
      {
        for (int k = 0; k < 4; ++k)
          tetConn[4 * p + k] = ids[piece.v[k]];
        tetOffsets[p] = 4 * p;
        source[p] = bridge.cellOfTet(t);
        blockOut[p] = piece.block;
        ++p;
      }
      if (!this->GenerateFacets)
        continue;
      const tetviz::Vec3 P[4] = { mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]] };
      const bool negative = tetviz::signedVolume(P[0], P[1], P[2], P[3]) < 0;
      Id fi = facetOffset[t];
      Id c = facetCorners[t];
      for (const tetviz::SplitFacet& fc : r.facets)
      {
        if (!emitsFacet(t, r, fc))
          continue;
        facetOffsets[fi] = c;
        for (int k = 0; k < fc.count; ++k)
          facetConn[c + k] = ids[fc.v[negative ? fc.count - 1 - k : k]];
        c += fc.count;
        facetSource->SetValue(fi, bridge.cellOfTet(t));
        facetValue->SetValue(fi, fc.value);
        ++fi;
      }
    }
  });
  tetOffsets[nPieces] = 4 * nPieces;
  facetOffsets[nFacets] = facetCorners[nt];
  this->UpdateProgress(0.8);

  // ---- points and point data
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(np + nNew);
  double* xyz = static_cast<double*>(points->GetVoidPointer(0));
  vtkSMPTools::For(0, np, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
    {
      const tetviz::Vec3 x = mesh.points[i];
      xyz[3 * i] = x[0];
      xyz[3 * i + 1] = x[1];
      xyz[3 * i + 2] = x[2];
    }
  });
  // edge points: x = x_a + t (x_b - x_a) with the edge's global endpoint order
  std::vector<double> edgeT(static_cast<std::size_t>(nNew));
  std::vector<Id> edgeA(static_cast<std::size_t>(nNew)), edgeB(static_cast<std::size_t>(nNew));
  std::vector<int> edgeJ(static_cast<std::size_t>(nNew));
  vtkSMPTools::For(0, ne, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType k = b; k < e; ++k)
    {
      const Id a = edges.endpoints[2 * k], bb = edges.endpoints[2 * k + 1];
      const tetviz::Vec3 pa = mesh.points[a], pb = mesh.points[bb];
      for (Id i = edgeOffset[k]; i < edgeOffset[k + 1]; ++i)
      {
        const int j = edgeFirst[k] + static_cast<int>(i - edgeOffset[k]);
        const double t = (values[j] - f[a]) / (f[bb] - f[a]);
        double* x = xyz + 3 * (np + i);
        for (int c = 0; c < 3; ++c)
          x[c] = pa[c] + t * (pb[c] - pa[c]);
        edgeT[i] = t;
        edgeA[i] = a;
        edgeB[i] = bb;
        edgeJ[i] = j;
      }
    }
  });
  output->SetPoints(points);
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  for (int a = 0; a < inPD->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* in = inPD->GetArray(a);
    if (!in || (!this->InterpolateAttributes && in != scalars))
      continue;
    vtkSmartPointer<vtkDataArray> out;
    out.TakeReference(in->NewInstance());
    out->SetName(in->GetName());
    const int nc = in->GetNumberOfComponents();
    out->SetNumberOfComponents(nc);
    for (int k = 0; k < nc; ++k)
      if (in->GetComponentName(k))
        out->SetComponentName(k, in->GetComponentName(k));
    out->SetNumberOfTuples(np + nNew);
    const bool isScalars = in == scalars;
    vtkSMPTools::For(0, np, [&](vtkIdType b, vtkIdType e) {
      for (vtkIdType i = b; i < e; ++i)
        for (int k = 0; k < nc; ++k)
          out->SetComponent(i, k, in->GetComponent(i, k));
    });
    vtkSMPTools::For(0, nNew, [&](vtkIdType b, vtkIdType e) {
      for (vtkIdType i = b; i < e; ++i)
        for (int k = 0; k < nc; ++k)
        {
          const double x = in->GetComponent(edgeA[i], k), y = in->GetComponent(edgeB[i], k);
          // the contoured component lies exactly on its value
          out->SetComponent(np + i, k, isScalars && k == 0 ? values[edgeJ[i]] : x + edgeT[i] * (y - x));
        }
    });
    const int idx = outPD->AddArray(out);
    const int attr = inPD->IsArrayAnAttribute(a);
    if (attr >= 0)
      outPD->SetActiveAttribute(idx, attr);
  }

  // ---- cells
  output->SetCells(VTK_TETRA, newCells(tetOffsets, tetConn));
  tvKernelBridge::gatherAttributes(input->GetCellData(), output->GetCellData(), source.data(), nPieces);
  output->GetCellData()->AddArray(tvKernelBridge::newIdArray("tvSourceCell", source));
  output->GetCellData()->AddArray(blockArray);

  if (this->GenerateFacets && facetsOut)
  {
    facetsOut->SetPoints(points);
    facetsOut->GetPointData()->ShallowCopy(outPD);
    facetsOut->SetPolys(newCells(facetOffsets, facetConn));
    facetsOut->GetCellData()->AddArray(facetSource);
    facetsOut->GetCellData()->AddArray(facetValue);
  }
  this->NumberOfPieces = nPieces;
  this->NumberOfNewPoints = nNew;
  this->NumberOfFacets = nFacets;
  this->UpdateProgress(1.0);
  return 1;
}
