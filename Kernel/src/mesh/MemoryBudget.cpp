#include "tetviz/mesh/MemoryBudget.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace tetviz
{
namespace
{
/// The budget and whether it came from TETVIZ_MEMORY_LIMIT_MB.
std::uint64_t budget(bool& fromEnvironment)
{
  fromEnvironment = false;
  if (const char* env = std::getenv("TETVIZ_MEMORY_LIMIT_MB"))
  {
    char* end = nullptr;
    const double mb = std::strtod(env, &end);
    if (end != env && mb > 0 && std::isfinite(mb))
    {
      fromEnvironment = true;
      return static_cast<std::uint64_t>(std::min(mb * 1048576.0, 1.8e19));
    }
  }
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0)
  {
    return std::numeric_limits<std::uint64_t>::max(); // unknown: no limit
  }
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}
} // namespace

std::uint64_t memoryBudget()
{
  bool env = false;
  return budget(env);
}

void checkMemoryBudget(double bytes, const std::string& what)
{
  bool env = false;
  const std::uint64_t limit = budget(env);
  if (!(bytes > static_cast<double>(limit)) && std::isfinite(bytes))
  {
    return;
  }
  auto human = [](double b) {
    char buf[64];
    if (b >= 1073741824.0)
      std::snprintf(buf, sizeof buf, "%.1f GiB", b / 1073741824.0);
    else
      std::snprintf(buf, sizeof buf, "%.1f MiB", b / 1048576.0);
    return std::string(buf);
  };
  throw InputError(what + " need " + (std::isfinite(bytes) ? human(bytes) : std::string("more than 2^64 bytes")) +
    ", more than the memory limit of " + human(static_cast<double>(limit)) +
    (env ? " (TETVIZ_MEMORY_LIMIT_MB)" : " (the physical memory; TETVIZ_MEMORY_LIMIT_MB sets another)"));
}

} // namespace tetviz
