// Case "adjacency": topology of a tetrahedral complex (the 6 tets/hex split
// of each grid, made before the measurement with tetviz::splitStructuredGrid).
//
// "face adjacency": tetviz::buildFaceAdjacency (hash of sorted face triples)
// vs VTK's way of finding the tetrahedron across every face:
// vtkUnstructuredGrid::BuildLinks() (a vtkStaticCellLinks on a non-editable
// grid) followed by GetCellNeighbors() on the 3 points of each of the 4 faces
// of each tet. Both produce 4 neighbour ids per tet (-1 boundary, -2 more than
// one neighbour).
//
// "edge table": tetviz::buildEdgeTable (global edge ids for the 6 edges of
// every tet, and the endpoints of each edge) vs vtkEdgeTable
// (InitEdgeInsertion with ids, IsEdge/InsertEdge for every tet edge), filling
// the same two arrays.
#include "Bench.h"

#include "tetviz/mesh/Adjacency.h"
#include "tetviz/mesh/GridSplit.h"
#include "tetviz/mesh/MeshView.h"

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkEdgeTable.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <type_traits>

namespace
{
using namespace tvbench;
using tetviz::Id;
static_assert(sizeof(vtkIdType) == sizeof(Id), "vtkIdType and tetviz::Id differ");

/// The tetrahedral complex both sides start from.
struct TetInput
{
  std::vector<Id> tets; // 4 per tet
  Id numberOfPoints = 0;
  Id numberOfTets() const { return static_cast<Id>(tets.size() / 4); }
};

std::shared_ptr<TetInput> splitGrid(vtkDataSet* d)
{
  int dims[3];
  if (auto* sg = vtkStructuredGrid::SafeDownCast(d))
    sg->GetDimensions(dims);
  else if (auto* im = vtkImageData::SafeDownCast(d))
    im->GetDimensions(dims);
  else
    throw std::runtime_error(std::string("adjacency: not a structured grid: ") + d->GetClassName());
  auto in = std::make_shared<TetInput>();
  in->tets = tetviz::splitStructuredGrid({ dims[0], dims[1], dims[2] }, tetviz::HexSplit::Six);
  in->numberOfPoints = d->GetNumberOfPoints();
  return in;
}

vtkSmartPointer<vtkPoints> pointsOf(vtkDataSet* d)
{
  if (auto* sg = vtkStructuredGrid::SafeDownCast(d))
    return sg->GetPoints();
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(d->GetNumberOfPoints());
  double x[3];
  for (vtkIdType i = 0; i < d->GetNumberOfPoints(); ++i)
  {
    d->GetPoint(i, x);
    pts->SetPoint(i, x);
  }
  return pts;
}

/// The same complex as a vtkUnstructuredGrid of VTK_TETRA.
struct VtkTets
{
  vtkSmartPointer<vtkPoints> points;
  vtkSmartPointer<vtkCellArray> cells;
  vtkSmartPointer<vtkIdTypeArray> connectivity;
  Id numberOfTets = 0;

  vtkSmartPointer<vtkUnstructuredGrid> grid() const // a new grid: no links yet
  {
    auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
    g->SetPoints(points);
    g->SetCells(VTK_TETRA, cells);
    return g;
  }
};

std::shared_ptr<VtkTets> toVtk(vtkDataSet* d, const TetInput& t)
{
  auto v = std::make_shared<VtkTets>();
  v->points = pointsOf(d);
  v->numberOfTets = t.numberOfTets();
  v->connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  v->connectivity->SetNumberOfValues(static_cast<vtkIdType>(t.tets.size()));
  std::copy(t.tets.begin(), t.tets.end(), v->connectivity->GetPointer(0));
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(v->numberOfTets + 1);
  for (vtkIdType i = 0; i <= v->numberOfTets; ++i)
    offsets->SetValue(i, 4 * i);
  v->cells = vtkSmartPointer<vtkCellArray>::New();
  v->cells->SetData(offsets, v->connectivity);
  return v;
}

// ------------------------------------------------------------ face adjacency

Side oursFaces()
{
  return { "tetviz::buildFaceAdjacency", [](const Input& in) {
            auto t = splitGrid(in.data);
            auto adj = std::make_shared<tetviz::FaceAdjacency>();
            Work w;
            w.run = [t, adj] {
              *adj = tetviz::buildFaceAdjacency(
                tetviz::TetsView(t->tets.data(), t->numberOfTets()), t->numberOfPoints);
            };
            w.reset = [adj] { *adj = tetviz::FaceAdjacency(); };
            w.figures = [adj] {
              return Figures{ { "boundary faces", double(adj->numberOfBoundaryFaces) },
                { "internal faces", double(adj->numberOfInternalFaces) },
                { "non-manifold faces", double(adj->nonManifoldFaces.size()) } };
            };
            return w;
          } };
}

struct PeerFaces
{
  std::shared_ptr<VtkTets> tets;
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  std::vector<vtkIdType> neighbors;
  Id boundary = 0, internalSides = 0, nonManifold = 0;
};

Side peerFaces()
{
  return { "vtkUnstructuredGrid::BuildLinks + GetCellNeighbors", [](const Input& in) {
            auto s = std::make_shared<PeerFaces>();
            s->tets = toVtk(in.data, *splitGrid(in.data));
            s->grid = s->tets->grid();
            Work w;
            w.run = [s] {
              vtkUnstructuredGrid* g = s->grid;
              g->BuildLinks();
              const vtkIdType nt = s->tets->numberOfTets;
              const vtkIdType* conn = s->tets->connectivity->GetPointer(0);
              s->neighbors.assign(static_cast<size_t>(4 * nt), -1);
              vtkNew<vtkIdList> nb;
              Id boundary = 0, internalSides = 0, nonManifold = 0;
              for (vtkIdType t = 0; t < nt; ++t)
              {
                const vtkIdType* v = conn + 4 * t;
                for (int f = 0; f < 4; ++f)
                {
                  const vtkIdType face[3] = { v[tetviz::kTetFace[f][0]], v[tetviz::kTetFace[f][1]],
                    v[tetviz::kTetFace[f][2]] };
                  g->GetCellNeighbors(t, 3, face, nb);
                  const vtkIdType n = nb->GetNumberOfIds();
                  vtkIdType& out = s->neighbors[static_cast<size_t>(4 * t + f)];
                  if (n == 0)
                  {
                    out = -1;
                    ++boundary;
                  }
                  else if (n == 1)
                  {
                    out = nb->GetId(0);
                    ++internalSides;
                  }
                  else
                  {
                    out = -2;
                    ++nonManifold;
                  }
                }
              }
              s->boundary = boundary;
              s->internalSides = internalSides;
              s->nonManifold = nonManifold;
            };
            w.reset = [s] {
              s->grid = s->tets->grid(); // fresh grid: links are rebuilt
              std::vector<vtkIdType>().swap(s->neighbors);
            };
            w.figures = [s] {
              return Figures{ { "boundary faces", double(s->boundary) },
                { "internal faces", double(s->internalSides / 2) },
                { "non-manifold faces", double(s->nonManifold) } }; // counted per tet side
            };
            return w;
          } };
}

// ------------------------------------------------------------ edge table

Side oursEdges()
{
  return { "tetviz::buildEdgeTable", [](const Input& in) {
            auto t = splitGrid(in.data);
            auto table = std::make_shared<tetviz::EdgeTable>();
            Work w;
            w.run = [t, table] {
              *table =
                tetviz::buildEdgeTable(tetviz::TetsView(t->tets.data(), t->numberOfTets()), t->numberOfPoints);
            };
            w.reset = [table] { *table = tetviz::EdgeTable(); };
            w.figures = [table] { return Figures{ { "edges", double(table->numberOfEdges()) } }; };
            return w;
          } };
}

struct PeerEdges
{
  std::shared_ptr<TetInput> tets;
  vtkSmartPointer<vtkEdgeTable> table;
  std::vector<vtkIdType> endpoints;
  std::vector<vtkIdType> tetEdges;
};

Side peerEdges()
{
  return { "vtkEdgeTable (IsEdge/InsertEdge per tet edge)", [](const Input& in) {
            auto s = std::make_shared<PeerEdges>();
            s->tets = splitGrid(in.data);
            Work w;
            w.run = [s] {
              const Id nt = s->tets->numberOfTets();
              const Id* conn = s->tets->tets.data();
              s->table = vtkSmartPointer<vtkEdgeTable>::New();
              vtkEdgeTable* table = s->table;
              table->InitEdgeInsertion(s->tets->numberOfPoints, 1); // 1: edges get ids
              s->tetEdges.resize(static_cast<size_t>(6 * nt));
              for (Id t = 0; t < nt; ++t)
              {
                const Id* v = conn + 4 * t;
                for (int k = 0; k < 6; ++k)
                {
                  const vtkIdType a = v[tetviz::kTetEdge[k][0]], b = v[tetviz::kTetEdge[k][1]];
                  vtkIdType id = table->IsEdge(a, b);
                  if (id < 0)
                  {
                    id = table->InsertEdge(a, b);
                    s->endpoints.push_back(std::min(a, b));
                    s->endpoints.push_back(std::max(a, b));
                  }
                  s->tetEdges[static_cast<size_t>(6 * t + k)] = id;
                }
              }
            };
            w.reset = [s] {
              s->table = nullptr;
              std::vector<vtkIdType>().swap(s->endpoints);
              std::vector<vtkIdType>().swap(s->tetEdges);
            };
            w.figures = [s] { return Figures{ { "edges", double(s->table->GetNumberOfEdges()) } }; };
            return w;
          } };
}

} // namespace

TVBENCH_REGISTER(registerAdjacencyCases)
{
  {
    Comparison c;
    c.caseName = "adjacency";
    c.variant = "face adjacency";
    c.order = 20;
    c.ours = oursFaces();
    c.peer = peerFaces();
    c.note = "on the 6 tets/hex split of the grid (made before the measurement); VTK's links are "
             "rebuilt on a fresh grid for every run";
    registerComparison(std::move(c));
  }
  {
    Comparison c;
    c.caseName = "adjacency";
    c.variant = "edge table";
    c.order = 21;
    c.ours = oursEdges();
    c.peer = peerEdges();
    c.note = "both fill the 6 global edge ids of every tet and the endpoints of every edge";
    registerComparison(std::move(c));
  }
}
