# ctest script for the benches' smoke tests: runs CMD (a ;-list), fails on a
# non-zero exit code (the benches exit 1 when they find a mismatch) and when
# the output does not match PASS (a regular expression). Never a timing.
separate_arguments(cmd UNIX_COMMAND "${CMD}")
execute_process(COMMAND ${cmd} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
message("${out}")
if(err)
  message("stderr:\n${err}")
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the bench exited with ${rc}")
endif()
if(NOT out MATCHES "${PASS}")
  message(FATAL_ERROR "the output does not match '${PASS}'")
endif()
