# tetviz_bench: TetViz next to its VTK peers, measured in the same run.
# Cases live in cases/*.cxx (globbed) and register themselves; see README.md.
file(GLOB tetviz_bench_cases CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cases/*.cxx")
add_executable(tetviz_bench main.cxx Bench.cxx Bench.h Datasets.cxx ${tetviz_bench_cases})
target_include_directories(tetviz_bench PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

set(tetviz_bench_vtk
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::CommonSystem
  VTK::FiltersCore VTK::FiltersGeneral VTK::IOXML VTK::IOParallel VTK::RenderingCore)
# TetViz modules present in this build (cases use __has_include for classes
# that may not exist yet).
set(tetviz_bench_modules)
foreach(_m IN ITEMS TetViz::FiltersMesh TetViz::IO TetViz::FiltersSort)
  if(TARGET ${_m})
    list(APPEND tetviz_bench_modules ${_m})
  endif()
endforeach()
target_link_libraries(tetviz_bench PRIVATE
  ${tetviz_bench_modules} TetViz::Kernel ${tetviz_bench_vtk}
  TBB::tbb CLI11::CLI11 nlohmann_json::nlohmann_json)
get_filename_component(tetviz_bench_embedded "${CMAKE_CURRENT_SOURCE_DIR}/../Data" ABSOLUTE)
target_compile_definitions(tetviz_bench PRIVATE
  TETVIZ_DEFAULT_DATA_DIR="${TETVIZ_DATA_DIR}"
  TETVIZ_EMBEDDED_DATA_DIR="${tetviz_bench_embedded}")
target_compile_options(tetviz_bench PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS tetviz_bench MODULES ${tetviz_bench_modules} ${tetviz_bench_vtk})

if(BUILD_TESTING)
  # Smoke test: the runner works end to end on the embedded data (no timing
  # is asserted; only the exit code, the table header and the JSON file).
  add_test(NAME bench.smoke
    COMMAND "${CMAKE_COMMAND}"
      "-DBENCH=$<TARGET_FILE:tetviz_bench>"
      "-DOUT=${CMAKE_BINARY_DIR}/Testing/Temporary/bench-smoke"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.cmake")
  set_tests_properties(bench.smoke PROPERTIES LABELS "bench" TIMEOUT 300)
endif()

# Isosurface extraction in the style of the thesis's Table 2.2 (issue 3): a
# dedicated runner, as its table (per isovalue, several VTK configurations,
# a sweep with median ratios) does not fit the one-peer rows above.
if(TARGET TetViz::FiltersContour)
  add_executable(tetviz_bench_contour contour/ContourBench.cxx)
  target_link_libraries(tetviz_bench_contour PRIVATE TetViz::FiltersContour TetViz::FiltersMesh TetViz::IO
    VTK::FiltersCore VTK::IOXML VTK::CommonExecutionModel CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(tetviz_bench_contour PRIVATE
    TETVIZ_DEFAULT_DATA_DIR="${TETVIZ_DATA_DIR}"
    TETVIZ_EMBEDDED_DATA_DIR="${tetviz_bench_embedded}")
  vtk_module_autoinit(TARGETS tetviz_bench_contour MODULES TetViz::FiltersContour TetViz::IO VTK::FiltersCore VTK::IOXML)
  if(BUILD_TESTING)
    # Fails on the bench's exit code (a triangle count off VTK's) too.
    add_test(NAME bench.contour.smoke COMMAND "${CMAKE_COMMAND}"
      "-DCMD=$<TARGET_FILE:tetviz_bench_contour> --data c60 --repeat 1 --sweep 3"
      "-DPASS=sweep of 3 isovalues: median ratio"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_smoke.cmake")
    set_tests_properties(bench.contour.smoke PROPERTIES LABELS "bench" TIMEOUT 300)
  endif()
endif()

# Direct volume rendering (issue 5): tvProjectedTetrahedraMapper next to VTK's
# unstructured-grid volume mappers, each image measured against the reference.
if(TARGET TetViz::RenderingVolume)
  add_executable(tetviz_bench_render render/RenderBench.cxx)
  # tvTestCamera.h: the camera framing and volume property the rendering tests share
  target_include_directories(tetviz_bench_render PRIVATE "${CMAKE_SOURCE_DIR}/Testing/Cxx")
  target_link_libraries(tetviz_bench_render PRIVATE TetViz::RenderingVolume TetViz::FiltersMesh TetViz::IO
    VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::IOImage
    VTK::IOXML VTK::FiltersCore VTK::FiltersGeneral CLI11::CLI11 nlohmann_json::nlohmann_json)
  foreach(_m IN ITEMS TetViz::FiltersSort)
    if(TARGET ${_m})
      target_link_libraries(tetviz_bench_render PRIVATE ${_m})
    endif()
  endforeach()
  target_compile_definitions(tetviz_bench_render PRIVATE
    TETVIZ_DEFAULT_DATA_DIR="${TETVIZ_DATA_DIR}"
    TETVIZ_EMBEDDED_DATA_DIR="${tetviz_bench_embedded}")
  vtk_module_autoinit(TARGETS tetviz_bench_render MODULES TetViz::RenderingVolume TetViz::IO
    VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::IOImage VTK::IOXML)
  if(BUILD_TESTING)
    # Every mapper on the embedded C60 at 64x64: TetViz's in-window image must
    # be within tolerance of the reference (else the bench exits 1), and no
    # row may fail.
    add_test(NAME bench.render.smoke COMMAND "${CMAKE_COMMAND}"
      "-DCMD=$<TARGET_FILE:tetviz_bench_render> --data c60 --size 64 --repeat 1 --out ${CMAKE_BINARY_DIR}/Testing/Temporary/bench-render-smoke"
      "-DPASS=tvProjectedTetrahedraMapper .window."
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_smoke.cmake")
    set_tests_properties(bench.render.smoke PROPERTIES LABELS "bench" TIMEOUT 300 FAIL_REGULAR_EXPRESSION "FAILED")
  endif()
endif()

# Isosurfaces inside the volume and DTFs (issue 6): the thesis's Table 4.1.
if(TARGET TetViz::RenderingVolume)
  add_executable(tetviz_bench_split split/SplitBench.cxx)
  # tvTestCamera.h: the camera framing and volume property the rendering tests share
  target_include_directories(tetviz_bench_split PRIVATE "${CMAKE_SOURCE_DIR}/Testing/Cxx")
  target_link_libraries(tetviz_bench_split PRIVATE TetViz::RenderingVolume TetViz::FiltersMesh TetViz::IO
    VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::IOImage
    VTK::IOXML CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(tetviz_bench_split PRIVATE
    TETVIZ_DEFAULT_DATA_DIR="${TETVIZ_DATA_DIR}"
    TETVIZ_EMBEDDED_DATA_DIR="${tetviz_bench_embedded}")
  vtk_module_autoinit(TARGETS tetviz_bench_split MODULES TetViz::RenderingVolume TetViz::IO
    VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::IOImage VTK::IOXML)
  if(BUILD_TESTING)
    # With the reference: the split images must be within RMSE 1/255 of it.
    add_test(NAME bench.split.smoke COMMAND "${CMAKE_COMMAND}"
      "-DCMD=$<TARGET_FILE:tetviz_bench_split> --size 64 --repeat 1"
      "-DPASS=split bench: every check passed"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_smoke.cmake")
    set_tests_properties(bench.split.smoke PROPERTIES LABELS "bench" TIMEOUT 300)
  endif()
endif()

# Simplification (issue 12): the thesis's Tables 5.1-5.3, refinement and
# decimation next to vtkUnstructuredGridQuadricDecimation, every row measured.
if(TARGET TetViz::FiltersSimplify)
  add_executable(tetviz_bench_simplify simplify/SimplifyBench.cxx)
  target_include_directories(tetviz_bench_simplify PRIVATE "${CMAKE_SOURCE_DIR}/Filters/Mesh")
  target_link_libraries(tetviz_bench_simplify PRIVATE TetViz::FiltersMesh TetViz::IO TetViz::Kernel
    VTK::FiltersCore VTK::CommonExecutionModel CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(tetviz_bench_simplify PRIVATE
    TETVIZ_DEFAULT_DATA_DIR="${TETVIZ_DATA_DIR}"
    TETVIZ_EMBEDDED_DATA_DIR="${tetviz_bench_embedded}")
  vtk_module_autoinit(TARGETS tetviz_bench_simplify MODULES TetViz::IO VTK::FiltersCore)
  if(BUILD_TESTING)
    # Both methods and VTK's decimator on the embedded C60 at two rows; fails
    # when a measured accuracy is above the requested one (exit code 1).
    add_test(NAME bench.simplify.smoke COMMAND "${CMAKE_COMMAND}"
      "-DCMD=$<TARGET_FILE:tetviz_bench_simplify> --data c60 --rows 4,1"
      "-DPASS=vtkUnstructuredGridQuadricDecimation at the decimation"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_smoke.cmake")
    set_tests_properties(bench.simplify.smoke PROPERTIES LABELS "bench" TIMEOUT 600)
  endif()
endif()

# Multiresolution (issue 13): the thesis's Table 5.4, levels of detail of the
# historical model next to the full mesh, rendered by the same mappers.
if(TARGET TetViz::FiltersMultires AND TARGET TetViz::RenderingVolume AND TARGET TetViz::FiltersSort
   AND TARGET TetViz::FiltersContour)
  add_executable(tetviz_bench_multires multires/MultiresBench.cxx multires/ExtractRate.cxx
    multires/LevelRendering.cxx)
  # tvTestCamera.h: the camera framing and volume property the rendering tests share
  target_include_directories(tetviz_bench_multires PRIVATE "${CMAKE_SOURCE_DIR}/Testing/Cxx")
  target_link_libraries(tetviz_bench_multires PRIVATE TetViz::FiltersMultires TetViz::RenderingVolume
    TetViz::FiltersSort TetViz::FiltersContour TetViz::FiltersMesh TetViz::IO TetViz::Kernel
    VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::IOXML
    CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(tetviz_bench_multires PRIVATE
    TETVIZ_DEFAULT_DATA_DIR="${TETVIZ_DATA_DIR}"
    TETVIZ_EMBEDDED_DATA_DIR="${tetviz_bench_embedded}")
  target_compile_options(tetviz_bench_multires PRIVATE -Wall -Wextra)
  vtk_module_autoinit(TARGETS tetviz_bench_multires MODULES TetViz::RenderingVolume TetViz::IO
    VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::IOXML)
  if(BUILD_TESTING)
    # The embedded C60 at 64x64: fails (exit 1) when a level's measured error
    # is above its accuracy, a count is off, or a stream prefix does not load.
    add_test(NAME bench.multires.smoke COMMAND "${CMAKE_COMMAND}"
      "-DCMD=$<TARGET_FILE:tetviz_bench_multires> --data c60 --size 64 --repeat 1 --decimate-sizes --out ${CMAKE_BINARY_DIR}/Testing/Temporary/bench-multires-smoke"
      "-DPASS=multires bench: every check passed"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/run_smoke.cmake")
    set_tests_properties(bench.multires.smoke PROPERTIES LABELS "bench" TIMEOUT 600)
  endif()
endif()

# The lifting on meshes that are not grid splits (issue 15 part 3): decision
# and seconds per step within a time limit (bench/sort/LiftingBench.cxx).
if(TARGET TetViz::FiltersMesh AND TARGET TetViz::IO)
  add_executable(tetviz_bench_lifting sort/LiftingBench.cxx)
  target_link_libraries(tetviz_bench_lifting PRIVATE TetViz::FiltersMesh TetViz::IO TetViz::Kernel
    VTK::FiltersCore VTK::FiltersGeneral VTK::CommonExecutionModel CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(tetviz_bench_lifting PRIVATE TETVIZ_DEFAULT_DATA_DIR="${TETVIZ_DATA_DIR}")
  target_compile_options(tetviz_bench_lifting PRIVATE -Wall -Wextra)
  vtk_module_autoinit(TARGETS tetviz_bench_lifting MODULES TetViz::FiltersMesh TetViz::IO VTK::FiltersCore
    VTK::FiltersGeneral)
endif()
