// tetviz_bench_multires: the extraction rate of tvMultiresExtract over many
// calls (median wall time and CPU time of each call), apart from the table.
#pragma once
#include <string>
#include <vector>

class tvMultiresExtract;

namespace multiresbench
{
struct ExtractRate
{
  long long tets = 0;
  int calls = 0;
  double extractSeconds = 0; ///< median GetExtractSeconds (query + copy, the filter's own clock)
  double updateSeconds = 0;  ///< median wall time of the whole Update (pipeline included)
  double cpuSeconds = 0;     ///< median process CPU time of the Update (every thread)
  double threadCpuSeconds = 0; ///< median CPU time of the calling thread
  double fastestSeconds = 0; ///< fastest GetExtractSeconds
};

/// `calls` executions of `ex` as set up (each after Modified()). keepLevels:
/// every level is kept by a consumer (a ShallowCopy held until the next
/// call, as a mapper holds its input), so the filter cannot reuse its
/// output arrays and allocates new ones every call.
ExtractRate measureExtractRate(tvMultiresExtract* ex, int calls, bool keepLevels = false);

/// One line: "label: N tets, median ... ms wall (query + copy), ... M tets/s; ..."
std::string describe(const std::string& label, const ExtractRate& r);
} // namespace multiresbench
