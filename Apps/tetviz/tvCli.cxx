#include "tvCli.h"

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCellTypes.h>
#include <vtkCommand.h>
#include <vtkDataSet.h>
#include <vtkDataSetWriter.h>
#include <vtkImageData.h>
#include <vtkLogger.h>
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

#include "tetviz/mesh/InputCheck.h"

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
/// One line out of a VTK message: drops VTK's "ERROR: In file, line N"
/// preamble and the "vtkClass (0x..): " prefix, and joins the remaining lines
/// (a reader's message and its causes) with "; ".
std::string lastLine(const std::string& text)
{
  std::istringstream in(text);
  std::string line;
  std::string out;
  while (std::getline(in, line))
  {
    if (line.rfind("ERROR: In ", 0) == 0 || line.rfind("Warning: In ", 0) == 0 ||
      line.rfind("Generic Warning: In ", 0) == 0)
      continue;
    const auto colon = line.find("): ");
    if (colon != std::string::npos && (line.rfind("vtk", 0) == 0 || line.rfind("tv", 0) == 0) &&
      line.find(" (0x") != std::string::npos && line.find(" (0x") < colon)
      line = line.substr(colon + 3);
    // collapse white space
    std::string t;
    bool space = false;
    for (char c : line)
    {
      const bool ws = c == ' ' || c == '\t' || c == '\r';
      if (ws)
      {
        space = !t.empty();
        continue;
      }
      if (space)
        t += ' ';
      space = false;
      t += c;
    }
    if (t.empty())
      continue;
    if (!out.empty())
      out += (out.back() == ':' ? " " : "; ");
    out += t;
  }
  return out;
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
    // malformed input reported by the kernel's checks is bad input (2)
    const bool input = error.message.find(tetviz::kInputErrorPrefix) != std::string::npos;
    throw Failure{ stage + ": " + (error.message.empty() ? std::string("failed") : error.message), input ? 2 : 4 };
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
  try
  {
    run(reader, "read");
  }
  catch (Failure& f)
  {
    f.code = 2; // an unreadable or corrupt file is bad input
    throw;
  }
  vtkDataSet* ds = vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
  if (!ds)
    throw Failure{ "read: " + o.file + " holds no dataset", 2 };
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

AtomicOutput::AtomicOutput(std::string file)
  : File(std::move(file))
{
  const auto slash = this->File.rfind('/');
  const std::string dir = slash == std::string::npos ? std::string() : this->File.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? this->File : this->File.substr(slash + 1);
  const std::string ext = extension(base);
  this->Temp = dir + "." + base + ".tmp" + std::to_string(::getpid()) + (ext.empty() ? "" : "." + ext);
}

AtomicOutput::~AtomicOutput()
{
  if (!this->Committed)
    std::remove(this->Temp.c_str());
}

void AtomicOutput::commit()
{
  if (!exists(this->Temp))
    throw Failure{ "write " + this->File + ": nothing was written", 4 };
  if (std::rename(this->Temp.c_str(), this->File.c_str()) != 0)
    throw Failure{ "write " + this->File + ": cannot rename the temporary file " + this->Temp + " onto it", 4 };
  this->Committed = true;
}

void write(vtkDataSet* ds, const std::string& file, bool compact)
{
  const std::string ext = extension(file);
  if (ext != "vtk" && ext != "vtu" && ext != "vtp" && ext != "vti" && ext != "vts" && ext != "vtr")
  {
    throw Failure{ "cannot write '" + file + "': use .vtu, .vtp, .vti, .vts or .vtk", 2 };
  }
  AtomicOutput output(file);
  ErrorState error;
  vtkNew<vtkCallbackCommand> ec;
  ec->SetCallback(onError);
  ec->SetClientData(&error);
  int ok = 0;
  if (ext == "vtk")
  {
    vtkNew<vtkDataSetWriter> w;
    w->SetFileName(output.temp().c_str());
    w->SetFileTypeToBinary();
    w->SetInputData(ds);
    w->AddObserver(vtkCommand::ErrorEvent, ec);
    ok = w->Write();
  }
  else
  {
    vtkNew<vtkXMLDataSetWriter> w;
    w->SetFileName(output.temp().c_str());
    w->SetInputData(ds);
    if (compact)
    {
      w->SetCompressorTypeToLZMA();
      if (ds->GetNumberOfPoints() < VTK_INT_MAX && ds->GetNumberOfCells() < VTK_INT_MAX / 8)
        w->SetIdTypeToInt32();
    }
    w->AddObserver(vtkCommand::ErrorEvent, ec);
    ok = w->Write();
  }
  if (ok != 1 || !error.message.empty())
    throw Failure{ "write " + file + ": " + (error.message.empty() ? "failed" : error.message), 4 };
  output.commit();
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
  // VTK also logs every error through vtkLogger (multi-line pipeline dumps on
  // stderr): only with -v. The option is looked for before parsing, since the
  // subcommands run inside app.parse().
  bool verbose = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "-v" || a == "--verbose")
      verbose = true;
    if (a.size() > 1 && a[0] == '-' && a[1] != '-' && a.find('v') != std::string::npos &&
      a.find_first_not_of("-qv") == std::string::npos)
      verbose = true; // -qv, -vq
  }
  vtkLogger::SetStderrVerbosity(verbose ? vtkLogger::VERBOSITY_WARNING : vtkLogger::VERBOSITY_OFF);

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
    std::cerr << "tetviz: error: " << tvcli::lastLine(f.what) << std::endl;
    return f.code;
  }
  catch (const std::bad_alloc&)
  {
    std::cerr << "tetviz: error: out of memory" << std::endl;
    return 4;
  }
  catch (const tetviz::InputError& e)
  {
    std::cerr << "tetviz: error: " << tvcli::lastLine(e.what()) << std::endl;
    return 2;
  }
  catch (const std::exception& e)
  {
    std::cerr << "tetviz: error: " << tvcli::lastLine(e.what()) << std::endl;
    return 4;
  }
  return 0;
}
