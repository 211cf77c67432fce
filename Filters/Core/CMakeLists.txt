tetviz_add_module(TetViz::FiltersCore)
vtk_module_link(TetViz::FiltersCore PRIVATE TBB::tbb)
