# The pure algorithm layer: plain C++17, no VTK. Depends on CGAL (exact
# predicates, Delaunay), TetGen, Clp and TBB only.
# Grouped by the thesis's parts, the same words as Filters/: mesh, contour,
# sort, render, split, simplify, multires (docs/ARCHITECTURE.md).
set(TETVIZ_KERNEL_PARTS mesh contour sort render split simplify multires)
set(tetviz_kernel_sources)
set(tetviz_kernel_headers "${CMAKE_CURRENT_SOURCE_DIR}/include/tetviz/Core.h")
foreach(_part IN LISTS TETVIZ_KERNEL_PARTS)
  file(GLOB _src CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${_part}/*.cpp")
  file(GLOB _hdr CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/tetviz/${_part}/*.h")
  list(APPEND tetviz_kernel_sources ${_src})
  list(APPEND tetviz_kernel_headers ${_hdr})
endforeach()

add_library(tetviz_kernel ${tetviz_kernel_sources} ${tetviz_kernel_headers})
add_library(TetViz::Kernel ALIAS tetviz_kernel)
target_include_directories(tetviz_kernel PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tetviz_kernel PUBLIC cxx_std_17)
target_link_libraries(tetviz_kernel
  PUBLIC Threads::Threads
  PRIVATE CGAL::CGAL TetGen::TetGen PkgConfig::CLP TBB::tbb Eigen3::Eigen LibLZMA::LibLZMA)
target_compile_options(tetviz_kernel PRIVATE -Wall -Wextra)
# Vectorized loops (#pragma omp simd, no OpenMP runtime) and direct calls
# between the library's own functions (no PLT detour for inline helpers).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tetviz_kernel PRIVATE -fopenmp-simd -fno-semantic-interposition)
  # The projected-tetrahedra renderer (all its files: they share the inline
  # helpers of src/render/ProjectedTetrahedraInternal.h): fused multiply-adds
  # where the CPU has them (its AVX2 and AVX-512 lanes). Its watertightness needs only
  # that a face's two tetrahedra evaluate exactly negated expressions, which
  # fma keeps; the image is the same for any thread count on a given machine.
  set_source_files_properties(
    src/render/ProjectedTetrahedra.cpp
    src/render/ProjectedTetrahedraFootprint.cpp
    src/render/ProjectedTetrahedraLanes.cpp
    src/render/ProjectedTetrahedraSplit.cpp
    src/render/ProjectedTetrahedraTiles.cpp
    PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
endif()
# The batched tet gradients and solid-angle terms (GeometryBatch.cpp): vector
# lanes bitwise equal to the scalar functions, so no contraction into fused
# multiply-adds (the AVX2/AVX-512 clones have fma); for the vectorizer, sqrt
# without errno, and no rounding-mode or trap assumptions (CGAL's
# -frounding-math is not needed here): none of them changes a value.
# Clang at -O1 (the sanitizer trees) does not vectorize, and says so for each
# "omp simd" loop (-Wpass-failed): not a defect there, so not printed.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(_tv_batch_options "-ffp-contract=off;-fno-math-errno;-fno-rounding-math;-fno-trapping-math")
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    list(APPEND _tv_batch_options "-Wno-pass-failed")
  endif()
  set_source_files_properties(src/mesh/GeometryBatch.cpp PROPERTIES COMPILE_OPTIONS "${_tv_batch_options}")
endif()
# Solid angles (Geometry.cpp, the vertex gradients' weights): glibc's vector
# atan2 (libmvec, AVX2 lanes, chosen at run time) where it links, 13x the
# scalar atan2 here; std::atan2 otherwise.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LIBRARIES mvec)
  check_cxx_source_compiles([=[
#include <immintrin.h>
extern "C" __m256d _ZGVdN4vv_atan2(__m256d, __m256d);
__attribute__((target("avx2"))) void f(const double* y, const double* x, double* o)
{ _mm256_storeu_pd(o, _ZGVdN4vv_atan2(_mm256_loadu_pd(y), _mm256_loadu_pd(x))); }
int main() { return __builtin_cpu_supports("avx2") ? 0 : 1; }
]=] TETVIZ_HAVE_LIBMVEC)
  unset(CMAKE_REQUIRED_LIBRARIES)
  if(TETVIZ_HAVE_LIBMVEC)
    set_property(SOURCE src/mesh/Geometry.cpp APPEND PROPERTY COMPILE_DEFINITIONS TETVIZ_HAVE_LIBMVEC=1)
    target_link_libraries(tetviz_kernel PRIVATE mvec)
  endif()
endif()
# Generator of the tetrahedron-splitting tables (TetSplit.h). It compiles the
# Marching Tetrahedra case table it reuses directly, so it never depends on the
# generated file it writes. The output is checked in (src/split/generated/); the test
# kernel.split_tables.regenerate rebuilds it and compares byte for byte.
add_executable(tetviz_generate_split_tables tools/generate_split_tables.cpp tools/split_tables_blocks.cpp
  tools/split_tables_blocks.h src/contour/MarchingTetrahedraCases.cpp)
target_include_directories(tetviz_generate_split_tables PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(tetviz_generate_split_tables PRIVATE CGAL::CGAL TBB::tbb Threads::Threads)
add_custom_target(tetviz_update_split_tables
  COMMAND tetviz_generate_split_tables "${CMAKE_CURRENT_SOURCE_DIR}/src/split/generated/TetSplitTables.inc"
  COMMENT "Regenerating Kernel/src/split/generated/TetSplitTables.inc"
  VERBATIM)

install(TARGETS tetviz_kernel EXPORT TetViz
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tetviz DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(BUILD_TESTING)
  set(tetviz_kernel_test_sources)
  foreach(_part IN LISTS TETVIZ_KERNEL_PARTS)
    file(GLOB _tst CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test/${_part}/*.cpp")
    list(APPEND tetviz_kernel_test_sources ${_tst})
  endforeach()
  add_executable(tetviz_kernel_tests ${tetviz_kernel_test_sources})
  target_include_directories(tetviz_kernel_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/test")
  target_link_libraries(tetviz_kernel_tests PRIVATE tetviz_kernel GTest::gtest_main CGAL::CGAL TBB::tbb)
  # Real datasets (tests skip without them; $TETVIZ_DATA overrides).
  target_compile_definitions(tetviz_kernel_tests PRIVATE TETVIZ_DEFAULT_DATA_DIR="${TETVIZ_DATA_DIR}")
  include(GoogleTest)
  gtest_discover_tests(tetviz_kernel_tests TEST_PREFIX "kernel." DISCOVERY_TIMEOUT 60)
  add_test(NAME kernel.split_tables.regenerate
    COMMAND "${CMAKE_COMMAND}"
      "-DGENERATOR=$<TARGET_FILE:tetviz_generate_split_tables>"
      "-DOUT=${CMAKE_BINARY_DIR}/Testing/Temporary/TetSplitTables.inc"
      "-DREFERENCE=${CMAKE_CURRENT_SOURCE_DIR}/src/split/generated/TetSplitTables.inc"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_split_tables.cmake")
  set_tests_properties(kernel.split_tables.regenerate PROPERTIES LABELS "kernel" TIMEOUT 600)
endif()
