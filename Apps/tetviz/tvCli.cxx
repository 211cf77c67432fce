#include "tvCli.h"

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCellTypes.h>
#include <vtkCommand.h>
#include <vtkDataSet.h>
#include <vtkDataSetWriter.h>
#include <vtkImageData.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataSetWriter.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "tvDatasetReader.h"
#include "tvTetrahedralize.h"

#include <cstdio>
#include <iostream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace tvcli
{
GlobalOptions& options()
{
  static GlobalOptions o;
  return o;
}

std::vector<Command>& registry()
{
  static std::vector<Command> r;
  return r;
}

namespace
{
/// Strips VTK's "ERROR: In file, line N\nvtkClass (0x..): " preamble.
std::string lastLine(const std::string& text)
{
  std::string s = text;
  while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
    s.pop_back();
  const auto nl = s.rfind('\n');
  if (nl != std::string::npos)
    s = s.substr(nl + 1);
  const auto colon = s.find("): ");
  if (colon != std::string::npos && s.rfind("vtk", 0) == 0)
    s = s.substr(colon + 3);
  else if (colon != std::string::npos && s.rfind("tv", 0) == 0)
    s = s.substr(colon + 3);
  return s;
}

struct ProgressState
{
  std::string stage;
  int lastPercent = -1;
  bool show = false;
};

void onProgress(vtkObject*, unsigned long, void* clientData, void* callData)
{
  auto* st = static_cast<ProgressState*>(clientData);
  const double f = *static_cast<double*>(callData);
  const int pct = static_cast<int>(f * 100.0 + 0.5);
  if (!st->show || pct == st->lastPercent)
    return;
  st->lastPercent = pct;
  const int width = 30;
  const int filled = pct * width / 100;
  std::fprintf(stderr, "\r%-24.24s [%.*s%*s] %3d%%", st->stage.c_str(), filled, "##############################",
    width - filled, "", pct);
  if (pct >= 100)
    std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

struct ErrorState
{
  std::string message;
};

void onError(vtkObject*, unsigned long, void* clientData, void* callData)
{
  auto* st = static_cast<ErrorState*>(clientData);
  if (st->message.empty() && callData)
    st->message = lastLine(static_cast<const char*>(callData));
}

bool exists(const std::string& f)
{
  struct stat s;
  return ::stat(f.c_str(), &s) == 0;
}

std::string lower(std::string s)
{
  for (auto& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string extension(const std::string& f)
{
  const auto dot = f.rfind('.');
  return dot == std::string::npos ? std::string() : lower(f.substr(dot + 1));
}
} // namespace

void run(vtkAlgorithm* algorithm, const std::string& stage)
{
  ProgressState progress;
  progress.stage = stage;
  progress.show = !options().quiet && !options().json && ::isatty(2);
  ErrorState error;
  vtkNew<vtkCallbackCommand> pc;
  pc->SetCallback(onProgress);
  pc->SetClientData(&progress);
  vtkNew<vtkCallbackCommand> ec;
  ec->SetCallback(onError);
  ec->SetClientData(&error);
  const unsigned long p = algorithm->AddObserver(vtkCommand::ProgressEvent, pc);
  const unsigned long e = algorithm->AddObserver(vtkCommand::ErrorEvent, ec);
  algorithm->Update();
  algorithm->RemoveObserver(p);
  algorithm->RemoveObserver(e);
  if (progress.show && progress.lastPercent >= 0 && progress.lastPercent < 100)
    std::fprintf(stderr, "\n");
  if (!error.message.empty() || algorithm->GetErrorCode() != 0)
  {
    throw Failure{ stage + ": " + (error.message.empty() ? std::string("failed") : error.message), 4 };
  }
}

void addReadOptions(CLI::App& app, ReadOptions& o)
{
  app.add_option("file", o.file, "input dataset (.vtu .vtk .vti .vts .vtp .slc .raw, PLOT3D .bin/.xyz)")
    ->required();
  app.add_option("--q", o.qfile, "PLOT3D solution (q) file; default: the xyz file name with xyz -> q");
  app.add_option("--function", o.function, "PLOT3D scalar function number (100 density, 110 pressure, 153 velocity magnitude)");
  app.add_option("--scalars", o.scalars, "name of the point array to use as the scalar field");
  app.add_option("--raw-dims", o.rawDimensions, "dimensions of a .raw volume (default: cube root of its size)")
    ->expected(3);
  app.add_option("--raw-type", o.rawType, "scalar type of a .raw volume (uint8, uint16, float32, ...)");
}

vtkSmartPointer<vtkDataSet> read(const ReadOptions& o)
{
  if (!exists(o.file))
    throw Failure{ "no such file: " + o.file, 3 };
  if (!o.qfile.empty() && !exists(o.qfile))
    throw Failure{ "no such file: " + o.qfile, 3 };
  vtkNew<tvDatasetReader> reader;
  reader->SetFileName(o.file.c_str());
  if (!o.qfile.empty())
    reader->SetQFileName(o.qfile.c_str());
  if (o.function >= 0)
    reader->SetScalarFunctionNumber(o.function);
  if (!o.scalars.empty())
    reader->SetScalarArrayName(o.scalars.c_str());
  if (o.rawDimensions.size() == 3)
    reader->SetRawDimensions(o.rawDimensions[0], o.rawDimensions[1], o.rawDimensions[2]);
  {
    static const std::pair<const char*, int> types[] = { { "uint8", VTK_UNSIGNED_CHAR }, { "int8", VTK_SIGNED_CHAR },
      { "uint16", VTK_UNSIGNED_SHORT }, { "int16", VTK_SHORT }, { "uint32", VTK_UNSIGNED_INT }, { "int32", VTK_INT },
      { "float32", VTK_FLOAT }, { "float64", VTK_DOUBLE } };
    int type = -1;
    for (const auto& t : types)
      if (o.rawType == t.first)
        type = t.second;
    if (type < 0)
      throw Failure{ "unknown --raw-type '" + o.rawType + "' (uint8, int8, uint16, int16, uint32, int32, float32, float64)", 2 };
    reader->SetRawScalarType(type);
  }
  run(reader, "read");
  vtkDataSet* ds = vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
  if (!ds)
    throw Failure{ "read: " + o.file + " holds no dataset", 4 };
  vtkSmartPointer<vtkDataSet> out;
  out.TakeReference(ds->NewInstance());
  out->ShallowCopy(ds);
  return out;
}

vtkSmartPointer<vtkUnstructuredGrid> toTets(vtkDataSet* ds, int tetsPerHex)
{
  vtkNew<tvTetrahedralize> tet;
  tet->SetInputData(ds);
  tet->SetTetsPerHex(tetsPerHex);
  run(tet, "tetrahedralize");
  vtkSmartPointer<vtkUnstructuredGrid> out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->ShallowCopy(tet->GetOutput());
  return out;
}

void write(vtkDataSet* ds, const std::string& file)
{
  const std::string ext = extension(file);
  ErrorState error;
  vtkNew<vtkCallbackCommand> ec;
  ec->SetCallback(onError);
  ec->SetClientData(&error);
  int ok = 0;
  if (ext == "vtk")
  {
    vtkNew<vtkDataSetWriter> w;
    w->SetFileName(file.c_str());
    w->SetFileTypeToBinary();
    w->SetInputData(ds);
    w->AddObserver(vtkCommand::ErrorEvent, ec);
    ok = w->Write();
  }
  else if (ext == "vtu" || ext == "vtp" || ext == "vti" || ext == "vts" || ext == "vtr")
  {
    vtkNew<vtkXMLDataSetWriter> w;
    w->SetFileName(file.c_str());
    w->SetInputData(ds);
    w->AddObserver(vtkCommand::ErrorEvent, ec);
    ok = w->Write();
  }
  else
  {
    throw Failure{ "cannot write '" + file + "': use .vtu, .vtp, .vti, .vts or .vtk", 2 };
  }
  if (ok != 1 || !error.message.empty())
    throw Failure{ "write " + file + ": " + (error.message.empty() ? "failed" : error.message), 4 };
}

void emit(const json& j, const std::string& text)
{
  if (options().json)
    std::cout << j.dump(2) << std::endl;
  else
    std::cout << text;
}

std::string humanCount(long long n)
{
  std::string s = std::to_string(n < 0 ? -n : n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3)
    s.insert(static_cast<size_t>(i), ",");
  return n < 0 ? "-" + s : s;
}

} // namespace tvcli

namespace
{
/// Routes VTK's messages: errors are kept for the one-line report (the
/// algorithm's ErrorEvent carries them), warnings go to stderr with a prefix
/// unless --quiet/--json, debug text only with --verbose.
class tvCliOutputWindow : public vtkOutputWindow
{
public:
  static tvCliOutputWindow* New();
  vtkTypeMacro(tvCliOutputWindow, vtkOutputWindow);
  void DisplayText(const char* t) override
  {
    if (tvcli::options().verbose)
      std::cerr << t;
  }
  void DisplayErrorText(const char* t) override
  {
    if (tvcli::options().verbose)
      std::cerr << "tetviz: vtk error: " << tvcli::lastLine(t) << "\n";
  }
  void DisplayWarningText(const char* t) override
  {
    if (!tvcli::options().quiet && !tvcli::options().json)
      std::cerr << "tetviz: warning: " << tvcli::lastLine(t) << "\n";
  }
  void DisplayGenericWarningText(const char* t) override { this->DisplayWarningText(t); }
  void DisplayDebugText(const char* t) override { this->DisplayText(t); }
};
vtkStandardNewMacro(tvCliOutputWindow);
} // namespace

int main(int argc, char** argv)
{
  vtkNew<tvCliOutputWindow> window;
  vtkOutputWindow::SetInstance(window);

  CLI::App app{ "tetviz: volume visualization on tetrahedral meshes (TetViz " TETVIZ_VERSION ")" };
  app.require_subcommand(1);
  app.add_flag("--json", tvcli::options().json, "machine-readable JSON on stdout");
  app.add_flag("-q,--quiet", tvcli::options().quiet, "no progress bar, no warnings");
  app.add_flag("-v,--verbose", tvcli::options().verbose, "show VTK's own messages");
  app.set_version_flag("--version", std::string("tetviz ") + TETVIZ_VERSION);
  for (auto& c : tvcli::registry())
  {
    CLI::App* sub = app.add_subcommand(c.name);
    // --json is accepted after the subcommand too
    sub->add_flag("--json", tvcli::options().json, "machine-readable JSON on stdout");
    c.setup(*sub);
  }
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  catch (const tvcli::Failure& f)
  {
    std::cerr << "tetviz: error: " << f.what << std::endl;
    return f.code;
  }
  catch (const std::exception& e)
  {
    std::cerr << "tetviz: error: " << e.what() << std::endl;
    return 4;
  }
  return 0;
}
