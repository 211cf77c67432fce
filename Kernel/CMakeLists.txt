# The pure algorithm layer: plain C++17, no VTK. Depends on CGAL (exact
# predicates, Delaunay), TetGen, Clp and TBB only.
file(GLOB tetviz_kernel_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB tetviz_kernel_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/tetviz/*.h")

add_library(tetviz_kernel ${tetviz_kernel_sources} ${tetviz_kernel_headers})
add_library(TetViz::Kernel ALIAS tetviz_kernel)
target_include_directories(tetviz_kernel PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tetviz_kernel PUBLIC cxx_std_17)
target_link_libraries(tetviz_kernel
  PUBLIC Threads::Threads
  PRIVATE CGAL::CGAL TetGen::TetGen PkgConfig::CLP TBB::tbb Eigen3::Eigen)
target_compile_options(tetviz_kernel PRIVATE -Wall -Wextra)
# Vectorized loops (#pragma omp simd, no OpenMP runtime) and direct calls
# between the library's own functions (no PLT detour for inline helpers).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tetviz_kernel PRIVATE -fopenmp-simd -fno-semantic-interposition)
  # The projected-tetrahedra renderer: fused multiply-adds where the CPU has
  # them (its AVX2 clone). Its watertightness needs only that a face's two
  # tetrahedra evaluate exactly negated expressions, which fma keeps; the
  # image is the same for any thread count on a given machine.
  set_source_files_properties(src/ProjectedTetrahedra.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
endif()
# Generator of the tetrahedron-splitting tables (TetSplit.h). It compiles the
# Marching Tetrahedra sources it reuses directly, so it never depends on the
# generated file it writes. The output is checked in (src/generated/); the test
# kernel.split_tables.regenerate rebuilds it and compares byte for byte.
add_executable(tetviz_generate_split_tables tools/generate_split_tables.cpp
  src/MarchingTetrahedra.cpp src/Geometry.cpp src/IntervalTree.cpp src/MeshView.cpp)
target_include_directories(tetviz_generate_split_tables PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(tetviz_generate_split_tables PRIVATE CGAL::CGAL TBB::tbb Threads::Threads)
add_custom_target(tetviz_update_split_tables
  COMMAND tetviz_generate_split_tables "${CMAKE_CURRENT_SOURCE_DIR}/src/generated/TetSplitTables.inc"
  COMMENT "Regenerating Kernel/src/generated/TetSplitTables.inc"
  VERBATIM)

install(TARGETS tetviz_kernel EXPORT TetViz
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tetviz DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(BUILD_TESTING)
  file(GLOB tetviz_kernel_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test/*.cpp")
  add_executable(tetviz_kernel_tests ${tetviz_kernel_test_sources})
  target_link_libraries(tetviz_kernel_tests PRIVATE tetviz_kernel GTest::gtest_main CGAL::CGAL TBB::tbb)
  include(GoogleTest)
  gtest_discover_tests(tetviz_kernel_tests TEST_PREFIX "kernel." DISCOVERY_TIMEOUT 60)
  add_test(NAME kernel.split_tables.regenerate
    COMMAND "${CMAKE_COMMAND}"
      "-DGENERATOR=$<TARGET_FILE:tetviz_generate_split_tables>"
      "-DOUT=${CMAKE_BINARY_DIR}/Testing/Temporary/TetSplitTables.inc"
      "-DREFERENCE=${CMAKE_CURRENT_SOURCE_DIR}/src/generated/TetSplitTables.inc"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_split_tables.cmake")
  set_tests_properties(kernel.split_tables.regenerate PROPERTIES LABELS "kernel" TIMEOUT 600)
endif()
