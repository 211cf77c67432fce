tetviz_add_module(TetViz::FiltersSimplify)
