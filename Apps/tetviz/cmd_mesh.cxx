// tetviz mesh SURFACE -o OUT.vtu: quality tetrahedral mesh of a closed
// surface with TetGen, optionally sampling a scalar field from a dataset.
#include "tvCli.h"

#include "tvTetGenMesh.h"

#include <vtkDataSet.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>

#include <sstream>

namespace
{
struct MeshOptions
{
  tvcli::ReadOptions surface;
  tvcli::ReadOptions field;
  std::string out;
  double radiusEdge = 2.0;
  double maxVolume = 0.0;
};

void runMesh(const MeshOptions& o)
{
  vtkSmartPointer<vtkDataSet> ds = tvcli::read(o.surface);
  vtkPolyData* surface = vtkPolyData::SafeDownCast(ds);
  if (!surface)
    throw tvcli::Failure{ o.surface.file + " is not a surface (vtkPolyData); it is a " + ds->GetClassName(), 2 };
  vtkNew<tvTetGenMesh> mesher;
  mesher->SetInputData(0, surface);
  vtkSmartPointer<vtkDataSet> field;
  if (!o.field.file.empty())
  {
    field = tvcli::read(o.field);
    mesher->SetInputData(1, field);
  }
  mesher->SetRadiusEdgeRatio(o.radiusEdge);
  mesher->SetMaxVolume(o.maxVolume);
  tvcli::run(mesher, "tetgen");
  vtkUnstructuredGrid* out = mesher->GetOutput();
  tvcli::write(out, o.out);
  tvcli::json j;
  j["surface"] = o.surface.file;
  j["output"] = o.out;
  j["points"] = out->GetNumberOfPoints();
  j["tets"] = out->GetNumberOfCells();
  std::ostringstream s;
  s << "wrote " << o.out << ": " << tvcli::humanCount(out->GetNumberOfPoints()) << " points, "
    << tvcli::humanCount(out->GetNumberOfCells()) << " tetrahedra\n";
  tvcli::emit(j, s.str());
}

void setupMesh(CLI::App& app)
{
  auto o = std::make_shared<MeshOptions>();
  app.description("mesh a closed triangulated surface into quality tetrahedra (TetGen)");
  app.add_option("surface", o->surface.file, "closed surface (.vtp, .vtk)")->required();
  app.add_option("-o,--output", o->out, "output mesh (.vtu)")->required();
  app.add_option("--field", o->field.file, "dataset whose point scalars are interpolated onto the mesh");
  app.add_option("--field-scalars", o->field.scalars, "point array of --field to use");
  app.add_option("--radius-edge", o->radiusEdge, "radius-edge ratio bound (TetGen -q); 0 disables");
  app.add_option("--max-volume", o->maxVolume, "maximum tetrahedron volume (TetGen -a); 0 unbounded");
  app.callback([o]() { runMesh(*o); });
}
} // namespace

TV_CLI_COMMAND("mesh", setupMesh);
