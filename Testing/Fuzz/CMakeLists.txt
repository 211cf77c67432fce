# Fuzz harnesses (issue 16). Each harness is one LLVMFuzzerTestOneInput:
# - with TETVIZ_FUZZ=ON (clang), tetviz_fuzz_<name> is a libFuzzer binary
#   built with -fsanitize=fuzzer,address,undefined (scripts/fuzz.sh);
# - in every build with tests, tetviz_fuzz_replay_<name> replays the
#   committed corpus (corpus/<name>/, seeds and every crash input found)
#   through the same function: ctest fuzz.replay.<name>.
# mesh_intake and model_stream need the kernel only; the read_<format> harnesses need
# TetViz::IO and TetViz::FiltersMesh (not in a TETVIZ_KERNEL_ONLY build).
set(_kernel_harnesses mesh_intake model_stream)
set(_reader_harnesses)
if(TARGET TetViz::IO AND TARGET TetViz::FiltersMesh)
  set(_reader_harnesses read_vtk read_vtu read_vti read_vtp read_slc read_plot3d read_raw)
endif()
foreach(_h IN LISTS _kernel_harnesses _reader_harnesses)
  set(_targets)
  if(TETVIZ_FUZZ)
    add_executable(tetviz_fuzz_${_h} fuzz_${_h}.cpp)
    target_compile_options(tetviz_fuzz_${_h} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(tetviz_fuzz_${_h} PRIVATE -fsanitize=fuzzer,address,undefined)
    list(APPEND _targets tetviz_fuzz_${_h})
  endif()
  if(BUILD_TESTING)
    add_executable(tetviz_fuzz_replay_${_h} fuzz_${_h}.cpp replay_main.cpp)
    list(APPEND _targets tetviz_fuzz_replay_${_h})
    add_test(NAME fuzz.replay.${_h} COMMAND tetviz_fuzz_replay_${_h} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_h}")
    set_tests_properties(fuzz.replay.${_h} PROPERTIES LABELS "reliability")
  endif()
  foreach(_t IN LISTS _targets)
    target_link_libraries(${_t} PRIVATE tetviz_kernel)
    if(_h IN_LIST _reader_harnesses)
      target_link_libraries(${_t} PRIVATE TetViz::IO TetViz::FiltersMesh VTK::CommonCore VTK::CommonDataModel)
      vtk_module_autoinit(TARGETS ${_t} MODULES TetViz::IO TetViz::FiltersMesh VTK::IOLegacy VTK::IOXML VTK::IOImage)
    endif()
  endforeach()
endforeach()
