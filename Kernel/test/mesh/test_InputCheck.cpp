// The kernel's input checks (issue 16): the memory budget that bounds what a
// declared size may allocate, and the id / finiteness checks it sits beside.
#include "tetviz/mesh/MemoryBudget.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace
{
struct EnvGuard
{
  std::string old;
  bool had;
  EnvGuard()
  {
    const char* v = std::getenv("TETVIZ_MEMORY_LIMIT_MB");
    had = v != nullptr;
    if (had)
      old = v;
  }
  ~EnvGuard()
  {
    if (had)
      setenv("TETVIZ_MEMORY_LIMIT_MB", old.c_str(), 1);
    else
      unsetenv("TETVIZ_MEMORY_LIMIT_MB");
  }
};

std::string messageOf(double bytes)
{
  try
  {
    tetviz::checkMemoryBudget(bytes, "the test arrays");
  }
  catch (const tetviz::InputError& e)
  {
    return e.what();
  }
  return std::string();
}
} // namespace

TEST(MemoryBudget, DefaultIsThePhysicalMemory)
{
  EnvGuard g;
  unsetenv("TETVIZ_MEMORY_LIMIT_MB");
  const std::uint64_t physical =
    static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  EXPECT_EQ(tetviz::memoryBudget(), physical);
  // 10^12 points of 3 floats: refused, naming what and where the limit comes from
  const std::string m = messageOf(1e12 * 12);
  EXPECT_EQ(m.rfind(tetviz::kInputErrorPrefix, 0), 0u) << m;
  EXPECT_NE(m.find("the test arrays need 11175.9 GiB"), std::string::npos) << m;
  EXPECT_NE(m.find("physical memory"), std::string::npos) << m;
  EXPECT_TRUE(messageOf(static_cast<double>(physical)).empty()); // the limit itself is allowed
  EXPECT_FALSE(messageOf(static_cast<double>(physical) * 1.01).empty());
}

TEST(MemoryBudget, EnvironmentSetsTheLimit)
{
  EnvGuard g;
  setenv("TETVIZ_MEMORY_LIMIT_MB", "2", 1);
  EXPECT_EQ(tetviz::memoryBudget(), 2u * 1048576u);
  EXPECT_TRUE(messageOf(2.0 * 1048576).empty());
  const std::string m = messageOf(2.0 * 1048576 + 1);
  EXPECT_NE(m.find("TETVIZ_MEMORY_LIMIT_MB"), std::string::npos) << m;
  EXPECT_NE(m.find("memory limit of 2.0 MiB"), std::string::npos) << m;
  // not a positive number: ignored (the physical memory again)
  for (const char* bad : { "0", "-5", "abc", "" })
  {
    setenv("TETVIZ_MEMORY_LIMIT_MB", bad, 1);
    EXPECT_GT(tetviz::memoryBudget(), 2u * 1048576u) << bad;
  }
}

TEST(MemoryBudget, OverflowingProductsAreRefused)
{
  EnvGuard g;
  unsetenv("TETVIZ_MEMORY_LIMIT_MB");
  // 10^12 x 10^12 x 8 does not wrap in double; infinity and NaN are refused
  EXPECT_FALSE(messageOf(1e12 * 1e12 * 8).empty());
  EXPECT_NE(messageOf(std::numeric_limits<double>::infinity()).find("more than 2^64 bytes"), std::string::npos);
  EXPECT_FALSE(messageOf(std::nan("")).empty());
  EXPECT_TRUE(messageOf(0).empty());
}

TEST(InputCheck, TetIdsOutOfRangeNameTheTet)
{
  const std::vector<tetviz::Id> ids = { 0, 1, 2, 3, 0, 1, 2, 4 };
  tetviz::TetsView tets(ids.data(), 2);
  EXPECT_NO_THROW(tetviz::checkTetIds(tets, 5));
  try
  {
    tetviz::checkTetIds(tets, 4);
    FAIL() << "id 4 of 4 points accepted";
  }
  catch (const tetviz::InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("1"), std::string::npos) << e.what();
  }
}
