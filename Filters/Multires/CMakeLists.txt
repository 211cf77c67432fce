tetviz_add_module(TetViz::FiltersMultires)
