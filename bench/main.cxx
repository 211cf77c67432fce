// tetviz_bench: TetViz next to its VTK peers, measured in the same run.
//
//   tetviz_bench [--case NAME]... [--data NAME|embedded|real|all]... [--repeat N]
//                [--warmup N] [--threads N] [--json FILE] [--no-fork] [--list]
//
// Prints one row per (comparison, dataset): median time of each side, peak
// memory increase of each side, the ratios TetViz/VTK, and the result figures
// of both sides (they must agree). See bench/README.md.
#include "Bench.h"

#include <vtkSMPTools.h>
#include <vtkVersion.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace
{
using namespace tvbench;

struct Row
{
  const Comparison* comparison;
  const DatasetInfo* dataset;
  SideResult ours, peer;
};

std::string fmtTime(double ms)
{
  char b[32];
  if (ms < 10)
    std::snprintf(b, sizeof b, "%.2f", ms);
  else if (ms < 100)
    std::snprintf(b, sizeof b, "%.1f", ms);
  else
    std::snprintf(b, sizeof b, "%.0f", ms);
  return b;
}

std::string fmtMiB(double m)
{
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", m);
  return b;
}

std::string fmtRatio(double a, double b)
{
  if (!(b > 0) || !std::isfinite(a / b))
    return "-";
  char s[32];
  std::snprintf(s, sizeof s, "%.2f", a / b);
  return s;
}

std::string fmtNumber(double v)
{
  char b[48];
  if (v == std::floor(v) && std::fabs(v) < 1e15)
    std::snprintf(b, sizeof b, "%.0f", v);
  else
    std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// "tets 187395 | points 40960" when both sides agree, else the differences.
std::string checkText(const SideResult& a, const SideResult& b)
{
  auto list = [](const SideResult& r, const char* prefix) {
    std::string out = prefix;
    for (size_t i = 0; i < r.figures.size(); ++i)
      out += (i ? ", " : "") + r.figures[i].first + " " + fmtNumber(r.figures[i].second);
    return out;
  };
  if (!a.ok || !b.ok)
    return a.ok ? list(a, "") : b.ok ? list(b, "VTK: ") : std::string();
  std::ostringstream s;
  bool first = true;
  for (const auto& fa : a.figures)
  {
    auto it = std::find_if(
      b.figures.begin(), b.figures.end(), [&](const std::pair<std::string, double>& fb) { return fb.first == fa.first; });
    if (!first)
      s << ", ";
    first = false;
    s << fa.first << " " << fmtNumber(fa.second);
    if (it == b.figures.end())
      s << " (VTK: -)";
    else if (it->second != fa.second)
      s << " (VTK: " << fmtNumber(it->second) << ")";
  }
  for (const auto& fb : b.figures)
  {
    auto it = std::find_if(
      a.figures.begin(), a.figures.end(), [&](const std::pair<std::string, double>& fa) { return fa.first == fb.first; });
    if (it == a.figures.end())
    {
      if (!first)
        s << ", ";
      first = false;
      s << "VTK " << fb.first << " " << fmtNumber(fb.second);
    }
  }
  return s.str();
}

std::string cellTime(const SideResult& r)
{
  if (!r.available)
    return "n/a";
  if (!r.ok)
    return "FAILED";
  return fmtTime(r.medianMs);
}

std::string cellMem(const SideResult& r)
{
  if (!r.ok || !r.haveMemory)
    return r.available && r.ok ? "-" : (r.available ? "FAILED" : "n/a");
  return fmtMiB(r.peakIncreaseMiB);
}

void printTable(const std::vector<Row>& rows)
{
  const std::vector<std::string> head = { "case", "variant", "dataset", "TetViz ms", "VTK ms", "ratio",
    "TetViz MiB", "VTK MiB", "ratio", "result (VTK's shown when it differs)" };
  std::vector<std::vector<std::string>> cells;
  for (const Row& r : rows)
  {
    cells.push_back({ r.comparison->caseName, r.comparison->variant, r.dataset->name, cellTime(r.ours),
      cellTime(r.peer), r.ours.ok && r.peer.ok ? fmtRatio(r.ours.medianMs, r.peer.medianMs) : "-",
      cellMem(r.ours), cellMem(r.peer),
      r.ours.haveMemory && r.peer.haveMemory ? fmtRatio(r.ours.peakIncreaseMiB, r.peer.peakIncreaseMiB) : "-",
      checkText(r.ours, r.peer) });
  }
  std::vector<size_t> width(head.size());
  for (size_t c = 0; c < head.size(); ++c)
  {
    width[c] = head[c].size();
    for (const auto& row : cells)
      width[c] = std::max(width[c], row[c].size());
  }
  auto line = [&](const std::vector<std::string>& v) {
    std::string out;
    for (size_t c = 0; c < v.size(); ++c)
    {
      const bool numeric = c >= 3 && c <= 8;
      const std::string pad(width[c] - v[c].size(), ' ');
      out += numeric ? pad + v[c] : v[c] + (c + 1 < v.size() ? pad : "");
      if (c + 1 < v.size())
        out += "  ";
    }
    std::printf("%s\n", out.c_str());
  };
  line(head);
  std::vector<std::string> rule;
  for (size_t w : width)
    rule.emplace_back(w, '-');
  line(rule);
  for (const auto& row : cells)
    line(row);
}

nlohmann::json sideJson(const SideResult& r)
{
  nlohmann::json j;
  j["implementation"] = r.label;
  j["available"] = r.available;
  j["ok"] = r.ok;
  if (!r.error.empty())
    j["error"] = r.error;
  if (!r.memoryError.empty())
    j["memory_error"] = r.memoryError;
  if (r.ok)
  {
    j["time_ms"] = { { "median", r.medianMs }, { "min", r.minMs }, { "max", r.maxMs }, { "samples", r.timesMs } };
    j["threads"] = r.threads;
    if (r.haveMemory)
    {
      j["memory"] = { { "peak_increase_mib", r.peakIncreaseMiB }, { "baseline_mib", r.baselineMiB },
        { "method", r.memoryMethod } };
    }
    nlohmann::json f = nlohmann::json::object();
    for (const auto& x : r.figures)
      f[x.first] = x.second;
    j["figures"] = f;
  }
  return j;
}

std::string isoNow()
{
  std::time_t t = std::time(nullptr);
  char b[64];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

/// The 1-minute load average (other processes compete for the cores).
std::string loadAverage()
{
  std::ifstream f("/proc/loadavg");
  std::string one;
  f >> one;
  return one.empty() ? "?" : one;
}

bool selected(const DatasetInfo& d, const std::vector<std::string>& wanted)
{
  for (const std::string& w : wanted)
  {
    if (w == "all" || w == d.name || w == d.group)
      return true;
  }
  return false;
}

} // namespace

int main(int argc, char* argv[])
{
  CLI::App app{ "tetviz_bench: TetViz next to its VTK peers, measured in the same run" };
  std::vector<std::string> cases;
  std::vector<std::string> data = { "all" };
  std::string jsonFile;
  bool list = false;
  bool noFork = false;
  Options opt;
  app.add_option("--case", cases, "comparison case(s) to run (default: all); see --list")->delimiter(',');
  app.add_option("--data", data, "dataset names, or 'embedded', 'real', 'all' (default)")->delimiter(',');
  app.add_option("--repeat", opt.repeat, "timed repetitions per side; the median is reported")
    ->check(CLI::PositiveNumber);
  app.add_option("--warmup", opt.warmup, "untimed runs before the timed ones")->check(CLI::NonNegativeNumber);
  app.add_option("--threads", opt.threads, "threads for vtkSMPTools and TBB (default: all cores)")
    ->check(CLI::NonNegativeNumber);
  app.add_option("--timeout", opt.timeout, "seconds allowed to each worker process");
  app.add_option("--json", jsonFile, "also write the results as JSON to FILE");
  app.add_flag("--no-fork", noFork, "run in this process (no memory figures; for debuggers)");
  app.add_flag("--list", list, "list the cases and datasets and exit");
  app.add_flag("-v,--verbose", opt.verbose, "report worker problems on stderr");
  CLI11_PARSE(app, argc, argv);
  opt.fork = !noFork;

  const std::vector<Comparison> all = comparisons();
  const std::vector<DatasetInfo>& sets = tvbench::datasets();

  if (list)
  {
    std::printf("cases:\n");
    for (const Comparison& c : all)
    {
      std::printf("  %-16s %-16s on %s datasets\n    TetViz: %s\n    VTK:    %s\n", c.caseName.c_str(),
        c.variant.c_str(), datasetKindName(c.datasetKind), c.ours.label.c_str(), c.peer.label.c_str());
    }
    std::printf("datasets:\n");
    for (const DatasetInfo& d : sets)
    {
      const std::string why = d.missing ? d.missing() : std::string();
      std::printf("  %-10s %-8s %-6s %s%s\n", d.name.c_str(), d.group.c_str(), datasetKindName(d.kind),
        d.description.c_str(), why.empty() ? "" : (" [unavailable: " + why + "]").c_str());
    }
    return 0;
  }

  // Validate the selection.
  std::set<std::string> caseNames;
  for (const Comparison& c : all)
    caseNames.insert(c.caseName);
  for (const std::string& c : cases)
  {
    if (!caseNames.count(c))
    {
      std::fprintf(stderr, "tetviz_bench: unknown case '%s' (see --list)\n", c.c_str());
      return 2;
    }
  }
  for (const std::string& w : data)
  {
    bool known = w == "all";
    for (const DatasetInfo& d : sets)
      known = known || w == d.name || w == d.group;
    if (!known)
    {
      std::fprintf(stderr, "tetviz_bench: unknown dataset '%s' (see --list)\n", w.c_str());
      return 2;
    }
  }

  std::vector<const Comparison*> chosen;
  for (const Comparison& c : all)
  {
    if (cases.empty() || std::find(cases.begin(), cases.end(), c.caseName) != cases.end())
      chosen.push_back(&c);
  }

  // Datasets: skip (with a message) those that cannot be loaded.
  std::vector<const DatasetInfo*> available;
  nlohmann::json skipped = nlohmann::json::array();
  for (const DatasetInfo& d : sets)
  {
    if (!selected(d, data))
      continue;
    bool used = false;
    for (const Comparison* c : chosen)
      used = used || c->datasetKind == d.kind;
    if (!used)
      continue;
    const std::string why = d.missing ? d.missing() : std::string();
    if (!why.empty())
    {
      std::printf("skipped dataset %s: %s\n", d.name.c_str(), why.c_str());
      skipped.push_back({ { "dataset", d.name }, { "reason", why } });
      continue;
    }
    available.push_back(&d);
  }

  std::printf("tetviz_bench: time = median of %d run(s) after %d warm-up run(s), in ms; memory = peak RSS "
              "increase during one run, in MiB (forked workers, see bench/README.md); ratio = TetViz / VTK\n",
    opt.repeat, opt.warmup);
  if (!opt.fork)
    std::printf("(--no-fork: everything runs in this process; no memory figures)\n");
  std::fflush(stdout);

  const std::string loadAtStart = loadAverage();
  std::vector<Row> rows;
  for (const Comparison* c : chosen)
  {
    for (const DatasetInfo* d : available)
    {
      if (d->kind != c->datasetKind)
        continue;
      if (opt.verbose)
        std::fprintf(stderr, "running %s / %s on %s\n", c->caseName.c_str(), c->variant.c_str(), d->name.c_str());
      Row r{ c, d, measureSide(*d, c->ours, opt), measureSide(*d, c->peer, opt) };
      rows.push_back(std::move(r));
    }
  }

  int threads = 0;
  for (const Row& r : rows)
    threads = std::max({ threads, r.ours.threads, r.peer.threads });
  std::printf("VTK %s, SMP backend %s, %d thread(s), %u hardware thread(s), load average %s at start\n\n",
    vtkVersion::GetVTKVersion(), vtkSMPTools::GetBackend(), threads, std::thread::hardware_concurrency(),
    loadAtStart.c_str());
  printTable(rows);

  // Notes: implementations, fairness notes, problems.
  std::printf("\n");
  std::set<const Comparison*> noted;
  bool failed = false;
  for (const Row& r : rows)
  {
    if (noted.insert(r.comparison).second)
    {
      std::printf("%s / %s: TetViz = %s; VTK = %s\n", r.comparison->caseName.c_str(),
        r.comparison->variant.c_str(), r.comparison->ours.label.c_str(), r.comparison->peer.label.c_str());
      if (!r.comparison->note.empty())
        std::printf("    %s\n", r.comparison->note.c_str());
    }
  }
  for (const Row& r : rows)
  {
    for (const SideResult* s : { &r.ours, &r.peer })
    {
      if (s->ok && !s->memoryError.empty())
      {
        std::printf("no memory figure for %s on %s: %s: %s\n", r.comparison->variant.c_str(),
          r.dataset->name.c_str(), s->label.c_str(), s->memoryError.c_str());
      }
      if (!s->ok)
      {
        std::printf("%s %s on %s: %s: %s\n", s->available ? "FAILED" : "n/a", r.comparison->variant.c_str(),
          r.dataset->name.c_str(), s->label.c_str(), s->error.c_str());
        failed = failed || s->available;
      }
    }
  }

  if (!jsonFile.empty())
  {
    char host[256] = "";
    ::gethostname(host, sizeof host - 1);
    nlohmann::json j;
    j["tool"] = "tetviz_bench";
    j["date"] = isoNow();
    j["machine"] = { { "host", host }, { "hardware_threads", std::thread::hardware_concurrency() },
      { "threads", threads }, { "load_average_at_start", loadAtStart }, { "vtk", vtkVersion::GetVTKVersion() }, { "smp_backend", vtkSMPTools::GetBackend() } };
    j["settings"] = { { "repeat", opt.repeat }, { "warmup", opt.warmup }, { "threads_option", opt.threads },
      { "fork", opt.fork }, { "time", "median of the timed repetitions, steady clock, ms" },
      { "memory", "peak RSS during one run minus RSS just before it, MiB (see bench/README.md)" },
      { "ratio", "TetViz / VTK" } };
    nlohmann::json results = nlohmann::json::array();
    for (const Row& r : rows)
    {
      nlohmann::json x;
      x["case"] = r.comparison->caseName;
      x["variant"] = r.comparison->variant;
      x["dataset"] = r.dataset->name;
      x["note"] = r.comparison->note;
      x["tetviz"] = sideJson(r.ours);
      x["vtk"] = sideJson(r.peer);
      if (r.ours.ok && r.peer.ok && r.peer.medianMs > 0)
        x["time_ratio"] = r.ours.medianMs / r.peer.medianMs;
      if (r.ours.haveMemory && r.peer.haveMemory && r.peer.peakIncreaseMiB > 0)
        x["memory_ratio"] = r.ours.peakIncreaseMiB / r.peer.peakIncreaseMiB;
      results.push_back(x);
    }
    j["results"] = results;
    j["skipped"] = skipped;
    std::ofstream f(jsonFile);
    if (!f)
    {
      std::fprintf(stderr, "tetviz_bench: cannot write %s\n", jsonFile.c_str());
      return 1;
    }
    f << j.dump(2) << "\n";
    std::printf("\nwrote %s\n", jsonFile.c_str());
  }
  return failed ? 1 : 0;
}
