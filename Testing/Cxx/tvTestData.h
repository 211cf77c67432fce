// Shared test harness: where the real datasets and the embedded data are, and
// how a test that needs a missing dataset reports itself.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <sys/stat.h>

namespace tvtest
{
inline bool fileExists(const std::string& p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

/// $TETVIZ_DATA, else the configured ../shared/data; empty when neither exists.
inline std::string realDataDir()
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

/// Full path of a real dataset file, or empty.
inline std::string realData(const std::string& name)
{
  const std::string dir = realDataDir();
  if (dir.empty())
    return {};
  const std::string p = dir + "/" + name;
  return fileExists(p) ? p : std::string();
}

inline std::string embeddedData(const std::string& name)
{
  return std::string(TETVIZ_EMBEDDED_DATA_DIR) + "/" + name;
}

/// Scratch folder for test outputs (never the baseline folder).
inline std::string outputDir()
{
  const char* env = std::getenv("TETVIZ_TEST_OUTPUT");
  std::string d = env ? env : TETVIZ_TEST_OUTPUT_DIR;
  ::mkdir(d.c_str(), 0755);
  return d;
}

inline bool inCI()
{
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}
} // namespace tvtest

/// In a test body: `std::string f = TV_REQUIRE_DATA("Bucky.raw");`
/// Skips with a clear message when the real data are absent; fails in CI.
#define TV_REQUIRE_DATA(name)                                                                      \
  [&]() {                                                                                          \
    std::string p_ = tvtest::realData(name);                                                       \
    return p_;                                                                                     \
  }();                                                                                             \
  do                                                                                               \
  {                                                                                                \
    if (tvtest::realData(name).empty())                                                            \
    {                                                                                              \
      if (tvtest::inCI())                                                                          \
      {                                                                                            \
        FAIL() << "real dataset " << (name) << " missing in CI (looked in $TETVIZ_DATA and "      \
               << TETVIZ_DEFAULT_DATA_DIR << ")";                                                  \
      }                                                                                            \
      GTEST_SKIP() << "real dataset " << (name) << " not found: set TETVIZ_DATA or place "        \
                   << "the data in " << TETVIZ_DEFAULT_DATA_DIR;                                   \
    }                                                                                              \
  } while (0)
