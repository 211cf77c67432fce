// tetviz contour IN --value v [--value w ...] -o out.vtp: isosurfaces by
// interval-tree search and marching tetrahedra (thesis 2.2).
#include "tvCli.h"

#include "tvIntervalTreeContour.h"

#include <vtkCellData.h>
#include <vtkDataSet.h>
#include <vtkIntArray.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>

#include "tetviz/mesh/MemoryBudget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace
{
struct ContourOptions
{
  tvcli::ReadOptions read;
  std::vector<double> values;
  std::vector<double> range; // MIN MAX N: N evenly spaced isovalues
  std::string out;
  int tetsPerHex = 6;
  bool noNormals = false;
  std::string normals = "vertex-gradients";
  bool thesisRuleOnly = false;
};

/// The --value list followed by the --range values.
std::vector<double> isovalues(const ContourOptions& o)
{
  std::vector<double> v = o.values;
  if (o.range.size() == 3)
  {
    const double a = o.range[0], b = o.range[1], n = o.range[2];
    if (!std::isfinite(a) || !std::isfinite(b) || !(n >= 1) || n != std::floor(n))
      throw tvcli::Failure{ "--range MIN MAX N: MIN and MAX finite, N a whole number >= 1", 2 };
    // Resource limit (issue 16): ~100 bytes per isovalue before any surface
    // (the value lists of the CLI, the filter and the kernel, the per-value
    // offsets and counts); tvIntervalTreeContour checks the surfaces.
    if (n > 2147483647.0 || n * 100.0 > static_cast<double>(tetviz::memoryBudget()))
    {
      char count[64];
      std::snprintf(count, sizeof count, "%.0f", n);
      throw tvcli::Failure{ std::string("--range asks for ") + count +
        " isovalues, more than the memory limit allows (TETVIZ_MEMORY_LIMIT_MB; at most 2^31 - 1)", 2 };
    }
    const long long count = static_cast<long long>(n);
    v.reserve(v.size() + static_cast<size_t>(count));
    for (long long i = 0; i < count; ++i)
      v.push_back(count == 1 ? a : a + (b - a) * static_cast<double>(i) / static_cast<double>(count - 1));
  }
  return v;
}

void runContour(const ContourOptions& given)
{
  ContourOptions o = given;
  o.values = isovalues(given);
  if (o.values.empty())
    throw tvcli::Failure{ "give at least one --value (or --range MIN MAX N)", 2 };
  vtkSmartPointer<vtkDataSet> ds = tvcli::read(o.read);
  vtkSmartPointer<vtkUnstructuredGrid> tets = tvcli::toTets(ds, o.tetsPerHex);
  vtkNew<tvIntervalTreeContour> c;
  c->SetInputData(tets);
  for (size_t i = 0; i < o.values.size(); ++i)
    c->SetValue(static_cast<int>(i), o.values[i]);
  c->SetComputeNormals(!o.noNormals);
  c->SetNormalMode(o.normals == "triangle-average" ? tvIntervalTreeContour::TRIANGLE_AVERAGE
                                                   : tvIntervalTreeContour::VERTEX_GRADIENTS);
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
  j["normals"] = o.noNormals ? "none" : o.normals;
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
  // one line per value for a few values; a summary for a sweep
  constexpr size_t kListed = 20;
  for (size_t i = 0; i < o.values.size() && (o.values.size() <= kListed || i < 3); ++i)
    s << "  value " << o.values[i] << ": " << tvcli::humanCount(perValue[i]) << " triangles\n";
  if (o.values.size() > kListed)
  {
    const size_t withTriangles = static_cast<size_t>(
      std::count_if(perValue.begin(), perValue.end(), [](long long t) { return t > 0; }));
    s << "  ... " << o.values.size() << " values from " << o.values.front() << " to " << o.values.back() << ": "
      << tvcli::humanCount(pd->GetNumberOfPolys()) << " triangles, " << withTriangles << " values with triangles\n";
  }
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
  app.add_option("--value", o->values, "isovalue (repeat for several surfaces)");
  app.add_option("--range", o->range, "MIN MAX N: N evenly spaced isovalues from MIN to MAX (a sweep)")->expected(3);
  app.add_option("-o,--output", o->out, "output surface (.vtp or .vtk)");
  app.add_option("--tets-per-hex", o->tetsPerHex, "5 or 6 tetrahedra per hexahedron")->check(CLI::IsMember({ 5, 6 }));
  app.add_flag("--no-normals", o->noNormals, "skip the point normals");
  app.add_option("--normals", o->normals,
       "vertex-gradients (default: interpolated solid-angle-weighted vertex gradients, smooth) or "
       "triangle-average (VTK's vtkContour3DLinearGrid normals: mean of the incident triangles' unit normals, "
       "cheaper)")
    ->check(CLI::IsMember({ "vertex-gradients", "triangle-average" }));
  app.add_flag("--thesis-rule-only", o->thesisRuleOnly,
    "decide facets on mesh faces by the class-5 rule alone (no face adjacency)");
  app.callback([o]() { runContour(*o); });
}
} // namespace

TV_CLI_COMMAND("contour", setupContour);
