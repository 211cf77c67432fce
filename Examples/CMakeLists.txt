# Examples. Every example is also a test.
file(GLOB _cxx_examples CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Cxx/*.cxx")
foreach(_src IN LISTS _cxx_examples)
  get_filename_component(_name "${_src}" NAME_WE)
  add_executable(${_name} "${_src}")
  target_link_libraries(${_name} PRIVATE ${tetviz_modules} ${TETVIZ_VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS ${_name} MODULES ${tetviz_modules} VTK::IOXML)
  # the example's output extension: .vtu for meshes, .vtp for surfaces
  set(_ext vtu)
  if(_name MATCHES "Contour")
    set(_ext vtp)
  endif()
  add_test(NAME example.cxx.${_name}
    COMMAND ${_name} "${CMAKE_SOURCE_DIR}/Data/c60.vti" "${CMAKE_BINARY_DIR}/Testing/Temporary/example-${_name}.${_ext}")
endforeach()

if(TETVIZ_WRAP_PYTHON)
  file(GLOB _py_examples CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Python/*.py")
  foreach(_src IN LISTS _py_examples)
    get_filename_component(_name "${_src}" NAME_WE)
    add_test(NAME example.python.${_name} COMMAND /usr/bin/python3 "${_src}"
      WORKING_DIRECTORY "${CMAKE_BINARY_DIR}/Testing/Temporary")
    set_tests_properties(example.python.${_name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/${TETVIZ_PYTHON_DESTINATION}")
  endforeach()
endif()
