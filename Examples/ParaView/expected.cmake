# The combined triangle counts and areas the pvbatch isosurface tests expect
# (6 tets per hex). Measured with the plugin serially
# (scripts/pvbatch.sh Examples/ParaView/isosurfaces.py ...); the -np 2 runs
# must give the same. Blunt Fin: density 0.5 and 2.0; Post: pressure 0.95.
set(TETVIZ_BLUNTFIN_TRIANGLES 21521)
set(TETVIZ_BLUNTFIN_AREA 218.0487368)
set(TETVIZ_POST_TRIANGLES 29804)
set(TETVIZ_POST_AREA 194.6677993)
