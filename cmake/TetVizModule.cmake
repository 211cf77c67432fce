# tetviz_add_module(<name>): every tvXxx.cxx in the folder with a tvXxx.h is a
# wrapped class; tv*Internal.h headers are private (not wrapped, not installed).
function(tetviz_add_module name)
  file(GLOB _cxx RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tv*.cxx")
  set(_classes)
  set(_sources)
  foreach(_f IN LISTS _cxx)
    get_filename_component(_base "${_f}" NAME_WE)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_base}.h")
      list(APPEND _classes "${_base}")
    else()
      list(APPEND _sources "${_f}")
    endif()
  endforeach()
  file(GLOB _private RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tv*Internal.h")
  vtk_module_add_module(${name}
    CLASSES ${_classes}
    SOURCES ${_sources}
    PRIVATE_HEADERS ${_private})
  vtk_module_link(${name} PUBLIC TetViz::Kernel)
  vtk_module_compile_features(${name} PUBLIC cxx_std_17)
endfunction()
