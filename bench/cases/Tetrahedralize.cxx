// Case "tetrahedralize": a structured grid split into 5 or 6 tetrahedra per
// hexahedron. TetViz: tvTetrahedralize (Filters/Mesh). VTK peer:
// vtkDataSetTriangleFilter, which gives 5 tets/hex on structured input and
// 6 tets/hex on the same grid given as an unstructured grid of hexahedra
// (converted with vtkAppendFilter before the measurement; see README.md).
#include "Bench.h"

#include <vtkAppendFilter.h>
#include <vtkCellType.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkImageData.h>
#include <vtkImageDataToPointSet.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>

#if __has_include("tvTetrahedralize.h")
#include "tvTetrahedralize.h"
#define TVBENCH_HAVE_TETRAHEDRALIZE 1
#else
#define TVBENCH_HAVE_TETRAHEDRALIZE 0
#endif

#include <cmath>
#include <memory>
#include <string>

namespace
{
using namespace tvbench;

struct State
{
  vtkSmartPointer<vtkDataSet> input;
  vtkSmartPointer<vtkUnstructuredGrid> output;
};

Figures tetFigures(vtkUnstructuredGrid* g)
{
  if (!g)
    return { { "tets", 0 } };
  double tets = 0, others = 0;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    (g->GetCellType(c) == VTK_TETRA ? tets : others) += 1;
  }
  Figures f = { { "tets", tets }, { "points", double(g->GetNumberOfPoints()) },
    { "output MiB", std::round(g->GetActualMemorySize() / 1024.0 * 10) / 10 } };
  if (others > 0)
    f.emplace_back("non-tet cells", others);
  return f;
}

Work makeWork(std::shared_ptr<State> s, std::function<vtkSmartPointer<vtkUnstructuredGrid>(vtkDataSet*)> body)
{
  Work w;
  w.run = [s, body] { s->output = body(s->input); };
  w.reset = [s] { s->output = nullptr; };
  w.figures = [s] { return tetFigures(s->output); };
  return w;
}

Side ours(int tetsPerHex)
{
  return { "tvTetrahedralize (TetsPerHex " + std::to_string(tetsPerHex) + ")",
    [tetsPerHex](const Input& in) -> Work {
#if TVBENCH_HAVE_TETRAHEDRALIZE
      auto s = std::make_shared<State>();
      s->input = in.data;
      return makeWork(s, [tetsPerHex](vtkDataSet* input) {
        vtkNew<tvTetrahedralize> f;
        f->SetTetsPerHex(tetsPerHex);
        f->SetInputData(input);
        f->Update();
        return vtkSmartPointer<vtkUnstructuredGrid>(vtkUnstructuredGrid::SafeDownCast(f->GetOutputDataObject(0)));
      });
#else
      (void)in;
      (void)tetsPerHex;
      throw NotAvailable("tvTetrahedralize is not in this build");
#endif
    } };
}

vtkSmartPointer<vtkUnstructuredGrid> triangulate(vtkDataSet* input)
{
  vtkNew<vtkDataSetTriangleFilter> f;
  f->SetInputData(input);
  f->Update();
  return f->GetOutput();
}

Side peer5()
{
  return { "vtkDataSetTriangleFilter (structured input)", [](const Input& in) {
            auto s = std::make_shared<State>();
            s->input = in.data;
            return makeWork(s, triangulate);
          } };
}

Side peer6()
{
  return { "vtkDataSetTriangleFilter (input as hexahedra via vtkAppendFilter)", [](const Input& in) {
            // Not measured: the conversion to an unstructured grid of hexahedra.
            // Image data would become VTK_VOXEL cells, which the filter splits
            // through its much slower general path: give it hexahedra (its
            // fastest input) by going through a structured grid first.
            vtkSmartPointer<vtkDataSet> grid = in.data;
            if (vtkImageData::SafeDownCast(grid))
            {
              vtkNew<vtkImageDataToPointSet> toPoints;
              toPoints->SetInputData(grid);
              toPoints->Update();
              grid = toPoints->GetOutput();
            }
            vtkNew<vtkAppendFilter> append;
            append->AddInputData(grid);
            append->Update();
            auto s = std::make_shared<State>();
            s->input = append->GetOutput();
            return makeWork(s, triangulate);
          } };
}

} // namespace

TVBENCH_REGISTER(registerTetrahedralizeCases)
{
  {
    Comparison c;
    c.caseName = "tetrahedralize";
    c.variant = "5 tets/hex";
    c.order = 10;
    c.ours = ours(5);
    c.peer = peer5();
    c.note = "both read the structured grid; the output keeps the one point scalar field";
    registerComparison(std::move(c));
  }
  {
    Comparison c;
    c.caseName = "tetrahedralize";
    c.variant = "6 tets/hex";
    c.order = 11;
    c.ours = ours(6);
    c.peer = peer6();
    c.note = "VTK gives 6 tets/hex only on unstructured hexahedra: the conversion (vtkAppendFilter, and "
             "vtkImageDataToPointSet for image data) is done before its measurement (not counted)";
    registerComparison(std::move(c));
  }
}
