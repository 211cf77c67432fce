# ctest script: tetviz_bench on the embedded data, one repetition.
# Checks the exit code, the table header and the JSON output; never a timing.
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
execute_process(
  COMMAND "${BENCH}" --case tetrahedralize,adjacency --data embedded --repeat 1 --warmup 0
          --json "${OUT}/bench.json"
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
message("${out}")
if(err)
  message("stderr:\n${err}")
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "tetviz_bench exited with ${rc}")
endif()
if(NOT out MATCHES "case +variant +dataset +TetViz ms +VTK ms +ratio +TetViz MiB +VTK MiB +ratio")
  message(FATAL_ERROR "no table header in the output")
endif()
foreach(row IN ITEMS "tetrahedralize +5 tets/hex +c60" "tetrahedralize +6 tets/hex +c60"
                     "adjacency +face adjacency +c60" "adjacency +edge table +c60")
  if(NOT out MATCHES "${row}")
    message(FATAL_ERROR "no row '${row}' in the table")
  endif()
endforeach()
if(NOT EXISTS "${OUT}/bench.json")
  message(FATAL_ERROR "no JSON file written")
endif()
file(READ "${OUT}/bench.json" json)
string(JSON n LENGTH "${json}" results)
if(NOT n EQUAL 4)
  message(FATAL_ERROR "the JSON file holds ${n} results, expected 4")
endif()
