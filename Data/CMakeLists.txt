# Embedded default datasets: small analytic files committed in this folder,
# written by tetviz_generate_data (deterministic). See README.md.
#
#   cmake --build <build> --target tetviz_update_data   rewrites the committed files
#   ctest -R data.regenerate                            checks they are up to date

set(tetviz_embedded_data
  "${CMAKE_CURRENT_SOURCE_DIR}/c60.vti"
  "${CMAKE_CURRENT_SOURCE_DIR}/scattered.vtp"
  "${CMAKE_CURRENT_SOURCE_DIR}/sphere_field.vti")
# Where other parts of the build (bench, tests) find the embedded data.
set(TETVIZ_EMBEDDED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}" CACHE INTERNAL "Folder of the embedded datasets")

add_executable(tetviz_generate_data generate_data.cxx)
target_link_libraries(tetviz_generate_data PRIVATE
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::vtksys)
vtk_module_autoinit(TARGETS tetviz_generate_data
  MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

add_custom_target(tetviz_update_data
  COMMAND tetviz_generate_data --out "${CMAKE_CURRENT_SOURCE_DIR}"
  COMMENT "Regenerating the embedded datasets in ${CMAKE_CURRENT_SOURCE_DIR}"
  VERBATIM)

install(FILES ${tetviz_embedded_data} DESTINATION "${CMAKE_INSTALL_DATADIR}/tetviz/data")

if(BUILD_TESTING)
  add_executable(tetviz_compare_data compare_data.cxx)
  target_link_libraries(tetviz_compare_data PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
  vtk_module_autoinit(TARGETS tetviz_compare_data
    MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

  # Regenerate into a scratch folder and compare value by value with the
  # committed files.
  add_test(NAME data.regenerate
    COMMAND "${CMAKE_COMMAND}"
      "-DGENERATOR=$<TARGET_FILE:tetviz_generate_data>"
      "-DCOMPARE=$<TARGET_FILE:tetviz_compare_data>"
      "-DOUT=${CMAKE_BINARY_DIR}/Testing/Temporary/data-regenerate"
      "-DREFERENCE=${CMAKE_CURRENT_SOURCE_DIR}"
      "-DFILES=c60.vti;scattered.vtp;sphere_field.vti"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/check_data.cmake")
  set_tests_properties(data.regenerate PROPERTIES LABELS "data" TIMEOUT 120)
endif()
