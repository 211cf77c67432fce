# The `tetviz` command line. Every cmd_*.cxx registers one subcommand.
file(GLOB tetviz_cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cxx")
add_executable(tetviz tvCli.cxx tvCli.h ${tetviz_cli_sources})
target_link_libraries(tetviz PRIVATE ${tetviz_modules} TetViz::Kernel CLI11::CLI11 nlohmann_json::nlohmann_json
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy)
target_compile_definitions(tetviz PRIVATE TETVIZ_VERSION="${PROJECT_VERSION}")
vtk_module_autoinit(TARGETS tetviz MODULES ${tetviz_modules} VTK::IOXML VTK::IOLegacy)
install(TARGETS tetviz RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
