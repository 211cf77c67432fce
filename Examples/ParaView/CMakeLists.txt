# pvbatch tests of the TetViz plugin, each run serially and with -np 2
# (scripts/pvbatch.sh; ctest itself runs under scripts/xvfb.sh).
set(_pvbatch bash "${TETVIZ_SOURCE_ROOT}/scripts/pvbatch.sh")
set(_ex "${CMAKE_CURRENT_SOURCE_DIR}")
set(TETVIZ_MAIN_BUILD "${TETVIZ_SOURCE_ROOT}/build" CACHE PATH
  "The main (VTK 9.1) build tree, for the reference image rendered by plain VTK")
set(TETVIZ_DATA_DIR "${TETVIZ_SOURCE_ROOT}/../shared/data" CACHE PATH "Folder with the real datasets")
set(_env "TETVIZ_PV_BUILD=${CMAKE_BINARY_DIR}" "TETVIZ_DATA=${TETVIZ_DATA_DIR}")
set(_out "${CMAKE_BINARY_DIR}/Testing/Temporary")
include("${CMAKE_CURRENT_SOURCE_DIR}/expected.cmake") # the CLI's counts

function(tetviz_pv_test name)
  cmake_parse_arguments(_t "" "" "ARGS" ${ARGN})
  foreach(_np 1 2)
    set(_n "pv.${name}.np${_np}")
    add_test(NAME ${_n} COMMAND ${_pvbatch} -np ${_np} ${_t_ARGS})
    set_tests_properties(${_n} PROPERTIES ENVIRONMENT "${_env}" LABELS "paraview" TIMEOUT 900
      FAIL_REGULAR_EXPRESSION "Segmentation fault|Traceback|signal [0-9]+")
  endforeach()
endfunction()

# Isosurfaces (thesis 2.2): the triangle counts and areas are those of the
# VTK build's CLI on the same data (`tetviz contour --tets-per-hex 6 ...`,
# see ParaView/README.md); serial and -np 2 must both give them.
tetviz_pv_test(isosurfaces.bluntfin ARGS "${_ex}/isosurfaces.py" --file bluntfinxyz.bin
  --function 100 --array Density --value 0.5 --value 2.0
  --expect-triangles ${TETVIZ_BLUNTFIN_TRIANGLES} --expect-area ${TETVIZ_BLUNTFIN_AREA})
tetviz_pv_test(isosurfaces.post ARGS "${_ex}/isosurfaces.py" --file postxyz.bin
  --function 110 --array Pressure --value 0.95
  --expect-triangles ${TETVIZ_POST_TRIANGLES} --expect-area ${TETVIZ_POST_AREA})

# Errors: one message each, no crash.
tetviz_pv_test(errors ARGS "${_ex}/errors.py")

# Volume rendering (thesis 3): the "TetViz Volume" image against the same
# scene rendered by plain VTK with the main build's mapper (RMSE <= 1/255),
# serially and with -np 2 (ordered compositing of the ranks' images).
if(EXISTS "${TETVIZ_MAIN_BUILD}/python/tetviz")
  add_test(NAME pv.volume.reference
    COMMAND /usr/bin/python3 "${_ex}/volume_reference.py" "${_out}/pv_volume_reference.png")
  set_tests_properties(pv.volume.reference PROPERTIES
    ENVIRONMENT "PYTHONPATH=${TETVIZ_MAIN_BUILD}/python;TETVIZ_DATA=${TETVIZ_DATA_DIR}"
    FIXTURES_SETUP pv_volume_reference LABELS "paraview" TIMEOUT 900)
  foreach(_np 1 2)
    add_test(NAME pv.volume.np${_np} COMMAND ${_pvbatch} -np ${_np} "${_ex}/volume.py"
      --output "${_out}/pv_volume_np${_np}.png" --reference "${_out}/pv_volume_reference.png")
    set_tests_properties(pv.volume.np${_np} PROPERTIES ENVIRONMENT "${_env}"
      FIXTURES_REQUIRED pv_volume_reference LABELS "paraview" TIMEOUT 900
      FAIL_REGULAR_EXPRESSION "Segmentation fault|Traceback|signal [0-9]+")
  endforeach()
else()
  message(STATUS "TetViz ParaView: no ${TETVIZ_MAIN_BUILD}/python/tetviz: the volume tests are left out")
endif()
