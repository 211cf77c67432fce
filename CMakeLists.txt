cmake_minimum_required(VERSION 3.16)
project(TetViz VERSION 0.1.0 LANGUAGES C CXX)
# VTK::mpi needs the C language enabled.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CTest)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(TetVizModule)

# Python modules misbehave with static VTK-style modules: always shared.
set(BUILD_SHARED_LIBS ON CACHE BOOL "Build shared libraries" FORCE)
option(TETVIZ_WRAP_PYTHON "Build the tetviz Python package" ON)
option(TETVIZ_BUILD_BENCH "Build the benchmarks in bench/" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

# ---------------------------------------------------------------- dependencies
find_package(Threads REQUIRED)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE) # libeigen3-dev: the lifting's small dense eigenproblem
find_package(TBB REQUIRED)
find_package(TetGen REQUIRED)          # cmake/FindTetGen.cmake (Debian ships no config)
find_package(LibLZMA REQUIRED)         # liblzma-dev: the compact model stream (Kernel multires)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# Where the real datasets live (tests skip cleanly when absent).
set(TETVIZ_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
  "Folder with the real datasets (overridden at run time by $TETVIZ_DATA)")

# ---------------------------------------------------------------- kernel (no VTK)
add_subdirectory(Kernel)
# Fuzz harnesses (issue 16, Testing/Fuzz): the kernel's mesh intake and one
# per reader format; corpus replay tests in every build with tests, libFuzzer
# binaries with -DTETVIZ_FUZZ=ON (clang).
option(TETVIZ_FUZZ "Build the libFuzzer harnesses (clang; -fsanitize=fuzzer,address,undefined)" OFF)

option(TETVIZ_KERNEL_ONLY "Build only the VTK-free kernel and its tests" OFF)
# The sanitizer / fuzz tree (scripts/sanitize.sh, scripts/fuzz.sh): the
# kernel, TetViz::FiltersMesh and TetViz::IO only, the kernel tests, the
# VTK-layer tests of the readers and tetrahedralization, the fuzz harnesses.
option(TETVIZ_READERS_ONLY "Build only the kernel, TetViz::FiltersMesh, TetViz::IO, TetViz::FiltersContour and TetViz::FiltersSplit, their tests and fuzz harnesses (the sanitizer tree)" OFF)
if(TETVIZ_KERNEL_ONLY)
  add_subdirectory(Testing/Fuzz)
  return()
endif()
if(TETVIZ_READERS_ONLY)
  set(TETVIZ_WRAP_PYTHON OFF)
endif()

# ---------------------------------------------------------------- VTK modules
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonSystem CommonMisc
  FiltersCore FiltersGeneral FiltersGeometry FiltersExtraction FiltersSources FiltersModeling
  IOCore IOLegacy IOXML IOImage IOParallel IOGeometry ImagingCore
  RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2
  InteractionStyle TestingRendering CommonComputationalGeometry FiltersHybrid ImagingHybrid
  )
# Every VTK module TetViz's tests, examples and tools may link.
set(TETVIZ_VTK_LIBRARIES ${VTK_LIBRARIES})
if(TETVIZ_WRAP_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
  find_package(VTK REQUIRED COMPONENTS Python WrappingPythonCore)
endif()

if(TETVIZ_READERS_ONLY)
  set(tetviz_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Filters/Mesh/vtk.module" "${CMAKE_CURRENT_SOURCE_DIR}/Filters/IO/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Filters/Contour/vtk.module" "${CMAKE_CURRENT_SOURCE_DIR}/Filters/Split/vtk.module")
else()
  vtk_module_find_modules(tetviz_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Filters" "${CMAKE_CURRENT_SOURCE_DIR}/Rendering")
endif()
vtk_module_scan(
  MODULE_FILES      ${tetviz_module_files}
  WANT_BY_DEFAULT   ON
  PROVIDES_MODULES  tetviz_modules
  ENABLE_TESTS      OFF)
vtk_module_build(
  MODULES             ${tetviz_modules}
  INSTALL_EXPORT      TetViz
  ARCHIVE_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/tetviz"
  CMAKE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}/cmake/tetviz"
  VERSION             "${PROJECT_VERSION}")

if(TETVIZ_WRAP_PYTHON)
  # The package lands in <build>/python/tetviz; PYTHONPATH=<build>/python.
  set(TETVIZ_PYTHON_DESTINATION "python")
  vtk_module_wrap_python(
    MODULES         ${tetviz_modules}
    TARGET          TetViz::Python
    WRAPPED_MODULES tetviz_wrapped_modules
    PYTHON_PACKAGE  "tetviz"
    MODULE_DESTINATION "${TETVIZ_PYTHON_DESTINATION}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    BUILD_STATIC    OFF
    INSTALL_HEADERS OFF)
  add_subdirectory(Wrapping/Python)
endif()

add_subdirectory(Testing/Fuzz)
if(TETVIZ_READERS_ONLY)
  if(BUILD_TESTING)
    add_subdirectory(Testing)
  endif()
  return()
endif()
add_subdirectory(Apps/tetviz)
add_subdirectory(Data)
if(BUILD_TESTING)
  add_subdirectory(Testing)
  add_subdirectory(Examples)
endif()
if(TETVIZ_BUILD_BENCH)
  add_subdirectory(bench)
endif()
