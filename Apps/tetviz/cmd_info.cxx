// tetviz info FILE: points, tets, boundary faces, validation findings and
// scalar ranges of any readable dataset (tetrahedralized first if needed).
#include "tvCli.h"

#include "tvMeshQuality.h"

#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>

#include <sstream>

namespace
{
struct InfoOptions
{
  tvcli::ReadOptions read;
  int tetsPerHex = 6;
};

void runInfo(const InfoOptions& o)
{
  vtkSmartPointer<vtkDataSet> ds = tvcli::read(o.read);
  const vtkIdType inputCells = ds->GetNumberOfCells();
  const std::string inputType = ds->GetClassName();
  vtkSmartPointer<vtkUnstructuredGrid> tets = tvcli::toTets(ds, o.tetsPerHex);
  vtkNew<tvMeshQuality> q;
  q->SetInputData(tets);
  tvcli::run(q, "validate");

  tvcli::json j;
  j["file"] = o.read.file;
  j["input_type"] = inputType;
  j["input_cells"] = inputCells;
  j["tets_per_hex"] = o.tetsPerHex;
  j["points"] = q->GetNumberOfPoints();
  j["tets"] = q->GetNumberOfTets();
  j["boundary_faces"] = q->GetNumberOfBoundaryFaces();
  j["internal_faces"] = q->GetNumberOfInternalFaces();
  j["volume"] = q->GetTotalVolume();
  tvcli::json v;
  v["non_tet_cells"] = q->GetNumberOfNonTetCells();
  v["repeated_vertex_tets"] = q->GetNumberOfRepeatedVertexTets();
  v["zero_volume_tets"] = q->GetNumberOfZeroVolumeTets();
  v["inverted_tets"] = q->GetNumberOfInvertedTets();
  v["duplicate_points"] = q->GetNumberOfDuplicatePoints();
  v["non_manifold_faces"] = q->GetNumberOfNonManifoldFaces();
  v["unused_points"] = q->GetNumberOfUnusedPoints();
  v["non_finite_scalars"] = q->GetNumberOfNonFiniteScalars();
  v["clean"] = q->GetClean();
  j["validation"] = v;
  tvcli::json arrays = tvcli::json::array();
  vtkPointData* pd = ds->GetPointData();
  vtkDataArray* active = pd->GetScalars();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* arr = pd->GetArray(a);
    if (!arr)
      continue;
    tvcli::json e;
    e["name"] = arr->GetName() ? arr->GetName() : "";
    e["type"] = arr->GetDataTypeAsString();
    e["components"] = arr->GetNumberOfComponents();
    double r[2];
    arr->GetRange(r, arr->GetNumberOfComponents() == 1 ? 0 : -1);
    e["range"] = { r[0], r[1] };
    e["active"] = arr == active;
    arrays.push_back(e);
  }
  j["point_arrays"] = arrays;

  std::ostringstream s;
  s << o.read.file << " (" << inputType << ", " << tvcli::humanCount(inputCells) << " cells)\n"
    << "  points:          " << tvcli::humanCount(q->GetNumberOfPoints()) << "\n"
    << "  tetrahedra:      " << tvcli::humanCount(q->GetNumberOfTets()) << " (" << o.tetsPerHex
    << " per hexahedron where split)\n"
    << "  boundary faces:  " << tvcli::humanCount(q->GetNumberOfBoundaryFaces()) << "\n"
    << "  internal faces:  " << tvcli::humanCount(q->GetNumberOfInternalFaces()) << "\n"
    << "  volume:          " << q->GetTotalVolume() << "\n"
    << "  validation:      " << (q->GetClean() ? "clean" : "findings below") << "\n";
  for (const auto& it : v.items())
  {
    if (it.key() != "clean" && it.value().get<long long>() != 0)
      s << "    " << it.key() << ": " << tvcli::humanCount(it.value().get<long long>()) << "\n";
  }
  s << "  point arrays:\n";
  for (const auto& e : arrays)
  {
    s << "    " << e["name"].get<std::string>() << " (" << e["type"].get<std::string>() << ", "
      << e["components"].get<int>() << " comp): [" << e["range"][0].get<double>() << ", "
      << e["range"][1].get<double>() << "]" << (e["active"].get<bool>() ? " active" : "") << "\n";
  }
  tvcli::emit(j, s.str());
}

void setupInfo(CLI::App& app)
{
  auto o = std::make_shared<InfoOptions>();
  app.description("mesh statistics, validation findings and scalar ranges of a dataset");
  tvcli::addReadOptions(app, o->read);
  app.add_option("--tets-per-hex", o->tetsPerHex, "5 or 6 tetrahedra per hexahedron")->check(CLI::IsMember({ 5, 6 }));
  app.callback([o]() { runInfo(*o); });
}
} // namespace

TV_CLI_COMMAND("info", setupInfo);
