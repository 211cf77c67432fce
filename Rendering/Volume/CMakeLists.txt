tetviz_add_module(TetViz::RenderingVolume)
