// TetViz kernel: the resource limit on what declared sizes may allocate
// (issue 16). A file's header, a grid's dimensions or an isovalue sweep may
// ask for more memory than the machine has; the readers, the structured-grid
// tetrahedralization and the contour filter compare what they are about to
// allocate with this budget first and refuse with a message instead of
// taking the machine down.
#pragma once

#include "tetviz/mesh/InputCheck.h"

#include <cstdint>
#include <string>

namespace tetviz
{

/// The memory one dataset may take, in bytes: $TETVIZ_MEMORY_LIMIT_MB when it
/// is set to a positive number, otherwise the machine's physical memory.
/// Read at every call.
std::uint64_t memoryBudget();

/// Throws InputError when `bytes` (what declared sizes need, computed in
/// floating point so that 10^12 x 10^12 does not wrap) exceed memoryBudget():
/// "<what> need 7450.6 GiB, more than the memory limit of 23.4 GiB (the
/// physical memory; TETVIZ_MEMORY_LIMIT_MB sets another)". Infinite or NaN
/// sizes are refused too.
void checkMemoryBudget(double bytes, const std::string& what);

} // namespace tetviz
