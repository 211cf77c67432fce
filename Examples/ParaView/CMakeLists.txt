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

# Volume rendering (thesis 2.3): the "TetViz Volume" representation serially,
# and with -np 2 (ordered compositing of the ranks' images) against the serial
# image (RMSE <= 1/255). The comparison with the same scene rendered by plain
# VTK (volume_reference.py) is not a test yet: in the first CI-style run the
# ParaView image was off the plain-VTK one by RMSE 36/255 (it covers 23% of the
# pixels against 64%), a difference of scene set-up still to be found (issue 14).
if(EXISTS "${TETVIZ_MAIN_BUILD}/python/tetviz")
  add_test(NAME pv.volume.np1 COMMAND ${_pvbatch} -np 1 "${_ex}/volume.py" --output "${_out}/pv_volume_np1.png")
  set_tests_properties(pv.volume.np1 PROPERTIES ENVIRONMENT "${_env}"
    FIXTURES_SETUP pv_volume_serial LABELS "paraview" TIMEOUT 900
    FAIL_REGULAR_EXPRESSION "Segmentation fault|Traceback|signal [0-9]+")
  add_test(NAME pv.volume.np2 COMMAND ${_pvbatch} -np 2 "${_ex}/volume.py"
    --output "${_out}/pv_volume_np2.png" --reference "${_out}/pv_volume_np1.png")
  set_tests_properties(pv.volume.np2 PROPERTIES ENVIRONMENT "${_env}"
    FIXTURES_REQUIRED pv_volume_serial LABELS "paraview" TIMEOUT 900
    FAIL_REGULAR_EXPRESSION "Segmentation fault|Traceback|signal [0-9]+")
else()
  message(STATUS "TetViz ParaView: no ${TETVIZ_MAIN_BUILD}/python/tetviz: the volume tests are left out")
endif()
