# The TetViz plugin: the same module sources as the VTK build (Filters/*,
# Rendering/Volume), built against ParaView's own VTK, plus the "TetViz
# Volume" representation (ParaView/Representation).
set(_root "${TETVIZ_SOURCE_ROOT}")
set(TETVIZ_PLUGIN_MODULE_FILES
  "${_root}/Filters/Mesh/vtk.module"
  "${_root}/Filters/IO/vtk.module"
  "${_root}/Filters/Contour/vtk.module"
  "${_root}/Filters/Sort/vtk.module"
  "${_root}/Filters/Split/vtk.module"
  "${_root}/Filters/Simplify/vtk.module"
  "${_root}/Filters/Multires/vtk.module"
  "${_root}/Rendering/Volume/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Representation/vtk.module")
set(TETVIZ_PLUGIN_MODULES
  TetViz::FiltersMesh TetViz::IO TetViz::FiltersContour TetViz::FiltersSort
  TetViz::FiltersSplit TetViz::FiltersSimplify TetViz::FiltersMultires
  TetViz::RenderingVolume TetViz::PVRepresentation)

paraview_add_plugin(TetViz
  REQUIRED_ON_SERVER
  REQUIRED_ON_CLIENT
  VERSION "${PROJECT_VERSION}"
  MODULES ${TETVIZ_PLUGIN_MODULES}
  MODULE_FILES ${TETVIZ_PLUGIN_MODULE_FILES}
  SERVER_MANAGER_XML
    TetVizReader.xml
    TetVizFilters.xml
    TetVizRepresentation.xml
  XML_DOCUMENTATION OFF)
