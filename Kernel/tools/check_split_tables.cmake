# ctest script: regenerate the tetrahedron-splitting tables into OUT and check
# that the result equals the committed file REFERENCE byte for byte.
# Inputs: GENERATOR, OUT, REFERENCE.
file(REMOVE "${OUT}")
execute_process(COMMAND "${GENERATOR}" "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "tetviz_generate_split_tables failed (${rc})")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${REFERENCE}" "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${REFERENCE} is out of date: rebuild it with the tetviz_update_split_tables target")
endif()
message(STATUS "split tables up to date")
