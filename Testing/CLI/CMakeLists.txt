# CLI tests: one ctest per case of test_cli.py (exit 77 = skipped).
set(_cases bucky ironprot neghip hydrogen tetramesh bluntfin post convert contour contour-bluntfin mesh missing corrupt badargs)
foreach(_c IN LISTS _cases)
  add_test(NAME cli.${_c} COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py" $<TARGET_FILE:tetviz> ${_c})
  set_tests_properties(cli.${_c} PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "TETVIZ_DEFAULT_DATA_DIR=${TETVIZ_DATA_DIR};TETVIZ_EMBEDDED_DATA_DIR=${CMAKE_SOURCE_DIR}/Data")
endforeach()

# tetviz render (issue 5)
foreach(_c IN ITEMS render accumulated paraview bluntfin badtf defaulttf iso dtf lod)
  add_test(NAME cli.render.${_c} COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_render.py" $<TARGET_FILE:tetviz> ${_c})
  set_tests_properties(cli.render.${_c} PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "TETVIZ_DEFAULT_DATA_DIR=${TETVIZ_DATA_DIR};TETVIZ_EMBEDDED_DATA_DIR=${CMAKE_SOURCE_DIR}/Data")
endforeach()

# tetviz split (issue 6)
foreach(_c IN ITEMS split split-bluntfin split-errors)
  add_test(NAME cli.${_c} COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py" $<TARGET_FILE:tetviz> ${_c})
  set_tests_properties(cli.${_c} PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "TETVIZ_DEFAULT_DATA_DIR=${TETVIZ_DATA_DIR};TETVIZ_EMBEDDED_DATA_DIR=${CMAKE_SOURCE_DIR}/Data")
endforeach()

# tetviz sort (issue 4)
foreach(_c IN ITEMS sort sort-save sort-errors)
  add_test(NAME cli.${_c} COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_sort.py" $<TARGET_FILE:tetviz> ${_c})
  set_tests_properties(cli.${_c} PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "TETVIZ_DEFAULT_DATA_DIR=${TETVIZ_DATA_DIR};TETVIZ_EMBEDDED_DATA_DIR=${CMAKE_SOURCE_DIR}/Data")
endforeach()

# tetviz simplify (issue 12)
foreach(_c IN ITEMS refine decimate bluntfin errors)
  add_test(NAME cli.simplify.${_c} COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_simplify.py" $<TARGET_FILE:tetviz> ${_c})
  set_tests_properties(cli.simplify.${_c} PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "TETVIZ_DEFAULT_DATA_DIR=${TETVIZ_DATA_DIR};TETVIZ_EMBEDDED_DATA_DIR=${CMAKE_SOURCE_DIR}/Data")
endforeach()

# tetviz multires (issue 13)
foreach(_c IN ITEMS refine decimate focus stream errors tf data)
  add_test(NAME cli.multires.${_c} COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_multires.py" $<TARGET_FILE:tetviz> ${_c})
  set_tests_properties(cli.multires.${_c} PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "TETVIZ_DEFAULT_DATA_DIR=${TETVIZ_DATA_DIR};TETVIZ_EMBEDDED_DATA_DIR=${CMAKE_SOURCE_DIR}/Data")
endforeach()

# reliability (issue 16): corrupt meshes through every command, atomic outputs,
# damaged copies of ordinary files (no crash, no hang, one line per error)
foreach(_c IN ITEMS valid id-too-large id-negative nan-point inf-point short-scalars offsets-decreasing
    offsets-past-end nan-scalars atomic)
  add_test(NAME cli.corrupt.${_c} COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_corrupt_mesh.py" $<TARGET_FILE:tetviz> ${_c})
  set_tests_properties(cli.corrupt.${_c} PROPERTIES LABELS "reliability")
endforeach()
add_test(NAME cli.damaged COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_damaged.py" $<TARGET_FILE:tetviz>
  --count 60 --seed 16 --timeout 120)
set_tests_properties(cli.damaged PROPERTIES LABELS "reliability" TIMEOUT 3000
  ENVIRONMENT "TETVIZ_DEFAULT_DATA_DIR=${TETVIZ_DATA_DIR};TETVIZ_EMBEDDED_DATA_DIR=${CMAKE_SOURCE_DIR}/Data")

# resource limits (issue 16): huge declared sizes, the memory budget, 10^6-isovalue sweeps
foreach(_c IN ITEMS huge-legacy huge-xml huge-slc huge-plot3d huge-image budget sweep-completes sweep-capped)
  add_test(NAME cli.limits.${_c} COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/test_limits.py" $<TARGET_FILE:tetviz> ${_c})
  set_tests_properties(cli.limits.${_c} PROPERTIES LABELS "reliability" TIMEOUT 1200)
endforeach()
