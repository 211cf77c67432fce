# Python tests: /usr/bin/python3 with the build's tetviz package on PYTHONPATH.
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
foreach(_t IN LISTS _tests)
  get_filename_component(_n "${_t}" NAME_WE)
  add_test(NAME python.${_n} COMMAND /usr/bin/python3 "${_t}")
  set_tests_properties(python.${_n} PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/${TETVIZ_PYTHON_DESTINATION};TETVIZ_DEFAULT_DATA_DIR=${TETVIZ_DATA_DIR}")
endforeach()
