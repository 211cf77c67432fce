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
  PRIVATE CGAL::CGAL TetGen::TetGen PkgConfig::CLP TBB::tbb)
target_compile_options(tetviz_kernel PRIVATE -Wall -Wextra)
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
endif()
