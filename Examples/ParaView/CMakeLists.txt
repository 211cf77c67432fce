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

# Distributed tetrahedralization (each rank reads its sub-extent and splits
# its hexahedra): the gathered tets equal, as sets of corner coordinates,
# those of the whole grid tetrahedralized in one process (in the same run),
# and so do the contours' triangle count and area. A curvilinear PLOT3D grid,
# an SLC volume, a raw volume and a .vti image, 5 tets per hex (the template
# parity) and 6.
tetviz_pv_test(tetrahedralize.bluntfin5 ARGS "${_ex}/tetrahedralize.py" --file bluntfinxyz.bin --tets-per-hex 5)
tetviz_pv_test(tetrahedralize.bluntfin6 ARGS "${_ex}/tetrahedralize.py" --file bluntfinxyz.bin --tets-per-hex 6)
tetviz_pv_test(tetrahedralize.neghip5 ARGS "${_ex}/tetrahedralize.py" --file neghip.slc --tets-per-hex 5)
tetviz_pv_test(tetrahedralize.bucky6 ARGS "${_ex}/tetrahedralize.py" --file Bucky.raw --tets-per-hex 6)
tetviz_pv_test(tetrahedralize.c60_5 ARGS "${_ex}/tetrahedralize.py"
  --file "${TETVIZ_SOURCE_ROOT}/Data/c60.vti" --tets-per-hex 5)

# Errors: one clear message per bad input (missing file, unknown file type,
# missing array, hexahedra where tetrahedra are needed, a volume of a missing
# array), no crash of any rank: check_errors.py runs errors.py under pvbatch
# and checks its output.
foreach(_np 1 2)
  add_test(NAME pv.errors.np${_np} COMMAND /usr/bin/python3 "${_ex}/check_errors.py" -np ${_np})
  set_tests_properties(pv.errors.np${_np} PROPERTIES ENVIRONMENT "${_env}" LABELS "paraview" TIMEOUT 900)
endforeach()

# Simplification (thesis chapter 5) and multiresolution (chapter 6) on the
# project's C60 (Data/c60.vti): counts as the VTK build gives them
# (Examples/Python/simplify.py), the error measured by the script against the
# input with VTK's point location and within the bound; the levels of detail
# equal the refinement run to their accuracy.
set(_c60 "${TETVIZ_SOURCE_ROOT}/Data/c60.vti")
tetviz_pv_test(simplify.c60 ARGS "${_ex}/simplify.py" --file "${_c60}" --error 1.0
  --expect-refine-tets ${TETVIZ_C60_REFINE_TETS} --expect-decimate-tets ${TETVIZ_C60_DECIMATE_TETS})
tetviz_pv_test(multires.c60 ARGS "${_ex}/multires.py" --file "${_c60}" --level 4 --level 2 --level 1
  --expect-tets ${TETVIZ_C60_LEVEL4_TETS} --expect-tets ${TETVIZ_C60_LEVEL2_TETS}
  --expect-tets ${TETVIZ_C60_LEVEL1_TETS})
# Variable resolution (thesis 6.3, 6.5): a focus sphere and a transfer
# function; the error at every datum measured by the script (inside the sphere
# / where visible within the fine accuracy, elsewhere within the coarse one);
# the model applied to other data is refused.
tetviz_pv_test(multires_focus.c60 ARGS "${_ex}/multires_focus.py" --file "${_c60}"
  --other "${TETVIZ_SOURCE_ROOT}/Data/sphere_field.vti")

# Volume rendering (thesis 2.3) with the "TetViz Volume" representation: the
# image of Blunt Fin against the same scene rendered by plain VTK with the
# main build's tvProjectedTetrahedraMapper (volume_reference.py), RMSE <=
# 1/255, serially and with -np 2 (ordered compositing of the ranks' images;
# also against the serial image). The split with a DTF (thesis chapter 4):
# the mesh split along density 2.0 (TetVizTetraSplit, each rank its own
# tets) rendered with the DTF isosurface 2.0, its tet count that of the VTK
# build, no tet crossed by the isovalue, the volume kept, and the image
# against plain VTK's of the same split mesh and DTF.
if(EXISTS "${TETVIZ_MAIN_BUILD}/python/tetviz")
  foreach(_case volume split_dtf)
    set(_args)
    if(_case STREQUAL "split_dtf")
      set(_args --split 2.0 --isosurface 2.0)
    endif()
    add_test(NAME pv.${_case}.reference
      COMMAND /usr/bin/python3 "${_ex}/volume_reference.py" "${_out}/pv_${_case}_reference.png" ${_args})
    set_tests_properties(pv.${_case}.reference PROPERTIES
      ENVIRONMENT "PYTHONPATH=${TETVIZ_MAIN_BUILD}/python;TETVIZ_DATA=${TETVIZ_DATA_DIR}"
      FIXTURES_SETUP pv_${_case}_reference LABELS "paraview" TIMEOUT 900)
    if(_case STREQUAL "split_dtf")
      list(APPEND _args --expect-tets ${TETVIZ_BLUNTFIN_SPLIT_TETS})
    endif()
    add_test(NAME pv.${_case}.np1 COMMAND ${_pvbatch} -np 1 "${_ex}/volume.py" ${_args}
      --output "${_out}/pv_${_case}_np1.png" --reference "${_out}/pv_${_case}_reference.png")
    set_tests_properties(pv.${_case}.np1 PROPERTIES ENVIRONMENT "${_env}"
      FIXTURES_SETUP pv_${_case}_serial FIXTURES_REQUIRED pv_${_case}_reference LABELS "paraview" TIMEOUT 900
      FAIL_REGULAR_EXPRESSION "Segmentation fault|Traceback|signal [0-9]+")
    add_test(NAME pv.${_case}.np2 COMMAND ${_pvbatch} -np 2 "${_ex}/volume.py" ${_args}
      --output "${_out}/pv_${_case}_np2.png" --reference "${_out}/pv_${_case}_reference.png"
      --reference "${_out}/pv_${_case}_np1.png")
    set_tests_properties(pv.${_case}.np2 PROPERTIES ENVIRONMENT "${_env}"
      FIXTURES_REQUIRED "pv_${_case}_reference;pv_${_case}_serial" LABELS "paraview" TIMEOUT 900
      FAIL_REGULAR_EXPRESSION "Segmentation fault|Traceback|signal [0-9]+")
  endforeach()
else()
  message(STATUS "TetViz ParaView: no ${TETVIZ_MAIN_BUILD}/python/tetviz: the volume tests are left out")
endif()
