vtk_module_add_module(TetViz::PVRepresentation
  CLASSES tvPVProjectedTetrahedraRepresentation tvPVDatasetReader tvPVQuietExecutive
  SOURCES tvPVThreads.cxx
  PRIVATE_HEADERS tvPVThreads.h)
vtk_module_compile_features(TetViz::PVRepresentation PUBLIC cxx_std_17)
find_package(TBB REQUIRED)
vtk_module_link(TetViz::PVRepresentation PRIVATE TBB::tbb)
