// tetviz_bench: a registry of benchmark comparisons, each one measuring a
// TetViz implementation next to its VTK peer on the same dataset, in the same
// run. See bench/README.md.
//
// Adding a comparison: drop a file in bench/cases/ (globbed) and register it
// at static-initialisation time:
//
//   TVBENCH_REGISTER(registerMyCases)
//   {
//     tvbench::Comparison c;
//     c.caseName = "isosurface";           // selected with --case isosurface
//     c.variant = "one isovalue";          // a row per variant and dataset
//     c.datasetKind = tvbench::DatasetKind::Grid;
//     c.ours = { "tvSomething", [](const tvbench::Input& in) { ...; return work; } };
//     c.peer = { "vtkSomething", ... };
//     tvbench::registerComparison(std::move(c));
//   }
//
// A side's factory prepares everything that must not be measured (derived
// inputs, conversions) and returns a Work whose run() is the measured code.
// Each side runs in its own forked processes (one for time, one for memory),
// so nothing one side allocates or caches is seen by the other.
#pragma once

#include <vtkDataSet.h>
#include <vtkSmartPointer.h>

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tvbench
{

/// What a comparison can run on.
enum class DatasetKind
{
  Grid,   // structured volume: vtkImageData or vtkStructuredGrid with point scalars
  Points, // scattered points (vtkPolyData) with point scalars
};
const char* datasetKindName(DatasetKind k);

/// A dataset the runner knows. load() runs inside the worker processes.
struct DatasetInfo
{
  std::string name;        // "c60", "bluntfin", "post": selected with --data
  std::string group;       // "embedded" or "real": --data embedded / --data real
  DatasetKind kind = DatasetKind::Grid;
  std::string description; // one line
  /// Empty when the dataset can be loaded, else why not (e.g. file missing).
  std::function<std::string()> missing;
  /// The dataset with its scalar field as the active point scalars. Throws on error.
  std::function<vtkSmartPointer<vtkDataSet>()> load;
};
void registerDataset(DatasetInfo d);
const std::vector<DatasetInfo>& datasets();

/// Result figures a side reports after its last timed run, printed next to
/// the other side's to show both computed the same thing ("tets" -> 224874).
using Figures = std::vector<std::pair<std::string, double>>;

/// The prepared, repeatable measured work of one side on one dataset.
struct Work
{
  /// The measured code. Called once per repetition (after reset()).
  std::function<void()> run;
  /// Optional, not measured: called before every run but the first, e.g. to
  /// release the previous run's output.
  std::function<void()> reset;
  /// Optional, not measured: called once after the last run.
  std::function<Figures()> figures;
};

/// What a side's factory receives.
struct Input
{
  const DatasetInfo* info = nullptr;
  vtkSmartPointer<vtkDataSet> data; // as returned by DatasetInfo::load
};

struct Side
{
  std::string label; // "tvTetrahedralize (TetsPerHex 5)"
  /// Prepares the work (not measured). Throw NotAvailable when the
  /// implementation is not built, std::exception on error.
  std::function<Work(const Input&)> prepare;
};

/// Thrown by a factory whose implementation is missing from this build.
class NotAvailable : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct Comparison
{
  std::string caseName; // selected with --case
  std::string variant;  // "5 tets/hex"
  DatasetKind datasetKind = DatasetKind::Grid;
  double order = 100;   // rows are sorted by (order, registration)
  Side ours;            // TetViz
  Side peer;            // VTK
  std::string note;     // how the comparison is made fair, printed under the table
};
void registerComparison(Comparison c);
std::vector<Comparison> comparisons(); // sorted by order

/// Registration at static-initialisation time (see the top of this file).
struct Registrar
{
  explicit Registrar(void (*f)()) { f(); }
};
#define TVBENCH_REGISTER(fn)                                                                       \
  static void fn();                                                                                \
  static const ::tvbench::Registrar fn##Registrar(&fn);                                            \
  static void fn()

// ------------------------------------------------------------ measurement

struct Options
{
  int repeat = 5;
  int warmup = 1;
  int threads = 0;       // 0: the SMP default
  bool fork = true;      // false: everything in-process, no memory figure
  double timeout = 900;  // seconds per worker process
  bool verbose = false;
};

/// One side measured on one dataset.
struct SideResult
{
  std::string label;
  bool ok = false;
  bool available = true;
  std::string error;
  std::vector<double> timesMs; // the timed repetitions
  double medianMs = 0, minMs = 0, maxMs = 0;
  bool haveMemory = false;
  double peakIncreaseMiB = 0; // peak RSS during the run minus RSS before it
  double baselineMiB = 0;     // RSS before the run (dataset and prepared input loaded)
  std::string memoryMethod;   // "clear_refs" or "fork" (see README)
  std::string memoryError;    // why there is no memory figure, when the time was measured
  int threads = 0;            // vtkSMPTools::GetEstimatedNumberOfThreads() in the worker
  Figures figures;
};

SideResult measureSide(const DatasetInfo& dataset, const Side& side, const Options& opt);

/// Directory helpers shared by the dataset loaders.
std::string realDataDir();     // $TETVIZ_DATA, else the configured TETVIZ_DATA_DIR; empty if neither exists
std::string embeddedDataDir(); // $TETVIZ_EMBEDDED_DATA, else the configured Data/ folder
bool fileExists(const std::string& path);

} // namespace tvbench
