tetviz_add_module(TetViz::FiltersSort)
