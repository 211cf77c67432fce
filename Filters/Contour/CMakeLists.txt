tetviz_add_module(TetViz::FiltersContour)
