// tetviz multires build IN -o MODEL.vtu [--method refine|decimate] [--limit E]:
// the historical multiresolution model (thesis 6.2, tvMultiresBuild): every
// tetrahedron of a simplification history with its life interval of accuracy,
// as a .vtu.
// tetviz multires extract MODEL.vtu --error E [--focus x,y,z,r --focus-error
// E2] [--max-tets N] -o OUT.vtu: the level of detail at accuracy E %
// (tvMultiresExtract), E2 % inside the focus sphere (variable resolution), or
// the finest within N tets. --tf TF.json [--dtf DTF.json] --tf-error E3: the
// range-based acceptance (E3 % where the transfer function shows the field).
// --data IN: the dataset the model is applied to (it must be the one the model
// was built from); --measure: the output's accuracy measured at every datum.
#include "cmd_render_tf.h"
#include "tvCli.h"

#include "tvDiscontinuousTransferFunction.h"

#include "tvMultiresBuild.h"
#include "tvMultiresExtract.h"
#include "tvMultiresModelReader.h"
#include "tvMultiresModelWriter.h"

#include "tetviz/Core.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolumeProperty.h>

#include <sys/stat.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <vector>

namespace
{
using tvcli::json;

struct BuildOptions
{
  tvcli::ReadOptions read;
  std::string method = "refine";
  double limit = -1.0;
  int tetsPerHex = 6;
  bool compact = false;
  bool plainStream = false;
  std::string out;
};

struct ExtractOptions
{
  std::string model;
  double error = 1.0;
  long long maxTets = 0;
  std::vector<double> focus;
  double focusError = 0.1;
  std::string tf, dtf;
  double tfError = 0.1;
  double tfOpacity = 0.0;
  std::string data;
  bool measure = false;
  bool adjacency = false;
  std::string out;
};

long long fileSize(const std::string& f)
{
  struct stat s;
  return ::stat(f.c_str(), &s) == 0 ? static_cast<long long>(s.st_size) : -1;
}

bool isStream(const std::string& f)
{
  const std::string ext = ".tvstream";
  return f.size() >= ext.size() && f.compare(f.size() - ext.size(), ext.size(), ext) == 0;
}

/// A model written as a progressive stream (docs/MULTIRES_STREAM.md),
/// atomically; compact (version 3) unless `plain`. Returns the chunk count.
long long writeStream(vtkUnstructuredGrid* model, const std::string& file, bool plain)
{
  vtkNew<tvMultiresModelWriter> w;
  w->SetInputData(model);
  w->SetFileName(file.c_str());
  w->SetCompact(!plain);
  if (w->Write() != 1 || w->GetBytesWritten() == 0)
    throw tvcli::Failure{ "cannot write the stream " + file, 4 };
  return static_cast<long long>(w->GetNumberOfChunks());
}

double fieldValue(vtkDataSet* g, const char* name)
{
  vtkDataArray* a = vtkDataArray::SafeDownCast(g->GetFieldData()->GetAbstractArray(name));
  return a && a->GetNumberOfTuples() > 0 ? a->GetTuple1(0) : NAN;
}

void runBuild(const BuildOptions& o)
{
  if (o.limit > 100.0 || !std::isfinite(o.limit))
    throw tvcli::Failure{ "--limit must be a percentage in [0, 100]", 2 };
  if (o.out.empty())
    throw tvcli::Failure{ "multires build needs -o MODEL.vtu", 2 };
  vtkSmartPointer<vtkDataSet> ds = tvcli::read(o.read);
  if (!ds->GetPointData()->GetScalars())
    throw tvcli::Failure{ o.read.file + " has no point scalars to simplify (choose one with --scalars)", 2 };
  vtkNew<tvMultiresBuild> b;
  if (o.method == "refine")
  {
    b->SetInputData(ds);
    b->SetMethodToRefine();
  }
  else
  {
    b->SetInputData(tvcli::toTets(ds, o.tetsPerHex));
    b->SetMethodToDecimate();
  }
  b->SetLimitError(o.limit);
  b->SetCompactModel(o.compact);
  tetviz::Timer timer;
  tvcli::run(b, o.method == "refine" ? "refine" : "decimate");
  const double seconds = timer.seconds();
  vtkUnstructuredGrid* model = b->GetOutput();
  if (o.plainStream && !isStream(o.out))
    throw tvcli::Failure{ "--plain-stream needs -o MODEL.tvstream", 2 };
  long long chunks = -1;
  if (isStream(o.out))
    chunks = writeStream(model, o.out, o.plainStream);
  else
    tvcli::write(model, o.out, o.compact);
  tvcli::json j;
  j["input"] = o.read.file;
  j["method"] = o.method;
  j["input_vertices"] = ds->GetNumberOfPoints();
  j["model_tetrahedra"] = model->GetNumberOfCells();
  j["steps"] = b->GetNumberOfSteps();
  j["finest_error"] = fieldValue(model, "tvFinestError");
  j["coarsest_error"] = fieldValue(model, "tvCoarsestError");
  j["seconds"] = seconds;
  j["output"] = o.out;
  j["model_bytes"] = fileSize(o.out);
  j["compact"] = o.compact;
  if (chunks >= 0)
  {
    j["stream_version"] = o.plainStream ? 2 : 3;
    j["stream_chunks"] = chunks;
  }
  std::ostringstream s;
  s << o.read.file << ": multiresolution model by "
    << (o.method == "refine" ? "Delaunay refinement" : "edge-collapse decimation") << ", "
    << tvcli::humanCount(model->GetNumberOfCells()) << " tetrahedra ever, " << b->GetNumberOfSteps()
    << " steps, accuracy " << 100.0 * j["finest_error"].get<double>() << " % .. "
    << 100.0 * j["coarsest_error"].get<double>() << " %, in " << seconds << " s\n"
    << "wrote " << o.out << " (" << j["model_bytes"].get<long long>() << " bytes)\n";
  tvcli::emit(j, s.str());
}

void runExtract(const ExtractOptions& o)
{
  if (!(o.error >= 0.0 && o.error <= 100.0))
    throw tvcli::Failure{ "--error " + std::to_string(o.error) + " out of range: a percentage in [0, 100]", 2 };
  if (o.maxTets < 0)
    throw tvcli::Failure{ "--max-tets must be >= 0", 2 };
  if (!o.focus.empty())
  {
    if (o.focus.size() != 4)
      throw tvcli::Failure{ "--focus takes x,y,z,r (4 numbers)", 2 };
    for (double v : o.focus)
      if (!std::isfinite(v))
        throw tvcli::Failure{ "--focus values must be finite", 2 };
    if (!(o.focus[3] > 0.0))
      throw tvcli::Failure{ "--focus radius " + std::to_string(o.focus[3]) + " must be > 0", 2 };
    if (!(o.focusError >= 0.0 && o.focusError <= 100.0))
      throw tvcli::Failure{
        "--focus-error " + std::to_string(o.focusError) + " out of range: a percentage in [0, 100]", 2 };
  }
  vtkSmartPointer<vtkDataSet> ds;
  bool complete = true;
  long long fragments = -1;
  int version = 0;
  if (isStream(o.model))
  {
    struct stat st;
    if (::stat(o.model.c_str(), &st) != 0)
      throw tvcli::Failure{ "cannot open " + o.model, 3 };
    vtkNew<tvMultiresModelReader> reader;
    reader->SetFileName(o.model.c_str());
    tvcli::run(reader, "read");
    ds = reader->GetOutput();
    complete = reader->GetComplete();
    fragments = reader->GetNumberOfFragmentsRead();
    version = reader->GetVersion();
  }
  else
  {
    tvcli::ReadOptions r;
    r.file = o.model;
    ds = tvcli::read(r);
  }
  auto* model = vtkUnstructuredGrid::SafeDownCast(ds);
  const bool intervals = model && model->GetCellData()->GetArray("tvBorn") && model->GetCellData()->GetArray("tvDies");
  const bool history = model && model->GetCellData()->GetArray("tvCreatedBy") &&
    model->GetCellData()->GetArray("tvDestroyedBy") && model->GetFieldData()->GetAbstractArray("tvStepAccuracy");
  if (!intervals && !history)
    throw tvcli::Failure{ o.model + " is not a multiresolution model (no tvBorn/tvDies nor history cell arrays; make one with "
                                    "`tetviz multires build`)",
      2 };
  if (!(o.tfError >= 0.0 && o.tfError <= 100.0))
    throw tvcli::Failure{ "--tf-error " + std::to_string(o.tfError) + " out of range: a percentage in [0, 100]", 2 };
  if (!(o.tfOpacity >= 0.0) || !std::isfinite(o.tfOpacity))
    throw tvcli::Failure{ "--tf-opacity must be a finite opacity >= 0", 2 };
  if (o.measure && o.data.empty())
    throw tvcli::Failure{ "--measure needs --data (the dataset the model was built from)", 2 };
  double range[2] = { 0.0, 1.0 };
  if (auto* sr = vtkDataArray::SafeDownCast(model->GetFieldData()->GetAbstractArray("tvScalarRange")))
    if (sr->GetNumberOfTuples() >= 2)
      range[0] = sr->GetTuple1(0), range[1] = sr->GetTuple1(1);
  // The transfer functions are read as `tetviz render` reads them (one
  // format, one set of errors: cmd_render_tf.h); the acceptance uses their
  // scalar opacity and the DTF's jumps and surfaces.
  vtkSmartPointer<vtkPiecewiseFunction> opacity;
  vtkSmartPointer<tvDiscontinuousTransferFunction> dtf;
  tvrender::TransferFunctionOptions tfo;
  tfo.tf = o.tf;
  tfo.dtf = o.dtf;
  const double diagonal = model->GetLength() > 0 ? model->GetLength() : 1.0;
  json tfInfo;
  if (!o.tf.empty())
    opacity = tvrender::loadTransferFunction(tfo, range, diagonal, tfInfo)->GetScalarOpacity();
  if (!o.dtf.empty())
  {
    vtkSmartPointer<vtkVolumeProperty> own;
    json dtfInfo;
    dtf = tvrender::loadDtf(tfo, range, diagonal, dtfInfo, own);
    if (!own && !opacity)
      throw tvcli::Failure{ o.dtf + " has no base of its own (\"color\", \"opacity\"): give --tf too", 2 };
  }
  vtkSmartPointer<vtkDataSet> data;
  if (!o.data.empty())
  {
    tvcli::ReadOptions r;
    r.file = o.data;
    data = tvcli::read(r);
  }
  vtkNew<tvMultiresExtract> ex;
  ex->SetInputData(model);
  ex->SetError(o.error);
  ex->SetMaximumNumberOfTets(static_cast<vtkIdType>(o.maxTets));
  if (!o.focus.empty())
  {
    ex->SetFocusCenter(o.focus[0], o.focus[1], o.focus[2]);
    ex->SetFocusRadius(o.focus[3]);
    ex->SetFocusError(o.focusError);
  }
  ex->SetComputeFaceAdjacency(o.adjacency);
  if (opacity)
    ex->SetTransferFunction(opacity);
  if (dtf)
    ex->SetDiscontinuousTransferFunction(dtf);
  ex->SetTransferFunctionError(o.tfError);
  ex->SetTransferFunctionOpacityThreshold(o.tfOpacity);
  if (data)
    ex->SetDataInputData(data);
  ex->SetMeasureAccuracy(o.measure);
  tvcli::run(ex, "extract");
  vtkUnstructuredGrid* out = ex->GetOutput();
  if (!o.out.empty())
    tvcli::write(out, o.out);
  tvcli::json j;
  j["model"] = o.model;
  j["requested_error"] = o.error / 100.0;
  j["max_tets"] = o.maxTets;
  j["error"] = ex->GetLevelError();
  j["vertices"] = out->GetNumberOfPoints();
  j["tetrahedra"] = out->GetNumberOfCells();
  j["model_tetrahedra"] = model->GetNumberOfCells();
  j["extract_seconds"] = ex->GetExtractSeconds();
  if (ex->GetSelectionSeconds() > 0)
    j["selection_seconds"] = ex->GetSelectionSeconds();
  if (o.adjacency)
    j["adjacency_seconds"] = ex->GetAdjacencySeconds();
  if (fragments >= 0)
  {
    j["stream_complete"] = complete;
    j["stream_fragments"] = fragments;
    j["stream_version"] = version;
  }
  std::ostringstream s;
  s << o.model << ": level of detail at " << 100.0 * ex->GetLevelError() << " %";
  if (!o.focus.empty())
  {
    j["focus"] = o.focus;
    j["requested_focus_error"] = o.focusError / 100.0;
    j["focus_error"] = ex->GetFocusLevelError();
    j["applied_fragments"] = ex->GetNumberOfAppliedFragments();
    s << ", " << 100.0 * ex->GetFocusLevelError() << " % within " << o.focus[3] << " of (" << o.focus[0] << ", "
      << o.focus[1] << ", " << o.focus[2] << ")";
  }
  if (opacity || dtf)
  {
    j["transfer_function"] = o.tf.empty() ? o.dtf : o.tf;
    if (!o.dtf.empty())
      j["dtf"] = o.dtf;
    j["requested_tf_error"] = o.tfError / 100.0;
    j["tf_error"] = ex->GetTransferFunctionLevelError();
    j["tf_opacity_threshold"] = o.tfOpacity;
    j["applied_fragments"] = ex->GetNumberOfAppliedFragments();
    s << ", " << 100.0 * ex->GetTransferFunctionLevelError() << " % where the transfer function shows the field";
  }
  if (data)
    j["data"] = o.data;
  if (o.measure)
  {
    j["measured_error"] = ex->GetMeasuredError();
    j["measured_warping"] = ex->GetMeasuredWarping();
  }
  s << ": "
    << tvcli::humanCount(out->GetNumberOfPoints()) << " vertices, " << tvcli::humanCount(out->GetNumberOfCells())
    << " tetrahedra (of " << tvcli::humanCount(model->GetNumberOfCells()) << " in the model), extracted in "
    << ex->GetExtractSeconds() << " s\n";
  if (o.measure)
    s << "measured at every datum of " << o.data << ": error " << 100.0 * ex->GetMeasuredError() << " %, warping "
      << 100.0 * ex->GetMeasuredWarping() << " %\n";
  if (!o.out.empty())
  {
    j["output"] = o.out;
    s << "wrote " << o.out << "\n";
  }
  tvcli::emit(j, s.str());
}

void setupMultires(CLI::App& app)
{
  app.description("multiresolution (thesis chapter 6): build the historical model, extract levels of detail");
  app.require_subcommand(1);
  auto b = std::make_shared<BuildOptions>();
  CLI::App* build = app.add_subcommand("build", "the historical model of a simplification (tvMultiresBuild)");
  tvcli::addReadOptions(*build, b->read);
  build->add_option("--method", b->method, "refine (regular, curvilinear, scattered data) or decimate (any tet mesh)")
    ->check(CLI::IsMember({ "refine", "decimate" }));
  build->add_option("--limit", b->limit,
    "where the history stops, %: refine, the finest accuracy (default 0); decimate, the coarsest (default 4)");
  build->add_option("--tets-per-hex", b->tetsPerHex, "decimate: 5 or 6 tetrahedra per hexahedron of a grid input")
    ->check(CLI::IsMember({ 5, 6 }));
  build->add_flag("--compact", b->compact,
    "compact model: no tvBorn/tvDies (recomputed on extraction), 32-bit ids, LZMA compression");
  build->add_flag("--plain-stream", b->plainStream,
    ".tvstream: the plain layout (version 2, one raw record per fragment) instead of the compact one (version 3, "
    "LZMA-compressed chunks)");
  build->add_option("-o,--output", b->out, "the model (.vtu; .tvstream: the progressive stream, compact)")->required();
  build->callback([b]() { runBuild(*b); });

  auto e = std::make_shared<ExtractOptions>();
  CLI::App* extract = app.add_subcommand("extract", "a level of detail of a model (tvMultiresExtract)");
  extract->add_option("model", e->model, "the model (.vtu or .tvstream from `tetviz multires build`)")->required();
  extract->add_option("--error", e->error, "accuracy, % of the scalar range and of the diagonal (default 1)");
  extract->add_option("--max-tets", e->maxTets, "the finest level within this many tetrahedra (0: no budget)");
  extract->add_option("--focus", e->focus, "focus sphere x,y,z,r: accuracy --focus-error inside it (variable resolution)")
    ->delimiter(',')
    ->expected(4);
  extract->add_option("--focus-error", e->focusError, "accuracy inside the focus sphere, % (default 0.1)");
  extract->add_option("--tf", e->tf,
    "transfer function (JSON, as `tetviz render --tf`): accuracy --tf-error where its opacity is non-zero");
  extract->add_option("--dtf", e->dtf,
    "discontinuous transfer function (JSON, as `tetviz render --dtf`): its jumps and surfaces count too");
  extract->add_option("--tf-error", e->tfError, "accuracy where the transfer function shows the field, % (default 0.1)");
  extract->add_option("--tf-opacity", e->tfOpacity, "opacity above which a scalar counts as shown (default 0)");
  extract->add_option("--data", e->data,
    "the dataset the model is applied to: must be the one it was built from (its point arrays go to the output)");
  extract->add_flag("--measure", e->measure, "measure the output's error and warping at every datum of --data");
  extract->add_flag("--adjacency", e->adjacency,
    "add the face adjacency (cell array tvNeighbors, read off the model's face rings, thesis 6.4)");
  extract->add_option("-o,--output", e->out, "output mesh (.vtu or .vtk)");
  extract->callback([e]() { runExtract(*e); });
}
} // namespace

TV_CLI_COMMAND("multires", setupMultires);
