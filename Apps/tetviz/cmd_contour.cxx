// tetviz contour IN --value v [--value w ...] -o out.vtp: isosurfaces by
// interval-tree search and marching tetrahedra (thesis 2.2).
#include "tvCli.h"

#include "tvIntervalTreeContour.h"

#include <vtkCellData.h>
#include <vtkDataSet.h>
#include <vtkIntArray.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>

#include <sstream>

namespace
{
struct ContourOptions
{
  tvcli::ReadOptions read;
  std::vector<double> values;
  std::string out;
  int tetsPerHex = 6;
  bool noNormals = false;
  bool thesisRuleOnly = false;
};

void runContour(const ContourOptions& o)
{
  if (o.values.empty())
    throw tvcli::Failure{ "give at least one --value", 2 };
  vtkSmartPointer<vtkDataSet> ds = tvcli::read(o.read);
  vtkSmartPointer<vtkUnstructuredGrid> tets = tvcli::toTets(ds, o.tetsPerHex);
  vtkNew<tvIntervalTreeContour> c;
  c->SetInputData(tets);
  for (size_t i = 0; i < o.values.size(); ++i)
    c->SetValue(static_cast<int>(i), o.values[i]);
  c->SetComputeNormals(!o.noNormals);
  c->SetUseAdjacency(!o.thesisRuleOnly);
  tvcli::run(c, "contour");
  vtkPolyData* pd = c->GetOutput();
  if (!o.out.empty())
    tvcli::write(pd, o.out);

  // per-value triangle counts
  std::vector<long long> perValue(o.values.size(), 0);
  if (auto* idx = vtkIntArray::SafeDownCast(pd->GetCellData()->GetArray("tvContourIndex")))
    for (vtkIdType t = 0; t < idx->GetNumberOfValues(); ++t)
      ++perValue[static_cast<size_t>(idx->GetValue(t))];

  tvcli::json j;
  j["input"] = o.read.file;
  j["tets"] = tets->GetNumberOfCells();
  j["points"] = pd->GetNumberOfPoints();
  j["triangles"] = pd->GetNumberOfPolys();
  tvcli::json vals = tvcli::json::array();
  for (size_t i = 0; i < o.values.size(); ++i)
    vals.push_back({ { "value", o.values[i] }, { "triangles", perValue[i] } });
  j["values"] = vals;
  j["active_cells"] = c->GetLastNumberOfActiveCells();
  // The first isovalues of a mesh come from a direct scan (nothing built);
  // the search structures are built once more values are asked for.
  j["search"] = c->GetLastExtractionWasDirect() ? "direct scan" : "interval tree";
  j["tree"] = { { "nodes", c->GetNumberOfTreeNodes() }, { "depth", c->GetTreeDepth() },
    { "memory_bytes", c->GetTreeMemorySize() } };
  j["build_seconds"] = c->GetLastBuildSeconds();
  j["extract_seconds"] = c->GetLastExtractSeconds();
  if (!o.out.empty())
    j["output"] = o.out;

  std::ostringstream s;
  s << o.read.file << ": " << tvcli::humanCount(tets->GetNumberOfCells()) << " tetrahedra\n";
  for (size_t i = 0; i < o.values.size(); ++i)
    s << "  value " << o.values[i] << ": " << tvcli::humanCount(perValue[i]) << " triangles\n";
  if (c->GetLastExtractionWasDirect())
    s << "  active cells by a direct scan (the interval tree is built when more isovalues are asked for)\n";
  else
    s << "  interval tree: " << tvcli::humanCount(c->GetNumberOfTreeNodes()) << " nodes, depth " << c->GetTreeDepth()
      << ", " << c->GetTreeMemorySize() / 1024 << " KiB\n"
      << "  search structures (interval tree, edge table, face adjacency, gradients) built in "
      << 1e3 * c->GetLastBuildSeconds() << " ms\n";
  s
    << "  query + extraction: " << 1e3 * c->GetLastExtractSeconds() << " ms\n";
  if (!o.out.empty())
    s << "wrote " << o.out << "\n";
  tvcli::emit(j, s.str());
}

void setupContour(CLI::App& app)
{
  auto o = std::make_shared<ContourOptions>();
  app.description("isosurfaces: interval-tree active-cell search + marching tetrahedra (three-value classification)");
  tvcli::addReadOptions(app, o->read);
  app.add_option("--value", o->values, "isovalue (repeat for several surfaces)")->required();
  app.add_option("-o,--output", o->out, "output surface (.vtp or .vtk)");
  app.add_option("--tets-per-hex", o->tetsPerHex, "5 or 6 tetrahedra per hexahedron")->check(CLI::IsMember({ 5, 6 }));
  app.add_flag("--no-normals", o->noNormals, "skip the solid-angle-weighted gradient normals");
  app.add_flag("--thesis-rule-only", o->thesisRuleOnly,
    "decide facets on mesh faces by the class-5 rule alone (no face adjacency)");
  app.callback([o]() { runContour(*o); });
}
} // namespace

TV_CLI_COMMAND("contour", setupContour);
