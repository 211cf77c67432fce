// tetviz simplify IN --method refine|decimate --error E --warping D -o OUT.vtu:
// the smallest mesh found within a field error of E % of the scalar range and
// a warping of D % of the bounding-box diagonal (thesis chapter 5):
// Delaunay refinement (tvTetraRefine, 5.3) or edge-collapse decimation
// (tvTetraDecimate, 5.4). The result's accuracy is then measured, not
// assumed: every datum of the input is located in the output with exact
// predicates and interpolated there (tetviz::measureAccuracy).
#include "tvCli.h"

#include "tvTetraDecimate.h"
#include "tvTetraRefine.h"

#include "tetviz/simplify/Accuracy.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>

#include <array>
#include <cmath>
#include <sstream>

namespace
{
struct SimplifyOptions
{
  tvcli::ReadOptions read;
  std::string method = "refine";
  double error = 1.0;
  double warping = 1.0;
  std::vector<int> blocks;
  int tetsPerHex = 6;
  std::string out;
  bool verify = true;
};

double fieldValue(vtkUnstructuredGrid* g, const char* name)
{
  vtkDataArray* a = vtkDataArray::SafeDownCast(g->GetFieldData()->GetAbstractArray(name));
  return a && a->GetNumberOfTuples() > 0 ? a->GetTuple1(0) : NAN;
}

/// Every datum of `input` located in `output` (whose point array tvInputPointId
/// or tvSourcePoint names the input point of each output point).
tetviz::AccuracyReport verify(vtkDataSet* input, vtkDataArray* scalars, vtkUnstructuredGrid* output, bool curvilinear)
{
  const vtkIdType n = input->GetNumberOfPoints();
  std::vector<double> xyz(3 * static_cast<std::size_t>(n)), f(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    input->GetPoint(i, &xyz[3 * i]);
    f[i] = scalars->GetComponent(i, 0);
  }
  vtkDataArray* ids = output->GetPointData()->GetArray("tvInputPointId");
  if (!ids)
    ids = output->GetPointData()->GetArray("tvSourcePoint");
  if (!ids)
    throw tvcli::Failure{ "the simplified mesh has no input point ids to verify it by", 4 };
  std::vector<std::array<tetviz::Id, 4>> tets;
  tets.reserve(static_cast<std::size_t>(output->GetNumberOfCells()));
  for (vtkIdType c = 0; c < output->GetNumberOfCells(); ++c)
  {
    const vtkIdType* p;
    vtkIdType np;
    output->GetCellPoints(c, np, p);
    if (np != 4)
      throw tvcli::Failure{ "the simplified mesh has a cell that is not a tetrahedron", 4 };
    std::array<tetviz::Id, 4> t;
    for (int k = 0; k < 4; ++k)
      t[k] = static_cast<tetviz::Id>(ids->GetComponent(p[k], 0));
    tets.push_back(t);
  }
  std::array<tetviz::Id, 3> dims{ { 0, 0, 0 } };
  if (auto* sg = vtkStructuredGrid::SafeDownCast(input); sg && curvilinear)
  {
    int d[3];
    sg->GetDimensions(d);
    dims = { d[0], d[1], d[2] };
  }
  return tetviz::measureAccuracy(tetviz::PointsView(xyz.data(), n), tetviz::ScalarView(f.data(), n), tets, dims);
}

void runSimplify(const SimplifyOptions& o)
{
  if (o.method != "refine" && o.method != "decimate")
    throw tvcli::Failure{ "--method must be refine or decimate (got " + o.method + ")", 2 };
  if (!(o.error >= 0) || !(o.warping >= 0) || !std::isfinite(o.error) || !std::isfinite(o.warping))
    throw tvcli::Failure{ "--error and --warping must be finite percentages >= 0", 2 };
  if (!o.blocks.empty() && o.method != "refine")
    throw tvcli::Failure{ "--blocks applies to --method refine only", 2 };
  vtkSmartPointer<vtkDataSet> ds = tvcli::read(o.read);
  vtkDataArray* scalars = ds->GetPointData()->GetScalars();
  if (!scalars)
    throw tvcli::Failure{ o.read.file + " has no point scalars to simplify (choose one with --scalars)", 2 };

  tetviz::Timer timer;
  double seconds = 0.0;
  vtkSmartPointer<vtkUnstructuredGrid> out;
  vtkSmartPointer<vtkDataSet> reference = ds; // the data the result is measured against
  bool curvilinear = false;
  if (o.method == "refine")
  {
    vtkNew<tvTetraRefine> f;
    f->SetInputData(ds);
    f->SetMaximumError(o.error);
    f->SetMaximumWarping(o.warping);
    if (o.blocks.size() == 3)
      f->SetBlocks(o.blocks[0], o.blocks[1], o.blocks[2]);
    timer.reset();
    tvcli::run(f, "refine");
    seconds = timer.seconds();
    out = f->GetOutput();
    curvilinear = vtkStructuredGrid::SafeDownCast(ds) != nullptr;
  }
  else
  {
    vtkSmartPointer<vtkUnstructuredGrid> tets = tvcli::toTets(ds, o.tetsPerHex);
    vtkNew<tvTetraDecimate> f;
    f->SetInputData(tets);
    f->SetMaximumError(o.error);
    f->SetMaximumWarping(o.warping);
    timer.reset();
    tvcli::run(f, "decimate");
    seconds = timer.seconds();
    out = f->GetOutput();
    reference = tets;
  }
  if (!o.out.empty())
    tvcli::write(out, o.out);

  tvcli::json j;
  j["input"] = o.read.file;
  j["method"] = o.method;
  j["input_vertices"] = reference->GetNumberOfPoints();
  j["requested_error"] = o.error / 100.0;
  j["requested_warping"] = o.warping / 100.0;
  j["vertices"] = out->GetNumberOfPoints();
  j["tetrahedra"] = out->GetNumberOfCells();
  j["seconds"] = seconds;
  j["max_error"] = fieldValue(out, "tvMaxError");
  j["max_warping"] = fieldValue(out, "tvMaxWarping");
  std::ostringstream s;
  s << o.read.file << ": " << tvcli::humanCount(reference->GetNumberOfPoints()) << " vertices -> "
    << tvcli::humanCount(out->GetNumberOfPoints()) << " vertices, " << tvcli::humanCount(out->GetNumberOfCells())
    << " tetrahedra by " << (o.method == "refine" ? "Delaunay refinement" : "edge-collapse decimation") << " in "
    << seconds << " s\n"
    << "  error " << 100.0 * j["max_error"].get<double>() << " % of the range (asked " << o.error << " %), warping "
    << 100.0 * j["max_warping"].get<double>() << " % of the diagonal (asked " << o.warping << " %)\n";
  // tvTetraDecimate measures its own result at every datum (tvMaxError is
  // that measure): only the refinement is measured here.
  const bool measuredByFilter = o.method == "decimate";
  if (o.verify || measuredByFilter)
  {
    tetviz::AccuracyReport r;
    if (measuredByFilter)
    {
      r.maxError = j["max_error"].get<double>();
      r.maxWarping = j["max_warping"].get<double>();
      r.outside = static_cast<tetviz::Id>(fieldValue(out, "tvDataOutside"));
    }
    else
      r = verify(reference, reference->GetPointData()->GetScalars(), out, curvilinear);
    j["measured_error"] = r.maxError;
    j["measured_warping"] = r.maxWarping;
    j["data_outside"] = r.outside;
    s << "  measured at every input datum: error " << 100.0 * r.maxError << " %, warping " << 100.0 * r.maxWarping
      << " %" << (r.outside ? " (" + std::to_string(r.outside) + " data outside, projected on the boundary)" : "")
      << "\n";
    // The guarantee, checked: a measured accuracy above the requested one is
    // a failure of the algorithm, not a result.
    const double slack = 1e-12;
    if (r.maxError > o.error / 100.0 + slack || r.maxWarping > o.warping / 100.0 + slack)
      throw tvcli::Failure{ "the simplified mesh misses the requested accuracy: measured error " +
          std::to_string(100.0 * r.maxError) + " %, warping " + std::to_string(100.0 * r.maxWarping) + " %",
        4 };
  }
  if (!o.out.empty())
  {
    j["output"] = o.out;
    s << "wrote " << o.out << "\n";
  }
  tvcli::emit(j, s.str());
}

void setupSimplify(CLI::App& app)
{
  auto o = std::make_shared<SimplifyOptions>();
  app.description("simplify within a field error and a domain warping (thesis chapter 5): Delaunay refinement or "
                  "edge-collapse decimation");
  tvcli::addReadOptions(app, o->read);
  app.add_option("--method", o->method, "refine (regular, curvilinear, scattered data) or decimate (any tet mesh)")
    ->check(CLI::IsMember({ "refine", "decimate" }));
  app.add_option("--error", o->error, "largest field error, % of the scalar range (default 1)");
  app.add_option("--warping", o->warping, "largest warping, % of the bounding-box diagonal (default 1)");
  app.add_option("--blocks", o->blocks, "refine by independent blocks i,j,k in parallel (thesis 5.3.1)")
    ->expected(3)
    ->delimiter(',');
  app.add_option("--tets-per-hex", o->tetsPerHex, "decimate: 5 or 6 tetrahedra per hexahedron of a grid input")
    ->check(CLI::IsMember({ 5, 6 }));
  app.add_option("-o,--output", o->out, "output mesh (.vtu or .vtk)");
  app.add_flag("!--no-verify", o->verify, "refine: skip measuring the result at every input datum (the decimation always measures its own)");
  app.callback([o]() { runSimplify(*o); });
}
} // namespace

TV_CLI_COMMAND("simplify", setupSimplify);
