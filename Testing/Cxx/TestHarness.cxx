// The shared harness itself: data lookup and the skip/fail rule.
#include "tvTestData.h"

#include <vtkVersion.h>

TEST(Harness, VtkVersionAndDataLookup)
{
  EXPECT_EQ(vtkVersion::GetVTKMajorVersion(), 9);
  const std::string dir = tvtest::realDataDir();
  if (dir.empty())
  {
    EXPECT_TRUE(tvtest::realData("Bucky.raw").empty());
  }
  else
  {
    EXPECT_TRUE(tvtest::fileExists(dir + "/README.md")) << dir;
  }
  EXPECT_TRUE(tvtest::fileExists(tvtest::outputDir()));
}

TEST(Harness, RealDataPresentOrSkipped)
{
  std::string f = TV_REQUIRE_DATA("tetraMesh.vtk");
  EXPECT_TRUE(tvtest::fileExists(f));
}
