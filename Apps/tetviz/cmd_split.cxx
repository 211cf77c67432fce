// tetviz split IN --iso v [--iso w ...] -o out.vtu [--facets facets.vtp]:
// the mesh split along isosurfaces by the thesis's tables (chapter 4,
// tvTetraSplit), with the isosurface facets optionally written as well.
#include "tvCli.h"

#include "tvTetraSplit.h"

#include "tetviz/mesh/Geometry.h"

#include <vtkCellData.h>
#include <vtkDataSet.h>
#include <vtkIntArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace
{
struct SplitOptions
{
  tvcli::ReadOptions read;
  std::vector<double> values;
  std::string out;
  std::string facets;
  int tetsPerHex = 6;
};

double volume(vtkUnstructuredGrid* g)
{
  double v = 0;
  vtkPoints* p = g->GetPoints();
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    const vtkIdType* ids;
    vtkIdType n;
    g->GetCellPoints(c, n, ids);
    if (n != 4)
      continue;
    tetviz::Vec3 x[4];
    for (int k = 0; k < 4; ++k)
      p->GetPoint(ids[k], x[k].data());
    v += tetviz::signedVolume(x[0], x[1], x[2], x[3]);
  }
  return v;
}

void runSplit(const SplitOptions& o)
{
  if (o.values.empty())
    throw tvcli::Failure{ "give at least one --iso value", 2 };
  for (double v : o.values)
    if (!std::isfinite(v))
      throw tvcli::Failure{ "--iso values must be finite numbers", 2 };
  vtkSmartPointer<vtkDataSet> ds = tvcli::read(o.read);
  vtkSmartPointer<vtkUnstructuredGrid> tets = tvcli::toTets(ds, o.tetsPerHex);
  vtkNew<tvTetraSplit> split;
  split->SetInputData(tets);
  for (size_t i = 0; i < o.values.size(); ++i)
    split->SetValue(static_cast<int>(i), o.values[i]);
  split->SetGenerateFacets(!o.facets.empty() || tvcli::options().json);
  tvcli::run(split, "split");
  vtkUnstructuredGrid* out = split->GetOutput();
  if (!o.out.empty())
    tvcli::write(out, o.out);
  vtkPolyData* facets = split->GetFacetsOutput();
  if (!o.facets.empty())
    tvcli::write(facets, o.facets);

  // the values as the filter used them (sorted, distinct)
  std::vector<double> values = o.values;
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  std::vector<long long> perBlock(values.size() + 1, 0);
  long long nanBlock = 0;
  if (auto* b = vtkIntArray::SafeDownCast(out->GetCellData()->GetArray("tvBlock")))
    for (vtkIdType c = 0; c < b->GetNumberOfValues(); ++c)
    {
      const int k = b->GetValue(c);
      if (k >= 0 && k < static_cast<int>(perBlock.size()))
        ++perBlock[static_cast<size_t>(k)];
      else
        ++nanBlock;
    }
  std::vector<long long> perValue(values.size(), 0);
  if (facets)
    if (auto* idx = vtkIntArray::SafeDownCast(facets->GetCellData()->GetArray("tvContourIndex")))
      for (vtkIdType t = 0; t < idx->GetNumberOfValues(); ++t)
        ++perValue[static_cast<size_t>(idx->GetValue(t))];
  const double vin = volume(tets), vout = volume(out);

  tvcli::json j;
  j["input"] = o.read.file;
  j["tets"] = tets->GetNumberOfCells();
  j["split_tets"] = split->GetNumberOfSplitTets();
  j["pieces"] = split->GetNumberOfPieces();
  j["points"] = out->GetNumberOfPoints();
  j["new_points"] = split->GetNumberOfNewPoints();
  j["facets"] = split->GetNumberOfFacets();
  j["volume_in"] = vin;
  j["volume_out"] = vout;
  tvcli::json vals = tvcli::json::array();
  for (size_t i = 0; i < values.size(); ++i)
    vals.push_back({ { "value", values[i] }, { "facets", perValue[i] } });
  j["values"] = vals;
  j["pieces_per_block"] = perBlock;
  if (nanBlock)
    j["pieces_with_nan"] = nanBlock;
  if (!o.out.empty())
    j["output"] = o.out;
  if (!o.facets.empty())
    j["facets_output"] = o.facets;

  std::ostringstream s;
  s << o.read.file << ": " << tvcli::humanCount(tets->GetNumberOfCells()) << " tetrahedra, "
    << tvcli::humanCount(split->GetNumberOfSplitTets()) << " crossed by the isosurfaces\n"
    << "  split mesh: " << tvcli::humanCount(split->GetNumberOfPieces()) << " tetrahedra ("
    << tvcli::humanCount(split->GetNumberOfNewPoints()) << " new points on edges)\n";
  for (size_t b = 0; b < perBlock.size(); ++b)
  {
    s << "  block " << b << " (";
    if (b == 0)
      s << "below " << values[0];
    else if (b == values.size())
      s << "above " << values.back();
    else
      s << values[b - 1] << " .. " << values[b];
    s << "): " << tvcli::humanCount(perBlock[b]) << " tetrahedra\n";
  }
  s << "  volume " << vin << " -> " << vout << "\n";
  if (!o.out.empty())
    s << "wrote " << o.out << "\n";
  if (!o.facets.empty())
    s << "wrote " << o.facets << " (" << tvcli::humanCount(split->GetNumberOfFacets()) << " facets)\n";
  tvcli::emit(j, s.str());
}

void setupSplit(CLI::App& app)
{
  auto o = std::make_shared<SplitOptions>();
  app.description("split the tetrahedra along isosurfaces (thesis chapter 4 tables): the explicitly split mesh");
  tvcli::addReadOptions(app, o->read);
  app.add_option("--iso", o->values, "isovalue (repeat for several isosurfaces)")->required();
  app.add_option("-o,--output", o->out, "output split mesh (.vtu or .vtk)");
  app.add_option("--facets", o->facets, "also write the isosurface facets (.vtp or .vtk)");
  app.add_option("--tets-per-hex", o->tetsPerHex, "5 or 6 tetrahedra per hexahedron")->check(CLI::IsMember({ 5, 6 }));
  app.callback([o]() { runSplit(*o); });
}
} // namespace

TV_CLI_COMMAND("split", setupSplit);
