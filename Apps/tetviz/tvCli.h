// The `tetviz` command line: shared pieces of the subcommands.
// Each subcommand lives in its own cmd_*.cxx and registers itself with
// TV_CLI_COMMAND, so later stages add a file, not a switch.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <vtkSmartPointer.h>

#include <functional>
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataSet;
class vtkUnstructuredGrid;

namespace tvcli
{
using json = nlohmann::ordered_json;

/// A one-line error for bad input: main() prints "tetviz: error: <what>" and
/// exits with the code (2 bad input, 3 missing file, 4 algorithm failure).
struct Failure
{
  std::string what;
  int code = 2;
};

struct GlobalOptions
{
  bool json = false;     // machine-readable output on stdout
  bool quiet = false;    // no progress bar
  bool verbose = false;  // VTK warnings and kernel debug logs on stderr
};
GlobalOptions& options();

/// Registry of subcommands.
struct Command
{
  std::string name;
  std::function<void(CLI::App& app)> setup; // add options to the subcommand; set app.callback
};
std::vector<Command>& registry();
struct Registrar
{
  explicit Registrar(Command c) { registry().push_back(std::move(c)); }
};
#define TV_CLI_CONCAT2(a, b) a##b
#define TV_CLI_CONCAT(a, b) TV_CLI_CONCAT2(a, b)
#define TV_CLI_COMMAND(name, setupFn) static tvcli::Registrar TV_CLI_CONCAT(tvRegistrar_, __LINE__)({ name, setupFn })

/// Runs an algorithm with a progress bar on stderr (unless quiet or json) and
/// turns VTK errors into a Failure with the VTK message.
void run(vtkAlgorithm* algorithm, const std::string& stage);

/// Options shared by every command that reads a dataset.
struct ReadOptions
{
  std::string file;
  std::string qfile;      // PLOT3D solution file (default: xyz -> q in the name)
  int function = -1;      // PLOT3D scalar function (default 100 = density)
  std::string scalars;    // point array to make active
  std::vector<int> rawDimensions; // for .raw files
  std::string rawType = "uint8";
};
void addReadOptions(CLI::App& app, ReadOptions& o);
/// Reads a dataset (throws Failure on a missing or unreadable file).
vtkSmartPointer<vtkDataSet> read(const ReadOptions& o);
/// Tetrahedralizes when the dataset is not already all tets.
vtkSmartPointer<vtkUnstructuredGrid> toTets(vtkDataSet* ds, int tetsPerHex);
/// Writes a dataset by extension (.vtu, .vtp, .vtk, .vti); throws Failure.
/// Atomic: written to a temporary file in the same folder, renamed at the end.
/// compact (XML formats): LZMA compression and 32-bit ids when they fit.
void write(vtkDataSet* ds, const std::string& file, bool compact = false);

/// An output written atomically: write to temp() (a hidden file next to the
/// target, same extension), then commit() renames it onto the target. A run
/// that fails (or throws) before commit() leaves the target untouched and the
/// temporary file removed.
class AtomicOutput
{
public:
  explicit AtomicOutput(std::string file);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  const std::string& temp() const { return this->Temp; }
  /// Renames the temporary file onto the target; throws Failure (code 4).
  void commit();

private:
  std::string File;
  std::string Temp;
  bool Committed = false;
};

/// Prints json when --json, else the text.
void emit(const json& j, const std::string& text);
std::string humanCount(long long n);

} // namespace tvcli
