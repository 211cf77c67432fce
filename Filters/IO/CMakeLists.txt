tetviz_add_module(TetViz::IO)
