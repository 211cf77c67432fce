# The TetViz ParaView plugin: a second build tree, against ParaView 5.11's own
# VTK (Debian's paraview-dev), next to the main tree against Debian's VTK 9.1.
#   bash scripts/build-paraview.sh      (configures ParaView/ into build-paraview/)
# ParaView's CMake package needs the links made by scripts/paraview-env.sh.
cmake_minimum_required(VERSION 3.16)
project(TetVizParaView VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(BUILD_SHARED_LIBS ON CACHE BOOL "Build shared libraries" FORCE)

get_filename_component(TETVIZ_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
include(GNUInstallDirs)
include(CTest)
list(APPEND CMAKE_MODULE_PATH "${TETVIZ_SOURCE_ROOT}/cmake")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

# ------------------------------------------------------------ the kernel (no VTK)
# The same Kernel/CMakeLists.txt as the main tree (its tests stay there).
find_package(Threads REQUIRED)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(TetGen REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
find_package(LibLZMA REQUIRED) # the compact model stream (Kernel multires)
set(_tetviz_testing "${BUILD_TESTING}")
set(BUILD_TESTING OFF)
add_subdirectory("${TETVIZ_SOURCE_ROOT}/Kernel" "${CMAKE_BINARY_DIR}/Kernel")
set(BUILD_TESTING "${_tetviz_testing}")

# ------------------------------------------------------------ ParaView
find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingCore RemotingServerManager RemotingViews)
include(TetVizModule) # tetviz_add_module, used by the modules' CMakeLists.txt

set("_paraview_plugin_default_TetViz" ON)
paraview_plugin_scan(
  PLUGIN_FILES     "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS tetviz_plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  RUNTIME_DESTINATION  "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION  "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "paraview-5.11/plugins"
  PLUGINS ${tetviz_plugins})

# ------------------------------------------------------------ pvbatch tests
if(BUILD_TESTING)
  add_subdirectory("${TETVIZ_SOURCE_ROOT}/Examples/ParaView" "${CMAKE_BINARY_DIR}/Examples/ParaView")
endif()
