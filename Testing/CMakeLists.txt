# End-to-end tests of the VTK layer, the CLI and Python.
# Testing/Cxx/*.cxx: GoogleTest cases linked against every TetViz module.
# Real-data tests find the datasets through Testing/Cxx/tvTestData.h: they run
# when ../shared/data (or $TETVIZ_DATA) exists, are skipped with a message when
# it does not, and fail when CI=true and the data are missing.
include(GoogleTest)

if(TETVIZ_READERS_ONLY)
  # The sanitizer tree builds TetViz::FiltersMesh, TetViz::IO,
  # TetViz::FiltersContour and TetViz::FiltersSplit only: the tests of the
  # readers, of tetrahedralization, of the interval-tree contour and of the
  # split (scripts/sanitize.sh).
  set(tetviz_vtk_test_sources)
  foreach(_t Harness DatasetReader DatasetReaderLegacyScan DatasetReaderXMLCompressed Tetrahedralize
      TetrahedralizeCells TetrahedralizeKernelBridge TetrahedralizePoints
      IntervalTreeContour IntervalTreeContourCases IntervalTreeContourExact IntervalTreeContourNormals TetraSplit)
    list(APPEND tetviz_vtk_test_sources "${CMAKE_CURRENT_SOURCE_DIR}/Cxx/Test${_t}.cxx")
  endforeach()
else()
  file(GLOB tetviz_vtk_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Cxx/*.cxx")
endif()
list(APPEND tetviz_vtk_test_sources "${CMAKE_CURRENT_SOURCE_DIR}/Cxx/tvTestData.h")
add_executable(tetviz_vtk_tests ${tetviz_vtk_test_sources})
target_link_libraries(tetviz_vtk_tests PRIVATE ${tetviz_modules} TetViz::Kernel GTest::gtest_main ${TETVIZ_VTK_LIBRARIES})
# The private headers of the modules some tests check against VTK itself.
target_include_directories(tetviz_vtk_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Cxx"
  "${CMAKE_SOURCE_DIR}/Filters/Mesh" "${CMAKE_SOURCE_DIR}/Rendering/Volume")
target_compile_definitions(tetviz_vtk_tests PRIVATE
  TETVIZ_DEFAULT_DATA_DIR="${TETVIZ_DATA_DIR}"
  TETVIZ_EMBEDDED_DATA_DIR="${CMAKE_SOURCE_DIR}/Data"
  TETVIZ_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/Testing/Temporary")
vtk_module_autoinit(TARGETS tetviz_vtk_tests MODULES ${tetviz_modules} ${TETVIZ_VTK_LIBRARIES})
gtest_discover_tests(tetviz_vtk_tests TEST_PREFIX "vtk." DISCOVERY_TIMEOUT 120
  PROPERTIES ENVIRONMENT "TETVIZ_TEST_OUTPUT=${CMAKE_BINARY_DIR}/Testing/Temporary")

if(TETVIZ_READERS_ONLY)
  return()
endif()
# CLI and Python tests register themselves from their own files.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/CLI/CMakeLists.txt")
  add_subdirectory(CLI)
endif()
if(TETVIZ_WRAP_PYTHON AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/Python/CMakeLists.txt")
  add_subdirectory(Python)
endif()
