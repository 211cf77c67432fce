tetviz_add_module(TetViz::FiltersSplit)
