# Fuzz harnesses (issue 16). Each harness is one LLVMFuzzerTestOneInput:
# - with TETVIZ_FUZZ=ON (clang), tetviz_fuzz_<name> is a libFuzzer binary
#   built with -fsanitize=fuzzer,address,undefined (scripts/fuzz.sh);
# - in every build with tests, tetviz_fuzz_replay_<name> replays the
#   committed corpus (corpus/<name>/, seeds and every crash input found)
#   through the same function: ctest fuzz.replay.<name>.
set(_harnesses mesh_intake)
foreach(_h IN LISTS _harnesses)
  if(TETVIZ_FUZZ)
    add_executable(tetviz_fuzz_${_h} fuzz_${_h}.cpp)
    target_compile_options(tetviz_fuzz_${_h} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(tetviz_fuzz_${_h} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(tetviz_fuzz_${_h} PRIVATE tetviz_kernel)
  endif()
  if(BUILD_TESTING)
    add_executable(tetviz_fuzz_replay_${_h} fuzz_${_h}.cpp replay_main.cpp)
    target_link_libraries(tetviz_fuzz_replay_${_h} PRIVATE tetviz_kernel)
    add_test(NAME fuzz.replay.${_h} COMMAND tetviz_fuzz_replay_${_h} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_h}")
    set_tests_properties(fuzz.replay.${_h} PROPERTIES LABELS "reliability")
  endif()
endforeach()
