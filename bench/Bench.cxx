// tetviz_bench: registry and measurement (forked workers, median time, peak
// RSS increase). The method is described in bench/README.md.
#include "Bench.h"

#include <vtkSMPTools.h>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include <fcntl.h>
#include <malloc.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace tvbench
{

const char* datasetKindName(DatasetKind k)
{
  switch (k)
  {
    case DatasetKind::Grid:
      return "grid";
    case DatasetKind::Points:
      return "points";
  }
  return "?";
}

// ------------------------------------------------------------ registries

namespace
{
std::vector<DatasetInfo>& datasetRegistry()
{
  static std::vector<DatasetInfo> r;
  return r;
}
std::vector<Comparison>& comparisonRegistry()
{
  static std::vector<Comparison> r;
  return r;
}
} // namespace

void registerDataset(DatasetInfo d)
{
  datasetRegistry().push_back(std::move(d));
}

const std::vector<DatasetInfo>& datasets()
{
  return datasetRegistry();
}

void registerComparison(Comparison c)
{
  comparisonRegistry().push_back(std::move(c));
}

std::vector<Comparison> comparisons()
{
  std::vector<Comparison> c = comparisonRegistry();
  std::stable_sort(
    c.begin(), c.end(), [](const Comparison& a, const Comparison& b) { return a.order < b.order; });
  return c;
}

// ------------------------------------------------------------ files

bool fileExists(const std::string& path)
{
  struct stat st;
  return !path.empty() && ::stat(path.c_str(), &st) == 0;
}

std::string realDataDir()
{
  if (const char* env = std::getenv("TETVIZ_DATA"))
  {
    if (fileExists(env))
      return env;
  }
  if (fileExists(TETVIZ_DEFAULT_DATA_DIR))
    return TETVIZ_DEFAULT_DATA_DIR;
  return {};
}

std::string embeddedDataDir()
{
  if (const char* env = std::getenv("TETVIZ_EMBEDDED_DATA"))
  {
    if (fileExists(env))
      return env;
  }
  return TETVIZ_EMBEDDED_DATA_DIR;
}

// ------------------------------------------------------------ memory probes

namespace
{
/// Resident set size from /proc/self/statm, in KiB (-1 when unavailable).
long residentKiB()
{
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f)
    return -1;
  long size = 0, resident = -1;
  if (std::fscanf(f, "%ld %ld", &size, &resident) != 2)
    resident = -1;
  std::fclose(f);
  return resident < 0 ? -1 : resident * (::sysconf(_SC_PAGESIZE) / 1024);
}

/// A field of /proc/self/status ("VmHWM", "Threads"), -1 when unavailable.
long statusField(const char* key)
{
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string prefix = std::string(key) + ":";
  while (std::getline(f, line))
  {
    if (line.compare(0, prefix.size(), prefix) == 0)
      return std::strtol(line.c_str() + prefix.size(), nullptr, 10);
  }
  return -1;
}

/// Resets the kernel's peak-RSS mark (VmHWM, and so ru_maxrss) of this process
/// to its current RSS: writing "5" to /proc/self/clear_refs (Linux >= 4.0).
bool resetPeakRss()
{
  const int fd = ::open("/proc/self/clear_refs", O_WRONLY);
  if (fd < 0)
    return false;
  const bool ok = ::write(fd, "5", 1) == 1;
  ::close(fd);
  return ok;
}

/// Gives freed heap memory back to the system, so that memory freed by the
/// loading and preparation steps is neither counted in the baseline nor
/// silently reused by the measured run.
void trimHeap()
{
  ::malloc_trim(0);
}

// ------------------------------------------------------------ forked workers

struct ChildOutcome
{
  bool ok = false;
  std::string payload; // what the child wrote to the pipe
  std::string error;
  struct rusage usage;
};

/// Runs body() in a forked child (its own process group) and returns what it
/// wrote plus its rusage from wait4. body returns the payload; an exception
/// becomes an error. The child ends with _exit, so no static destructor runs.
ChildOutcome runInChild(const std::function<std::string()>& body, double timeoutSeconds)
{
  ChildOutcome out;
  std::memset(&out.usage, 0, sizeof(out.usage));
  int fds[2];
  if (::pipe(fds) != 0)
  {
    out.error = std::string("pipe: ") + std::strerror(errno);
    return out;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0)
  {
    out.error = std::string("fork: ") + std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    return out;
  }
  if (pid == 0)
  {
    ::setpgid(0, 0);
    ::close(fds[0]);
    std::string payload;
    int code = 0;
    try
    {
      payload = "ok\n" + body();
    }
    catch (const NotAvailable& e)
    {
      payload = std::string("na\n") + e.what();
      code = 0;
    }
    catch (const std::exception& e)
    {
      payload = std::string("error\n") + e.what();
      code = 3;
    }
    catch (...)
    {
      payload = "error\nunknown exception";
      code = 3;
    }
    const char* p = payload.data();
    size_t left = payload.size();
    while (left > 0)
    {
      const ssize_t n = ::write(fds[1], p, left);
      if (n <= 0)
        break;
      p += n;
      left -= static_cast<size_t>(n);
    }
    ::close(fds[1]);
    std::fflush(stdout);
    std::fflush(stderr);
    ::_exit(code);
  }
  ::setpgid(pid, pid); // also from the parent, so a kill below never misses
  ::close(fds[1]);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeoutSeconds);
  bool timedOut = false;
  char buffer[65536];
  for (;;)
  {
    const double left =
      std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0)
    {
      timedOut = true;
      break;
    }
    struct pollfd pfd = { fds[0], POLLIN, 0 };
    const int r = ::poll(&pfd, 1, static_cast<int>(std::min(left * 1000.0, 1000.0)) + 1);
    if (r < 0 && errno == EINTR)
      continue;
    if (r <= 0)
      continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      break; // end of file: the child closed its end (or ended)
    out.payload.append(buffer, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  if (timedOut)
  {
    ::kill(-pid, SIGKILL); // the worker's own process group (it and its children only)
  }
  int status = 0;
  while (::wait4(pid, &status, 0, &out.usage) < 0 && errno == EINTR)
  {
  }
  if (timedOut)
  {
    out.error = "timed out after " + std::to_string(static_cast<int>(timeoutSeconds)) + " s";
    return out;
  }
  if (WIFSIGNALED(status))
  {
    out.error = std::string("worker killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
      ::strsignal(WTERMSIG(status)) + ")";
    return out;
  }
  const size_t nl = out.payload.find('\n');
  const std::string tag = out.payload.substr(0, nl);
  out.payload = nl == std::string::npos ? std::string() : out.payload.substr(nl + 1);
  if (tag == "ok")
  {
    out.ok = true;
  }
  else if (tag == "na")
  {
    out.error = "na:" + out.payload;
  }
  else if (tag == "error")
  {
    out.error = out.payload;
  }
  else
  {
    out.error = "worker exited with code " + std::to_string(WEXITSTATUS(status)) + " without a result";
  }
  return out;
}

/// Per-worker settings: thread count for VTK's SMP tools and for TBB (the
/// kernel uses TBB directly). The returned object must stay alive.
std::unique_ptr<tbb::global_control> applyThreads(const Options& opt)
{
  if (opt.threads <= 0)
    return nullptr;
  vtkSMPTools::Initialize(opt.threads);
  return std::make_unique<tbb::global_control>(
    tbb::global_control::max_allowed_parallelism, static_cast<size_t>(opt.threads));
}

Work prepareWork(const DatasetInfo& dataset, const Side& side)
{
  Input in;
  in.info = &dataset;
  in.data = dataset.load();
  if (!in.data)
    throw std::runtime_error("dataset " + dataset.name + " did not load");
  Work w = side.prepare(in);
  if (!w.run)
    throw std::runtime_error("side " + side.label + " returned no work");
  return w;
}

double median(std::vector<double> v)
{
  if (v.empty())
    return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Timing worker body: load, prepare, warm up, time `repeat` runs.
nlohmann::json timeSide(const DatasetInfo& dataset, const Side& side, const Options& opt)
{
  auto control = applyThreads(opt);
  Work w = prepareWork(dataset, side);
  nlohmann::json j;
  std::vector<double> times;
  const int total = std::max(0, opt.warmup) + std::max(1, opt.repeat);
  for (int i = 0; i < total; ++i)
  {
    if (i > 0 && w.reset)
      w.reset();
    const auto t0 = std::chrono::steady_clock::now();
    w.run();
    const auto t1 = std::chrono::steady_clock::now();
    if (i >= std::max(0, opt.warmup))
      times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  j["times_ms"] = times;
  nlohmann::json figs = nlohmann::json::array();
  if (w.figures)
  {
    for (const auto& f : w.figures())
      figs.push_back({ f.first, f.second });
  }
  j["figures"] = figs;
  j["threads"] = vtkSMPTools::GetEstimatedNumberOfThreads();
  return j;
}

/// Memory worker body: load, prepare, trim the heap, reset the peak mark,
/// one run. The parent reads the peak from wait4's rusage. When the peak mark
/// cannot be reset, the run happens in a grandchild forked here instead, whose
/// peak starts at its RSS at fork time.
nlohmann::json memorySide(const DatasetInfo& dataset, const Side& side, const Options& opt)
{
  auto control = applyThreads(opt);
  Work w = prepareWork(dataset, side);
  trimHeap();
  nlohmann::json j;
  j["threads_before_run"] = statusField("Threads");
  // TETVIZ_BENCH_MEMORY=fork forces the fallback method (to compare the two).
  const char* forced = std::getenv("TETVIZ_BENCH_MEMORY");
  const bool forceFork = forced && std::string(forced) == "fork";
  if (!forceFork && resetPeakRss())
  {
    const long base = residentKiB();
    w.run();
    j["method"] = "clear_refs";
    j["baseline_kib"] = base;
    j["hwm_kib"] = statusField("VmHWM");
    return j;
  }
  // Fallback: a grandchild. Note: if TBB already started its worker threads
  // in this process, the grandchild runs parallel code on one thread.
  std::string base;
  ChildOutcome c = runInChild(
    [&]() {
      const long b = residentKiB();
      w.run();
      return std::to_string(b);
    },
    opt.timeout);
  if (!c.ok)
    throw std::runtime_error("memory grandchild: " + c.error);
  j["method"] = "fork";
  j["baseline_kib"] = std::stol(c.payload);
  j["maxrss_kib"] = c.usage.ru_maxrss;
  return j;
}

bool isNotAvailable(const std::string& error, std::string& reason)
{
  if (error.compare(0, 3, "na:") == 0)
  {
    reason = error.substr(3);
    return true;
  }
  return false;
}

} // namespace

SideResult measureSide(const DatasetInfo& dataset, const Side& side, const Options& opt)
{
  SideResult r;
  r.label = side.label;
  nlohmann::json timing;
  if (opt.fork)
  {
    ChildOutcome t = runInChild([&]() { return timeSide(dataset, side, opt).dump(); }, opt.timeout);
    if (!t.ok)
    {
      std::string reason;
      r.available = !isNotAvailable(t.error, reason);
      r.error = r.available ? t.error : reason;
      return r;
    }
    timing = nlohmann::json::parse(t.payload);

    ChildOutcome m = runInChild([&]() { return memorySide(dataset, side, opt).dump(); }, opt.timeout);
    if (m.ok)
    {
      const nlohmann::json mj = nlohmann::json::parse(m.payload);
      const std::string method = mj.value("method", "");
      const double base = mj.value("baseline_kib", -1.0);
      double peak = -1;
      if (method == "clear_refs")
      {
        // ru_maxrss (KiB on Linux) of the worker, from wait4. It is also the
        // maximum over threads that ended before the reset, so when it
        // exceeds the worker's own VmHWM read right after the run, the
        // latter is the figure for the run.
        peak = static_cast<double>(m.usage.ru_maxrss);
        const double hwm = mj.value("hwm_kib", -1.0);
        if (hwm > 0 && peak > hwm + 1024)
          peak = hwm;
      }
      else
      {
        peak = mj.value("maxrss_kib", -1.0);
      }
      if (base >= 0 && peak >= 0)
      {
        r.haveMemory = true;
        r.memoryMethod = method;
        r.baselineMiB = base / 1024.0;
        r.peakIncreaseMiB = std::max(0.0, peak - base) / 1024.0;
      }
    }
    else
    {
      r.memoryError = m.error;
    }
  }
  else
  {
    try
    {
      timing = timeSide(dataset, side, opt);
    }
    catch (const NotAvailable& e)
    {
      r.available = false;
      r.error = e.what();
      return r;
    }
    catch (const std::exception& e)
    {
      r.error = e.what();
      return r;
    }
  }
  r.timesMs = timing["times_ms"].get<std::vector<double>>();
  r.medianMs = median(r.timesMs);
  r.minMs = *std::min_element(r.timesMs.begin(), r.timesMs.end());
  r.maxMs = *std::max_element(r.timesMs.begin(), r.timesMs.end());
  r.threads = timing.value("threads", 0);
  for (const auto& f : timing["figures"])
    r.figures.emplace_back(f[0].get<std::string>(), f[1].get<double>());
  r.ok = true;
  return r;
}

} // namespace tvbench
