tetviz_add_module(TetViz::FiltersMesh)
vtk_module_link(TetViz::FiltersMesh PRIVATE TBB::tbb)
