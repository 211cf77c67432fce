# tetviz_add_module (cmake/TetVizModule.cmake) lists the files: tvDatasetReader
# (.h + .cxx) is the one wrapped class; the per-format readers tvReadPLOT3D.cxx,
# tvReadVTK.cxx (legacy and XML), tvReadSLC.cxx and tvReadRaw.cxx have no
# header of their own and are private sources, and tvDatasetReaderInternal.h,
# which declares them, is a private header (not wrapped, not installed).
tetviz_add_module(TetViz::IO)
