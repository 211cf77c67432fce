// The extraction rate of tvMultiresExtract (ExtractRate.h).
#include "ExtractRate.h"
#include "LevelRendering.h"

#include "tvMultiresExtract.h"

#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cstdio>
#include <ctime>

namespace multiresbench
{
namespace
{
double clockSeconds(clockid_t id)
{
  timespec t;
  ::clock_gettime(id, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
} // namespace

ExtractRate measureExtractRate(tvMultiresExtract* ex, int calls, bool keepLevels)
{
  vtkNew<vtkUnstructuredGrid> kept;
  ex->Modified();
  ex->Update(); // the search structure, once
  std::vector<double> extract, update, cpu, thread;
  for (int k = 0; k < std::max(calls, 1); ++k)
  {
    ex->Modified();
    const double w0 = clockSeconds(CLOCK_MONOTONIC), c0 = clockSeconds(CLOCK_PROCESS_CPUTIME_ID),
                 t0 = clockSeconds(CLOCK_THREAD_CPUTIME_ID);
    ex->Update();
    thread.push_back(clockSeconds(CLOCK_THREAD_CPUTIME_ID) - t0);
    cpu.push_back(clockSeconds(CLOCK_PROCESS_CPUTIME_ID) - c0);
    update.push_back(clockSeconds(CLOCK_MONOTONIC) - w0);
    extract.push_back(ex->GetExtractSeconds());
    if (keepLevels)
      kept->ShallowCopy(ex->GetOutput());
  }
  ExtractRate r;
  r.tets = ex->GetOutput()->GetNumberOfCells();
  r.calls = static_cast<int>(extract.size());
  r.extractSeconds = median(extract);
  r.updateSeconds = median(update);
  r.cpuSeconds = median(cpu);
  r.threadCpuSeconds = median(thread);
  r.fastestSeconds = *std::min_element(extract.begin(), extract.end());
  return r;
}

std::string describe(const std::string& label, const ExtractRate& r)
{
  auto rate = [&](double s) { return s > 0 ? r.tets / s / 1e6 : 0.0; };
  char line[512];
  std::snprintf(line, sizeof line,
    "%s: %lld tets, %d calls: query + copy median %.3f ms (%.1f M tets/s, fastest %.3f ms); whole Update median "
    "%.3f ms wall (%.1f M tets/s), %.3f ms CPU all threads, %.3f ms CPU calling thread (%.1f M tets/s)",
    label.c_str(), r.tets, r.calls, 1e3 * r.extractSeconds, rate(r.extractSeconds), 1e3 * r.fastestSeconds,
    1e3 * r.updateSeconds, rate(r.updateSeconds), 1e3 * r.cpuSeconds, 1e3 * r.threadCpuSeconds,
    rate(r.threadCpuSeconds));
  return line;
}
} // namespace multiresbench
