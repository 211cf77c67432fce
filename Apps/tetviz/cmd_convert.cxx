// tetviz convert IN OUT: any readable dataset to a tetrahedral mesh (.vtu).
#include "tvCli.h"

#include "tvMeshQuality.h"

#include <vtkDataSet.h>
#include <vtkUnstructuredGrid.h>

#include <sstream>

namespace
{
struct ConvertOptions
{
  tvcli::ReadOptions read;
  std::string out;
  int tetsPerHex = 6;
  bool repair = false;
  bool dropZeroVolume = false;
};

void runConvert(const ConvertOptions& o)
{
  vtkSmartPointer<vtkDataSet> ds = tvcli::read(o.read);
  vtkSmartPointer<vtkUnstructuredGrid> tets = tvcli::toTets(ds, o.tetsPerHex);
  vtkSmartPointer<vtkUnstructuredGrid> result = tets;
  vtkNew<tvMeshQuality> q;
  if (o.repair)
  {
    q->SetInputData(tets);
    q->RepairOn();
    q->SetDropZeroVolume(o.dropZeroVolume);
    tvcli::run(q, "repair");
    result = q->GetOutput();
  }
  tvcli::write(result, o.out);
  tvcli::json j;
  j["input"] = o.read.file;
  j["output"] = o.out;
  j["points"] = result->GetNumberOfPoints();
  j["tets"] = result->GetNumberOfCells();
  j["tets_per_hex"] = o.tetsPerHex;
  std::ostringstream s;
  s << "wrote " << o.out << ": " << tvcli::humanCount(result->GetNumberOfPoints()) << " points, "
    << tvcli::humanCount(result->GetNumberOfCells()) << " tetrahedra\n";
  tvcli::emit(j, s.str());
}

void setupConvert(CLI::App& app)
{
  auto o = std::make_shared<ConvertOptions>();
  app.description("convert any readable dataset into a tetrahedral mesh (.vtu)");
  tvcli::addReadOptions(app, o->read);
  app.add_option("output", o->out, "output file (.vtu or .vtk)")->required();
  app.add_option("--tets-per-hex", o->tetsPerHex, "5 or 6 tetrahedra per hexahedron")->check(CLI::IsMember({ 5, 6 }));
  app.add_flag("--repair", o->repair, "reorient inverted tets and drop tets with a repeated vertex (reported)");
  app.add_flag("--drop-zero-volume", o->dropZeroVolume, "with --repair: also drop zero-volume tets");
  app.callback([o]() { runConvert(*o); });
}
} // namespace

TV_CLI_COMMAND("convert", setupConvert);
