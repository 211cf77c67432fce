#include "tvPVThreads.h"

#include "vtkMultiProcessController.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <thread>

namespace
{
int envInt(const char* name, int fallback)
{
  const char* v = std::getenv(name);
  if (!v || !*v)
    return fallback;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return end && *end == '\0' && n >= 0 && n < 1 << 20 ? static_cast<int>(n) : fallback;
}

std::unique_ptr<tbb::global_control>& control()
{
  static std::unique_ptr<tbb::global_control> c;
  return c;
}
}

int tvPVLocalRanks()
{
  for (const char* name : { "OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "PMI_LOCAL_SIZE" })
  {
    const int n = envInt(name, 0);
    if (n > 0)
      return n;
  }
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  return c ? std::max(1, c->GetNumberOfProcesses()) : 1;
}

int tvPVLimitThreads()
{
  static std::once_flag once;
  std::call_once(once, [] {
    const int cores = std::max(1u, std::thread::hardware_concurrency());
    const int forced = envInt("TETVIZ_THREADS", -1);
    int cap = 0;
    if (forced >= 0)
      cap = forced;
    else if (tvPVLocalRanks() > 1)
      cap = std::max(1, cores / tvPVLocalRanks());
    if (cap > 0)
      control() = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, cap);
  });
  return static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}
